#include "rdogm/static_map/params.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>
#include <type_traits>

namespace rdogm::static_map {

namespace {

[[noreturn]] void fail(const std::string& key, const std::string& problem) {
  throw ConfigError("static_map config: key '" + key + "': " + problem);
}

// Reads the keys of one YAML map and refuses the ones nobody asked for.
class MapReader {
 public:
  MapReader(const YAML::Node& node, std::string prefix) : node_(node), prefix_(std::move(prefix)) {
    if (node_ && !node_.IsNull() && !node_.IsMap()) {
      fail(prefix_.empty() ? "<root>" : prefix_, "expected a map");
    }
  }
  std::string key(const std::string& k) const { return prefix_.empty() ? k : prefix_ + "." + k; }

  template <typename T>
  void get(const std::string& k, T& out) {
    seen_.insert(k);
    if (!node_ || node_.IsNull()) return;
    const YAML::Node v = node_[k];
    if (!v) return;
    if (!v.IsScalar()) fail(key(k), "expected a scalar value");
    try {
      out = v.as<T>();
    } catch (const YAML::Exception&) {
      fail(key(k), "cannot parse '" + v.Scalar() + "' as " + typeName<T>());
    }
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(out)) fail(key(k), "must be finite");
    }
  }
  YAML::Node sub(const std::string& k) {
    seen_.insert(k);
    if (!node_ || node_.IsNull()) return YAML::Node();
    return node_[k];
  }
  void finish() const {
    if (!node_ || node_.IsNull()) return;
    for (const auto& kv : node_) {
      const std::string k = kv.first.as<std::string>();
      if (!seen_.count(k)) fail(key(k), "unknown key");
    }
  }

 private:
  template <typename T>
  static const char* typeName() {
    if constexpr (std::is_integral_v<T>) return "an integer";
    return "a number";
  }
  YAML::Node node_;
  std::string prefix_;
  std::set<std::string> seen_;
};

void requireOpenUnit(const std::string& key, double v) {
  if (!(v > 0.0 && v < 1.0)) fail(key, "must be in (0, 1)");
}

}  // namespace

StaticMapParams StaticMapParams::fromYamlFile(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError("static_map config: cannot read '" + path + "'");
  } catch (const YAML::Exception& e) {
    throw ConfigError("static_map config: '" + path + "': " + e.what());
  }
  try {
    return fromYaml(root);
  } catch (const ConfigError& e) {
    // Name the file too (issue 10: one line naming file and problem).
    const std::string m = e.what(), prefix = "static_map config: ";
    throw ConfigError(prefix + "'" + path + "': " +
                      (m.rfind(prefix, 0) == 0 ? m.substr(prefix.size()) : m));
  }
}

StaticMapParams StaticMapParams::fromYaml(const YAML::Node& root) {
  StaticMapParams p;
  if (!root || root.IsNull()) return p;
  MapReader r(root, "");
  {
    MapReader m(r.sub("map"), "map");
    m.get("resolution_m", p.map.resolution_m);
    m.get("z_min_m", p.map.z_min_m);
    m.get("z_max_m", p.map.z_max_m);
    m.finish();
  }
  {
    MapReader m(r.sub("classify"), "classify");
    m.get("static_min_prob", p.classify.static_min_prob);
    m.get("free_min_prob", p.classify.free_min_prob);
    m.finish();
  }
  {
    MapReader m(r.sub("sensor_model"), "sensor_model");
    m.get("prob_hit", p.sensor.prob_hit);
    m.get("prob_miss", p.sensor.prob_miss);
    m.get("clamping_min", p.sensor.clamping_min);
    m.get("clamping_max", p.sensor.clamping_max);
    m.get("occupancy_thres", p.sensor.occupancy_thres);
    m.finish();
  }
  {
    MapReader m(r.sub("update"), "update");
    m.get("min_cell_interval_s", p.update.min_cell_interval_s);
    m.get("min_static_observations", p.update.min_static_observations);
    m.finish();
  }
  {
    MapReader m(r.sub("node"), "node");
    m.get("publish_period_s", p.node.publish_period_s);
    m.get("log_period_s", p.node.log_period_s);
    m.get("queue_depth", p.node.queue_depth);
    m.finish();
  }
  r.finish();
  p.validate();
  return p;
}

void StaticMapParams::validate() const {
  if (!(map.resolution_m > 0.0)) fail("map.resolution_m", "must be > 0");
  if (!(map.z_max_m > map.z_min_m)) fail("map.z_max_m", "must be > map.z_min_m");
  if (!(classify.static_min_prob > 0.5 && classify.static_min_prob <= 1.0)) {
    fail("classify.static_min_prob", "must be in (0.5, 1]");
  }
  if (!(classify.free_min_prob > 0.5 && classify.free_min_prob <= 1.0)) {
    fail("classify.free_min_prob", "must be in (0.5, 1]");
  }
  requireOpenUnit("sensor_model.prob_hit", sensor.prob_hit);
  if (!(sensor.prob_hit > 0.5)) fail("sensor_model.prob_hit", "must be > 0.5 (a hit is evidence)");
  requireOpenUnit("sensor_model.prob_miss", sensor.prob_miss);
  if (!(sensor.prob_miss < 0.5)) fail("sensor_model.prob_miss", "must be < 0.5 (a miss clears)");
  requireOpenUnit("sensor_model.clamping_min", sensor.clamping_min);
  requireOpenUnit("sensor_model.clamping_max", sensor.clamping_max);
  requireOpenUnit("sensor_model.occupancy_thres", sensor.occupancy_thres);
  if (!(sensor.clamping_min < sensor.occupancy_thres)) {
    fail("sensor_model.clamping_min", "must be < sensor_model.occupancy_thres");
  }
  if (!(sensor.occupancy_thres < sensor.clamping_max)) {
    fail("sensor_model.clamping_max", "must be > sensor_model.occupancy_thres");
  }
  if (!(update.min_cell_interval_s >= 0.0)) fail("update.min_cell_interval_s", "must be >= 0");
  if (update.min_static_observations < 1) fail("update.min_static_observations", "must be >= 1");
  if (!(node.publish_period_s > 0.0)) fail("node.publish_period_s", "must be > 0");
  if (!(node.log_period_s > 0.0)) fail("node.log_period_s", "must be > 0");
  if (node.queue_depth < 1) fail("node.queue_depth", "must be >= 1");
}

}  // namespace rdogm::static_map
