#include "stand_in_line/common/option_fields.h"

#include <cmath>
#include <filesystem>
#include <sstream>

namespace stand_in_line {

namespace fs = std::filesystem;

void FailKey(const OptionReader& reader, const std::string& key, const std::string& what) {
  throw OptionError(reader.KeyPath(key) + ": " + what);
}

double ReadNumber(OptionReader* reader, const std::string& key, double fallback, bool required) {
  if (!reader->Has(key)) {
    if (required) FailKey(*reader, key, "required");
    return fallback;
  }
  double v = fallback;
  reader->Get(key, &v);
  if (!std::isfinite(v)) FailKey(*reader, key, "not finite");
  return v;
}

std::vector<double> ReadNumbers(OptionReader* reader, const std::string& key, size_t n,
                                const std::string& shape) {
  std::vector<double> v;
  reader->Get(key, &v);
  if (v.size() != n) FailKey(*reader, key, "expected " + shape);
  for (double x : v) {
    if (!std::isfinite(x)) FailKey(*reader, key, "not finite");
  }
  return v;
}

Pose2 ReadPose(OptionReader* reader, const std::string& key) {
  const std::vector<double> v = ReadNumbers(reader, key, 3, "[x, y, yaw]");
  return {v[0], v[1], v[2]};
}

std::string ReadText(OptionReader* reader, const std::string& key, const std::string& fallback) {
  std::string s = fallback;
  reader->Get(key, &s);
  return s;
}

void ReadRange(OptionReader* reader, const std::string& key, double lo, double hi, double* min,
               double* max) {
  if (!reader->Has(key)) return;
  const std::vector<double> v = ReadNumbers(reader, key, 2, "[min, max]");
  if (v[0] > v[1]) FailKey(*reader, key, "min must be <= max");
  if (v[0] < lo || v[1] > hi) {
    std::ostringstream s;
    s << "must be within [" << lo << ", " << hi << "]";
    FailKey(*reader, key, s.str());
  }
  *min = v[0];
  *max = v[1];
}

std::vector<double> ItemNumbers(const YAML::Node& node, const std::string& where, size_t n,
                                const std::string& shape) {
  std::vector<double> v;
  try {
    v = node.as<std::vector<double>>();
  } catch (const YAML::Exception&) {
    throw OptionError(where + ": expected " + shape);
  }
  if (v.size() != n) throw OptionError(where + ": expected " + shape);
  for (double x : v) {
    if (!std::isfinite(x)) throw OptionError(where + ": not finite");
  }
  return v;
}

std::string ResolveFile(const OptionReader& reader, const std::string& key, const std::string& path,
                        const std::string& base_dir) {
  std::error_code ec;
  const fs::path p(path);
  if (p.is_absolute()) return p.string();
  const fs::path base = base_dir.empty() ? fs::current_path() : fs::path(base_dir);
  if (fs::exists(base / p, ec)) return (base / p).string();
  const std::string root = FindPackageRoot(base.string());
  if (!root.empty() && fs::exists(fs::path(root) / p, ec)) return (fs::path(root) / p).string();
  FailKey(reader, key,
          "no such file '" + path + "' (relative to " + base.string() + " or the package root)");
}

std::string FindPackageRoot(const std::string& start) {
  std::error_code ec;
  for (fs::path dir = fs::absolute(start.empty() ? "." : start, ec); !dir.empty();
       dir = dir.parent_path()) {
    if (fs::exists(dir / "package.xml", ec)) return dir.string();
    if (dir == dir.parent_path()) break;
  }
  return "";
}

std::string FindOwnPackageRoot() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec || exe.empty()) return "";
  if (std::string root = FindPackageRoot(exe.parent_path().string()); !root.empty()) return root;
  const fs::path installed =
      exe.parent_path().parent_path().parent_path() / "share" / "stand_in_line";
  return fs::exists(installed / "package.xml", ec) ? installed.string() : "";
}

}  // namespace stand_in_line
