// sil trials: headless trials of standing in line (and the coffee errand) in the simulator.

#include <algorithm>
#include <atomic>
#include <cstdlib>  // mkdtemp (POSIX)
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "args.h"
#include "commands.h"
#include "stand_in_line/common/option_fields.h"
#include "stand_in_line/sim/generator.h"
#include "stand_in_line/sim/scenario.h"
#include "stand_in_line/sim/trace.h"
#include "stand_in_line/sim/trial.h"
#include "trials_batch.h"

namespace stand_in_line::tools {
namespace {

namespace fs = std::filesystem;

// Each trial keeps its result (and log) until the summary: a bound on a batch's memory.
constexpr long long kMaxTrials = 100000;

constexpr const char* kTrialsUsage =
    R"(usage: sil trials --scenario S.yaml [--scenario S2.yaml ...] [--trials N] [--seed K]
                  [--jobs J] [--verbose] [--json OUT.json] [--trace DIR] [--root DIR]
                  [--shard I/N]
       sil trials --generate K [--seed S] [--task line|coffee] [--out DIR] [--trials N] ...
       sil trials merge SHARD.json... [--json ALL.json]

Runs N trials of the scenario (seeds K, K+1, ...) through the full loop: rendered stereo ->
people detection -> the stand-in-line behaviour (or the coffee errand) -> motion -> the world,
judged against the simulator's ground truth. Prints one line per trial and a summary, and
writes JSON:
  {"scenario": ..., "trials": [{"seed", "success", "reason", "time_s", "collisions",
    "robot_collisions", "person_collisions", "line_cuts", "min_clearance_m",
    "min_clearance_others_m", "min_clearance_ahead_m", "spacing_error_m",
    "localization_error_p95_m", "localization_error_at_counter_m", ...}],
   "summary": {"trials", "success_rate", "collisions", "line_cuts"}}
(every key: sim::TrialResult, include/stand_in_line/sim/judge.h). A contact the robot makes
while its base moves fails the trial; a person walking into the standing robot is counted
(person_collisions) and logged, not a failure. The table's "coll" is both.
With several scenarios, N trials of each, in the order given; each row starts with its
scenario's file name (with its folder's name when two share one), the JSON has
"scenarios": [...] and each trial its "scenario" and "label".

With --generate K, the scenarios are K generated ones (sil scenario generate, the distributions
in include/stand_in_line/sim/generator.h) of generator seeds S, S+1, ..., S+K-1 (S: --seed,
default 1), each run with its own seed; each row is named <task>_<seed> and its JSON has
"generator_seed" and "task", so that any row is regenerated and rerun alone with
  sil scenario generate --seed <seed> --task <task> --out D && sil trials --scenario D/scenario.yaml
The generated files are kept in --out DIR (DIR/<task>_<seed>/), else in a temporary folder
removed at the end (shards need --out: the merge checks every shard ran the same files).

A batch (the scenarios times the seeds) splits into N shards that can run on other hosts:
--shard I/N runs shard I's share (every N-th trial of the batch, from its I-th) and writes it
with --json; 'sil trials merge' combines the shards' JSON into the batch's table and JSON,
the same as one run of the whole batch (with --jobs 1) prints and writes. Drivers for a Slurm
job array and GNU parallel: scripts/trials.sbatch, scripts/trials_parallel.sh.

options:
  --scenario FILE  the scenario (see data/scenarios/README.md); may be given several times
  --generate K     run K generated scenarios instead (1 <= K <= 10000)
  --task T         line (default) or coffee: the generated scenarios' task
  --out DIR        keep the generated scenarios in DIR
  --trials N       number of trials (of each scenario; default 1)
  --seed K         first seed (default: each scenario's seed); with --generate, the first
                   generator seed (default 1)
  --jobs J         trials run in parallel (default 1; each trial is deterministic for its seed)
  --json FILE      write the results as JSON
  --trace DIR      draw each trial as a top view, DIR/trial_<seed>.png (paper Figure 16;
                   DIR/<scenario>_trial_<seed>.png with several scenarios)
  --root DIR       package root with config/, data/ and urdf/ (default: found above the
                   scenario files, else above the working directory, else the package
                   sil belongs to)
  --shard I/N      run only shard I of N of the batch (1 <= I <= N); needs --json
  --verbose        print each trial's log (state changes with their reasons, speech, ...)
  --help           this text

Exit status: 0 when every trial succeeded, 3 when some failed, 1 on an error.
)";

// One trial of the batch: a scenario (an index into the scenarios given) and a seed.
struct Unit {
  int scenario = 0;
  std::uint64_t seed = 0;
};

// The package root of a scenario file: --root, else the nearest above the file, else above the
// working directory.
std::string RootOf(const ArgParser& parser, const std::string& scenario_path) {
  std::string root = parser.Get("--root").value_or("");
  if (root.empty()) root = FindPackageRoot(fs::path(scenario_path).parent_path().string());
  if (root.empty()) root = FindPackageRoot(".");
  if (root.empty()) root = FindOwnPackageRoot();
  if (root.empty()) {
    throw std::invalid_argument(
        "no package root (with package.xml) above the scenario; use --root");
  }
  return root;
}

// The scenarios of --generate K: written to --out DIR, else to a temporary folder removed when
// the batch ends.
struct GeneratedBatch {
  std::string task;
  std::vector<std::uint64_t> seeds;
  std::vector<std::string> paths, labels;
  fs::path temporary;  // empty when kept
  GeneratedBatch() = default;
  GeneratedBatch(const GeneratedBatch&) = delete;
  GeneratedBatch& operator=(const GeneratedBatch&) = delete;
  GeneratedBatch(GeneratedBatch&&) = delete;
  GeneratedBatch& operator=(GeneratedBatch&&) = delete;
  ~GeneratedBatch() {
    std::error_code ignored;
    if (!temporary.empty()) fs::remove_all(temporary, ignored);
  }
};

void GenerateBatch(const ArgParser& parser, GeneratedBatch* out) {
  GeneratedBatch& batch = *out;
  const long long count = parser.Integer("--generate", 1, 1, 10000);
  const auto first = static_cast<std::uint64_t>(
      parser.Integer("--seed", 1, 0, static_cast<long long>(sim::kMaxSeed) - (count - 1)));
  batch.task = parser.Get("--task").value_or("line");
  sim::Task task = sim::Task::kLine;
  if (batch.task == "coffee") {
    task = sim::Task::kCoffee;
  } else if (batch.task != "line") {
    throw std::invalid_argument("--task must be line or coffee, got '" + batch.task + "'");
  }
  fs::path dir;
  if (const auto out = parser.Get("--out")) {
    dir = *out;
  } else {
    std::string name = (fs::temp_directory_path() / "sil-generated-XXXXXX").string();
    if (::mkdtemp(name.data()) == nullptr) throw std::runtime_error(name + ": cannot create");
    dir = name;
    batch.temporary = dir;
  }
  for (long long k = 0; k < count; ++k) {
    const std::uint64_t seed = first + static_cast<std::uint64_t>(k);
    const std::string label = batch.task + "_" + std::to_string(seed);
    batch.seeds.push_back(seed);
    batch.labels.push_back(label);
    batch.paths.push_back(sim::WriteGenerated(sim::Generate(seed, task), (dir / label).string()));
  }
}

// The rows' names of several scenario files: their file names without .yaml, or, when two share
// one (generated scenarios are all scenario.yaml), each with its folder's name before it.
std::vector<std::string> ScenarioLabels(const std::vector<std::string>& paths) {
  for (const bool with_folder : {false, true}) {
    std::vector<std::string> labels;
    for (const std::string& path : paths) {
      const fs::path p(path);
      labels.push_back(with_folder ? p.parent_path().filename().string() + "_" + p.stem().string()
                                   : p.stem().string());
    }
    bool distinct = true;
    for (size_t a = 0; a < labels.size() && distinct; ++a) {
      for (size_t b = a + 1; b < labels.size() && distinct; ++b) distinct = labels[a] != labels[b];
    }
    if (distinct) return labels;
  }
  throw std::invalid_argument(
      "two scenarios have the same folder and file names; rename one (the rows and the traces "
      "are named after them)");
}

}  // namespace

