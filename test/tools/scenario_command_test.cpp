// `sil scenario generate|check` and `sil trials --generate` as a user runs them: the files are
// written and load, the same seed writes the same bytes, check passes them and refuses a bad
// one, bad usage is one line; a batch of generated scenarios names each row by its generator
// seed, and a row regenerated and rerun alone gives the same trial.

#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <utility>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "sil_runner.h"

namespace {

namespace fs = std::filesystem;
using stand_in_line::testing::ExpectOneLineError;
using stand_in_line::testing::Lines;
using stand_in_line::testing::ReadAll;
using stand_in_line::testing::RunSil;

const std::string kSource = SIL_SOURCE_DIR;

class ScenarioCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sil_scenario_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(ScenarioCommand, GenerateWritesFilesThatLoadAndCheck) {
  const auto run = RunSil("scenario generate --seed 12 --task coffee --out " + Path("a"));
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_TRUE(run.err.empty()) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["seed"], 12);
  EXPECT_EQ(j["task"], "coffee");
  EXPECT_EQ(j["scenario"], Path("a/scenario.yaml"));
  EXPECT_FALSE(j["description"].get<std::string>().empty());
  for (const char* f : {"map.pgm", "map.yaml", "site.yaml", "scenario.yaml"}) {
    EXPECT_TRUE(fs::exists(dir_ / "a" / f)) << f;
  }
  // The same seed, the same bytes.
  ASSERT_EQ(RunSil("scenario generate --seed 12 --task coffee --out " + Path("b")).code, 0);
  for (const char* f : {"map.pgm", "map.yaml", "site.yaml", "scenario.yaml"}) {
    EXPECT_EQ(ReadAll(dir_ / "a" / f), ReadAll(dir_ / "b" / f)) << f;
  }
  // check passes it and the shipped ones, and refuses one whose start is walled in.
  const auto check = RunSil("scenario check " + Path("a/scenario.yaml") + " " + kSource +
                            "/data/scenarios/feeds.yaml");
  EXPECT_EQ(check.code, 0) << check.out << check.err;
  EXPECT_EQ(Lines(check.out), 2);
  // The same scenario with its start moved off the building's floor is refused.
  std::string text = ReadAll(dir_ / "a" / "scenario.yaml");
  const size_t at = text.find("robot: {start: [");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, text.find(']', at) - at + 1, "robot: {start: [-0.5, -0.5, 0.0]");
  std::ofstream(dir_ / "a" / "bad.yaml") << text;
  const auto bad = RunSil("scenario check " + Path("a/bad.yaml") + " " + Path("a/scenario.yaml"));
  EXPECT_EQ(bad.code, 3);
  EXPECT_NE(bad.out.find("bad.yaml: FAILED: "), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("scenario.yaml: ok"), std::string::npos) << bad.out;
}

