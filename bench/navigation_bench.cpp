// Benchmarks of the navigation core on the foyer map (data/maps/foyer.yaml):
//  - ParticleFilter::Update with the laser strip (61 returns, 15 used) and the sonar ring (24, 12
//    used, each scored at 5 points across its cone; 1 = on its axis), for 100 / 300 / 1000
//    particles; Predict alone; the likelihood field's construction.
//  - GridPlanner::MakePlan office -> kiosk (~40 m), and re-planning after temporary obstacles
//    (which recomputes the inflation's distance transform).
//  - BaseControl::Step with a full set of readings.
// Readings come from a simple grid ray cast at a pose in the corridor (walls only).
//
// Run on one core, e.g.
//   taskset -c 1 navigation_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <cmath>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "stand_in_line/navigation/base_control.h"
#include "stand_in_line/navigation/grid_planner.h"
#include "stand_in_line/navigation/occupancy_map.h"
#include "stand_in_line/navigation/particle_filter.h"

namespace {

namespace nav = stand_in_line::navigation;
using stand_in_line::Pose2;
using stand_in_line::RangeReadings;

const nav::OccupancyMap& Foyer() {
  static const nav::OccupancyMap map =
      nav::OccupancyMap::Load(std::string(SIL_SOURCE_DIR) + "/data/maps/foyer.yaml");
  return map;
}

double Cast(const nav::OccupancyMap& map, const Eigen::Vector2d& from, double yaw,
            double max_range) {
  const Eigen::Vector2d dir(std::cos(yaw), std::sin(yaw));
  for (double s = 0; s < max_range; s += 0.01) {
    if (map.StateAt(from + s * dir) == nav::CellState::kOccupied) return s;
  }
  return max_range;
}

// Laser strip (61 beams over 30 deg from (0.3, 0), 4 m) and sonar ring (24, 6.5 m) at `pose`.
RangeReadings Readings(const Pose2& pose) {
  const nav::OccupancyMap& map = Foyer();
  RangeReadings r;
  const Eigen::Vector2d laser = stand_in_line::TransformPoint(pose, {0.3, 0.0});
  for (int b = 0; b < 61; ++b) {
    const double a = -M_PI / 12 + b * (M_PI / 6) / 60;
    const double range = Cast(map, laser, pose.yaw + a, 4.0);
    if (range < 4.0) r.laser.emplace_back(0.3 + range * std::cos(a), range * std::sin(a));
  }
  for (int k = 0; k < 24; ++k) {
    const double bearing = stand_in_line::WrapAngle(k * M_PI / 12);
    const Eigen::Vector2d mount = stand_in_line::TransformPoint(
        pose, 0.305 * Eigen::Vector2d(std::cos(bearing), std::sin(bearing)));
    const double range = Cast(map, mount, pose.yaw + bearing, 6.5);
    r.sonar.push_back({bearing, range >= 6.5 ? 6.5 : range + 0.305});
  }
  return r;
}

// In the corridor near the turn, facing east: the laser sees the corridor's end wall.
const Pose2 kPose{27.0, 12.9, 0.0};

void BM_ParticleFilterUpdate(benchmark::State& state) {
  nav::ParticleFilterOptions options;
  options.particles = static_cast<int>(state.range(0));
  options.sonar_arc_points = static_cast<int>(state.range(1));  // 1: the echo on the axis only
  options.resample_threshold = 1.0;  // resample every update: the worst case
  nav::ParticleFilter filter(Foyer(), options);
  filter.Initialize(kPose, Eigen::Vector3d(0.2, 0.2, 0.05));
  const RangeReadings r = Readings(kPose);
  for (auto _ : state) {
    const nav::UpdateResult u = filter.Update(r, true);
    benchmark::DoNotOptimize(u);
  }
  state.counters["laser_returns"] = static_cast<double>(r.laser.size());
}
BENCHMARK(BM_ParticleFilterUpdate)
    ->ArgNames({"particles", "arc"})
    ->Args({100, 5})
    ->Args({300, 1})
    ->Args({300, 5})
    ->Args({1000, 5})
    ->Unit(benchmark::kMicrosecond);

void BM_ParticleFilterPredictUpdateEstimate(benchmark::State& state) {
  // One localization cycle as the simulator or the node runs it at 2-5 Hz.
  nav::ParticleFilterOptions options;
  options.particles = static_cast<int>(state.range(0));
  nav::ParticleFilter filter(Foyer(), options);
  filter.Initialize(kPose, Eigen::Vector3d(0.2, 0.2, 0.05));
  const RangeReadings r = Readings(kPose);
  const Pose2 a{0, 0, 0}, b{0.06, 0.0, 0.01};
  for (auto _ : state) {
    filter.Predict(a, b);
    filter.Update(r);
    benchmark::DoNotOptimize(filter.Estimate());
  }
}
BENCHMARK(BM_ParticleFilterPredictUpdateEstimate)->Arg(300)->Unit(benchmark::kMicrosecond);

void BM_ParticleFilterConstruct(benchmark::State& state) {
  for (auto _ : state) {
    nav::ParticleFilter filter(Foyer(), nav::ParticleFilterOptions{});
    benchmark::DoNotOptimize(filter);
  }
}
BENCHMARK(BM_ParticleFilterConstruct)->Unit(benchmark::kMillisecond);

void BM_PlanOfficeToKiosk(benchmark::State& state) {
  nav::GridPlanner planner(Foyer(), nav::GridPlannerOptions{});
  double length = 0;
  for (auto _ : state) {
    const nav::Plan plan = planner.MakePlan({4.0, 16.5}, {34.9, 4.5});
    length = plan.length_m;
    benchmark::DoNotOptimize(plan);
  }
  state.counters["length_m"] = length;
}
BENCHMARK(BM_PlanOfficeToKiosk)->Unit(benchmark::kMillisecond);

void BM_ReplanWithObstacles(benchmark::State& state) {
  // A person in the corridor, seen as a few returns: mark, re-inflate, plan the rest of the route.
  nav::GridPlanner planner(Foyer(), nav::GridPlannerOptions{});
  const std::vector<Eigen::Vector2d> person = {{20.0, 12.9}, {20.0, 13.0}, {20.05, 12.8}};
  for (auto _ : state) {
    planner.ClearObstacles();
    planner.AddObstacles(person);
    benchmark::DoNotOptimize(planner.MakePlan({18.0, 12.9}, {34.9, 4.5}));
  }
}
BENCHMARK(BM_ReplanWithObstacles)->Unit(benchmark::kMillisecond);

void BM_BaseControlStep(benchmark::State& state) {
  nav::BaseControl control{nav::BaseControlOptions{}};
  const RangeReadings r = Readings(kPose);
  double t = 0;
  for (auto _ : state) {
    t += 0.1;
    benchmark::DoNotOptimize(control.Step(t, {0.2, 0.1}, r, t, false));
  }
}
BENCHMARK(BM_BaseControlStep)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
