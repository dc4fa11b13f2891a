#include "rdogm/static_map/params.hpp"

#include <yaml-cpp/yaml.h>

#include "rdogm/common/config.hpp"

#include <cmath>

namespace rdogm::static_map {

namespace {

constexpr const char* kConfig = "static_map config";

[[noreturn]] void fail(const std::string& key, const std::string& problem) {
  throw ConfigError(kConfig, "", key, problem);
}

void requireOpenUnit(const std::string& key, double v) {
  if (!(v > 0.0 && v < 1.0)) fail(key, "must be in (0, 1)");
}

}  // namespace

StaticMapParams StaticMapParams::fromYamlFile(const std::string& path, config::KeyLog* log) {
  return config::readFile(kConfig, path, log, [](const YAML::Node& root, const config::Source& s) {
    return fromYaml(root, s);
  });
}

StaticMapParams StaticMapParams::fromYaml(const YAML::Node& root) {
  const config::Source source{kConfig, "", nullptr};
  return fromYaml(root, source);
}

StaticMapParams StaticMapParams::fromYaml(const YAML::Node& root, const config::Source& source) {
  StaticMapParams p;
  config::Section r(root, source);
  {
    config::Section m = r.sub("map");
    m.get("resolution_m", p.map.resolution_m);
    m.get("z_min_m", p.map.z_min_m);
    m.get("z_max_m", p.map.z_max_m);
    m.finish();
  }
  {
    config::Section m = r.sub("classify");
    m.get("static_min_prob", p.classify.static_min_prob);
    m.get("free_min_prob", p.classify.free_min_prob);
    m.finish();
  }
  {
    config::Section m = r.sub("sensor_model");
    m.get("prob_hit", p.sensor.prob_hit);
    m.get("prob_miss", p.sensor.prob_miss);
    m.get("clamping_min", p.sensor.clamping_min);
    m.get("clamping_max", p.sensor.clamping_max);
    m.get("occupancy_thres", p.sensor.occupancy_thres);
    m.finish();
  }
  {
    config::Section m = r.sub("update");
    m.get("min_cell_interval_s", p.update.min_cell_interval_s);
    m.get("min_static_observations", p.update.min_static_observations);
    m.finish();
  }
  {
    config::Section m = r.sub("node");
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