int RunTrials(const Args& args, std::ostream& out, std::ostream& err) {
  if (!args.empty() && args.front() == "merge") {
    return RunTrialsMerge(Args(args.begin() + 1, args.end()), out, err);
  }
  try {
    const ArgParser parser(args,
                           {"--scenario", "--trials", "--seed", "--jobs", "--json", "--trace",
                            "--root", "--shard", "--generate", "--task", "--out"},
                           {"--help", "-h", "--verbose"}, {"--scenario"});
    if (parser.Flag("--help") || parser.Flag("-h")) {
      out << kTrialsUsage;
      return 0;
    }
    const bool generate = parser.Has("--generate");
    if (generate == parser.Has("--scenario")) {
      throw std::invalid_argument("give --scenario or --generate (one of them)");
    }
    for (const char* key : {"--task", "--out"}) {
      if (!generate && parser.Has(key)) {
        throw std::invalid_argument(std::string(key) + " is for --generate");
      }
    }
    std::vector<std::string> paths;
    std::vector<std::string> labels;  // the rows' and the traces' names of the scenarios
    std::optional<GeneratedBatch> generated;
    if (generate) {
      if (parser.Has("--shard") && !parser.Has("--out")) {
        throw std::invalid_argument(
            "--shard with --generate needs --out (every shard must run the same files)");
      }
      GenerateBatch(parser, &generated.emplace());
      paths = generated->paths;
      labels = generated->labels;
    } else {
      paths = parser.All("--scenario");
    }
    const bool several = paths.size() > 1 || generate;
    const int trials = static_cast<int>(parser.Integer("--trials", 1, 1, kMaxTrials));
    const int jobs = static_cast<int>(parser.Integer("--jobs", 1, 1, 64));
    std::optional<Shard> shard;
    if (const auto text = parser.Get("--shard")) {
      shard = ParseShard(*text);
      if (!parser.Has("--json")) {
        throw std::invalid_argument("--shard needs --json (the shard's results to merge)");
      }
    }
    std::vector<sim::Scenario> scenarios;
    std::vector<std::uint64_t> first_seeds;
    for (const std::string& path : paths) {
      scenarios.push_back(sim::Scenario::Load(path));
      // Seeds K .. K + N - 1 must all be seeds a scenario may give; a generated scenario runs
      // with its own (its generator seed).
      first_seeds.push_back(generate
                                ? scenarios.back().seed
                                : static_cast<std::uint64_t>(parser.Integer(
                                      "--seed", static_cast<long long>(scenarios.back().seed), 0,
                                      static_cast<long long>(sim::kMaxSeed) - (trials - 1))));
    }
    if (several && !generate) labels = ScenarioLabels(paths);
    const std::string root = generate ? RootOf(parser, ".") : RootOf(parser, paths.front());
    for (const std::string& path : generate ? std::vector<std::string>() : paths) {
      if (const std::string r = RootOf(parser, path); r != root) {
        throw std::invalid_argument("scenarios under different package roots (" + root + ", " + r +
                                    "); use --root");
      }
    }
    const sim::TrialConfig config = sim::TrialConfig::Load(root);
    const auto trace_dir = parser.Get("--trace");
    if (trace_dir) fs::create_directories(*trace_dir);
    // A bad scenario for the simulator fails here, once, with its message.
    for (size_t k = 0; k < scenarios.size(); ++k) {
      sim::Trial check(scenarios[k], config, first_seeds[k]);
    }

    // The batch, scenario by scenario, and the share of it this run runs.
    std::vector<Unit> batch;
    for (size_t k = 0; k < scenarios.size(); ++k) {
      for (int i = 0; i < trials; ++i) {
        batch.push_back({static_cast<int>(k), first_seeds[k] + i});
      }
    }
    std::vector<int> share;
    if (shard) {
      share = ShareOf(*shard, static_cast<int>(batch.size()));
    } else {
      for (size_t u = 0; u < batch.size(); ++u) share.push_back(static_cast<int>(u));
    }
    int label_width = 0;
    for (const std::string& l : labels)
      label_width = std::max(label_width, static_cast<int>(l.size()));

    const int n = static_cast<int>(share.size());
    std::vector<sim::TrialResult> results(n);
    std::vector<nlohmann::ordered_json> rows(n);
    std::vector<std::string> errors(n);
    std::atomic<int> next{0};
    std::mutex print;
    const auto worker = [&] {
      for (int i = next++; i < n; i = next++) {
        const Unit& unit = batch[share[i]];
        const sim::Scenario& scenario = scenarios[unit.scenario];
        const std::uint64_t seed = unit.seed;
        try {
          sim::Trial trial(scenario, config, seed);
          if (trace_dir) trial.RecordTrace(0.5);
          results[i] = trial.Run();
          if (trace_dir) {
            const sim::TrialResult& r = results[i];
            const std::string title =
                (several ? labels[unit.scenario]
                         : fs::path(paths[unit.scenario]).filename().string()) +
                "  seed " + std::to_string(seed) + ": " + (r.success ? "success" : "FAILED") +
                " - " + r.reason;
            const cv::Mat picture =
                sim::DrawTrace(scenario, trial.Trace(), config.model->BaseRadius(), title);
            const std::string name = (several ? labels[unit.scenario] + "_" : std::string()) +
                                     "trial_" + std::to_string(seed) + ".png";
            const std::string file = (fs::path(*trace_dir) / name).string();
            if (!cv::imwrite(file, picture)) throw std::runtime_error(file + ": cannot write");
          }
        } catch (const std::exception& e) {
          errors[i] = e.what();
          results[i].seed = seed;
          results[i].reason = std::string("error: ") + e.what();
        }
        // The trial's JSON (with its scenario first when there are several) is also its row.
        const nlohmann::ordered_json result = results[i].ToJson();
        if (several) {
          rows[i]["scenario"] = paths[unit.scenario];
          rows[i]["label"] = labels[unit.scenario];
          if (generated) {
            rows[i]["generator_seed"] = generated->seeds[unit.scenario];
            rows[i]["task"] = generated->task;
          }
          for (const auto& [key, value] : result.items()) rows[i][key] = value;
        } else {
          rows[i] = result;
        }
        const std::lock_guard<std::mutex> lock(print);
        PrintTrialRow(rows[i], label_width, out);
        if (parser.Flag("--verbose")) {
          for (const auto& [t, text] : results[i].log) {
            out << "    " << std::setw(7) << std::setprecision(1) << t << " s  " << text << "\n";
          }
        }
        out << std::flush;
      }
    };
    std::vector<std::thread> pool;
    for (int j = 1; j < std::min(jobs, n); ++j) pool.emplace_back(worker);
    worker();
    for (auto& t : pool) t.join();

    nlohmann::ordered_json j;
    if (generated) {
      j["generated"] = {{"task", generated->task},
                        {"first_seed", generated->seeds.front()},
                        {"count", generated->seeds.size()}};
    }
    if (several) {
      j["scenarios"] = paths;
    } else {
      j["scenario"] = paths.front();
    }
    if (shard) {
      nlohmann::ordered_json described = nlohmann::ordered_json::array();
      for (size_t k = 0; k < paths.size(); ++k) {
        described.push_back(
            {{"path", paths[k]}, {"digest", FileDigest(paths[k])}, {"first_seed", first_seeds[k]}});
      }
      j["shard"] = {{"index", shard->index},
                    {"count", shard->count},
                    {"units", share},
                    {"batch",
                     {{"scenarios", described},
                      {"trials", trials},
                      {"units", static_cast<int>(batch.size())}}}};
    }
    j["trials"] = nlohmann::ordered_json::array();
    for (auto& row : rows) j["trials"].push_back(std::move(row));
    j["summary"] = Summarize(j["trials"],
                             shard ? "summary of shard " + std::to_string(shard->index) + "/" +
                                         std::to_string(shard->count)
                                   : "summary",
                             out);
    if (const auto path = parser.Get("--json")) {
      std::ofstream f(*path);
      f << j.dump(2) << "\n";
      if (!f) throw std::runtime_error(*path + ": cannot write");
    }
    for (const auto& e : errors) {
      if (!e.empty()) {
        err << "sil trials: " << e << "\n";
        return 1;
      }
    }
    int ok = 0;
    for (const auto& r : results) ok += r.success ? 1 : 0;
    return ok == n ? 0 : 3;
  } catch (const std::exception& e) {
    err << "sil trials: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace stand_in_line::tools
