#pragma once

// Base Control, the last guard (doc/ARCHITECTURE.md; paper §4: Xavier's base control module drove
// the wheels, avoided obstacles and reported sonar and laser). Every velocity command, from any
// module, passes through Step before it reaches the wheels:
//
//  1. clip to the speed limits (20 cm/s by default, paper §5);
//  2. stop on bump: a bump panel contact stops the base and holds it for bump_hold_s;
//  3. guarded motion: sweep the robot's disc along the commanded arc (forwards or backwards) and
//     find the free travel before it would come within clearance_m of a sonar or laser return;
//     limit the speed so that the base, reacting after reaction_time_s and braking at decel_v,
//     stops stop_margin_m short of that point, and ramp it down linearly over slow_distance_m so
//     the approach is gentle. Returns the base is already moving away from do not block, so the
//     base may back away from something close (if nothing is behind) and turn in place (a round
//     synchronous-drive base sweeps nothing new when it turns in place).
//  4. stale readings: without a reading newer than readings_timeout_s, no translation.
//
// With the defaults, at top speed the base needs 0.2 m/s * 0.2 s + (0.2 m/s)^2 / (2 * 0.5 m/s^2)
// = 0.08 m to stop: someone stepping into its path more than ~0.18 m ahead of its rim is never
// touched (test/navigation/base_control_test.cpp).
//
// Frames: readings in base_link (RangeReadings), commands in base_link [m/s, rad/s].
// A pure function of its inputs and a little state (the bump hold). No clock, no ROS.

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "stand_in_line/common/geometry.h"
#include "stand_in_line/common/options.h"
#include "stand_in_line/common/range_readings.h"

namespace stand_in_line::navigation {

struct BaseControlOptions {
  double max_v = 0.20;  // [m/s] paper §5: "a maximum speed of 20 cm/s" for safety
  double max_w = 0.8;   // [rad/s] sim::BaseMotionOptions' default (the rim at ~0.24 m/s)
  // [m/s^2] deceleration the base can be counted on: sim::BaseMotionOptions' acceleration limit.
  double decel_v = 0.5;
  // [s] from a reading to the base braking: a 10 Hz control cycle plus the sonar ring's firing
  // cycle (chosen, conservative: Xavier's sonars fired in ~0.1-0.2 s).
  double reaction_time_s = 0.2;
  double robot_radius_m = 0.305;  // [m] the 24-inch base (paper §4)
  // [m] returns closer than this to the rim along the swept arc block the motion (the width of the
  // corridor swept on each side is radius + clearance). Chosen: 5 cm passes a 1.4 m doorway with
  // the planner's 0.1 m margin, yet keeps a hand's width to a person beside the path.
  double clearance_m = 0.05;
  // [m] the clearance to returns the map explains (within map_explained_m of its walls and
  // furniture, when Step is given the map), which do not overhang what the laser and sonar see
  // as people's torsos overhang their legs: config/navigation.yaml keeps 0.15 m from people, and
  // that left no way between the jambs of a 0.9-1.0 m door with the sonar cones' spread. Chosen:
  // the 5 cm of clearance_m's default; never more than clearance_m is used.
  double map_clearance_m = 0.05;
  // [m] a return this close to the map's walls or furniture is theirs. Chosen smaller than the
  // navigator's map_explained_m (0.2): someone standing against a wall keeps the full clearance
  // unless their legs are within a localization error of it.
  double map_explained_m = 0.1;
  // [m] the base stops this much before the blocking point (so its rim ends >= clearance +
  // margin = 0.1 m from a person straight ahead). Chosen with the stand-in-line behaviour's counter
  // stop (0.55 m from base_link, i.e. 0.245 m from the rim) in mind: the approach must get there.
  double stop_margin_m = 0.05;
  // [m] speed ramps down linearly over this much free travel (chosen: 2 s at top speed).
  double slow_distance_m = 0.4;
  // [m/s] within the slow-down ramp the speed is never cut below this while the base can still
  // stop in time (chosen: a 5 cm/s creep stops within 1.25 cm; without it the linear ramp would
  // approach a counter or the person ahead exponentially slowly).
  double approach_v = 0.05;
  double min_v = 0.01;  // [m/s] allowed speeds below this are a stop
  // [rad] half-width of a sonar cone (30 deg, paper §4 / the URDF): the echo may come from
  // anywhere across it, so a reading blocks as an arc of points at its range, less the bearings
  // covered by another transducer's cone that heard nothing that close (the ring's cones overlap).
  double sonar_half_cone_rad = 0.2617993877991494;
  double sonar_max_range_m = 6.4;   // [m] readings at or beyond are "no echo"
  double readings_timeout_s = 0.5;  // [s] older readings allow no translation
  double bump_hold_s = 1.0;         // [s] stopped after the last bump contact

  static BaseControlOptions Load(OptionReader& reader);
  void Validate() const;
};

struct BaseControlOutput {
  Velocity velocity;         // what goes to the wheels
  bool clipped = false;      // the command exceeded a speed limit
  bool slowed = false;       // the translation was reduced for an obstacle
  bool blocked = false;      // ... to zero (a translation was asked for)
  bool bumped = false;       // stopped by the bump hold
  bool stale = false;        // no fresh readings: translation refused
  double free_travel_m = 0;  // [m] along the commanded arc before the clearance is violated
  double nearest_m = 0;      // [m] nearest return to the rim in any direction (inf if none)
};

class BaseControl {
 public:
  explicit BaseControl(BaseControlOptions options);

  // [m] from a point (base_link) to the nearest wall or piece of furniture of the map, as the
  // robot's localization places it; empty: no map (every return keeps clearance_m).
  using MapClearance = std::function<double(const Eigen::Vector2d&)>;

  // `time` [s] now; `command` from any module; `readings` (base_link) taken at `readings_time`
  // [s]; `bumped`: a bump panel is in contact now; `map`: how far each return lies from the
  // map's walls (those within map_explained_m keep map_clearance_m).
  BaseControlOutput Step(double time, const Velocity& command, const RangeReadings& readings,
                         double readings_time, bool bumped, const MapClearance& map = {});

  // [m/s] the fastest speed that still stops within `travel` [m] (reaction then braking).
  double StoppableSpeed(double travel) const;
  // [m] distance covered from speed v [m/s] until standstill.
  double StoppingDistance(double v) const;

  const BaseControlOptions& Options() const { return options_; }
  // New limits from the next Step on (dynamic_reconfigure); throws OptionError and keeps the old
  // ones when `options` fail validation. The bump hold carries over.
  void SetOptions(const BaseControlOptions& options);

 private:
  BaseControlOptions options_;
  double last_bump_time_ = -1e300;
};

// [m] free travel along the arc of (v, w) [m/s, rad/s] (direction from the sign of v) before a
// disc of `radius` [m] centred on base_link comes within `clearance` [m] of any of `points`
// (base_link; `clearances`, when given, one per point instead), looked at up to `horizon` [m]
// (returned when nothing blocks). Points the disc moves away from do not block. v == 0 gives
// `horizon` (turning in place sweeps nothing).
double FreeTravel(const std::vector<Eigen::Vector2d>& points, double v, double w, double radius,
                  double clearance, double horizon,
                  const std::vector<double>* clearances = nullptr);

}  // namespace stand_in_line::navigation
