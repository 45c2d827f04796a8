#pragma once

// A scenario for the simulator's headless trials: a site (the map and the points of service,
// robot/site.h) and who is there. Read from YAML through OptionReader: every key is validated, an
// unknown key or a bad value is an OptionError naming the file and the key
// ("s.yaml: service_points[0].people_in_line: ..."). The site comes in one of two forms:
//
//   site: data/sites/foyer.yaml    # a site file (robot/site.h), as a real robot's nodes read it;
//                                  # relative paths: against the scenario's folder first, then
//                                  # the package root (the nearest folder above with package.xml)
//   service_points:                # optional: who queues at the site's points, by name (the
//     - name: kiosk                # keys below from line_path on; the site's own keys - pose,
//       people_in_line: 3          # line_direction, feeds, mean_service_s - are the site's)
//
// or inline, the site's keys in the scenario itself (as map_server YAML + points):
//
//   map: data/maps/foyer.yaml      # required; map_server YAML (see navigation/occupancy_map.h),
//                                  # relative as `site`
//   service_points:                # required, at least one
//     - name: kiosk                # required, unique
//       pose: [x, y, yaw]          # required; the served customer, facing the counter [m, rad]
//       line_direction: yaw        # optional [rad]; default pose yaw + pi (away from the counter)
//       mean_service_s: 60         # optional [s]: what the robot expects per person; default
//                                  # the mean of service_time_s over the servers it feeds
//       line_path: [[x, y], ...]   # optional polyline the line follows, >= 2 points
//       people_in_line: 3          # optional, 0..kMaxPeopleInLine (14), default 0
//       service_time_s: [8, 25]    # optional uniform range, 0 < lo <= hi; default [8, 25]
//       feeds: [kiosk, kiosk2]     # optional: this is one line feeding several servers (a
//                                  # bank's queue): its head waits at `pose` (a "wait here"
//                                  # spot, no counter) and is served at whichever of the named
//                                  # service points frees first, then leaves (sideways, or
//                                  # the first other way clear of the map's walls). Each
//                                  # name must be another service point with people_in_line 0
//                                  # and no feeds of its own, fed by this line only; a fed point
//                                  # is then no line of its own (arrivals never join it, the
//                                  # robot never chooses it) and only its pose counts; the
//                                  # line's service_time_s is each customer's time at a server
//                                  # (a fed point giving service_time_s is an error)
//       backwards: [1]             # optional: which of the people_in_line (0 = the head) stand
//                                  # facing away from the one ahead, in addition to those drawn
//                                  # with people.backward_fraction
//   arrivals: {rate_per_min: 1.0, start_s: 5,   # optional; rate >= 0 (0 = none), start >= 0:
//              times_s: [12],                   #   Poisson arrivals from start_s, plus these
//              from: [x, y]}                    #   fixed times [s]; `from`: where arrivals
//                                               #   appear (free floor; default: 5 m beyond the
//                                               #   line's end along it, up to 2 m nearer
//                                               #   where the robot or someone stands there;
//                                               #   an arrival waits while all is taken)
//   bystanders: [[x, y, yaw], ...]              # optional, at most kMaxBystanders (50)
//   people:                        # optional; each person's body is drawn from these (the
//                                  # distributions and their sources: sim/body.h). A range
//                                  # [min, max] truncates the draw; a number pins the value
//     height_m: [1.10, 2.00]       # stature, in [1, 2.3]
//     child_fraction: 0.05         # children: 1.10-1.50 m (within height_m)
//     female_fraction: 0.5         # adult statures and breadths by sex (ANSUR II)
//     shoulder_semi_width_m: [0.17, 0.26]   # chest ellipse across (arms included), [0.1, 0.4]
//     chest_semi_depth_m: [0.09, 0.16]      # chest ellipse front to back, [0.06, 0.25]
//     head_radius_m: [0.08, 0.11]           # skull sphere, [0.06, 0.14]
//     head_forward_m: [0.0, 0.07]           # head centre ahead of the torso's, [-0.05, 0.12]
//     lean_forward_deg: [-4, 6]             # upper body about the hips, [-15, 15]
//     lean_side_deg: [-3, 3]                # [-15, 15]
//     girth: [0.9, 1.15]                    # hips and legs across, uniform, [0.5, 2]
//     heads: [plain, bald, hat, upswept]    # uniform over the list (repeats weigh more)
//     arms: [hanging, hanging, crossed, pockets, phone, cup]   # (or none: the armless body)
//     bags: [none, none, none, backpack, shoulder_bag]
//     coat_fraction: 0.25          # a coat to the knees
//     left_handed_fraction: 0.1    # the phone or cup in the left hand
//     backward_fraction: 0.1       # people in line facing away from the one ahead
//     facing_jitter_deg: 15
//   lighting: normal               # normal | harsh
//   robot: {start: [x, y, yaw],    # required
//           order_at: [x, y, yaw]} # optional (coffee): where the order is given and the cup
//                                  # delivered; default start
//   task: line                     # line | coffee
//   time_limit_s: 600              # in (0, 7200]
//   seed: 1                        # integer >= 0
//
// Every position (service points, line_path points, bystanders, robot.start) must lie on a free
// cell of the map. Angles are in radians, in the scene frame (REP-103).
//
// The loader then runs Scenario::Check, which refuses a scenario that cannot be: a person (of a
// line, as the simulator places them, or a bystander) whose body is in a wall or off the map, a
// line that runs through a wall, two people in one spot, a person on the robot's start or order
// place, the robot's start in a wall, and more people, points or arrivals than the limits below.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "stand_in_line/common/options.h"
#include "stand_in_line/navigation/occupancy_map.h"
#include "stand_in_line/robot/site.h"
#include "stand_in_line/sim/body.h"
#include "stand_in_line/sim/scene.h"  // Lighting
#include "stand_in_line/social/personal_space.h"

