#include "stand_in_line/navigation/particle_filter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace stand_in_line::navigation {
namespace {

constexpr const char* kSection = "particle_filter";
// [m] below this the direction of an odometry step is meaningless (AMCL's choice): the step is
// taken as a translation along the heading followed by the whole rotation.
constexpr double kMinTransForDirection = 0.01;

// Indices of k items spread evenly over n (k <= n).
int Spread(int idx, int k, int n) {
  return std::min(n - 1, static_cast<int>((idx + 0.5) * n / static_cast<double>(k)));
}

}  // namespace

ParticleFilterOptions ParticleFilterOptions::Load(OptionReader& reader) {
  ParticleFilterOptions o;
  reader.Get("particles", &o.particles);
  reader.Get("alpha_rot_from_rot", &o.alpha_rot_from_rot);
  reader.Get("alpha_rot_from_trans", &o.alpha_rot_from_trans);
  reader.Get("alpha_trans_from_trans", &o.alpha_trans_from_trans);
  reader.Get("alpha_trans_from_rot", &o.alpha_trans_from_rot);
  reader.Get("trans_walk_per_sqrt_m", &o.trans_walk_per_sqrt_m);
  reader.Get("rot_walk_per_sqrt_rad", &o.rot_walk_per_sqrt_rad);
  reader.Get("laser_beams", &o.laser_beams);
  reader.Get("laser_sigma_m", &o.laser_sigma_m);
  reader.Get("laser_z_hit", &o.laser_z_hit);
  reader.Get("laser_z_rand", &o.laser_z_rand);
  reader.Get("sonar_beams", &o.sonar_beams);
  reader.Get("sonar_max_range_m", &o.sonar_max_range_m);
  reader.Get("sonar_cone_rad", &o.sonar_cone_rad);
  reader.Get("sonar_arc_points", &o.sonar_arc_points);
  reader.Get("sonar_mount_radius_m", &o.sonar_mount_radius_m);
  reader.Get("sonar_sigma_m", &o.sonar_sigma_m);
  reader.Get("sonar_sigma_per_m", &o.sonar_sigma_per_m);
  reader.Get("sonar_z_hit", &o.sonar_z_hit);
  reader.Get("sonar_z_rand", &o.sonar_z_rand);
  reader.Get("max_field_distance_m", &o.max_field_distance_m);
  reader.Get("outside_free_likelihood", &o.outside_free_likelihood);
  reader.Get("beam_skip_distance_m", &o.beam_skip_distance_m);
  reader.Get("beam_skip_threshold", &o.beam_skip_threshold);
  reader.Get("beam_skip_max_fraction", &o.beam_skip_max_fraction);
  reader.Get("resample_threshold", &o.resample_threshold);
  reader.Get("recovery_alpha_slow", &o.recovery_alpha_slow);
  reader.Get("recovery_alpha_fast", &o.recovery_alpha_fast);
  reader.Get("global_particles", &o.global_particles);
  reader.Get("global_converged_sigma_m", &o.global_converged_sigma_m);
  reader.Get("global_converged_resamples", &o.global_converged_resamples);
  reader.Get("global_min_effective_fraction", &o.global_min_effective_fraction);
  reader.Get("global_jitter_m", &o.global_jitter_m);
  reader.Get("global_jitter_rad", &o.global_jitter_rad);
  reader.Get("update_min_distance_m", &o.update_min_distance_m);
  reader.Get("update_min_angle_rad", &o.update_min_angle_rad);
  int seed = static_cast<int>(o.seed);
  reader.Get("seed", &seed);
  RequireNonNegative(seed, kSection, "seed");
  o.seed = static_cast<std::uint32_t>(seed);
  reader.Finish();
  o.Validate();
  return o;
}

