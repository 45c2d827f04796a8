#include "stand_in_line/perception/people_detector.h"

#include <stdexcept>
#include <utility>

namespace stand_in_line::perception {

PerceptionOptions PerceptionOptions::Load(OptionReader& reader) {
  PerceptionOptions o;
  {
    auto r = reader.Child("stereo");
    o.stereo = StereoMatcherOptions::Load(r);
  }
  reader.Get("estimate_floor", &o.estimate_floor);
  {
    auto r = reader.Child("floor");
    o.floor = FloorOptions::Load(r);
  }
  {
    auto r = reader.Child("distance_map");
    o.distance_map = DistanceMapOptions::Load(r);
  }
  {
    auto r = reader.Child("smoothing");
    o.smoothing = SmoothingOptions::Load(r);
  }
  {
    auto r = reader.Child("clustering");
    o.clustering = ClusteringOptions::Load(r);
  }
  {
    auto r = reader.Child("landmarks");
    o.landmarks = LandmarkOptions::Load(r);
  }
  {
    auto r = reader.Child("hough");
    o.hough = HoughOptions::Load(r);
  }
  {
    auto r = reader.Child("orientation");
    o.orientation = OrientationOptions::Load(r);
  }
  reader.Finish();
  return o;
}

PerceptionOptions PerceptionOptions::LoadFile(const std::string& path) {
  auto reader = OptionReader::FromFile(path);
  return Load(reader);
}

void PerceptionOptions::Validate() const {
  stereo.Validate();
  floor.Validate();
  distance_map.Validate();
  smoothing.Validate();
  clustering.Validate();
  landmarks.Validate();
  hough.Validate();
  orientation.Validate();
}

PeopleDetector::PeopleDetector(PerceptionOptions options, std::function<double()> clock)
    : options_(std::move(options)),
      clock_(std::move(clock)),
      matcher_(options_.stereo),
      floor_(options_.floor),
      builder_(options_.distance_map),
      smoother_(options_.smoothing),
      clusterer_(options_.clustering),
      landmarks_(options_.landmarks),
      hough_(options_.hough),
      orientation_(options_.orientation) {}

DetectionResult PeopleDetector::Detect(const cv::Mat& left, const cv::Mat& right,
                                       const StereoCalibration& calibration,
                                       const CameraMount& mount) const {
  CheckMount(mount);  // before the stereo matching, the costly part
  if (left.cols != calibration.width || left.rows != calibration.height) {
    throw std::invalid_argument("left image is " + std::to_string(left.cols) + "x" +
                                std::to_string(left.rows) + ", the calibration says " +
                                std::to_string(calibration.width) + "x" +
                                std::to_string(calibration.height));
  }
  DetectionResult result;
  const double t0 = Now();
  result.num_disparities = options_.stereo.DisparitiesFor(calibration);
  result.disparity = matcher_.Compute(left, right, result.num_disparities);
  result.timing.emplace_back("stereo", 1e3 * (Now() - t0));
  Run(
      &result, mount, [&] { return floor_.FitDisparity(result.disparity, calibration); },
      [&](const CameraMount& m) { return builder_.Build(result.disparity, calibration, m); });
  return result;
}

DetectionResult PeopleDetector::DetectFromDisparity(const cv::Mat& disparity,
                                                    const StereoCalibration& calibration,
                                                    const CameraMount& mount) const {
  DetectionResult result;
  result.disparity = disparity;
  Run(
      &result, mount, [&] { return floor_.FitDisparity(disparity, calibration); },
      [&](const CameraMount& m) { return builder_.Build(disparity, calibration, m); });
  return result;
}

DetectionResult PeopleDetector::DetectFromDepth(const cv::Mat& depth, const PinholeCamera& camera,
                                                const CameraMount& mount) const {
  DetectionResult result;
  result.depth = depth;
  Run(
      &result, mount, [&] { return floor_.FitDepth(depth, camera); },
      [&](const CameraMount& m) { return builder_.BuildFromDepth(depth, camera, m); });
  return result;
}

void PeopleDetector::Run(DetectionResult* result, const CameraMount& mount,
                         const std::function<std::optional<FloorFit>()>& fit_floor,
                         const std::function<DistanceMap(const CameraMount&)>& build_map) const {
  CheckMount(mount);
  auto& timing = result->timing;
  double t = Now();
  const auto lap = [&](const char* stage) {
    const double now = Now();
    timing.emplace_back(stage, 1e3 * (now - t));
    t = now;
  };
  result->mount = mount;
  if (options_.estimate_floor) {
    result->floor = fit_floor();
    if (result->floor) {
      result->mount.height_m = result->floor->mount.height_m;
      result->mount.tilt_rad = result->floor->mount.tilt_rad;
      result->mount.roll_rad = result->floor->mount.roll_rad;
    }
    lap("floor");
  }
  DistanceMap map = build_map(result->mount);
  lap("distance_map");
  smoother_.SmoothInPlace(&map);
  lap("smoothing");
  const auto clusters = clusterer_.ExtractPeople(map);
  result->clusters = static_cast<int>(clusters.size());
  lap("clustering");
  std::vector<Landmarks> found;
  std::vector<int> sizes;  // cells of each found person's cluster
  for (const auto& cluster : clusters) {
    auto lm = landmarks_.Find(map, cluster);
    if (!lm) continue;
    found.push_back(std::move(*lm));
    sizes.push_back(static_cast<int>(cluster.cells.size()));
  }
  lap("landmarks");
  const Eigen::Vector2d camera = Eigen::Vector2d::Zero();  // the left camera is above the origin
  std::vector<EllipseFit> chests(found.size());
  std::vector<std::optional<CircleFit>> heads(found.size());
  std::vector<bool> ok(found.size(), false);
  for (size_t i = 0; i < found.size(); ++i) {
    const auto chest = hough_.FitEllipse(found[i].chest_points, camera);
    if (!chest) continue;
    chests[i] = *chest;
    heads[i] = hough_.FitCircle(found[i].head_points, camera);
    ok[i] = true;
  }
  lap("hough");
  for (size_t i = 0; i < found.size(); ++i) {
    if (!ok[i]) continue;
    std::optional<Eigen::Vector2d> head;
    if (heads[i]) head = heads[i]->centre;
    const Orientation orientation =
        orientation_.Estimate(chests[i].theta, chests[i].centre, head, camera);
    DetectedPerson p;
    p.x = chests[i].centre.x();
    p.y = chests[i].centre.y();
    p.facing = orientation.facing;
    p.head_height = found[i].top_height;
    p.chest_height = found[i].chest_height;
    p.neck_height = found[i].neck_height;
    p.nose_height = found[i].nose_height;
    p.points = sizes[i];
    p.ellipse_theta = chests[i].theta;
    p.head_x = head ? head->x() : p.x;
    p.head_y = head ? head->y() : p.y;
    p.score = chests[i].score;
    result->people.push_back(p);
  }
  lap("orientation");
}

}  // namespace stand_in_line::perception