namespace stand_in_line::sim {

// What a scenario may ask of the simulator: every person is a Bullet body that is rendered,
// ray-cast and stepped each 0.1 s, so their number bounds a trial's time and memory.
constexpr int kMaxServicePoints = 16;
// Per line: lines of 10 and 14 were joined and served on seeds 1-2 (foyer, westwards); at 20 the
// robot's localization drifted 1.9 m walking down the 15 m line and it stood in at place 13
// ("done with 4 people still ahead").
constexpr int kMaxPeopleInLine = 14;
constexpr int kMaxBystanders = 50;
constexpr int kMaxLinePathPoints = 200;
constexpr int kMaxArrivals = 200;  // fixed times plus the Poisson rate's expected number
constexpr double kMaxTimeLimitS = 7200.0;
constexpr std::uint64_t kMaxSeed = 9223372036854775807ULL;  // 2^63 - 1 (a YAML integer)

// What Scenario::Check assumes of the simulator; the defaults are the built-in ones
// (config/sim.yaml, urdf/xavier.urdf). The simulator checks again with its own.
struct PlacementRules {
  double initial_spacing_m = 0.75;  // SimulationOptions::initial_spacing_m
  double robot_radius_m = 0.305;    // RobotModel::BaseRadius()
};

// A point of service of the site (name, pose, line direction, servers) and who queues there.
struct ServicePointSpec : robot::SitePoint {
  std::vector<Eigen::Vector2d> line_path;  // empty = straight along line_direction
  int people_in_line = 0;
  double service_time_min_s = 8.0;
  double service_time_max_s = 25.0;
  bool service_time_given = false;  // service_time_s was in the file (a fed point must not)
  std::vector<int> backwards;       // indices into the initial people (0 = head)
};

struct ArrivalSpec {
  double rate_per_min = 0.0;  // 0 = no arrivals
  double start_s = 0.0;
  std::vector<double> times_s;          // fixed arrival times [s], ascending
  std::optional<Eigen::Vector2d> from;  // where arrivals appear
};

// The people's bodies (drawn per person, sim/body.h's distributions) and stance.
struct PeopleVariation : BodyDistribution {
  double backward_fraction = 0.1;
  double facing_jitter_deg = 15.0;
};

enum class Task { kLine, kCoffee };

struct Scenario {
  std::string site_path;  // the site file named by `site:` (resolved); empty = inline
  std::string map_path;   // resolved
  navigation::OccupancyMap map;
  std::vector<ServicePointSpec> service_points;
  ArrivalSpec arrivals;
  std::vector<Pose2> bystanders;
  PeopleVariation people;
  Lighting lighting = Lighting::kNormal;
  Pose2 robot_start;
  Pose2 order_at;  // = robot_start unless robot.order_at is given
  Task task = Task::kLine;
  double time_limit_s = 600.0;
  std::uint64_t seed = 1;
  std::string source = "scenario";  // the file (or generator) named in Check's messages

  // Refuses a scenario that cannot be, throwing OptionError "<source>: <key>: <why>" that names
  // the key and the person: people of a line (placed as the simulator places them, `rules`'
  // spacing apart along the line from its service point, each facing the one ahead), bystanders,
  // fed servers' customers and arrivals' `from` must have their whole torso (girth
  // people.girth max) on free floor; the line between consecutive people of a line must not
  // cross a wall or leave the map; no two of them may overlap; none may stand within the robot's
  // radius of robot.start or robot.order_at; the robot's base at robot.start and robot.order_at
  // must be on free floor; counts within the limits above. Load runs it with the default rules;
  // a scenario built in code (a generator) calls it on its own output.
  void Check(const PlacementRules& rules = {}) const;

  // Index of the service point named `name`, or -1.
  int FindServicePoint(const std::string& name) const {
    return robot::FindPoint(service_points, name);
  }
  // Whether service point `index` is a server another line feeds (then it is no line itself).
  bool IsFed(int index) const { return robot::IsFed(service_points, index); }
  // The service points that are lines people stand in (not fed), ascending.
  std::vector<int> Lines() const { return robot::LinesOf(service_points); }
  // The service points line `index` feeds, in its `feeds` order (empty: served at its pose).
  std::vector<int> Servers(int index) const { return robot::ServersOf(service_points, index); }
  // The site: what the robot is told of the place (the map and the points of service).
  robot::Site Site() const;

  // Reads a scenario file; throws OptionError naming the file and the key.
  static Scenario Load(const std::string& path);
  // From YAML text; relative map paths resolve against `base_dir`, then the package root above it.
  static Scenario FromString(const std::string& text, const std::string& where,
                             const std::string& base_dir);
};

// The point at arc length s [m] along a service point's line: from its pose through line_path,
// then straight on along the last leg (or along line_direction when there is no path). The
// simulator stands the line's person k at s = k * initial_spacing_m.
Eigen::Vector2d PointAlongLine(const ServicePointSpec& sp, double s);

}  // namespace stand_in_line::sim
