#pragma once

// Monte Carlo localization (Thrun, Burgard, Fox, "Probabilistic Robotics", ch. 8; the navigation
// module of the paper's Xavier localized probabilistically, §4): a particle filter over the
// robot's pose in the map frame, predicted from wheel odometry and weighted by the laser strip and
// the sonar ring against a likelihood field of the occupancy map.
//
// - Motion: the odometry motion model (rotation, translation, rotation; Table 5.6) with two noise
//   terms per component: Thrun's alphas (std proportional to the motion) and a random walk (std
//   proportional to the square root of the motion, independent of how often Predict is called,
//   the model of sim::Base's odometry noise).
// - Measurement: the likelihood field (§6.4). The distance from every map cell to the nearest
//   wall surface (an occupied cell next to a non-occupied one) is precomputed once with
//   cv::distanceTransform; a return's likelihood is
//   z_hit * exp(-d^2 / (2 sigma^2)) + z_rand, where d is the distance from its end point (in the
//   map, through the particle's pose) to the nearest wall. z_rand keeps people and other things
//   that are not on the map from killing good particles. Sonar returns are end points along the
//   transducer's axis; the cone (30 deg) blurs them, so the sonar sigma grows with range.
// - Resampling: low-variance (systematic) when the effective sample size drops below a fraction of
//   the particle count; optional random injection (augmented MCL, Table 8.3) uniformly on free
//   cells.
// - An Update after no motion is skipped (as AMCL does): repeated updates with the same view while
//   standing in line would shrink the particle set to a few copies and overstate the confidence.
//
// Frames: poses in the map frame, odometry in the odom frame, readings in base_link. Deterministic
// for a seed (std::mt19937). No clock, no ROS.

#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "stand_in_line/common/geometry.h"
#include "stand_in_line/common/options.h"
#include "stand_in_line/common/range_readings.h"
#include "stand_in_line/navigation/occupancy_map.h"

namespace stand_in_line::navigation {

struct ParticleFilterOptions {
  // Chosen: 300 particles track a robot whose start is known to ~0.5 m within a few metres of
  // travel (test/navigation/particle_filter_test.cpp) at well under a millisecond per update
  // (bench/navigation_bench.cpp); AMCL's default range is 100-5000.
  int particles = 300;

  // Odometry motion model, Thrun's alphas (variances: alpha * motion^2). Chosen a few times the
  // noise of a synchronous drive on a hard floor so that the filter is never overconfident:
  double alpha_rot_from_rot = 0.01;      // [rad^2/rad^2] rotation noise from rotation
  double alpha_rot_from_trans = 0.005;   // [rad^2/m^2] heading drift while driving
  double alpha_trans_from_trans = 0.01;  // [m^2/m^2] distance noise from distance
  double alpha_trans_from_rot = 0.001;   // [m^2/rad^2] distance noise from turning
  // Random walk: std = k * sqrt(motion). Chosen 1.5x sim::BaseMotionOptions' defaults (2 % per
  // sqrt(m), 3 % per sqrt(rad)).
  double trans_walk_per_sqrt_m = 0.03;   // [m / sqrt(m)]
  double rot_walk_per_sqrt_rad = 0.045;  // [rad / sqrt(rad)]

  // Laser strip (30 deg, 61 beams, 4 m, paper §4): use this many returns, evenly spread.
  int laser_beams = 15;
  // [m] chosen: the map's 5 cm cells and a 1-2 cm laser give ~3 cm of end-point error; 8 cm
  // tolerates small map errors and the odometry between updates.
  double laser_sigma_m = 0.08;
  double laser_z_hit = 1.0;
  // A return far from any wall (a person) counts this much of a perfect one. Chosen: people fill
  // much of the 30 deg strip near the line, so the floor must be generous.
  double laser_z_rand = 0.1;

