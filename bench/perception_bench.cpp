// Benchmarks of the people-detection pipeline (paper Sec. 3.1, Table 1) on rendered stereo scenes,
// stage by stage and as a whole, with two comparisons beside it:
//  - our grid union-find clustering vs PCL's EuclideanClusterExtraction on the same cells (the
//    two partitions are checked for equality before timing);
//  - the Hough chest ellipse vs OpenCV's least-squares cv::fitEllipse / cv::fitEllipseDirect on
//    the same chest slices, with each fit's centre error against the renderer's truth.
//
// Scenes: 1, 3 or 5 people at 1.5-4 m, rendered once per (image size, people) and cached.
// Benchmark arguments are {image width (320 or 640), people (1, 3, 5)}; the per-person fit
// benchmarks add the person's index in the 5-person scene.
//
// Run on one core, e.g.
//   taskset -c 1 perception_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <opencv2/imgproc.hpp>

#include "stand_in_line/perception/clustering.h"
#include "stand_in_line/perception/distance_map.h"
#include "stand_in_line/perception/hough.h"
#include "stand_in_line/perception/landmarks.h"
#include "stand_in_line/perception/orientation.h"
#include "stand_in_line/perception/people_detector.h"
#include "stand_in_line/perception/smoothing.h"
#include "stand_in_line/perception/stereo_matcher.h"
#include "stand_in_line/sim/scene.h"
#include "stand_in_line/sim/stereo_renderer.h"
#include "stand_in_line/sim/world.h"

