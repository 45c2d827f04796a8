#include "trials_batch.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "args.h"

namespace stand_in_line::tools {
namespace {

using Json = nlohmann::ordered_json;

constexpr const char* kMergeUsage =
    R"(usage: sil trials merge SHARD.json... [--json ALL.json]

Merges the JSON files of the shards of one batch (sil trials ... --shard I/N --json SHARD.json,
for I = 1..N) into the batch's table and JSON, the same as one unsharded run of the batch prints
(its rows in batch order, as with --jobs 1) and writes. Refuses, with one line naming the files,
shards of different batches or splits, a shard given twice, missing shards and files that are not
shards.

options:
  --json FILE  write the merged results as JSON
  --help       this text

Exit status: 0 when every trial succeeded, 3 when some failed, 1 on an error (also when a trial
of the batch ended in an error).
)";

// A number of a trial's JSON: a NaN was written as null.
double Number(const Json& j) {
  return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>();
}

std::string ShardName(const Shard& s) {
  return std::to_string(s.index) + "/" + std::to_string(s.count);
}

struct ShardFile {
  std::string file;
  Json json;
  Shard shard;
  std::vector<int> units;
};

// Reads a shard's JSON and its "shard" object; throws std::runtime_error naming the file.
ShardFile ReadShard(const std::string& file) {
  ShardFile s;
  s.file = file;
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file + ": cannot read");
  try {
    s.json = Json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(file + ": malformed JSON: " + e.what());
  }
  if (!s.json.is_object() || !s.json.contains("shard")) {
    throw std::runtime_error(file + ": not the JSON of a shard (sil trials --shard I/N --json)");
  }
  try {
    const Json& shard = s.json.at("shard");
    s.shard.index = shard.at("index").get<int>();
    s.shard.count = shard.at("count").get<int>();
    s.units = shard.at("units").get<std::vector<int>>();
    if (!shard.at("batch").is_object() || !shard.at("batch").at("units").is_number_integer()) {
      throw std::runtime_error("its shard.batch is not a batch");
    }
    if (!s.json.at("trials").is_array()) throw std::runtime_error("its trials are not an array");
    for (const Json& t : s.json.at("trials")) {
      if (!t.is_object()) throw std::runtime_error("a trial is not an object");
      // What the table and the summary read.
      (void)t.at("seed").get<std::uint64_t>();
      (void)t.at("success").get<bool>();
      (void)t.at("reason").get<std::string>();
      (void)t.at("collisions").get<int>();
      (void)t.at("line_cuts").get<int>();
      for (const char* key : {"time_s", "min_clearance_m", "spacing_error_m"}) {
        if (!t.at(key).is_null()) (void)t.at(key).get<double>();
      }
    }
  } catch (const std::exception& e) {
    throw std::runtime_error(file + ": not the JSON of a shard: " + e.what());
  }
  return s;
}

// The first key whose value differs between two JSON objects ("" when they are equal).
std::string FirstDifference(const Json& a, const Json& b) {
  for (const auto& [key, value] : a.items()) {
    if (!b.contains(key) || b.at(key) != value) return key;
  }
  for (const auto& [key, value] : b.items()) {
    if (!a.contains(key)) return key;
  }
  return "";
}

// "their <what>"key" differs", with both values when they are short.
std::string Differs(const std::string& what, const Json& a, const Json& b) {
  const std::string key = FirstDifference(a, b);
  std::string text = "their " + what + "\"" + key + "\" differs";
  if (a.contains(key) && b.contains(key) && a.at(key).is_primitive() && b.at(key).is_primitive()) {
    text += ": " + a.at(key).dump() + " and " + b.at(key).dump();
  }
  return text;
}

// The top-level keys of a shard's JSON that describe the batch itself (not the shard, its trials
// or its summary), e.g. "scenario".
Json Header(const Json& j) {
  Json h = Json::object();
  for (const auto& [key, value] : j.items()) {
    if (key != "shard" && key != "trials" && key != "summary") h[key] = value;
  }
  return h;
}

}  // namespace

