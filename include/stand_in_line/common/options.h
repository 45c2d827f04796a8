#pragma once

// The one loader of options for every component ("one loader of options per
// component"). An options struct reads itself from an OptionReader; the reader remembers which
// keys were read, so a misspelled or unknown key is an error naming the key, never a silent
// default. Validation helpers throw OptionError with the full key path.

#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace stand_in_line {

// A bad option: the message names the key (e.g. "perception.yaml: clustering.tolerance_m: ...").
class OptionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class OptionReader {
 public:
  // `node` must be a mapping or null (null = all defaults). `where` prefixes messages
  // (a file name and/or key path such as "perception.yaml: hough").
  OptionReader(YAML::Node node, std::string where);

  // Parses a YAML file; a missing or malformed file throws OptionError naming it.
  static OptionReader FromFile(const std::string& path);
  // Parses YAML text (for tests and embedded defaults).
  static OptionReader FromString(const std::string& text, const std::string& where);
  // Options that came from a parameter tree named `ns` (a ROS node's private parameters, built
  // by the ROS layer): keys are named as parameters are, "<ns>/planner/inflation_margin_m".
  static OptionReader FromParameters(YAML::Node node, const std::string& ns);

  // Reads `key` into `*value` when present; leaves the default otherwise. Wrong types throw.
  template <typename T>
  void Get(const std::string& key, T* value);

  // A nested mapping; an absent key gives a reader with all defaults.
  OptionReader Child(const std::string& key);

  bool Has(const std::string& key) const;

  // Throws OptionError listing every key that was present but never read.
  void Finish();

  // Full path of `key` for messages, e.g. "perception.yaml: clustering.min_points" (or
  // "/stereo_vision/clustering/min_points" for options from parameters).
  std::string KeyPath(const std::string& key) const;

 private:
  YAML::Node node_;
  std::string where_;
  bool parameter_names_ = false;  // KeyPath joins with '/' (FromParameters)
  std::vector<std::string> used_;
};

// Validation helpers: throw OptionError("<section>.<key>: <what>, got <value>").
void RequireOption(bool ok, const std::string& section, const std::string& key,
                   const std::string& what, double value);
void RequirePositive(double value, const std::string& section, const std::string& key);
void RequireNonNegative(double value, const std::string& section, const std::string& key);
void RequireInRange(double value, double lo, double hi, const std::string& section,
                    const std::string& key);

}  // namespace stand_in_line

#include "stand_in_line/common/options_impl.h"
