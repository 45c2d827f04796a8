#pragma once

// Batches of `sil trials` split into shards that run apart (other cores, hosts, Slurm array
// tasks) and merged back into the table and the JSON of the whole batch.
//
// A batch is a list of units numbered 0..M-1, each one trial (a scenario and a seed), in the
// order an unsharded run reports them: scenario by scenario in the order given, seeds ascending.
// (A batch of generated scenarios lists one unit per generated scenario, each with its seed.)
// Shard I of N (1 <= I <= N <= M) runs the units u with u mod N == I - 1: scenarios and seeds
// interleave, so the shards of a batch whose scenarios differ in cost get similar work.
//
// A shard's JSON is the unsharded JSON of its units with one key more, before "trials":
//   "shard": {"index": I, "count": N, "units": [u, ...],
//             "batch": {..., "units": M}}
// "units" lists the batch's unit of each of its trials (in order); "batch" describes the whole
// batch (for scenario files: each path as given with a digest of the file, its first seed, the
// trials per scenario), so that merge takes only shards of one batch, each index once and none
// missing, and rebuilds the unsharded JSON byte for byte and its table line for line.

#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.h"

namespace stand_in_line::tools {

struct Shard {
  int index = 1;  // I, 1-based
  int count = 1;  // N
};

// "I/N" (1 <= I <= N); throws std::invalid_argument naming --shard.
Shard ParseShard(const std::string& text);

// The units of `shard` in a batch of `units`, ascending. Throws std::invalid_argument when the
// batch has fewer units than shards.
std::vector<int> ShareOf(const Shard& shard, int units);

// The 64-bit FNV-1a digest of a file's bytes, as 16 hex digits: tells two versions of a
// scenario file apart. Throws std::runtime_error when the file cannot be read.
std::string FileDigest(const std::string& path);

// The row label of a trial of the table: its "label" (a batch of several scenarios names each
// row), else the file name (without .yaml) of its "scenario", else empty.
std::string RowLabel(const nlohmann::ordered_json& trial);

// One row of the trials table from a trial's JSON (TrialResult::ToJson()), after its label
// padded to `label_width` when the label is not empty.
void PrintTrialRow(const nlohmann::ordered_json& trial, int label_width, std::ostream& out);

// The "summary" object of the trials (a JSON array of trials), and its line on `out`,
// "<title>: k/n succeeded (p%), collisions c, line cuts l".
nlohmann::ordered_json Summarize(const nlohmann::ordered_json& trials, const std::string& title,
                                 std::ostream& out);

// `sil trials merge A.json B.json ... [--json ALL.json]`.
int RunTrialsMerge(const Args& args, std::ostream& out, std::ostream& err);

}  // namespace stand_in_line::tools