Shard ParseShard(const std::string& text) {
  const auto slash = text.find('/');
  const auto whole = [](const std::string& s) {
    return !s.empty() && s.size() <= 9 &&
           std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  if (slash == std::string::npos || !whole(text.substr(0, slash)) ||
      !whole(text.substr(slash + 1))) {
    throw std::invalid_argument("--shard '" + text + "': expected I/N (shard I of N, e.g. 2/8)");
  }
  Shard s;
  s.index = std::stoi(text.substr(0, slash));
  s.count = std::stoi(text.substr(slash + 1));
  if (s.count < 1) throw std::invalid_argument("--shard " + text + ": N must be >= 1");
  if (s.index < 1 || s.index > s.count) {
    throw std::invalid_argument("--shard " + text + ": I must be in 1.." + std::to_string(s.count));
  }
  return s;
}

std::vector<int> ShareOf(const Shard& shard, int units) {
  if (shard.count > units) {
    throw std::invalid_argument("--shard " + ShardName(shard) + ": the batch has " +
                                std::to_string(units) + " trial" + (units == 1 ? "" : "s") +
                                ", fewer than " + std::to_string(shard.count) + " shards");
  }
  std::vector<int> share;
  for (int u = shard.index - 1; u < units; u += shard.count) share.push_back(u);
  return share;
}

std::string FileDigest(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read");
  // FNV-1a, 64 bits: offset basis and prime of the published definition.
  std::uint64_t h = 14695981039346656037ULL;
  for (auto it = std::istreambuf_iterator<char>(in); it != std::istreambuf_iterator<char>(); ++it) {
    h ^= static_cast<unsigned char>(*it);
    h *= 1099511628211ULL;
  }
  std::ostringstream s;
  s << std::hex << std::setw(16) << std::setfill('0') << h;
  return s.str();
}

std::string RowLabel(const Json& trial) {
  if (trial.contains("label")) return trial.at("label").get<std::string>();
  if (!trial.contains("scenario")) return "";
  return std::filesystem::path(trial.at("scenario").get<std::string>()).stem().string();
}

void PrintTrialRow(const Json& trial, int label_width, std::ostream& out) {
  const std::string label = RowLabel(trial);
  if (!label.empty()) out << std::left << std::setw(label_width) << label << std::right << "  ";
  out << "seed " << std::setw(4) << trial.at("seed").get<std::uint64_t>() << "  "
      << (trial.at("success").get<bool>() ? "ok  " : "FAIL") << "  " << std::fixed
      << std::setprecision(1) << std::setw(6) << Number(trial.at("time_s")) << " s  coll "
      << trial.at("collisions").get<int>() << "  cuts " << trial.at("line_cuts").get<int>()
      << "  clear " << std::setprecision(2) << Number(trial.at("min_clearance_m")) << " m  spacing "
      << Number(trial.at("spacing_error_m")) << " m  " << trial.at("reason").get<std::string>()
      << "\n";
}

Json Summarize(const Json& trials, const std::string& title, std::ostream& out) {
  int ok = 0, collisions = 0, cuts = 0;
  const int n = static_cast<int>(trials.size());
  for (const Json& t : trials) {
    ok += t.at("success").get<bool>() ? 1 : 0;
    collisions += t.at("collisions").get<int>();
    cuts += t.at("line_cuts").get<int>();
  }
  const double rate = static_cast<double>(ok) / n;
  Json summary = {
      {"trials", n}, {"success_rate", rate}, {"collisions", collisions}, {"line_cuts", cuts}};
  out << title << ": " << ok << "/" << n << " succeeded (" << std::setprecision(0) << 100.0 * rate
      << "%), collisions " << collisions << ", line cuts " << cuts << "\n";
  return summary;
}

int RunTrialsMerge(const Args& args, std::ostream& out, std::ostream& err) {
  try {
    const ArgParser parser(args, {"--json"}, {"--help", "-h"}, {}, /*positionals=*/true);
    if (parser.Flag("--help") || parser.Flag("-h")) {
      out << kMergeUsage;
      return 0;
    }
    const std::vector<std::string>& files = parser.Positionals();
    if (files.empty()) {
      throw std::invalid_argument(
          "no shard files given (usage: sil trials merge A.json B.json ...)");
    }
    std::vector<ShardFile> shards;
    shards.reserve(files.size());
    for (const std::string& f : files) shards.push_back(ReadShard(f));

    // One batch, one split, each shard once and complete.
    const ShardFile& first = shards.front();
    const Json& batch = first.json.at("shard").at("batch");
    const Json header = Header(first.json);
    const int count = first.shard.count;
    const int units = batch.at("units").get<int>();
    std::map<int, const ShardFile*> by_index;
    for (const ShardFile& s : shards) {
      const Json& b = s.json.at("shard").at("batch");
      if (b != batch) {
        throw std::runtime_error(first.file + " and " + s.file +
                                 " are shards of different batches (" +
                                 Differs("batch's ", batch, b) + ")");
      }
      if (const Json h = Header(s.json); h != header) {
        throw std::runtime_error(first.file + " and " + s.file +
                                 " are shards of different batches (" + Differs("", header, h) +
                                 ")");
      }
      if (s.shard.count != count) {
        throw std::runtime_error(s.file + " is shard " + ShardName(s.shard) + " but " + first.file +
                                 " is shard " + ShardName(first.shard) +
                                 ": the batch was split in different numbers of shards");
      }
      if (s.shard.index < 1 || s.shard.index > count) {
        throw std::runtime_error(s.file + ": shard index " + std::to_string(s.shard.index) +
                                 " out of 1.." + std::to_string(count));
      }
      if (const auto [it, fresh] = by_index.emplace(s.shard.index, &s); !fresh) {
        throw std::runtime_error(s.file + ": shard " + ShardName(s.shard) +
                                 " is given twice (also " + it->second->file + ")");
      }
      if (count > units || s.units != ShareOf(s.shard, units)) {
        throw std::runtime_error(s.file + ": the units of shard " + ShardName(s.shard) +
                                 " are not its share of the batch");
      }
      if (s.json.at("trials").size() != s.units.size()) {
        throw std::runtime_error(s.file + ": shard " + ShardName(s.shard) + " has " +
                                 std::to_string(s.json.at("trials").size()) + " trials for its " +
                                 std::to_string(s.units.size()) + " units");
      }
    }
    std::string missing;
    int n_missing = 0;
    for (int i = 1; i <= count; ++i) {
      if (by_index.count(i) > 0) continue;
      missing += (missing.empty() ? "" : ", ") + ShardName({i, count});
      ++n_missing;
    }
    if (n_missing > 0) {
      throw std::runtime_error("missing shard" + std::string(n_missing > 1 ? "s " : " ") + missing +
                               " of the batch (given: " + std::to_string(shards.size()) + " of " +
                               std::to_string(count) + ")");
    }

    // The batch's trials in unit order, then the unsharded run's table and JSON.
    Json trials = Json::array();
    std::vector<Json> placed(units);
    for (const ShardFile& s : shards) {
      for (size_t k = 0; k < s.units.size(); ++k) placed[s.units[k]] = s.json.at("trials")[k];
    }
    int width = 0;
    for (Json& t : placed) {
      width = std::max(width, static_cast<int>(RowLabel(t).size()));
      trials.push_back(std::move(t));
    }
    for (const Json& t : trials) PrintTrialRow(t, width, out);
    Json merged = Json::object();
    for (const auto& [key, value] : first.json.items()) {
      if (key == "shard") continue;
      if (key == "trials" || key == "summary") break;
      merged[key] = value;
    }
    merged["trials"] = trials;
    merged["summary"] = Summarize(trials, "summary", out);
    if (const auto path = parser.Get("--json")) {
      std::ofstream f(*path);
      f << merged.dump(2) << "\n";
      if (!f) throw std::runtime_error(*path + ": cannot write");
    }
    // As the unsharded run: a trial that ended in an error fails the batch with its message.
    int ok = 0;
    for (const Json& t : trials) {
      const std::string reason = t.at("reason").get<std::string>();
      if (reason.rfind("error: ", 0) == 0) {
        err << "sil trials: " << reason.substr(7) << "\n";
        return 1;
      }
      ok += t.at("success").get<bool>() ? 1 : 0;
    }
    return ok == units ? 0 : 3;
  } catch (const std::exception& e) {
    err << "sil trials merge: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace stand_in_line::tools
