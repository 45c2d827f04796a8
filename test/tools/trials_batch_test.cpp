// `sil trials --shard I/N` and `sil trials merge` end to end: the shards of a batch partition it,
// and merged (in any order) give the unsharded run's JSON byte for byte and its table line for
// line; bad shards, splits and files are refused with one line.

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <sys/wait.h>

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

class TrialsBatch : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sil_trials_batch_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // Two shipped scenarios with their time limits cut (cheap trials that all end at the limit,
    // each scenario with its own reason), the map path made absolute.
    Shorten("empty.yaml", "empty_1s.yaml", 1);
    Shorten("straight_1.yaml", "straight_1_2s.yaml", 2);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  void Shorten(const std::string& shipped, const std::string& name, int limit_s) const {
    std::string yaml = ReadAll(kSource + "/data/scenarios/" + shipped);
    yaml =
        std::regex_replace(yaml, std::regex("\n(map|site): data/"), "\n$1: " + kSource + "/data/");
    yaml = std::regex_replace(yaml, std::regex("\ntime_limit_s: [0-9.]+"),
                              "\ntime_limit_s: " + std::to_string(limit_s));
    ASSERT_NE(yaml.find("time_limit_s: " + std::to_string(limit_s)), std::string::npos);
    std::ofstream(dir_ / name) << yaml;
  }
  // `sil trials` on the batch `batch` (options), as shard `shard` ("" for the whole batch),
  // writing `json`.
  stand_in_line::testing::SilResult Trials(const std::string& batch, const std::string& shard,
                                           const std::string& json) const {
    return RunSil("trials " + batch + " --root " + kSource + " --json " + Path(json) +
                  (shard.empty() ? "" : " --shard " + shard));
  }
  static nlohmann::ordered_json Json(const std::string& path) {
    return nlohmann::ordered_json::parse(ReadAll(path));
  }
  fs::path dir_;
};

// Run from a folder outside the package (a scenario there, no --root): sil finds the package it
// belongs to instead of refusing with "no package root".
TEST_F(TrialsBatch, OutsideThePackageWithoutRootFindsItsOwnPackage) {
  const std::string command = "cd " + dir_.string() + " && " + SIL_BINARY +
                              " trials --scenario empty_1s.yaml --trials 1 --json " +
                              Path("own.json") + " >/dev/null 2>" + Path("own.err");
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_NE(WEXITSTATUS(status), 1) << ReadAll(Path("own.err"));
  ASSERT_TRUE(fs::exists(Path("own.json"))) << ReadAll(Path("own.err"));
  EXPECT_EQ(Json(Path("own.json"))["trials"].size(), 1u);
}

TEST_F(TrialsBatch, ShardsOfSeveralScenariosMergeIntoTheUnshardedRun) {
  const std::string batch = "--scenario " + Path("empty_1s.yaml") + " --scenario " +
                            Path("straight_1_2s.yaml") + " --trials 3 --seed 4";
  const auto whole = Trials(batch, "", "whole.json");
  ASSERT_EQ(whole.code, 3) << whole.err;  // every trial ends at its time limit
  const nlohmann::ordered_json whole_json = Json(Path("whole.json"));
  ASSERT_EQ(whole_json.at("trials").size(), 6u);
  // The batch's order: scenario by scenario, seeds ascending, each row named by its scenario.
  for (int u = 0; u < 6; ++u) {
    const auto& trial = whole_json.at("trials")[u];
    EXPECT_EQ(trial.at("scenario"), Path(u < 3 ? "empty_1s.yaml" : "straight_1_2s.yaml"));
    EXPECT_EQ(trial.at("seed").get<int>(), 4 + u % 3);
  }
  EXPECT_EQ(Lines(whole.out), 7);
  EXPECT_EQ(whole.out.rfind("empty_1s       seed    4  FAIL  ", 0), 0u) << whole.out;

  // 6 trials in 4 shards: 2, 2, 1 and 1 trials, interleaved across the scenarios.
  const std::vector<std::vector<int>> expected = {{0, 4}, {1, 5}, {2}, {3}};
  std::string files;
  for (int i = 4; i >= 1; --i) {
    const std::string name = "shard_" + std::to_string(i) + ".json";
    const auto run = Trials(batch, std::to_string(i) + "/4", name);
    EXPECT_EQ(run.code, 3) << run.err;
    const nlohmann::ordered_json shard = Json(Path(name));
    EXPECT_EQ(shard.at("shard").at("units").get<std::vector<int>>(), expected[i - 1]);
    ASSERT_EQ(shard.at("trials").size(), expected[i - 1].size());
    for (size_t k = 0; k < expected[i - 1].size(); ++k) {
      EXPECT_EQ(shard.at("trials")[k], whole_json.at("trials")[expected[i - 1][k]]);
    }
    EXPECT_NE(run.out.find("summary of shard " + std::to_string(i) + "/4: 0/"), std::string::npos)
        << run.out;
    files += " " + Path(name);
  }
  const auto merged = RunSil("trials merge" + files + " --json " + Path("merged.json"));
  EXPECT_EQ(merged.code, whole.code) << merged.err;
  EXPECT_TRUE(merged.err.empty()) << merged.err;
  EXPECT_EQ(merged.out, whole.out);
  EXPECT_EQ(ReadAll(Path("merged.json")), ReadAll(Path("whole.json")));
}

