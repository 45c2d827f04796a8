#include "stand_in_line/common/options.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

namespace stand_in_line {

OptionReader::OptionReader(YAML::Node node, std::string where)
    : node_(std::move(node)), where_(std::move(where)) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) {
    throw OptionError(where_ + ": expected a mapping of options");
  }
}

OptionReader OptionReader::FromFile(const std::string& path) {
  // A directory opens as a stream on Linux and reads as empty: all defaults, silently.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw OptionError(path + ": is a directory, not an options file");
  }
  std::ifstream in(path);
  if (!in) throw OptionError(path + ": cannot open options file");
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) throw OptionError(path + ": cannot read options file");
  return FromString(text.str(), path);
}

OptionReader OptionReader::FromString(const std::string& text, const std::string& where) {
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw OptionError(where + ": not valid YAML (" + e.msg + ")");
  }
  return {node, where};
}

OptionReader OptionReader::FromParameters(YAML::Node node, const std::string& ns) {
  OptionReader reader(std::move(node), ns);
  reader.parameter_names_ = true;
  return reader;
}

OptionReader OptionReader::Child(const std::string& key) {
  OptionReader child(node_ && node_[key] ? node_[key] : YAML::Node(), KeyPath(key));
  child.parameter_names_ = parameter_names_;
  if (node_ && node_[key]) used_.push_back(key);
  return child;
}

bool OptionReader::Has(const std::string& key) const { return node_ && node_[key]; }

std::string OptionReader::KeyPath(const std::string& key) const {
  if (parameter_names_) return where_ + "/" + key;
  // "file.yaml" + key -> "file.yaml: key"; "file.yaml: a" + key -> "file.yaml: a.key".
  if (where_.find(": ") == std::string::npos) return where_ + ": " + key;
  return where_ + "." + key;
}

void OptionReader::Finish() {
  if (!node_ || !node_.IsMap()) return;
  std::string unknown;
  for (const auto& item : node_) {
    const auto key = item.first.as<std::string>();
    if (std::find(used_.begin(), used_.end(), key) == used_.end()) {
      unknown += (unknown.empty() ? "" : ", ") + KeyPath(key);
    }
  }
  if (!unknown.empty()) throw OptionError("unknown option key: " + unknown);
}

void RequireOption(bool ok, const std::string& section, const std::string& key,
                   const std::string& what, double value) {
  if (ok) return;
  std::ostringstream msg;
  msg << section << "." << key << ": " << what << ", got " << value;
  throw OptionError(msg.str());
}

void RequirePositive(double value, const std::string& section, const std::string& key) {
  RequireOption(value > 0.0, section, key, "must be > 0", value);
}

void RequireNonNegative(double value, const std::string& section, const std::string& key) {
  RequireOption(value >= 0.0, section, key, "must be >= 0", value);
}

void RequireInRange(double value, double lo, double hi, const std::string& section,
                    const std::string& key) {
  std::ostringstream what;
  what << "must be in [" << lo << ", " << hi << "]";
  RequireOption(value >= lo && value <= hi, section, key, what.str(), value);
}

}  // namespace stand_in_line
