// Detection accuracy sweep: one rendered person at 2, 3 and 4 m, facing every 30 deg, two seeds
// (72 frames), detected with each perception config given on the command line (none: the
// defaults). Prints, per config, how many are within 5 cm and 20 deg, the front-back flips and
// the median and 90th-percentile facing error. Used to choose the slice height (landmarks.h).
//   detection_accuracy [perception.yaml ...]

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "stand_in_line/perception/people_detector.h"
#include "stand_in_line/sim/scene.h"
#include "stand_in_line/sim/stereo_renderer.h"
#include "stand_in_line/sim/world.h"

namespace {

using stand_in_line::perception::PeopleDetector;
using stand_in_line::perception::PerceptionOptions;

struct Score {
  std::string name;
  PerceptionOptions options;
  int good = 0;
  int flips = 0;
  std::vector<double> facing_errors;  // [deg]
};

}  // namespace

int main(int argc, char** argv) {
  namespace sim = stand_in_line::sim;
  std::vector<Score> scores;
  for (int i = 1; i < argc; ++i) {
    scores.push_back({argv[i], PerceptionOptions::LoadFile(argv[i]), 0, 0, {}});
  }
  if (scores.empty()) scores.push_back({"defaults", PerceptionOptions{}, 0, 0, {}});
  int total = 0;
  for (const double distance : {2.0, 3.0, 4.0}) {
    for (int facing = 0; facing < 360; facing += 30) {
      for (const int seed : {1, 2}) {
        const std::string yaml =
            "camera: {width: 640, height: 480, fx: 400, baseline_m: 0.20, height_m: 1.4}\n"
            "seed: " +
            std::to_string(seed * 7 + facing) + "\npeople:\n  - {x: " + std::to_string(distance) +
            ", y: " + (seed == 1 ? "0.3" : "-0.4") + ", facing_deg: " + std::to_string(facing) +
            ", height_m: 1.75}\n";
        const auto scene = sim::Scene::FromString(yaml, "sweep");
        sim::World world;
        scene.Populate(&world);
        const auto images = sim::StereoRenderer(scene).Render(world);
        const auto truth = world.Truth().front();
        ++total;
        for (auto& s : scores) {
          const auto result = PeopleDetector(s.options).Detect(images.left, images.right,
                                                               scene.Calibration(), scene.Mount());
          double best = 1e9;
          double error = 180.0;
          for (const auto& p : result.people) {
            const double d = std::hypot(p.x - truth.x, p.y - truth.y);
            if (d < best) {
              best = d;
              error = std::abs(std::remainder(p.facing - truth.facing, 2 * M_PI)) * 180 / M_PI;
            }
          }
          if (best > 0.3) error = 180.0;
          s.good += best <= 0.05 && error <= 20.0 ? 1 : 0;
          s.flips += error > 150.0 ? 1 : 0;
          s.facing_errors.push_back(error);
        }
      }
    }
  }
  for (auto& s : scores) {
    std::sort(s.facing_errors.begin(), s.facing_errors.end());
    std::cout << s.name << ": " << s.good << " of " << total << " within 5 cm and 20 deg, "
              << s.flips << " front-back flips, facing error median "
              << s.facing_errors[s.facing_errors.size() / 2] << " deg, 90% "
              << s.facing_errors[s.facing_errors.size() * 9 / 10] << " deg\n";
  }
  return 0;
}