TEST_F(TrialsBatch, ShardsOfOneScenarioMergeIntoTheUnshardedRun) {
  const std::string batch = "--scenario " + Path("empty_1s.yaml") + " --trials 3 --seed 11";
  const auto whole = Trials(batch, "", "whole.json");
  ASSERT_EQ(whole.code, 3) << whole.err;
  // The unsharded run's JSON keeps its shape: no "shard", the trials as TrialResult writes them.
  const nlohmann::ordered_json whole_json = Json(Path("whole.json"));
  std::vector<std::string> keys;
  for (const auto& [key, value] : whole_json.items()) keys.push_back(key);
  EXPECT_EQ(keys, (std::vector<std::string>{"scenario", "trials", "summary"}));
  EXPECT_EQ(whole_json.at("trials")[0].begin().key(), "seed");
  EXPECT_EQ(whole.out.rfind("seed   11  FAIL  ", 0), 0u) << whole.out;

  for (const std::string split : {"1", "2", "3"}) {
    std::string files;
    for (int i = 1; i <= std::stoi(split); ++i) {
      const std::string name = "shard_" + std::to_string(i) + "_of_" + split + ".json";
      ASSERT_EQ(Trials(batch + " --jobs 2", std::to_string(i) + "/" + split, name).code, 3);
      files = " " + Path(name) + files;
    }
    const auto merged = RunSil("trials merge" + files + " --json " + Path("merged.json"));
    EXPECT_EQ(merged.code, whole.code) << split << ": " << merged.err;
    EXPECT_EQ(merged.out, whole.out) << split;
    EXPECT_EQ(ReadAll(Path("merged.json")), ReadAll(Path("whole.json"))) << split;
  }
}