void ParticleFilterOptions::Validate() const {
  RequireInRange(particles, 1, 1000000, kSection, "particles");
  RequireInRange(alpha_rot_from_rot, 0.0, 10.0, kSection, "alpha_rot_from_rot");
  RequireInRange(alpha_rot_from_trans, 0.0, 10.0, kSection, "alpha_rot_from_trans");
  RequireInRange(alpha_trans_from_trans, 0.0, 10.0, kSection, "alpha_trans_from_trans");
  RequireInRange(alpha_trans_from_rot, 0.0, 10.0, kSection, "alpha_trans_from_rot");
  RequireInRange(trans_walk_per_sqrt_m, 0.0, 10.0, kSection, "trans_walk_per_sqrt_m");
  RequireInRange(rot_walk_per_sqrt_rad, 0.0, 10.0, kSection, "rot_walk_per_sqrt_rad");
  RequireInRange(laser_beams, 0, 10000, kSection, "laser_beams");
  RequirePositive(laser_sigma_m, kSection, "laser_sigma_m");
  RequireNonNegative(laser_z_hit, kSection, "laser_z_hit");
  RequirePositive(laser_z_rand, kSection, "laser_z_rand");
  RequireInRange(sonar_beams, 0, 10000, kSection, "sonar_beams");
  RequirePositive(sonar_max_range_m, kSection, "sonar_max_range_m");
  RequireInRange(sonar_cone_rad, 0.0, M_PI, kSection, "sonar_cone_rad");
  RequireOption(sonar_arc_points >= 1 && sonar_arc_points <= 64, kSection, "sonar_arc_points",
                "must be in [1, 64]", sonar_arc_points);
  RequireNonNegative(sonar_mount_radius_m, kSection, "sonar_mount_radius_m");
  RequirePositive(sonar_sigma_m, kSection, "sonar_sigma_m");
  RequireNonNegative(sonar_sigma_per_m, kSection, "sonar_sigma_per_m");
  RequireNonNegative(sonar_z_hit, kSection, "sonar_z_hit");
  RequirePositive(sonar_z_rand, kSection, "sonar_z_rand");
  RequirePositive(max_field_distance_m, kSection, "max_field_distance_m");
  RequireInRange(outside_free_likelihood, 1e-300, 1.0, kSection, "outside_free_likelihood");
  RequireNonNegative(beam_skip_distance_m, kSection, "beam_skip_distance_m");
  RequireInRange(beam_skip_threshold, 0.0, 1.0, kSection, "beam_skip_threshold");
  RequireInRange(beam_skip_max_fraction, 0.0, 1.0, kSection, "beam_skip_max_fraction");
  RequireInRange(resample_threshold, 0.0, 1.0, kSection, "resample_threshold");
  RequireInRange(recovery_alpha_slow, 0.0, 1.0, kSection, "recovery_alpha_slow");
  RequireInRange(recovery_alpha_fast, 0.0, 1.0, kSection, "recovery_alpha_fast");
  RequireOption(recovery_alpha_fast == 0.0 || recovery_alpha_fast > recovery_alpha_slow, kSection,
                "recovery_alpha_fast", "must be 0 or > recovery_alpha_slow", recovery_alpha_fast);
  RequireInRange(global_particles, 1, 1000000, kSection, "global_particles");
  RequirePositive(global_converged_sigma_m, kSection, "global_converged_sigma_m");
  RequireInRange(global_converged_resamples, 1, 1000000, kSection, "global_converged_resamples");
  RequireInRange(global_min_effective_fraction, 0.0, 1.0, kSection,
                 "global_min_effective_fraction");
  RequireNonNegative(global_jitter_m, kSection, "global_jitter_m");
  RequireNonNegative(global_jitter_rad, kSection, "global_jitter_rad");
  RequireNonNegative(update_min_distance_m, kSection, "update_min_distance_m");
  RequireNonNegative(update_min_angle_rad, kSection, "update_min_angle_rad");
}