TEST_F(ScenarioCommand, BadUsageIsOneLine) {
  ExpectOneLineError("scenario generate --out " + Path("x"), "missing required option --seed");
  ExpectOneLineError("scenario generate --seed 1", "missing required option --out");
  ExpectOneLineError("scenario generate --seed -1 --out " + Path("x"), "--seed");
  ExpectOneLineError("scenario generate --seed 1 --task bus --out " + Path("x"),
                     "--task must be line or coffee");
  ExpectOneLineError("scenario frobnicate", "unknown subcommand 'frobnicate'");
  ExpectOneLineError("scenario check", "needs a scenario file");
  ExpectOneLineError("trials --generate 0", "--generate");
  ExpectOneLineError("trials --generate 2 --scenario x.yaml", "give --scenario or --generate");
  ExpectOneLineError("trials --scenario x.yaml --task line", "--task is for --generate");
  ExpectOneLineError("trials --generate 2 --json " + Path("s.json") + " --shard 1/2",
                     "--shard with --generate needs --out");
  EXPECT_FALSE(fs::exists(dir_ / "x"));
  const auto help = RunSil("scenario --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("sil scenario generate --seed N"), std::string::npos);
}

// Rows named by generator seed; any row regenerated and rerun alone is the same trial.
TEST_F(ScenarioCommand, GeneratedBatchRowsRerunAlone) {
  const auto run = RunSil("trials --generate 2 --seed 9 --jobs 2 --root " + kSource + " --out " +
                          Path("gen") + " --json " + Path("batch.json"));
  ASSERT_LT(run.code, 4) << run.err;
  ASSERT_NE(run.code, 1) << run.err;
  EXPECT_EQ(Lines(run.out), 3) << run.out;
  EXPECT_NE(run.out.find("line_9 "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("line_10 "), std::string::npos) << run.out;
  const nlohmann::json batch = nlohmann::json::parse(ReadAll(Path("batch.json")));
  EXPECT_EQ(batch["generated"]["first_seed"], 9);
  EXPECT_EQ(batch["generated"]["count"], 2);
  ASSERT_EQ(batch["trials"].size(), 2U);
  const nlohmann::json row = batch["trials"][1];
  EXPECT_EQ(row["label"], "line_10");
  EXPECT_EQ(row["generator_seed"], 10);
  EXPECT_EQ(row["task"], "line");
  EXPECT_TRUE(fs::exists(dir_ / "gen" / "line_10" / "scenario.yaml"));

  ASSERT_EQ(RunSil("scenario generate --seed 10 --task line --out " + Path("alone")).code, 0);
  const auto alone = RunSil("trials --scenario " + Path("alone/scenario.yaml") + " --root " +
                            kSource + " --json " + Path("alone.json"));
  ASSERT_NE(alone.code, 1) << alone.err;
  nlohmann::json rerun = nlohmann::json::parse(ReadAll(Path("alone.json")))["trials"][0];
  nlohmann::json original = row;
  for (const char* key : {"scenario", "label", "generator_seed", "task"}) original.erase(key);
  EXPECT_EQ(rerun, original);
  // Without --out the generated files are removed when the batch ends.
  int before = 0, after = 0;
  for (const auto& e : fs::directory_iterator(fs::temp_directory_path())) {
    before += e.path().filename().string().rfind("sil-generated-", 0) == 0 ? 1 : 0;
  }
  ASSERT_NE(RunSil("trials --generate 1 --seed 4 --root " + kSource).code, 1);
  for (const auto& e : fs::directory_iterator(fs::temp_directory_path())) {
    after += e.path().filename().string().rfind("sil-generated-", 0) == 0 ? 1 : 0;
  }
  EXPECT_EQ(after, before);
}

// The fixed subset of the generated benchmark (bench/generated.md): line seeds 1-5, coffee seeds
// 6-10. Every trial runs to a judged end, and no fewer succeed than when last measured: line 4
// of 5 (2 before the sonar's cone model, 3 before the judge measured the robot's own bodies:
// seed 1 touched someone's cup above the base); coffee 4 of 5 (seed 9 met a newcomer who
// appeared on the robot in the door, until arrivals waited for a clear spot).
TEST_F(ScenarioCommand, GeneratedSubsetMeetsItsFloor) {
  for (const auto& [task, seed, floor] : {std::tuple<std::string, int, int>{"line", 1, 4},
                                          std::tuple<std::string, int, int>{"coffee", 6, 4}}) {
    const auto run =
        RunSil("trials --generate 5 --seed " + std::to_string(seed) + " --task " + task +
               " --jobs 2 --root " + kSource + " --json " + Path(task + ".json"));
    ASSERT_TRUE(run.code == 0 || run.code == 3) << task << ": " << run.err;
    const nlohmann::json j = nlohmann::json::parse(ReadAll(Path(task + ".json")));
    ASSERT_EQ(j["trials"].size(), 5U);
    int succeeded = 0;
    for (const auto& t : j["trials"]) {
      EXPECT_EQ(t["reason"].get<std::string>().rfind("error", 0), std::string::npos)
          << t["label"] << ": " << t["reason"];
      succeeded += t["success"].get<bool>() ? 1 : 0;
    }
    EXPECT_GE(succeeded, floor) << task << ":\n" << run.out;
  }
}

}  // namespace
