#pragma once

// Template part of options.h; include options.h, not this file.

#include <algorithm>
#include <string>

namespace stand_in_line {

template <typename T>
void OptionReader::Get(const std::string& key, T* value) {
  if (!node_ || !node_[key]) return;
  used_.push_back(key);
  try {
    *value = node_[key].as<T>();
  } catch (const YAML::Exception& e) {
    throw OptionError(KeyPath(key) + ": wrong type (" + e.msg + ")");
  }
}

}  // namespace stand_in_line
