// sil coffee-run: one simulated coffee errand (paper §4, Table 2), told step by step.

#include <filesystem>
#include <iomanip>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "args.h"
#include "commands.h"
#include "stand_in_line/common/option_fields.h"
#include "stand_in_line/sim/scenario.h"
#include "stand_in_line/sim/trace.h"
#include "stand_in_line/sim/trial.h"

namespace stand_in_line::tools {
namespace {

namespace fs = std::filesystem;

constexpr const char* kCoffeeRunUsage =
    R"(usage: sil coffee-run [--scenario S.yaml] [--seed K] [--trace OUT.png] [--root DIR]

Runs one simulated coffee run: the order is given in the office, the robot navigates to the
kiosk, stands in line, orders by speech, waits for the cup, thanks, navigates back and announces
(paper Table 2). Prints the procedure's steps with their simulated times and the outcome.

options:
  --scenario FILE  a coffee scenario (default: data/scenarios/coffee.yaml of the package)
  --seed K         seed (default: the scenario's)
  --trace FILE     draw the run as a top view (PNG)
  --root DIR       package root with config/, data/ and urdf/ (default: found above the
                   scenario file, else above the working directory, else the package
                   sil belongs to)
  --help           this text

Exit status: 0 when the coffee was delivered, 3 when the run failed, 1 on an error.
)";

}  // namespace

int RunCoffeeRun(const Args& args, std::ostream& out, std::ostream& err) {
  try {
    const ArgParser parser(args, {"--scenario", "--seed", "--trace", "--root"}, {"--help", "-h"});
    if (parser.Flag("--help") || parser.Flag("-h")) {
      out << kCoffeeRunUsage;
      return 0;
    }
    std::string root = parser.Get("--root").value_or("");
    std::string scenario_path = parser.Get("--scenario").value_or("");
    if (root.empty() && !scenario_path.empty()) {
      root = FindPackageRoot(fs::path(scenario_path).parent_path().string());
    }
    if (root.empty()) root = FindPackageRoot(".");
    if (root.empty()) root = FindOwnPackageRoot();
    if (root.empty())
      throw std::invalid_argument("no package root (with package.xml) found; use --root");
    if (scenario_path.empty())
      scenario_path = (fs::path(root) / "data/scenarios/coffee.yaml").string();
    const sim::Scenario scenario = sim::Scenario::Load(scenario_path);
    if (scenario.task != sim::Task::kCoffee) {
      throw std::invalid_argument(scenario_path + ": task must be coffee (this one is line)");
    }
    const auto seed = static_cast<std::uint64_t>(parser.Integer(
        "--seed", static_cast<long long>(scenario.seed), 0, static_cast<long long>(sim::kMaxSeed)));
    const sim::TrialConfig config = sim::TrialConfig::Load(root);
    sim::Trial trial(scenario, config, seed);
    const auto trace = parser.Get("--trace");
    if (trace) trial.RecordTrace(0.5);
    out << "coffee run: " << scenario_path << ", seed " << seed << "\n";
    size_t printed = 0;
    const auto flush = [&] {
      const auto& log = trial.Result().log;
      for (; printed < log.size(); ++printed) {
        out << std::fixed << std::setprecision(1) << std::setw(8) << log[printed].first << " s  "
            << log[printed].second << "\n";
      }
      out << std::flush;
    };
    while (trial.Step()) flush();
    flush();
    const sim::TrialResult& r = trial.Result();
    out << (r.delivered ? "DELIVERED" : "NOT DELIVERED") << " in " << std::setprecision(1)
        << r.time_s << " s simulated; travelled " << r.distance_m << " m; collisions "
        << r.collisions << ", line cuts " << r.line_cuts << "; localization error mean "
        << std::setprecision(3) << r.localization_error_mean_m << " m, max "
        << r.localization_error_max_m << " m, at the counter " << r.localization_error_at_counter_m
        << " m\n";
    if (trace) {
      const cv::Mat picture =
          sim::DrawTrace(scenario, trial.Trace(), config.model->BaseRadius(),
                         "coffee run, seed " + std::to_string(seed) + ": " + r.reason);
      if (!cv::imwrite(*trace, picture)) throw std::runtime_error(*trace + ": cannot write");
      out << "trace: " << *trace << "\n";
    }
    return r.success ? 0 : 3;
  } catch (const std::exception& e) {
    err << "sil coffee-run: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace stand_in_line::tools
