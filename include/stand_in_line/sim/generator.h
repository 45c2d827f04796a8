#pragma once

// A generator of sites and scenarios nobody hand-made: from a seed it draws a building (a hall or
// foyer, rooms with doors, corridors that turn, pillars, tables, a counter on any wall with one
// to three points of service), who is there (lines, bystanders, arrivals), where the robot starts
// and the lighting, and writes them as the shipped ones are written: a map_server map (YAML +
// PGM), a site file (robot/site.h) and a scenario (sim/scenario.h, the site inline).
//
// The distributions (every draw uniform unless said; sizes in metres, angles in degrees):
//   hall          width 6-40, depth 6-min(25, width); a rectangle, or (30 %) L-shaped: a corner
//                 of 30-50 % x 30-50 % cut away (never on the counter's wall)
//   counter       against one wall (north, east, south or west, uniform), 0.6-0.9 deep, long
//                 enough for its servers (1.6-2.2 apart) plus 0.5-2 at each end
//   servers       1 (60 %), 2 (25 %) or 3 (15 %); each customer stands 0.6 from the counter
//                 facing it. Two or three servers are either one line feeding them all (50 %:
//                 its head waits 2.5-3.5 from the counter, `feeds`) or a line each
//   lines         0-8 people each (uniform); a line leaves the counter square to it tilted by
//                 up to +-10; a single line of 3 or more is bent (30 %) by 30-75 either way after
//                 1 to n-2 people, and then (50 %) a table or a pillar stands where it would
//                 have gone straight on: the line follows the furniture. Each person faces away
//                 from the one ahead with probability 0.1 (`backwards`), on top of the bodies'
//                 own backward_fraction
//   rooms         line task: 50 %, coffee task: always, one room of 4-9 x 4-8 joined to a
//                 wall other than the counter's, directly by a door (35 %) or by a corridor
//                 (1.4-2.4 wide, a leg of 3-12 and, half the time, a turn and a second leg of
//                 3-12); doors 0.9-1.6 wide (never wider than the corridor); a desk in the room
//   furniture     0-3 pillars (square 0.4-0.8 or round, radius 0.2-0.4) and 0-6 tables
//                 (0.7-1.6 x 0.6-1.0, one per 25 m2 of hall at most) in the hall, kept 1.4 from
//                 doorways, off the counter's service area and off the lines' lanes (the line,
//                 two places beyond its end and 0.7 either side) but anywhere else: across the
//                 robot's way too
//   bystanders    0-5 (0 with 30 %), each one of: anywhere in the hall; on the straight way from
//                 the robot's start to the line's end (30-70 % of the way); beside the viewing
//                 spot (1.0-1.6 to the side of the line's end, facing the line); beside a doorway
//                 (0.6-1.0 off its axis, 0.5 into the hall: the doorway stays passable)
//   arrivals      none (40 %) or a Poisson rate of 0.3-4 per minute, at most 80 % of what the
//                 servers serve; they appear at the hall side of a doorway when there is one
//   robot         line task: near the line (35 %: 1.5-3 beside its end), across the hall (35 %:
//                 the half away from the counter), in the room (30 %, when there is one; else
//                 across the hall); coffee task: it starts in the room, where the order is given
//                 and the cup delivered (`robot.order_at` = start); heading uniform
//   service       each line's service time: a uniform range [lo, lo + 5..30] with lo in 8-30 s
//   lighting      harsh 25 %, else normal
//   time limit    240 s + 1.3 x the planned route at 0.3 m/s (twice for coffee) + 1.5 x the
//                 people ahead's expected service, capped at 7200 s
//
// Every candidate is checked before it is given: Scenario::Check (nobody in a wall, in furniture
// or in another person, every line fitting the free floor, the robot's base on free floor and
// nobody on its start), every pose on a free cell (the loaders' rule), and — with the robot's
// radius and the planner's margin (navigation::GridPlannerOptions) — the robot's start reaching
// every server and the end of every line, past the people standing there, and (coffee) the order
// place. A candidate that fails is drawn again from the next attempt's stream; the attempts are
// numbered, so the same seed gives the same files.

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "stand_in_line/navigation/grid_planner.h"
#include "stand_in_line/sim/scenario.h"

namespace stand_in_line::sim {

struct GeneratedScenario {
  std::uint64_t seed = 0;
  Task task = Task::kLine;
  int attempts = 0;   // candidates drawn until one passed the checks
  cv::Mat map_image;  // CV_8UC1 map_server grey levels (0 wall, 254 free, 205 unknown), row 0 top
  navigation::MapMetadata map_metadata;  // image "map.pgm"
  std::string map_yaml;                  // map.yaml's text
  std::string site_yaml;                 // site.yaml's text (map: map.yaml)
  std::string scenario_yaml;             // scenario.yaml's text (the site inline, map: map.yaml)
  nlohmann::ordered_json summary;        // what was drawn, in words and numbers
  std::string description;               // one line of it
};

// Draws the scenario of `seed` for `task`. Throws std::runtime_error when no candidate passes the
// checks within the attempts (not seen in seeds 1-2000).
GeneratedScenario Generate(std::uint64_t seed, Task task);

// Writes DIR/map.pgm, map.yaml, site.yaml and scenario.yaml (DIR is created) and loads the
// scenario back through Scenario::Load, which checks it again; returns the scenario's path.
// Throws std::runtime_error for a file that cannot be written, OptionError when the loaders refuse.
std::string WriteGenerated(const GeneratedScenario& generated, const std::string& dir);

// The generator's reachability check, also for any scenario: with the robot's radius plus the
// planner's margin, from robot.start to every server's pose and (past the people standing at time
// 0, bystanders and lines, as discs of `person_radius_m`) to the end of every line, and to
// robot.order_at. Returns an empty string when all are reachable, else why not in words.
std::string Unreachable(const Scenario& scenario,
                        const navigation::GridPlannerOptions& planner = {},
                        double initial_spacing_m = PlacementRules{}.initial_spacing_m,
                        double person_radius_m = 0.3);

}  // namespace stand_in_line::sim
