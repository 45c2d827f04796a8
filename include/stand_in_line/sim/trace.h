#pragma once

// A trial drawn as a top view, like the paper's Figure 16: the whole site (walls and furniture =
// the map's occupied cells dark, outside the map light grey, a 1 m grid), the points of service,
// the robot's true path coloured from green (start) to red (end) with its base at the end, its
// own estimate (localization) beside it, and every person over time — each one's path as a thin
// line and their last pose bold with a facing tick: standing in line blue, walking to the line
// cyan, served or leaving purple, bystanders orange; a person who left the scene ends in an x.
// When all that happened covers less than 30 % of the site, a detail view of it (at a larger
// scale, its place boxed in the site's view) follows below. A legend to the right says what
// each colour and mark means; a scale bar (5 m with 1 m ticks, or 1 m on a small view) sits in
// each view's lower left. North (+y) is up.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "stand_in_line/common/geometry.h"
#include "stand_in_line/sim/scenario.h"
#include "stand_in_line/sim/simulation.h"

namespace stand_in_line::sim {

// One snapshot of a trial for drawing it.
struct TraceFrame {
  double time = 0;
  Pose2 robot;     // true pose
  Pose2 estimate;  // the robot's own estimate of its pose (localization), map frame
  std::string state;
  struct Person {
    enum class Role { kInLine, kJoining, kServed, kBystander };
    int id = -1;  // world person index: the same person in every frame
    double x = 0, y = 0, facing = 0;
    // kJoining: in line but walking, more than 0.3 m from their place (an arrival walking up,
    // someone moving up); kServed: at a server, served, or walking away after service.
    Role role = Role::kInLine;
  };
  std::vector<Person> people;  // those still in the scene
};

// Snapshots of the world every `every_s` of sim time (none with every_s <= 0), and at the end.
class TraceRecorder {
 public:
  void RecordEvery(double every_s) { every_s_ = every_s; }
  // A snapshot now when one is due (or `force`d: the trial's end), with the robot's estimate.
  void Record(const Simulation& sim, const Pose2& estimate, const std::string& state, bool force);
  const std::vector<TraceFrame>& Frames() const { return frames_; }

 private:
  double every_s_ = 0;
  double next_ = 0;
  std::vector<TraceFrame> frames_;
};

// Where DrawTrace put things (image pixels), for checking a picture.
struct TraceLayout {
  cv::Rect map;                    // the top view of the site
  cv::Rect detail;                 // the detail view below it (empty when there is none)
  cv::Rect legend;                 // the legend panel
  double pixels_per_m = 0;         // of the site's view
  double detail_pixels_per_m = 0;  // of the detail's (0: none)
  cv::Point scale_start;           // the scale bar's left end (on its line)
  double scale_m = 0;              // its length [m]
};

// `title` is written at the top. The view fits the site (the map's known cells), the robot's
// path, the service points and the people, with a margin; its scale is pixels_per_m, less for a
// site larger than max_side_px (3/4 of it with a detail view) allows on its longer side; the
// detail's scale is at most 1.5 pixels_per_m, its height at most max_side_px / 2. Throws
// std::invalid_argument for no frames. `layout`, when given, receives where things went.
cv::Mat DrawTrace(const Scenario& scenario, const std::vector<TraceFrame>& frames,
                  double robot_radius, const std::string& title, double pixels_per_m = 60.0,
                  int max_side_px = 1600, TraceLayout* layout = nullptr);

}  // namespace stand_in_line::sim