namespace {

namespace p = stand_in_line::perception;
namespace sim = stand_in_line::sim;

// ---------------------------------------------------------------------------------------------
// Scenes

struct PersonPlacement {
  double x, y;        // [m] torso centre, robot frame
  double facing_deg;  // [deg] 0 = away from the robot, 180 = towards it
  double height_m;    // [m]
};

// Everybody is inside the part of the left image where the matcher can find a disparity: with
// the default 96 px search range OpenCV leaves the leftmost 96 columns invalid, which at 320x240
// (fx 200) blinds the left 30 % of the image (tan(bearing) > 0.31 to the left). Bearings are
// chosen so that nobody hides anybody (the silhouettes' bearings, torso half-width 0.22 m, do not
// overlap) and no two people touch in the distance map. The n-person scene uses the first n.
const PersonPlacement kPlacements[] = {
    {1.600, 0.000, 180.0, 1.75},   // range 1.6 m, bearing 0: centre, facing the robot
    {3.709, 0.830, 135.0, 1.65},   // range 3.8 m, bearing +0.22 rad: left, turned to its right
    {2.191, -0.979, 240.0, 1.80},  // range 2.4 m, bearing -0.42 rad: right, turned to its left
    {3.123, -0.698, 20.0, 1.70},   // range 3.2 m, bearing -0.22 rad: back to the robot
    {3.219, -2.202, 90.0, 1.60},   // range 3.9 m, bearing -0.60 rad: far right, side on
};

std::string SceneYaml(int width, int people) {
  const int height = width * 3 / 4;
  const double fx = width * 400.0 / 640.0;
  std::ostringstream s;
  s << "camera: {width: " << width << ", height: " << height << ", fx: " << fx << "}\n";
  s << "people:\n";
  for (int i = 0; i < people; ++i) {
    const auto& q = kPlacements[i];
    s << "  - {x: " << q.x << ", y: " << q.y << ", facing_deg: " << q.facing_deg
      << ", height_m: " << q.height_m << "}\n";
  }
  return s.str();
}

// One rendered scene with every stage's output computed once, so each stage's benchmark gets the
// same input the pipeline would hand it.
struct Frame {
  p::StereoCalibration calibration;
  p::CameraMount mount;
  cv::Mat left, right;
  cv::Mat disparity;  // SGBM, default options
  std::vector<p::DetectedPerson> truth;
  p::DistanceMap raw, map;  // before and after smoothing
  std::vector<p::Cluster> clusters;
  std::vector<p::Landmarks> landmarks;  // of the clusters that pass as people
  std::vector<p::EllipseFit> chests;
  std::vector<std::optional<p::CircleFit>> heads;
  // For truth person i, the index into `landmarks` of their detection (-1 = not found).
  std::vector<int> landmarks_of_truth;
};

// The defaults, or the perception YAML named by SIL_PERCEPTION_CONFIG (to compare settings).
const p::PerceptionOptions& Options() {
  static const p::PerceptionOptions options = [] {
    const char* path = std::getenv("SIL_PERCEPTION_CONFIG");
    return path != nullptr ? p::PerceptionOptions::LoadFile(path) : p::PerceptionOptions{};
  }();
  return options;
}

std::unique_ptr<Frame> MakeFrame(int width, int people) {
  const auto scene = sim::Scene::FromString(SceneYaml(width, people), "perception_bench scene");
  sim::World world;
  scene.Populate(&world);
  const sim::StereoRenderer renderer(scene);
  auto frame = std::make_unique<Frame>();
  const auto images = renderer.Render(world);
  frame->left = images.left;
  frame->right = images.right;
  frame->calibration = scene.Calibration();
  frame->mount = scene.Mount();
  frame->truth = world.Truth();

  const auto& o = Options();
  frame->disparity = p::StereoMatcher(o.stereo).Compute(
      frame->left, frame->right, o.stereo.DisparitiesFor(frame->calibration));
  frame->raw = p::DistanceMapBuilder(o.distance_map)
                   .Build(frame->disparity, frame->calibration, frame->mount);
  frame->map = p::Smoother(o.smoothing).Smooth(frame->raw);
  frame->clusters = p::Clusterer(o.clustering).Extract(frame->map);
  const p::LandmarkFinder finder(o.landmarks);
  for (const auto& cluster : frame->clusters) {
    if (auto lm = finder.Find(frame->map, cluster)) frame->landmarks.push_back(std::move(*lm));
  }
  const p::HoughFitter hough(o.hough);
  const Eigen::Vector2d camera = Eigen::Vector2d::Zero();
  for (const auto& lm : frame->landmarks) {
    const auto chest = hough.FitEllipse(lm.chest_points, camera);
    frame->chests.push_back(chest.value_or(p::EllipseFit{}));
    frame->heads.push_back(hough.FitCircle(lm.head_points, camera));
  }
  // Match each truth person to the detection whose chest slice lies nearest (slice mean within
  // 0.5 m of the truth torso centre), independently of any fit.
  for (const auto& t : frame->truth) {
    int best = -1;
    double best_distance = 0.5;
    for (size_t k = 0; k < frame->landmarks.size(); ++k) {
      Eigen::Vector2d mean = Eigen::Vector2d::Zero();
      for (const auto& q : frame->landmarks[k].chest_points) mean += q;
      mean /= static_cast<double>(frame->landmarks[k].chest_points.size());
      const double d = (mean - Eigen::Vector2d(t.x, t.y)).norm();
      if (d < best_distance) {
        best_distance = d;
        best = static_cast<int>(k);
      }
    }
    frame->landmarks_of_truth.push_back(best);
  }
  return frame;
}

// The cached frame, or nullptr after reporting why on `state`.
const Frame* GetFrame(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  const int people = static_cast<int>(state.range(1));
  static std::map<std::pair<int, int>, std::unique_ptr<Frame>> cache;
  static std::map<std::pair<int, int>, std::string> errors;
  const auto key = std::make_pair(width, people);
  if (cache.count(key) == 0 && errors.count(key) == 0) {
    try {
      cache[key] = MakeFrame(width, people);
    } catch (const std::exception& e) {
      errors[key] = std::string("scene setup failed: ") + e.what();
    }
  }
  if (errors.count(key) != 0) {
    state.SkipWithError(errors[key].c_str());
    return nullptr;
  }
  return cache[key].get();
}

void CountPeople(benchmark::State& state, const Frame& frame, size_t found, size_t clusters) {
  state.counters["people"] = static_cast<double>(found);
  state.counters["truth"] = static_cast<double>(frame.truth.size());
  state.counters["clusters"] = static_cast<double>(clusters);
}

// ---------------------------------------------------------------------------------------------
// 1. Stages

void RunStereo(benchmark::State& state, const char* algorithm) {
  const Frame* f = GetFrame(state);
  if (f == nullptr) return;
  auto options = Options().stereo;
  options.algorithm = algorithm;
  const p::StereoMatcher matcher(options);
  const int n = options.DisparitiesFor(f->calibration);
  for (auto _ : state) {
    cv::Mat disparity = matcher.Compute(f->left, f->right, n);
    benchmark::DoNotOptimize(disparity.data);
  }
}

void BM_StereoSgbm(benchmark::State& state) { RunStereo(state, "sgbm"); }
void BM_StereoBm(benchmark::State& state) { RunStereo(state, "bm"); }

void BM_DistanceMap(benchmark::State& state) {
  const Frame* f = GetFrame(state);
  if (f == nullptr) return;
  const p::DistanceMapBuilder builder(Options().distance_map);
  for (auto _ : state) {
    p::DistanceMap map = builder.Build(f->disparity, f->calibration, f->mount);
    benchmark::DoNotOptimize(map.depth.data());
  }
  state.counters["occupied"] = static_cast<double>(f->raw.Occupied());
}

void BM_Smoothing(benchmark::State& state) {
  const Frame* f = GetFrame(state);
  if (f == nullptr) return;
  const p::Smoother smoother(Options().smoothing);
  for (auto _ : state) {
    p::DistanceMap map = smoother.Smooth(f->raw);
    benchmark::DoNotOptimize(map.depth.data());
  }
  state.counters["occupied"] = static_cast<double>(f->map.Occupied());
}

void BM_Clustering(benchmark::State& state) {
  const Frame* f = GetFrame(state);
  if (f == nullptr) return;
  const p::Clusterer clusterer(Options().clustering);
  size_t clusters = 0;
  for (auto _ : state) {
    auto result = clusterer.Extract(f->map);
    clusters = result.size();
    benchmark::DoNotOptimize(result.data());
  }
  state.counters["clusters"] = static_cast<double>(clusters);
  state.counters["occupied"] = static_cast<double>(f->map.Occupied());
}

void BM_Landmarks(benchmark::State& state) {
  const Frame* f = GetFrame(state);
  if (f == nullptr) return;
  const p::LandmarkFinder finder(Options().landmarks);
  size_t found = 0;
  for (auto _ : state) {
    found = 0;
    for (const auto& cluster : f->clusters) {
      auto lm = finder.Find(f->map, cluster);
      benchmark::DoNotOptimize(lm);
      found += lm.has_value() ? 1 : 0;
    }
  }
  CountPeople(state, *f, found, f->clusters.size());
}

void BM_Hough(benchmark::State& state) {  // chest ellipse + head circle of every person
  const Frame* f = GetFrame(state);
  if (f == nullptr) return;
  const p::HoughFitter hough(Options().hough);
  const Eigen::Vector2d camera = Eigen::Vector2d::Zero();
  for (auto _ : state) {
    for (const auto& lm : f->landmarks) {
      auto chest = hough.FitEllipse(lm.chest_points, camera);
      auto head = hough.FitCircle(lm.head_points, camera);
      benchmark::DoNotOptimize(chest);
      benchmark::DoNotOptimize(head);
    }
  }
  CountPeople(state, *f, f->landmarks.size(), f->clusters.size());
}

void BM_Orientation(benchmark::State& state) {
  const Frame* f = GetFrame(state);
  if (f == nullptr) return;
  const p::OrientationEstimator estimator(Options().orientation);
  const Eigen::Vector2d camera = Eigen::Vector2d::Zero();
  for (auto _ : state) {
    for (size_t i = 0; i < f->chests.size(); ++i) {
      std::optional<Eigen::Vector2d> head;
      if (f->heads[i]) head = f->heads[i]->centre;
      auto o = estimator.Estimate(f->chests[i].theta, f->chests[i].centre, head, camera);
      benchmark::DoNotOptimize(o);
    }
  }
  CountPeople(state, *f, f->chests.size(), f->clusters.size());
}

double Seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Post-disparity pipeline: distance map -> smoothing -> clustering -> landmarks -> Hough ->
// orientation. The detector's own per-stage laps are reported as counters [ms per frame].
void BM_DetectFromDisparity(benchmark::State& state) {
  const Frame* f = GetFrame(state);
  if (f == nullptr) return;
  const p::PeopleDetector detector(Options(), Seconds);
  std::map<std::string, double> laps;
  p::DetectionResult last;
  for (auto _ : state) {
    last = detector.DetectFromDisparity(f->disparity, f->calibration, f->mount);
    benchmark::DoNotOptimize(last.people.data());
    for (const auto& [stage, ms] : last.timing) laps[stage] += ms;
  }
  for (const auto& [stage, ms] : laps) {
    state.counters["ms_" + stage] = benchmark::Counter(ms, benchmark::Counter::kAvgIterations);
  }
  CountPeople(state, *f, last.people.size(), static_cast<size_t>(last.clusters));
}

// The whole frame: stereo pair -> people.
void BM_Detect(benchmark::State& state) {
  const Frame* f = GetFrame(state);
  if (f == nullptr) return;
  const p::PeopleDetector detector(Options(), Seconds);
  std::map<std::string, double> laps;
  p::DetectionResult last;
  for (auto _ : state) {
    last = detector.Detect(f->left, f->right, f->calibration, f->mount);
    benchmark::DoNotOptimize(last.people.data());
    for (const auto& [stage, ms] : last.timing) laps[stage] += ms;
  }
  for (const auto& [stage, ms] : laps) {
    state.counters["ms_" + stage] = benchmark::Counter(ms, benchmark::Counter::kAvgIterations);
  }
  CountPeople(state, *f, last.people.size(), static_cast<size_t>(last.clusters));
}

// ---------------------------------------------------------------------------------------------
// 2. Clustering vs PCL

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

// The occupied cells as robot-frame points; `cell_of[k]` is point k's cell index.
Cloud::Ptr CloudFromMap(const p::DistanceMap& map, std::vector<int>* cell_of) {
  auto cloud = std::make_shared<Cloud>();
  cell_of->clear();
  for (int r = 0; r < map.rows; ++r) {
    for (int c = 0; c < map.cols; ++c) {
      if (!(map.at(r, c) > 0.0F)) continue;
      const Eigen::Vector3d q = map.Point(r, c);
      cloud->push_back(pcl::PointXYZ(static_cast<float>(q.x()), static_cast<float>(q.y()),
                                     static_cast<float>(q.z())));
      cell_of->push_back(r * map.cols + c);
    }
  }
  return cloud;
}

std::vector<pcl::PointIndices> PclClusters(const Cloud::ConstPtr& cloud, double tolerance,
                                           int min_points) {
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(tolerance);
  ec.setMinClusterSize(min_points);
  ec.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  ec.setInputCloud(cloud);
  std::vector<pcl::PointIndices> out;
  ec.extract(out);
  return out;
}

using Partition = std::vector<std::vector<int>>;  // sorted cell sets, sorted

Partition FromOurs(const std::vector<p::Cluster>& clusters) {
  Partition out;
  for (const auto& c : clusters) {
    out.push_back(c.cells);
    std::sort(out.back().begin(), out.back().end());
  }
  std::sort(out.begin(), out.end());
  return out;
}

Partition FromPcl(const std::vector<pcl::PointIndices>& clusters, const std::vector<int>& cell_of) {
  Partition out;
  for (const auto& c : clusters) {
    out.emplace_back();
    for (int k : c.indices) out.back().push_back(cell_of[k]);
    std::sort(out.back().begin(), out.back().end());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string Sizes(const Partition& partition) {
  std::vector<size_t> sizes;
  for (const auto& c : partition) sizes.push_back(c.size());
  std::sort(sizes.rbegin(), sizes.rend());
  std::ostringstream s;
  s << partition.size() << " clusters [";
  for (size_t i = 0; i < sizes.size(); ++i) s << (i ? " " : "") << sizes[i];
  s << "]";
  return s.str();
}

// Pairs of occupied cells whose Euclidean distance, computed in double from the cell centres and
// depths, lies within `band` of `tolerance`: the ones a "<" (FLANN) vs "<=" (ours) test or float
// rounding could decide differently.
size_t BoundaryPairs(const p::DistanceMap& map, double tolerance, double band) {
  const int reach = static_cast<int>(std::ceil(tolerance / map.cell)) + 1;
  size_t n = 0;
  for (int r = 0; r < map.rows; ++r) {
    for (int c = 0; c < map.cols; ++c) {
      const float d = map.at(r, c);
      if (!(d > 0.0F)) continue;
      for (int dr = 0; dr <= reach; ++dr) {
        for (int dc = -reach; dc <= reach; ++dc) {
          if (dr == 0 && dc <= 0) continue;
          const int rr = r + dr;
          const int cc = c + dc;
          if (rr >= map.rows || cc < 0 || cc >= map.cols) continue;
          const float d2 = map.at(rr, cc);
          if (!(d2 > 0.0F)) continue;
          const double dist = std::sqrt(std::pow(dr * map.cell, 2) + std::pow(dc * map.cell, 2) +
                                        std::pow(static_cast<double>(d2) - d, 2));
          if (std::abs(dist - tolerance) <= band) ++n;
        }
      }
    }
  }
  return n;
}

// Empty when the two agree; otherwise how they differ, with the diagnosis.
std::string CompareWithPcl(const Frame& f) {
  const auto& co = Options().clustering;
  std::vector<int> cell_of;
  const auto cloud = CloudFromMap(f.map, &cell_of);
  const Partition ours = FromOurs(f.clusters);
  const Partition pcl = FromPcl(PclClusters(cloud, co.tolerance_m, co.min_points), cell_of);
  if (ours == pcl) return {};
  std::ostringstream s;
  s << "clusters differ: ours " << Sizes(ours) << ", PCL " << Sizes(pcl) << "; only in ours:";
  for (const auto& c : ours) {
    if (!std::binary_search(pcl.begin(), pcl.end(), c)) s << " " << c.size();
  }
  s << ", only in PCL:";
  for (const auto& c : pcl) {
    if (!std::binary_search(ours.begin(), ours.end(), c)) s << " " << c.size();
  }
  // Diagnosis: is it the boundary at exactly the tolerance?
  s << "; cell pairs within 1e-6 m of " << co.tolerance_m
    << " m: " << BoundaryPairs(f.map, co.tolerance_m, 1e-6);
  for (const double delta : {-1e-5, 1e-5}) {
    const Partition shifted =
        FromPcl(PclClusters(cloud, co.tolerance_m + delta, co.min_points), cell_of);
    s << "; PCL at tolerance " << (delta > 0 ? "+" : "") << delta << " m "
      << (shifted == ours ? "matches ours" : "still differs (" + Sizes(shifted) + ")");
  }
  return s.str();
}

struct PclCheck {
  std::string diff;              // empty = same partition
  size_t boundary_pairs = 0;     // cell pairs within 1e-6 m of the tolerance
  bool same_just_below = false;  // PCL at tolerance - 1e-5 m gives the same partition too
};

const PclCheck& CheckedAgainstPcl(const Frame& f) {
  static std::map<const Frame*, PclCheck> checks;
  auto it = checks.find(&f);
  if (it == checks.end()) {
    PclCheck check;
    check.diff = CompareWithPcl(f);
    check.boundary_pairs = BoundaryPairs(f.map, Options().clustering.tolerance_m, 1e-6);
    // Whether those pairs decide anything here: PCL just below the tolerance, where every pair
    // at exactly 5 cm is cut, still giving the same partition says they do not.
    if (check.diff.empty()) {
      const auto& co = Options().clustering;
      std::vector<int> cell_of;
      const auto cloud = CloudFromMap(f.map, &cell_of);
      check.same_just_below = FromPcl(PclClusters(cloud, co.tolerance_m - 1e-5, co.min_points),
                                      cell_of) == FromOurs(f.clusters);
    }
    it = checks.emplace(&f, std::move(check)).first;
  }
  return it->second;
}

void BM_ClusteringPcl(benchmark::State& state) {  // kd-tree build + Euclidean extraction
  const Frame* f = GetFrame(state);
  if (f == nullptr) return;
  const PclCheck& check = CheckedAgainstPcl(*f);
  const std::string& diff = check.diff;
  if (!diff.empty()) {
    state.SkipWithError(diff.c_str());
    return;
  }
  const auto& co = Options().clustering;
  std::vector<int> cell_of;
  const Cloud::ConstPtr cloud = CloudFromMap(f->map, &cell_of);
  size_t clusters = 0;
  for (auto _ : state) {
    auto result = PclClusters(cloud, co.tolerance_m, co.min_points);
    clusters = result.size();
    benchmark::DoNotOptimize(result.data());
  }
  state.counters["clusters"] = static_cast<double>(clusters);
  state.counters["occupied"] = static_cast<double>(cloud->size());
  state.counters["pairs_at_tol"] = static_cast<double>(check.boundary_pairs);
  state.counters["same_at_tol-1e-5"] = check.same_just_below ? 1.0 : 0.0;
}

// The map -> cloud conversion PCL needs first (not counted in BM_ClusteringPcl).
void BM_ClusteringPclCloud(benchmark::State& state) {
  const Frame* f = GetFrame(state);
  if (f == nullptr) return;
  std::vector<int> cell_of;
  for (auto _ : state) {
    auto cloud = CloudFromMap(f->map, &cell_of);
    benchmark::DoNotOptimize(cloud->points.data());
  }
}

// ---------------------------------------------------------------------------------------------
// 3. Hough ellipse vs least-squares ellipse fits, per person of the 5-person scene

struct PersonInput {
  const Frame* frame = nullptr;
  const std::vector<Eigen::Vector2d>* chest = nullptr;
  std::vector<cv::Point2f> cv_chest;
  Eigen::Vector2d truth = Eigen::Vector2d::Zero();
};

// Range 2 = the truth person's index.
std::optional<PersonInput> GetPerson(benchmark::State& state) {
  const Frame* f = GetFrame(state);
  if (f == nullptr) return std::nullopt;
  const int person = static_cast<int>(state.range(2));
  if (person >= static_cast<int>(f->truth.size())) {
    state.SkipWithError("no such person");
    return std::nullopt;
  }
  const int k = f->landmarks_of_truth[person];
  if (k < 0) {
    state.SkipWithError("person not detected (no landmarks near the truth)");
    return std::nullopt;
  }
  PersonInput in;
  in.frame = f;
  in.chest = &f->landmarks[k].chest_points;
  for (const auto& q : *in.chest) {
    in.cv_chest.emplace_back(static_cast<float>(q.x()), static_cast<float>(q.y()));
  }
  in.truth = {f->truth[person].x, f->truth[person].y};
  state.counters["points"] = static_cast<double>(in.chest->size());
  state.counters["range_m"] = in.truth.norm();
  return in;
}

void BM_ChestHough(benchmark::State& state) {
  auto in = GetPerson(state);
  if (!in) return;
  const p::HoughFitter hough(Options().hough);
  const Eigen::Vector2d camera = Eigen::Vector2d::Zero();
  std::optional<p::EllipseFit> fit;
  for (auto _ : state) {
    fit = hough.FitEllipse(*in->chest, camera);
    benchmark::DoNotOptimize(fit);
  }
  if (!fit) {
    state.SkipWithError("Hough gave no ellipse");
    return;
  }
  state.counters["centre_err_m"] = (fit->centre - in->truth).norm();
  state.counters["semi_a_m"] = Options().hough.ellipse_a_m;  // fixed by construction
  state.counters["semi_b_m"] = Options().hough.ellipse_b_m;
}

void LeastSquaresCounters(benchmark::State& state, const PersonInput& in,
                          const cv::RotatedRect& fit) {
  state.counters["centre_err_m"] = (Eigen::Vector2d(fit.center.x, fit.center.y) - in.truth).norm();
  state.counters["semi_a_m"] = 0.5 * std::max(fit.size.width, fit.size.height);
  state.counters["semi_b_m"] = 0.5 * std::min(fit.size.width, fit.size.height);
}

void BM_ChestFitEllipse(benchmark::State& state) {
  auto in = GetPerson(state);
  if (!in) return;
  cv::RotatedRect fit;
  for (auto _ : state) {
    fit = cv::fitEllipse(in->cv_chest);
    benchmark::DoNotOptimize(fit);
  }
  LeastSquaresCounters(state, *in, fit);
}

void BM_ChestFitEllipseDirect(benchmark::State& state) {
  auto in = GetPerson(state);
  if (!in) return;
  cv::RotatedRect fit;
  for (auto _ : state) {
    fit = cv::fitEllipseDirect(in->cv_chest);
    benchmark::DoNotOptimize(fit);
  }
  LeastSquaresCounters(state, *in, fit);
}

// ---------------------------------------------------------------------------------------------
// Registration

void AllScenes(benchmark::internal::Benchmark* b) {
  b->ArgNames({"width", "people"});
  for (int width : {320, 640}) {
    for (int people : {1, 3, 5}) b->Args({width, people});
  }
}

void EveryPerson(benchmark::internal::Benchmark* b) {
  b->ArgNames({"width", "people", "person"});
  for (int width : {320, 640}) {
    for (int person = 0; person < 5; ++person) b->Args({width, 5, person});
  }
}

// OpenCV's matchers may run on several threads: wall-clock time is what a frame costs.
BENCHMARK(BM_StereoSgbm)->Apply(AllScenes)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_StereoBm)->Apply(AllScenes)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_DistanceMap)->Apply(AllScenes)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Smoothing)->Apply(AllScenes)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Clustering)->Apply(AllScenes)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ClusteringPcl)->Apply(AllScenes)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ClusteringPclCloud)->Apply(AllScenes)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Landmarks)->Apply(AllScenes)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Hough)->Apply(AllScenes)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Orientation)->Apply(AllScenes)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DetectFromDisparity)->Apply(AllScenes)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Detect)->Apply(AllScenes)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ChestHough)->Apply(EveryPerson)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ChestFitEllipse)->Apply(EveryPerson)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ChestFitEllipseDirect)->Apply(EveryPerson)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
