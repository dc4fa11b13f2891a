#include "rdogm/radarscenes/dataset.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "coverage_yaml.hpp"
#include "json_util.hpp"
#include "rdogm/common/config.hpp"
#include "rdogm/radarscenes/format_error.hpp"

namespace rdogm::radarscenes {

namespace fs = std::filesystem;

namespace {

// Natural order: digits compare as numbers ("sequence_2" < "sequence_10").
bool naturalLess(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) &&
        std::isdigit(static_cast<unsigned char>(b[j]))) {
      std::size_t i2 = i, j2 = j;
      while (i2 < a.size() && std::isdigit(static_cast<unsigned char>(a[i2]))) ++i2;
      while (j2 < b.size() && std::isdigit(static_cast<unsigned char>(b[j2]))) ++j2;
      const std::string na = a.substr(i, i2 - i), nb = b.substr(j, j2 - j);
      const auto strip = [](const std::string& s) {
        const auto p = s.find_first_not_of('0');
        return p == std::string::npos ? std::string("0") : s.substr(p);
      };
      const std::string sa = strip(na), sb = strip(nb);
      if (sa.size() != sb.size()) return sa.size() < sb.size();
      if (sa != sb) return sa < sb;
      i = i2;
      j = j2;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return (a.size() - i) < (b.size() - j);
}

void readOptional(const nlohmann::ordered_json& obj, const char* key, double& out,
                  const std::string& file, const std::string& where) {
  const auto it = obj.find(key);
  if (it == obj.end()) return;
  if (!it->is_number()) {
    throw FormatError(file, where + " field '" + key + "' is not a number");
  }
  out = it->get<double>();
}

}  // namespace

std::vector<SensorMount> readSensorsJson(const std::string& path, const SensorMount& defaults) {
  const auto root = json_util::readFile(path);
  if (!root.is_object()) throw FormatError(path, "top level is not a JSON object");
  std::vector<SensorMount> sensors;
  for (const auto& [key, value] : root.items()) {
    const std::string where = "'" + key + "'";
    SensorMount m = defaults;
    m.id = static_cast<int>(json_util::integer(value, "id", path, where));
    m.x_m = json_util::number(value, "x", path, where);
    m.y_m = json_util::number(value, "y", path, where);
    m.yaw_rad = json_util::number(value, "yaw", path, where);
    readOptional(value, "fov_half_rad", m.fov_half_rad, path, where);
    readOptional(value, "min_range_m", m.min_range_m, path, where);
    readOptional(value, "max_range_m", m.max_range_m, path, where);
    readOptional(value, "range_std_m", m.range_std_m, path, where);
    readOptional(value, "azimuth_std_rad", m.azimuth_std_rad, path, where);
    readOptional(value, "range_rate_std_mps", m.range_rate_std_mps, path, where);
    for (const auto& other : sensors) {
      if (other.id == m.id) {
        throw FormatError(path, where + " field 'id': duplicate sensor id " + std::to_string(m.id));
      }
    }
    sensors.push_back(m);
  }
  if (sensors.empty()) throw FormatError(path, "no sensors");
  std::sort(sensors.begin(), sensors.end(),
            [](const SensorMount& a, const SensorMount& b) { return a.id < b.id; });
  return sensors;
}

ReaderOptions ReaderOptions::fromYaml(const std::string& path) {
  constexpr const char* kConfig = "reader config";
  ReaderOptions o;
  const YAML::Node root = config::loadFile(kConfig, path);
  const config::Source source{kConfig, path, nullptr};
  config::Section r(root, source);
  {
    config::Section cov = r.sub("coverage_defaults");
    dataset::readCoverage(cov, o.coverage_defaults);
  }
  r.get("decimate", o.decimate);
  r.get("recompute_vr_compensated", o.recompute_vr_compensated);
  r.get("vr_compensated_tolerance_mps", o.vr_compensated_tolerance_mps);
  r.get("isolate_hdf5", o.isolate_hdf5);
  if (o.decimate < 1) r.fail("decimate", "must be >= 1");
  r.finish();
  return o;
}

Dataset Dataset::open(const std::string& root_dir, const ReaderOptions& options) {
  Dataset d;
  d.root_ = root_dir;
  d.options_ = options;
  if (!fs::is_directory(root_dir)) throw FormatError(root_dir, "not a directory");
  d.sensors_ =
      readSensorsJson((fs::path(root_dir) / "sensors.json").string(), options.coverage_defaults);
  const std::string seq_path = (fs::path(root_dir) / "sequences.json").string();
  const auto root = json_util::readFile(seq_path);
  const auto& seqs = json_util::member(root, "sequences", seq_path, "top level");
  if (!seqs.is_object()) throw FormatError(seq_path, "field 'sequences' is not a JSON object");
  for (const auto& [name, value] : seqs.items()) {
    SequenceInfo info;
    info.name = name;
    const auto& cat = json_util::member(value, "category", seq_path, "'" + name + "'");
    if (!cat.is_string()) {
      throw FormatError(seq_path, "'" + name + "' field 'category' is not a string");
    }
    info.category = cat.get<std::string>();
    d.sequences_.push_back(info);
  }
  std::sort(
      d.sequences_.begin(), d.sequences_.end(),
      [](const SequenceInfo& a, const SequenceInfo& b) { return naturalLess(a.name, b.name); });
  return d;
}

const SensorMount* Dataset::findSensor(int id) const {
  for (const auto& s : sensors_) {
    if (s.id == id) return &s;
  }
  return nullptr;
}

std::vector<std::string> Dataset::sequenceNames(const std::string& split) const {
  if (split != "all" && split != "train" && split != "validation") {
    throw FormatError(root_, "unknown split '" + split + "' (validation, train or all)");
  }
  std::vector<std::string> names;
  for (const auto& s : sequences_) {
    if (split == "all" || s.category == split) names.push_back(s.name);
  }
  return names;
}

std::string Dataset::category(const std::string& sequence_name) const {
  for (const auto& s : sequences_) {
    if (s.name == sequence_name) return s.category;
  }
  return "";
}

std::string Dataset::sequenceDir(const std::string& sequence_name) const {
  return (fs::path(root_) / sequence_name).string();
}

}  // namespace rdogm::radarscenes
