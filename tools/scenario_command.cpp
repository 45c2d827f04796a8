// sil scenario: generate sites and scenarios nobody hand-made, and check any scenario.

#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "args.h"
#include "commands.h"
#include "stand_in_line/sim/generator.h"
#include "stand_in_line/sim/scenario.h"

namespace stand_in_line::tools {
namespace {

constexpr const char* kScenarioUsage =
    R"(usage: sil scenario generate --seed N [--task line|coffee] --out DIR
       sil scenario check S.yaml [S2.yaml ...]

generate: draws a site (a hall or foyer of 6-40 m, rooms with doors, corridors that turn,
  pillars, tables, a counter on any wall with 1-3 servers, lines that feed several servers) and a
  scenario for it (lines of 0-8, bent ones following furniture, people facing away, bystanders on
  the way, beside the viewing spot and beside doorways, arrivals of 0-4 per minute, the robot near
  the line, across the hall or in another room, harsh or normal light), from the distributions
  documented in include/stand_in_line/sim/generator.h. Writes DIR/map.pgm and DIR/map.yaml (a
  map_server map), DIR/site.yaml (the site for the robot's nodes, ~site) and DIR/scenario.yaml
  (for sil trials, sil coffee-run and the simulated launches), loads them back through the
  loaders, and prints what was drawn as JSON. The same seed and task give the same files.
  Every generated scenario passes 'check'.

check: loads each scenario (every key and the placement of every person, sim::Scenario::Check)
  and checks that the robot can reach, with its radius and the planner's margin, every server
  from its start, the end of every line past the people standing there, and its order place.
  Prints one line per file.

options:
  --seed N     generator seed, an integer >= 0 (generate)
  --task T     line (default) or coffee (generate)
  --out DIR    the folder to write (created; existing files of those names are replaced)
  --help       this text

Exit status: 0 when written (generate) or when every file passed (check), 3 when some file
failed the check, 1 on an error, 2 on bad usage.
)";

sim::Task ParseTask(const std::string& text) {
  if (text == "line") return sim::Task::kLine;
  if (text == "coffee") return sim::Task::kCoffee;
  throw std::invalid_argument("--task must be line or coffee, got '" + text + "'");
}

int Generate(const Args& args, std::ostream& out, std::ostream& err) {
  const ArgParser parser(args, {"--seed", "--task", "--out"}, {"--help", "-h"});
  if (parser.Flag("--help") || parser.Flag("-h")) {
    out << kScenarioUsage;
    return 0;
  }
  parser.Require("--seed");
  const std::string dir = parser.Require("--out");
  const auto seed = static_cast<std::uint64_t>(
      parser.Integer("--seed", 0, 0, static_cast<long long>(sim::kMaxSeed)));
  const sim::Task task = ParseTask(parser.Get("--task").value_or("line"));
  const sim::GeneratedScenario g = sim::Generate(seed, task);
  const std::string path = sim::WriteGenerated(g, dir);
  nlohmann::ordered_json j = g.summary;
  j["scenario"] = path;
  out << j.dump(2) << "\n";
  (void)err;
  return 0;
}

int Check(const Args& args, std::ostream& out, std::ostream& err) {
  const ArgParser parser(args, {}, {"--help", "-h"}, {}, true);
  if (parser.Flag("--help") || parser.Flag("-h")) {
    out << kScenarioUsage;
    return 0;
  }
  if (parser.Positionals().empty()) throw std::invalid_argument("check needs a scenario file");
  int failed = 0;
  for (const std::string& path : parser.Positionals()) {
    std::string why;
    try {
      const sim::Scenario sc = sim::Scenario::Load(path);
      why = sim::Unreachable(sc);
    } catch (const std::exception& e) {
      why = e.what();
    }
    if (why.empty()) {
      out << path << ": ok\n";
    } else {
      ++failed;
      out << path << ": FAILED: " << why << "\n";
    }
  }
  (void)err;
  return failed == 0 ? 0 : 3;
}

}  // namespace

int RunScenario(const Args& args, std::ostream& out, std::ostream& err) {
  try {
    if (args.empty() || args.front() == "--help" || args.front() == "-h") {
      (args.empty() ? err : out) << kScenarioUsage;
      return args.empty() ? 2 : 0;
    }
    const Args rest(args.begin() + 1, args.end());
    if (args.front() == "generate") return Generate(rest, out, err);
    if (args.front() == "check") return Check(rest, out, err);
    err << "sil scenario: unknown subcommand '" << args.front()
        << "' (generate or check; see 'sil scenario --help')\n";
    return 2;
  } catch (const std::exception& e) {
    err << "sil scenario: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace stand_in_line::tools