  // Sonar ring (24 transducers, 6.5 m, paper §4): use this many (evenly over the ring), 0 = none.
  int sonar_beams = 12;
  // Readings at or beyond this [m] are "no echo" and carry no information.
  double sonar_max_range_m = 6.4;
  // The echo is the nearest thing anywhere in the transducer's cone (sim::RangeSensors casts it
  // so, and real sonars answer so), not on its axis: a wall met obliquely answers from the
  // cone's edge nearest to it, shorter than along the axis. Scored as an end point on the axis,
  // every oblique echo says "the wall is nearer" and in a room with one wall in range the
  // estimate slid towards it while odometry held (generated coffee seed 52: 1.57 m off with
  // odometry 0.18 m off). The echo is scored at the best of sonar_arc_points end points across
  // the cone (0.5236 rad = 30 deg, paper §4; 1 point = the axis only), from transducers on a rim
  // of sonar_mount_radius_m (urdf/xavier.urdf: 0.305 m).
  double sonar_cone_rad = 0.5235987755982988;
  int sonar_arc_points = 5;
  double sonar_mount_radius_m = 0.305;
  // [m] and [m/m]: sigma(r) = hypot(sonar_sigma_m, r * sonar_sigma_per_m). The 30 deg cone lets
  // the echo come from up to 15 deg off the axis: the end point can be ~0.13 r from the wall.
  double sonar_sigma_m = 0.1;
  double sonar_sigma_per_m = 0.1;
  double sonar_z_hit = 1.0;
  // Sonar sees people, specular reflections and cross-talk: a generous floor (chosen).
  double sonar_z_rand = 0.2;

  // [m] distances beyond this are clipped in the field (far beyond several sigmas: likelihood
  // z_rand). Also bounds the memory of nothing: a float per map cell either way.
  double max_field_distance_m = 2.0;
  // Weight of a particle whose centre is not on a free cell (inside a wall, unknown, off the map).
  // Chosen tiny: the robot's centre is always >= its radius from a wall, while a likelihood field
  // scores end points inside thick walls as perfect hits, which can pull particles into them.
  double outside_free_likelihood = 1e-6;

  // Beam skipping (AMCL's do_beamskip), laser and sonar: a return that lands within
  // beam_skip_distance_m of a wall for less than beam_skip_threshold of the particle weight is
  // something not on the map (a person filling the 30 deg strip, people around the ring) and is
  // left out, for every particle alike. Without it a person's returns pull the heading until they
  // land on a wall. When more than beam_skip_max_fraction of the returns would be skipped the
  // filter may be lost: all are used. The sonar is skipped alike: in open floor its echoes off
  // a line of people pull the estimate off as the laser's would (measured: 0.98 m in 20 s beside
  // a line with the sonar exempt, 0.32 m with it skipped). Chosen: 3 laser sigmas; AMCL's 0.3,
  // 0.9. beam_skip_threshold 0 = off.
  double beam_skip_distance_m = 0.25;
  double beam_skip_threshold = 0.3;
  double beam_skip_max_fraction = 0.9;

  // Resample when N_eff < resample_threshold * particles (1 = every update).
  double resample_threshold = 0.5;
  // Augmented MCL (Table 8.3): averages of the per-beam likelihood with these rates; random
  // particles are injected with probability max(0, 1 - w_fast / w_slow). Both 0 = off (the
  // default: tracking from a known start; a jump of the estimate into another room is worse than a
  // slowly recovering one).
  double recovery_alpha_slow = 0.0;
  double recovery_alpha_fast = 0.0;

  // Global localization (InitializeUniform, e.g. amcl's global_localization service): this many
  // particles are spread uniformly over the free cells (chosen: amcl's max_particles default;
  // 300 over a 40 m x 22 m floor would leave a particle per ~3 m^2 and no yaw near the truth).
  // The set keeps its size while the estimate is spread, and resampling returns it to
  // `particles` once sqrt(var x + var y) of the estimate has stayed below
  // global_converged_sigma_m for global_converged_resamples resamplings in a row (chosen: twice
  // the tracking sigma of a converged filter, ~0.25 m in test/navigation/particle_filter_test.cpp;
  // and about a metre of travel at one resampling per 5 cm, so that a corridor's mirror-image
  // places, alike to the sonar ring for a moment, are told apart before the set commits).
  int global_particles = 5000;
  double global_converged_sigma_m = 0.5;
  int global_converged_resamples = 20;
  // While globally spread the likelihood is tempered to keep N_eff at this fraction of the set
  // (annealed particle filtering; without it the first scan hands all the weight to the few
  // particles that happen to fit best, seldom the truth: measured in particle_filter_test), beam
  // skipping is off, and resampled copies are jittered by these standard deviations (chosen:
  // about the spacing of 5000 particles over a corridor's 30 m^2 and a tenth of the laser's
  // 30 deg strip). Chosen: 0.1.
  double global_min_effective_fraction = 0.1;
  double global_jitter_m = 0.05;    // [m]
  double global_jitter_rad = 0.05;  // [rad]

