#pragma once

// Field readers shared by the file formats built on OptionReader (sites, scenarios): numbers that
// must be finite, fixed-size lists, lists of items, paths resolved against a file's folder and
// the package root. Each throws OptionError naming the file and the key ("s.yaml: robot.start:
// expected [x, y, yaw]").

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "stand_in_line/common/geometry.h"
#include "stand_in_line/common/options.h"

namespace stand_in_line {

[[noreturn]] void FailKey(const OptionReader& reader, const std::string& key,
                          const std::string& what);

// `key` as a finite number; `fallback` when absent (an error when `required`).
double ReadNumber(OptionReader* reader, const std::string& key, double fallback, bool required);
// `key` as a list of exactly `n` finite numbers; `shape` names it in the error ("[x, y]").
std::vector<double> ReadNumbers(OptionReader* reader, const std::string& key, size_t n,
                                const std::string& shape);
// `key` as [x, y, yaw] [m, m, rad].
Pose2 ReadPose(OptionReader* reader, const std::string& key);
// `key` as text; `fallback` when absent.
std::string ReadText(OptionReader* reader, const std::string& key, const std::string& fallback);
// `key` as [min, max] within [lo, hi] into *min, *max (unchanged when absent).
void ReadRange(OptionReader* reader, const std::string& key, double lo, double hi, double* min,
               double* max);

// An item of a list as `n` finite numbers (`where` = "file: key[i]").
std::vector<double> ItemNumbers(const YAML::Node& node, const std::string& where, size_t n,
                                const std::string& shape);

// A list under `key` (absent or null = empty): read(item_node, item_where) for each item.
template <typename F>
void ForEachItem(OptionReader* reader, const std::string& key, F read) {
  if (!reader->Has(key)) return;
  YAML::Node list;
  reader->Get(key, &list);
  if (list.IsNull()) return;
  if (!list.IsSequence()) FailKey(*reader, key, "expected a list");
  for (size_t i = 0; i < list.size(); ++i) {
    read(list[i], reader->KeyPath(key) + "[" + std::to_string(i) + "]");
  }
}

// A file named by `key` (value `path`): absolute, else relative to `base_dir` (the file's
// folder; empty = the working directory), else to the package root above it. Throws naming the
// key when it exists in neither.
std::string ResolveFile(const OptionReader& reader, const std::string& key, const std::string& path,
                        const std::string& base_dir);

// The package root: the nearest folder at or above `start` holding package.xml (empty if none).
std::string FindPackageRoot(const std::string& start);
// The package root of the running program: the nearest package.xml above the executable (a
// build inside the source tree), else <prefix>/share/stand_in_line of an installed
// <prefix>/lib/stand_in_line/<program>; empty if neither (or not on Linux's /proc). The last
// fallback of the tools and nodes that need config/ and data/, so that `sil trials` run from any
// folder finds the package it belongs to.
std::string FindOwnPackageRoot();

}  // namespace stand_in_line
