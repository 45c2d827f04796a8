#pragma once

// Where the robot believes it is: Monte Carlo localization (navigation::ParticleFilter) on
// odometry, laser and sonar against the map — or dead reckoning when configured so — with the hold
// of standing in line. In line the laser strip and the sonar ring see mostly legs, not the map:
// the filter was measured to drift 0.5-0.8 m there against 5-8 cm of dead reckoning over the few
// metres a line takes, so while held the estimate is carried on by odometry from where the filter
// left it, and the filter restarts around that pose when the hold ends. The headless trials and
// the ROS navigation node both localize through this class.
//
// Frames: odometry in odom, the estimate in map (REP-105). No clock, no ROS.

#include <optional>
#include <string>

#include <Eigen/Core>

#include "stand_in_line/common/geometry.h"
#include "stand_in_line/common/range_readings.h"
#include "stand_in_line/navigation/occupancy_map.h"
#include "stand_in_line/navigation/particle_filter.h"

namespace stand_in_line::robot {

// Odometry the base can have produced: each reading must follow the last accepted one by no more
// than the base can travel in the time between them (max_speed_m_s, max_turn_rad_s, plus a slack
// for timing jitter), so that one corrupt message (x = 1e300) cannot poison the estimate for good.
// An odometry source that restarts (a jump that then stays put) is re-anchored: after
// `reanchor_after` readings in a row that agree with each other but not with the last accepted
// one, the new readings are taken as a reset (kReanchor: no motion between the two).
struct OdometryGateOptions {
  // [m/s], [rad/s] well above the base's 0.2 m/s and 0.8 rad/s (navigation/base_control.h): a
  // push or wheel slip is odometry too, a teleport is not.
  double max_speed_m_s = 1.0;
  double max_turn_rad_s = 3.0;
  double slack_m = 0.05;    // [m] allowed whatever the time between readings
  double slack_rad = 0.10;  // [rad]
  int reanchor_after = 10;  // readings
};

class OdometryGate {
 public:
  enum class Verdict { kAccept, kRefuse, kReanchor };
  // Throws std::invalid_argument when an option is not finite and > 0 (reanchor_after >= 1).
  explicit OdometryGate(OdometryGateOptions options = {});
  // The reading `odometry` (odom frame) at `time` [s]; `why` says what is wrong with a refused
  // one (a non-finite pose or time, or the jump and what the base could have done).
  Verdict Check(const Pose2& odometry, double time, std::string* why);

 private:
  bool Reachable(const Pose2& from, double from_time, const Pose2& to, double to_time,
                 std::string* why) const;

  OdometryGateOptions options_;
  bool started_ = false;
  Pose2 last_;  // the last accepted reading, and its time
  double last_time_ = 0;
  int refused_in_row_ = 0;
  Pose2 refused_;  // the last refused reading, and its time
  double refused_time_ = 0;
};

class Localizer {
 public:
  // With `use_filter` false the estimate is the odometry itself (dead reckoning from the start;
  // the odom frame is then the map frame). `spread` (x [m], y [m], yaw [rad]) is how far the
  // filter spreads around a pose it restarts from.
  Localizer(const navigation::OccupancyMap& map, navigation::ParticleFilterOptions options,
            bool use_filter, Eigen::Vector3d spread);

  // The robot stands at `pose` (map frame), known to within `sigma` (x, y, yaw): the filter
  // restarts around it (and, while held, the dead reckoning from it).
  void Initialize(const Pose2& pose, const Eigen::Vector3d& sigma);
  // Spreads the particles over the map's free floor (global localization; ParticleFilter::
  // InitializeUniform). While held, the estimate stays on odometry and the spread is made when the
  // hold ends (instead of the restart around the held estimate).
  void InitializeUniform();

  // One cycle: odometry now; `readings` (nullptr: no fresh ones) correct the filter; `hold`:
  // the robot stands in line. When the hold begins the estimate is anchored to this odometry;
  // when it ends the filter restarts around the held estimate.
  void Update(const Pose2& odometry, const RangeReadings* readings, bool hold);
  // The odometry restarted: `odometry` is where the reading now stands for the same place as the
  // last one; the estimate stays where it is (no motion), later readings move it from here.
  void Reanchor(const Pose2& odometry);

  // The estimate (map frame) at the last odometry given, or carried on to `odometry` (the
  // reading since, while held or dead-reckoning; the filter's estimate otherwise).
  Pose2 Estimate() const;
  Pose2 EstimateAt(const Pose2& odometry) const;
  // Covariance of (x, y, yaw) of the filter's last estimate (zero without the filter).
  Eigen::Matrix3d Covariance() const;

  bool Held() const { return held_; }
  bool UsesFilter() const { return filter_.has_value(); }
  const navigation::ParticleFilter* Filter() const { return filter_ ? &*filter_ : nullptr; }

 private:
  std::optional<navigation::ParticleFilter> filter_;
  Eigen::Vector3d spread_;
  bool started_ = false;  // an odometry reading has come
  Pose2 odometry_;        // the last one
  bool held_ = false;
  bool uniform_on_release_ = false;  // InitializeUniform came while held
  Pose2 anchor_;                     // the estimate when the hold began (map), and odometry then
  Pose2 anchor_odometry_;
};

}  // namespace stand_in_line::robot