  // Skip an Update unless the odometry moved at least this far or turned this much since the last
  // one (AMCL's update_min_d / update_min_a, chosen smaller for a 20 cm/s robot).
  double update_min_distance_m = 0.05;
  double update_min_angle_rad = 0.05;

  std::uint32_t seed = 1;

  static ParticleFilterOptions Load(OptionReader& reader);
  void Validate() const;
};

struct Particle {
  Pose2 pose;         // map frame
  double weight = 0;  // normalized: the weights sum to 1
};

struct PoseEstimate {
  Pose2 pose;  // weighted mean; yaw is the circular mean
  // Covariance of (x [m], y [m], yaw [rad]); yaw deviations are wrapped around the mean.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

struct UpdateResult {
  bool applied = false;            // false: skipped (no motion since the last update)
  bool resampled = false;          // the particle set was resampled after this update
  double effective_particles = 0;  // N_eff = 1 / sum(w^2) after weighting, before resampling
  int laser_used = 0;              // returns used
  int sonar_used = 0;
  int skipped = 0;  // of those, left out by beam skipping
};

class ParticleFilter {
 public:
  // The map is copied into the likelihood field; it need not outlive the filter. Throws
  // OptionError for invalid options, std::invalid_argument for an empty map or one without
  // occupied cells.
  ParticleFilter(const OccupancyMap& map, ParticleFilterOptions options);

  // All particles at `pose` (map frame).
  void Initialize(const Pose2& pose);
  // Gaussian spread around `pose` with standard deviations (x [m], y [m], yaw [rad]), all >= 0.
  void Initialize(const Pose2& pose, const Eigen::Vector3d& sigma);
  // Uniform over the map's free cells, uniform yaw (global localization): max(global_particles,
  // particles) of them, back to `particles` at the first resampling after the estimate has
  // converged (global_converged_sigma_m).
  void InitializeUniform();

  // Moves every particle by the odometry motion from `odom_prev` to `odom_now` (odom frame) with
  // sampled noise.
  void Predict(const Pose2& odom_prev, const Pose2& odom_now);

  // Weights the particles with the readings (base_link) and resamples when due. Laser points are
  // end points of returns in base_link (beams without a return are left out, as in
  // RangeReadings); sonar readings are ranges along bearings from the base_link origin. Skipped
  // (returns applied = false) when the robot has not moved enough since the last update, unless
  // `force`.
  UpdateResult Update(const RangeReadings& readings, bool force = false);
  UpdateResult Update(const std::vector<Eigen::Vector2d>& laser_points,
                      const std::vector<SonarReading>& sonar, bool force = false);

  PoseEstimate Estimate() const;
  const std::vector<Particle>& Particles() const { return particles_; }
  const ParticleFilterOptions& Options() const { return options_; }

  // [m] distance from a world point to the nearest wall-surface cell centre (clipped at
  // max_field_distance_m; the clip value outside the map). For tests and diagnostics.
  double FieldDistance(const Eigen::Vector2d& world) const;

 private:
  void Resample();
  Pose2 RandomFreePose();
  float Field(double x, double y) const;  // world point -> clipped distance [m]
  bool OnFree(double x, double y) const;

  ParticleFilterOptions options_;
  std::mt19937 rng_;
  std::vector<Particle> particles_;
  // Likelihood field: CV_32F, row j (map y), column i (map x), distances [m].
  cv::Mat field_;
  cv::Mat free_;                 // CV_8U, 1 on free cells
  std::vector<int> free_cells_;  // j * width + i of the free cells, for random poses
  int width_ = 0, height_ = 0;
  double resolution_ = 0;
  double origin_x_ = 0, origin_y_ = 0, origin_cos_ = 1, origin_sin_ = 0;
  double moved_d_ = 0, moved_a_ = 0;  // odometry motion since the last applied update
  bool updated_once_ = false;
  double w_slow_ = 0, w_fast_ = 0;
  bool global_ = false;              // spread by InitializeUniform, not yet converged
  int global_converged_ = 0;         // resamplings in a row with the estimate converged
  std::vector<double> log_weights_;  // scratch: log-likelihood per particle
  std::vector<double> log_priors_;   // scratch: log of the weight before the update
  std::vector<float> distances_;     // scratch: particle-major end-point distances [m]
};

}  // namespace stand_in_line::navigation