ParticleFilter::ParticleFilter(const OccupancyMap& map, ParticleFilterOptions options)
    : options_(options), rng_(options.seed) {
  options_.Validate();
  if (map.Width() <= 0 || map.Height() <= 0) {
    throw std::invalid_argument("ParticleFilter: empty map");
  }
  width_ = map.Width();
  height_ = map.Height();
  resolution_ = map.Resolution();
  origin_x_ = map.Origin().x();
  origin_y_ = map.Origin().y();
  origin_cos_ = std::cos(map.Origin().z());
  origin_sin_ = std::sin(map.Origin().z());

  // distanceTransform measures the distance to the nearest zero pixel: occupied cells are 0.
  cv::Mat not_occupied(height_, width_, CV_8U);
  free_ = cv::Mat::zeros(height_, width_, CV_8U);
  bool any_occupied = false;
  for (int j = 0; j < height_; ++j) {
    for (int i = 0; i < width_; ++i) {
      const CellState s = map.State(i, j);
      not_occupied.at<std::uint8_t>(j, i) = s == CellState::kOccupied ? 0 : 255;
      any_occupied |= s == CellState::kOccupied;
      if (s == CellState::kFree) {
        free_.at<std::uint8_t>(j, i) = 1;
        free_cells_.push_back(j * width_ + i);
      }
    }
  }
  if (!any_occupied) throw std::invalid_argument("ParticleFilter: the map has no occupied cell");
  // Distances are to the surface of the walls: occupied cells with a non-occupied neighbour. An
  // end point deep inside a thick block of occupied cells is then as unlikely as one in the open,
  // instead of a perfect hit. (Erosion treats outside the map as occupied: no surface there.)
  cv::Mat occupied = not_occupied == 0;
  cv::Mat interior;
  cv::erode(occupied, interior, cv::Mat::ones(3, 3, CV_8U));
  not_occupied.setTo(255);
  not_occupied.setTo(0, occupied & ~interior);
  cv::distanceTransform(not_occupied, field_, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  field_ *= resolution_;
  cv::min(field_, options_.max_field_distance_m, field_);
  Initialize(Pose2{});
}

float ParticleFilter::Field(double x, double y) const {
  const double dx = x - origin_x_, dy = y - origin_y_;
  const double mx = origin_cos_ * dx + origin_sin_ * dy;
  const double my = -origin_sin_ * dx + origin_cos_ * dy;
  const int i = static_cast<int>(std::floor(mx / resolution_));
  const int j = static_cast<int>(std::floor(my / resolution_));
  if (i < 0 || j < 0 || i >= width_ || j >= height_) {
    return static_cast<float>(options_.max_field_distance_m);
  }
  return field_.at<float>(j, i);
}

bool ParticleFilter::OnFree(double x, double y) const {
  const double dx = x - origin_x_, dy = y - origin_y_;
  const double mx = origin_cos_ * dx + origin_sin_ * dy;
  const double my = -origin_sin_ * dx + origin_cos_ * dy;
  const int i = static_cast<int>(std::floor(mx / resolution_));
  const int j = static_cast<int>(std::floor(my / resolution_));
  return i >= 0 && j >= 0 && i < width_ && j < height_ && free_.at<std::uint8_t>(j, i) != 0;
}

double ParticleFilter::FieldDistance(const Eigen::Vector2d& world) const {
  return Field(world.x(), world.y());
}

void ParticleFilter::Initialize(const Pose2& pose) { Initialize(pose, Eigen::Vector3d::Zero()); }

void ParticleFilter::Initialize(const Pose2& pose, const Eigen::Vector3d& sigma) {
  if (!(sigma.array() >= 0).all() || !sigma.allFinite()) {
    throw std::invalid_argument("ParticleFilter::Initialize: sigma must be finite and >= 0");
  }
  std::normal_distribution<double> n01(0.0, 1.0);
  particles_.assign(options_.particles, Particle{});
  const double w = 1.0 / options_.particles;
  for (Particle& p : particles_) {
    p.pose.x = pose.x + sigma.x() * n01(rng_);
    p.pose.y = pose.y + sigma.y() * n01(rng_);
    p.pose.yaw = WrapAngle(pose.yaw + sigma.z() * n01(rng_));
    p.weight = w;
  }
  moved_d_ = moved_a_ = 0;
  updated_once_ = false;
  w_slow_ = w_fast_ = 0;
  global_ = false;
}

Pose2 ParticleFilter::RandomFreePose() {
  if (free_cells_.empty()) throw std::logic_error("ParticleFilter: the map has no free cell");
  std::uniform_int_distribution<std::size_t> cell(0, free_cells_.size() - 1);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const int k = free_cells_[cell(rng_)];
  const int row = k / width_, column = k % width_;  // the cell, then a point inside it
  const double mx = (column + u01(rng_)) * resolution_;
  const double my = (row + u01(rng_)) * resolution_;
  return {origin_x_ + origin_cos_ * mx - origin_sin_ * my,
          origin_y_ + origin_sin_ * mx + origin_cos_ * my,
          WrapAngle(-M_PI + 2.0 * M_PI * u01(rng_))};
}

void ParticleFilter::InitializeUniform() {
  const int n = std::max(options_.global_particles, options_.particles);
  particles_.assign(n, Particle{});
  for (Particle& p : particles_) {
    p.pose = RandomFreePose();
    p.weight = 1.0 / n;
  }
  moved_d_ = moved_a_ = 0;
  updated_once_ = false;
  w_slow_ = w_fast_ = 0;
  global_ = true;
  global_converged_ = 0;
}

void ParticleFilter::Predict(const Pose2& odom_prev, const Pose2& odom_now) {
  const double dx = odom_now.x - odom_prev.x, dy = odom_now.y - odom_prev.y;
  double trans = std::hypot(dx, dy);
  double rot1 = 0.0;
  if (trans >= kMinTransForDirection) {
    rot1 = WrapAngle(std::atan2(dy, dx) - odom_prev.yaw);
    // Backing up: the direction of travel is behind; model it as a negative translation so that
    // the rotation noise is not that of a half turn.
    if (std::abs(rot1) > M_PI / 2) {
      rot1 = WrapAngle(rot1 + M_PI);
      trans = -trans;
    }
  }
  const double rot2 = WrapAngle(odom_now.yaw - odom_prev.yaw - rot1);
  moved_d_ += std::abs(trans);
  moved_a_ += std::abs(WrapAngle(odom_now.yaw - odom_prev.yaw));

  const ParticleFilterOptions& o = options_;
  const double t2 = trans * trans, at = std::abs(trans);
  auto rot_sigma = [&](double rot) {
    return std::sqrt(o.alpha_rot_from_rot * rot * rot + o.alpha_rot_from_trans * t2 +
                     o.rot_walk_per_sqrt_rad * o.rot_walk_per_sqrt_rad * std::abs(rot));
  };
  const double s_rot1 = rot_sigma(rot1), s_rot2 = rot_sigma(rot2);
  const double s_trans = std::sqrt(o.alpha_trans_from_trans * t2 +
                                   o.alpha_trans_from_rot * (rot1 * rot1 + rot2 * rot2) +
                                   o.trans_walk_per_sqrt_m * o.trans_walk_per_sqrt_m * at);

  std::normal_distribution<double> n01(0.0, 1.0);
  for (Particle& p : particles_) {
    const double r1 = rot1 + s_rot1 * n01(rng_);
    const double tr = trans + s_trans * n01(rng_);
    const double r2 = rot2 + s_rot2 * n01(rng_);
    const double heading = p.pose.yaw + r1;
    p.pose.x += tr * std::cos(heading);
    p.pose.y += tr * std::sin(heading);
    p.pose.yaw = WrapAngle(heading + r2);
  }
}

UpdateResult ParticleFilter::Update(const RangeReadings& readings, bool force) {
  return Update(readings.laser, readings.sonar, force);
}

UpdateResult ParticleFilter::Update(const std::vector<Eigen::Vector2d>& laser_points,
                                    const std::vector<SonarReading>& sonar, bool force) {
  UpdateResult result;
  const ParticleFilterOptions& o = options_;
  if (!force && updated_once_ && moved_d_ < o.update_min_distance_m &&
      moved_a_ < o.update_min_angle_rad) {
    return result;
  }

  // The returns used, each as end points [first, first + count) of `ends` (base_link) with the
  // 1 / (2 sigma^2) of its model; its distance to the walls is the least over them. A laser
  // return has one; a sonar echo comes from the nearest thing anywhere in its cone, so its end
  // points lie across the cone.
  struct Beam {
    double inv_two_sigma2, z_hit, z_rand;
    int first, count;
  };
  std::vector<Beam> beams;
  std::vector<Eigen::Vector2d> ends;
  const int n_laser = static_cast<int>(laser_points.size());
  const int k_laser = std::min(o.laser_beams, n_laser);
  const double laser_inv = 1.0 / (2.0 * o.laser_sigma_m * o.laser_sigma_m);
  for (int b = 0; b < k_laser; ++b) {
    const Eigen::Vector2d& p = laser_points[Spread(b, k_laser, n_laser)];
    if (!p.allFinite()) continue;
    beams.push_back({laser_inv, o.laser_z_hit, o.laser_z_rand, static_cast<int>(ends.size()), 1});
    ends.push_back(p);
  }
  result.laser_used = static_cast<int>(beams.size());
  std::vector<int> valid_sonar;
  for (int s = 0; s < static_cast<int>(sonar.size()); ++s) {
    const double r = sonar[s].range;
    if (std::isfinite(r) && std::isfinite(sonar[s].bearing) && r > 0 && r < o.sonar_max_range_m) {
      valid_sonar.push_back(s);
    }
  }
  const int n_sonar = static_cast<int>(valid_sonar.size());
  const int k_sonar = std::min(o.sonar_beams, n_sonar);
  const auto unit = [](double a) { return Eigen::Vector2d(std::cos(a), std::sin(a)); };
  const int arc_points = o.sonar_cone_rad > 0 ? o.sonar_arc_points : 1;
  for (int b = 0; b < k_sonar; ++b) {
    const SonarReading& s = sonar[valid_sonar[Spread(b, k_sonar, n_sonar)]];
    const double sigma = std::hypot(o.sonar_sigma_m, s.range * o.sonar_sigma_per_m);
    beams.push_back({1.0 / (2.0 * sigma * sigma), o.sonar_z_hit, o.sonar_z_rand,
                     static_cast<int>(ends.size()), arc_points});
    // The echo travels from the transducer on the rim; its range is from the base_link origin
    // (one point: on the axis).
    const Eigen::Vector2d mount = o.sonar_mount_radius_m * unit(s.bearing);
    const double along = std::max(0.0, s.range - o.sonar_mount_radius_m);
    for (int i = 0; i < arc_points; ++i) {
      const double a =
          arc_points == 1 ? 0.0 : -0.5 * o.sonar_cone_rad + o.sonar_cone_rad * i / (arc_points - 1);
      ends.emplace_back(mount + along * unit(s.bearing + a));
    }
  }
  result.sonar_used = static_cast<int>(beams.size()) - result.laser_used;

  // End-point distances of every beam for every particle (data(), not &[0]: with no beam the
  // buffer is empty, and indexing it is undefined; UBSan found it).
  const int m = static_cast<int>(particles_.size());
  const int nb = static_cast<int>(beams.size());
  distances_.resize(static_cast<std::size_t>(m) * nb);
  for (int k = 0; k < m; ++k) {
    const Pose2& pose = particles_[k].pose;
    const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
    float* d = distances_.data() + static_cast<std::size_t>(k) * nb;
    for (int b = 0; b < nb; ++b) {
      float least = std::numeric_limits<float>::infinity();
      for (int i = beams[b].first; i < beams[b].first + beams[b].count; ++i) {
        const Eigen::Vector2d& q = ends[static_cast<std::size_t>(i)];
        least =
            std::min(least, Field(pose.x + c * q.x() - s * q.y(), pose.y + s * q.x() + c * q.y()));
      }
      d[b] = least;
    }
  }
  // Beam skipping: the weight of particles for which each beam lands near a wall.
  std::vector<char> use(nb, 1);
  // Not while globally spread: the particles do not agree on where the robot is, and the beams
  // that single out the true pose have the support of the few particles near it.
  if (o.beam_skip_threshold > 0 && nb > 0 && !global_) {
    std::vector<double> support(nb, 0.0);
    for (int k = 0; k < m; ++k) {
      const float* d = distances_.data() + static_cast<std::size_t>(k) * nb;
      for (int b = 0; b < nb; ++b) {
        if (d[b] <= o.beam_skip_distance_m) support[b] += particles_[k].weight;
      }
    }
    int skipped = 0;
    for (int b = 0; b < nb; ++b) {
      if (support[b] < o.beam_skip_threshold) {
        use[b] = 0;
        ++skipped;
      }
    }
    if (skipped > o.beam_skip_max_fraction * nb) {
      std::fill(use.begin(), use.end(), 1);
      skipped = 0;
    }
    result.skipped = skipped;
  }
  const int used = nb - result.skipped;

  // Log-likelihood of each particle, plus the log of its prior weight.
  log_weights_.resize(m);
  log_priors_.resize(m);
  const double log_outside = std::log(o.outside_free_likelihood);
  double sum_beam_likelihood = 0.0;  // for augmented MCL: prior-weighted per-beam geometric mean
  for (int k = 0; k < m; ++k) {
    const Pose2& pose = particles_[k].pose;
    const float* d = distances_.data() + static_cast<std::size_t>(k) * nb;
    double ll = 0.0;
    for (int b = 0; b < nb; ++b) {
      if (!use[b]) continue;
      const double db = d[b];
      ll +=
          std::log(beams[b].z_hit * std::exp(-db * db * beams[b].inv_two_sigma2) + beams[b].z_rand);
    }
    if (used > 0) sum_beam_likelihood += particles_[k].weight * std::exp(ll / used);
    if (!OnFree(pose.x, pose.y)) ll += log_outside;
    log_weights_[k] = ll;
    log_priors_[k] = std::log(std::max(particles_[k].weight, 1e-300));
  }
  // Weights exp(beta * log-likelihood) * prior, normalized; returns N_eff.
  auto weigh = [&](double beta) {
    double best = -std::numeric_limits<double>::infinity();
    for (int k = 0; k < m; ++k) best = std::max(best, beta * log_weights_[k] + log_priors_[k]);
    double total = 0.0;
    for (int k = 0; k < m; ++k) {
      particles_[k].weight = std::exp(beta * log_weights_[k] + log_priors_[k] - best);
      total += particles_[k].weight;
    }
    double sum_sq = 0.0;
    for (Particle& p : particles_) {
      p.weight /= total;
      sum_sq += p.weight * p.weight;
    }
    return 1.0 / sum_sq;
  };
  result.effective_particles = weigh(1.0);
  // Globally spread, the particles are far apart for a likelihood this sharp: the few that
  // happen to fit best would take all the weight, seldom near the truth. The likelihood is
  // tempered (annealed particle filtering) with the largest beta in (0, 1] that keeps N_eff at
  // global_min_effective_fraction of the set, so that hypotheses survive until motion tells
  // them apart.
  if (global_ && result.effective_particles < o.global_min_effective_fraction * m) {
    double lo = 0.0, hi = 1.0;
    for (int it = 0; it < 30; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (weigh(mid) >= o.global_min_effective_fraction * m) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    result.effective_particles = weigh(lo);
  }
  result.applied = true;

  if (o.recovery_alpha_slow > 0 && used > 0) {
    if (w_slow_ == 0) {
      w_slow_ = w_fast_ = sum_beam_likelihood;
    } else {
      w_slow_ += o.recovery_alpha_slow * (sum_beam_likelihood - w_slow_);
      w_fast_ += o.recovery_alpha_fast * (sum_beam_likelihood - w_fast_);
    }
  }
  if (result.effective_particles < o.resample_threshold * m) {
    Resample();
    result.resampled = true;
  }
  moved_d_ = moved_a_ = 0;
  updated_once_ = true;
  return result;
}

void ParticleFilter::Resample() {
  const int m = static_cast<int>(particles_.size());
  // A globally spread set (InitializeUniform) shrinks back to the tracking size once the
  // estimate has converged; until then it keeps its size.
  int out = m;
  const bool was_global = global_;
  if (global_) {
    const PoseEstimate e = Estimate();
    if (std::sqrt(e.covariance(0, 0) + e.covariance(1, 1)) < options_.global_converged_sigma_m) {
      ++global_converged_;
    } else {
      global_converged_ = 0;
    }
    if (global_converged_ >= options_.global_converged_resamples) {
      out = options_.particles;
      global_ = false;
    }
  }
  const double inject = (options_.recovery_alpha_slow > 0 && w_slow_ > 0)
                            ? std::max(0.0, 1.0 - w_fast_ / w_slow_)
                            : 0.0;
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<Particle> next(out);
  // Low-variance (systematic) resampling: one random offset, `out` evenly spaced pointers.
  const double step = 1.0 / out;
  const double r = u01(rng_) * step;
  double c = particles_[0].weight;
  int i = 0;
  for (int k = 0; k < out; ++k) {
    const double u = r + k * step;
    while (u > c && i < m - 1) c += particles_[++i].weight;
    next[k].pose = particles_[i].pose;
    next[k].weight = step;
  }
  if (inject > 0) {
    for (Particle& p : next) {
      if (u01(rng_) < inject) p.pose = RandomFreePose();
    }
  }
  // Globally spread, copies of one particle are jittered apart (regularized resampling) so that
  // the set explores around the hypotheses it keeps rather than repeating them.
  if (was_global) {
    std::normal_distribution<double> n01(0.0, 1.0);
    for (Particle& p : next) {
      p.pose.x += options_.global_jitter_m * n01(rng_);
      p.pose.y += options_.global_jitter_m * n01(rng_);
      p.pose.yaw = WrapAngle(p.pose.yaw + options_.global_jitter_rad * n01(rng_));
    }
  }
  particles_.swap(next);
}

PoseEstimate ParticleFilter::Estimate() const {
  PoseEstimate e;
  double sx = 0, sy = 0, sc = 0, ss = 0, total = 0;
  for (const Particle& p : particles_) {
    sx += p.weight * p.pose.x;
    sy += p.weight * p.pose.y;
    sc += p.weight * std::cos(p.pose.yaw);
    ss += p.weight * std::sin(p.pose.yaw);
    total += p.weight;
  }
  if (total <= 0) return e;
  e.pose = {sx / total, sy / total, std::atan2(ss, sc)};
  for (const Particle& p : particles_) {
    const Eigen::Vector3d d(p.pose.x - e.pose.x, p.pose.y - e.pose.y,
                            WrapAngle(p.pose.yaw - e.pose.yaw));
    e.covariance += (p.weight / total) * d * d.transpose();
  }
  return e;
}

}  // namespace stand_in_line::navigation