TEST_F(TrialsBatch, MergeRefusesShardsThatAreNotOneWholeBatch) {
  const std::string batch = "--scenario " + Path("empty_1s.yaml") + " --trials 3 --seed 1";
  for (int i = 1; i <= 3; ++i) {
    ASSERT_EQ(Trials(batch, std::to_string(i) + "/3", "s" + std::to_string(i) + ".json").code, 3);
  }
  ASSERT_EQ(Trials(batch, "1/2", "split2.json").code, 3);
  ASSERT_EQ(Trials("--scenario " + Path("empty_1s.yaml"), "", "whole.json").code, 3);
  const std::string other = "--scenario " + Path("empty_1s.yaml") + " --trials 3 --seed 2";
  ASSERT_EQ(Trials(other, "3/3", "other_seed.json").code, 3);
  const std::string s1 = Path("s1.json"), s2 = Path("s2.json"), s3 = Path("s3.json");

  ExpectOneLineError("trials merge " + s1 + " " + s3, "missing shard 2/3");
  ExpectOneLineError("trials merge " + s2, "missing shards 1/3, 3/3");
  ExpectOneLineError("trials merge " + s1 + " " + s2 + " " + s3 + " " + s2, "given twice");
  ExpectOneLineError("trials merge " + s1 + " " + s2 + " " + Path("other_seed.json"),
                     "different batches");
  ExpectOneLineError("trials merge " + s1 + " " + s2 + " " + s3 + " " + Path("split2.json"),
                     "different numbers of shards");
  ExpectOneLineError("trials merge " + Path("whole.json"), "not the JSON of a shard");
  ExpectOneLineError("trials merge " + s1 + " " + Path("none.json"), "none.json: cannot read");
  ExpectOneLineError("trials merge", "no shard files");
  ExpectOneLineError("trials merge --bogus " + s1, "--bogus");

  // Malformed files: cut short, an index out of range, a trial missing, not its share.
  const std::string text = ReadAll(s3);
  std::ofstream(Path("cut.json")) << text.substr(0, text.size() / 2);
  ExpectOneLineError("trials merge " + s1 + " " + s2 + " " + Path("cut.json"),
                     "cut.json: malformed JSON");
  const auto edited = [&](const std::string& name, const auto& edit) {
    nlohmann::ordered_json j = Json(s3);
    edit(j);
    std::ofstream(Path(name)) << j.dump(2);
    return " " + s1 + " " + s2 + " " + Path(name);
  };
  ExpectOneLineError(
      "trials merge" + edited("index.json", [](auto& j) { j["shard"]["index"] = 4; }),
      "shard index 4 out of 1..3");
  ExpectOneLineError("trials merge" + edited("short.json", [](auto& j) { j["trials"].erase(0); }),
                     "has 0 trials for its 1 units");
  ExpectOneLineError(
      "trials merge" + edited("units.json", [](auto& j) { j["shard"]["units"][0] = 1; }),
      "not its share");
  ExpectOneLineError(
      "trials merge" + edited("seed.json", [](auto& j) { j["trials"][0]["seed"] = "x"; }),
      "seed.json: not the JSON of a shard");

  // A scenario edited between shards makes another batch.
  std::ofstream(Path("empty_1s.yaml"), std::ios::app) << "# edited\n";
  ASSERT_EQ(Trials(batch, "3/3", "edited.json").code, 3);
  ExpectOneLineError("trials merge " + s1 + " " + s2 + " " + Path("edited.json"),
                     "different batches");
}

TEST_F(TrialsBatch, BadShardsAreOneLineErrors) {
  const std::string run = "trials --scenario " + Path("empty_1s.yaml") + " --trials 3 --root " +
                          kSource + " --json " + Path("x.json") + " --shard ";
  ExpectOneLineError(run + "0/3", "I must be in 1..3");
  ExpectOneLineError(run + "4/3", "I must be in 1..3");
  ExpectOneLineError(run + "1/0", "N must be >= 1");
  ExpectOneLineError(run + "2", "expected I/N");
  ExpectOneLineError(run + "a/b", "expected I/N");
  ExpectOneLineError(run + "1/4", "the batch has 3 trials, fewer than 4 shards");
  ExpectOneLineError(
      "trials --scenario " + Path("empty_1s.yaml") + " --root " + kSource + " --shard 1/1",
      "--shard needs --json");
  EXPECT_FALSE(fs::exists(Path("x.json")));
  // Several scenarios need distinct names (their rows and traces are named by them): the file
  // names, else the folders' and the files' names.
  for (const char* folder : {"a/other", "b/other"}) {
    fs::create_directories(dir_ / folder);
    fs::copy_file(Path("empty_1s.yaml"), dir_ / folder / "empty_1s.yaml");
  }
  ExpectOneLineError("trials --scenario " + Path("a/other/empty_1s.yaml") + " --scenario " +
                         Path("b/other/empty_1s.yaml") + " --root " + kSource,
                     "the same folder and file names");
  ExpectOneLineError("trials --scenario " + Path("empty_1s.yaml") + " --seed 1 --seed 2",
                     "option --seed given twice");
}

}  // namespace
