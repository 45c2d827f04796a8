#pragma once

// A line of people as a chain of personal spaces (paper §2 Figure 1, §3.2): starting at the
// person nearest the point of service, each next person stands behind the previous one at a
// distance between the closest and the farthest personal-space distance and faces roughly
// towards them. The end of the chain is the end of the line; the robot joins behind it at the
// in-between distance.

#include <cmath>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "stand_in_line/common/options.h"
#include "stand_in_line/perception/person.h"
#include "stand_in_line/social/personal_space.h"

namespace stand_in_line::social {

struct LineOptions {
  // [m] the head of the line stands at most this far from the point of service (a person at a
  // counter stands about 0.3-0.8 m from the service point; 1.5 m leaves room for a reach).
  double head_tolerance_m = 1.5;
  // [m] slack on both ends of [closest, farthest] for a link (stereo centres are good to ~10 cm).
  double distance_tolerance_m = 0.15;
  // [rad] a person faces "roughly towards" the one ahead (or the head the service) when their
  // facing is within this of the direction to them (45 deg, the spacing of the paper's facings).
  double facing_tolerance_rad = 0.785398163397448;
  // [rad] the line may turn by at most this much per link (the paper assumes lines that "do not
  // bend too sharply", §5); keeps a bystander beside the line out of it. The first link is
  // compared with the query direction.
  double max_bend_rad = 1.0471975511965976;  // 60 deg
  // A person within this of the point of service [m] is at it; no facing check for the head.
  // 0.3 m: the served customer faces the counter, and stereo (~5-10 cm) plus the robot's own
  // pose error (~5 cm of heading error at 1.5 m) can put them on the counter side of the point,
  // where "facing the point" would reverse (measured in the simulator's trials).
  double at_service_m = 0.3;
  // [m] a person this close to where the robot would join behind the end is in line too, and the
  // line goes on behind them: the robot could not stand there without touching them, whatever
  // their facing or spacing. The robot's radius (0.3 m) plus stereo's ~0.1 m. 0 = off.
  double occupied_join_m = 0.4;

  static LineOptions Load(OptionReader& reader);  // keys as the member names
  void Validate() const;                          // throws OptionError naming the key
};

struct LineQuery {
  Eigen::Vector2d service = Eigen::Vector2d::Zero();  // [m] point of service
  double direction = 0;  // [rad] approximate direction the line extends away from it
};

struct LineResult {
  std::vector<int> line;         // indices into the people, ordered from the head
  std::optional<int> end;        // last person in line
  std::vector<int> not_in_line;  // ascending
  // Where the robot should stand: behind the last person at the in-between distance, facing
  // along the line towards the head. Nobody in line: at the point of service, facing it along
  // the reverse of the query direction.
  Pose2 join;
  // [rad] local direction of the line at its end (from the last-but-one to the last person; the
  // query direction when fewer than two are in line), pointing away from the head.
  double direction = 0;
};

// {"line": [...], "end": index or null, "not_in_line": [...], "join": {"x","y","yaw"},
//  "direction": rad}
nlohmann::ordered_json ToJson(const LineResult& result);

Pose2 ToPose(const perception::DetectedPerson& person);

// The side of a line (through `service` [m], extending along `direction` [rad]) that `from` [m]
// lies on: +1 on its left (counter-clockwise of the direction) or on it, -1 on its right. The
// side the robot views the line from (behavior::ServicePoint::side).
inline int SideOfLine(const Eigen::Vector2d& service, double direction,
                      const Eigen::Vector2d& from) {
  const Eigen::Vector2d u(std::cos(direction), std::sin(direction));
  const Eigen::Vector2d r = from - service;
  return u.x() * r.y() - u.y() * r.x() >= 0 ? 1 : -1;
}

class LineModel {
 public:
  // Validates both (throws OptionError).
  LineModel(PersonalSpace space, LineOptions options);

  // The line of people at the query's point of service. Non-finite people or query values throw
  // std::invalid_argument naming the person/field. No people gives an empty line.
  LineResult Find(const std::vector<perception::DetectedPerson>& people,
                  const LineQuery& query) const;

  // Whether `next` continues the line behind `ahead` (distance and facing tests only).
  bool Continues(const Pose2& ahead, const Pose2& next) const;

  // Where the robot stands behind the last person `end` of a line whose local direction (away
  // from the head) is `direction` [rad].
  Pose2 JoinBehind(const Pose2& end, double direction) const;

  const PersonalSpace& space() const { return space_; }
  const LineOptions& options() const { return options_; }

 private:
  PersonalSpace space_;
  LineOptions options_;
};

}  // namespace stand_in_line::social
