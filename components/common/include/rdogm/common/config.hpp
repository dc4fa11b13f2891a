// The one reader of the project's YAML config files (config/*.yaml): a section reader that binds
// keys to fields, refuses unknown keys and wrong types, and one error type that names the file,
// the key and the problem in one line. Every parameter struct reads through it (DOGM, objects,
// static map, simulator). A key log records every key a reader asked for with the value then in
// effect, so a test can compare the code defaults with a shipped file key by key.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "rdogm/common/config_error.hpp"

namespace rdogm {

namespace config {

/// The folder of the shipped config files for a tool: $RDOGM_CONFIG_DIR if set, else the
/// `config/` folder of the source tree the executable was built in (<tree>/build/bin/<tool>), else
/// `compiled_dir` (the build's RDOGM_CONFIG_DIR).
std::string shippedConfigDir(const std::string& compiled_dir);

/// Parses a YAML file; throws ConfigError ("cannot read file", "not valid YAML: ...").
YAML::Node loadFile(const std::string& config, const std::string& path);

/// Reads the config file at `path` with `parse(root, source)`: the file is loaded, parsed and a
/// refusal that does not name the file yet (a parameter struct's validate() knows only the key)
/// gets it, so every refusal is one line with file, key and problem.
template <class Parse>
auto readFile(const std::string& config, const std::string& path, KeyLog* log, Parse parse) {
  const YAML::Node root = loadFile(config, path);
  const Source source{config, path, log};
  try {
    return parse(root, source);
  } catch (const ConfigError& e) {
    if (!e.file().empty() || e.key().empty()) throw;
    throw ConfigError(config, path, e.key(), e.problem());
  }
}

/// One YAML map of a config file. get() binds an optional key to a field (the field keeps its
/// value when the key is absent), require() a mandatory one; finish() refuses keys nobody asked
/// for. Key names in messages are full paths ("particles.max_per_cell",
/// "sensor_sets.paper[2].x_m").
class Section {
 public:
  /// The document's root; `source` must outlive the section and its sub-sections.
  Section(const YAML::Node& node, const Source& source) : Section(node, source, "") {}

  template <typename T>
  bool get(const std::string& k, T& out) {
    seen_.push_back(k);
    const YAML::Node v = child(k);
    if (v) parseInto(k, v, out);
    record(k, out);
    return static_cast<bool>(v);
  }
  template <typename T>
  void require(const std::string& k, T& out) {
    if (!child(k)) fail(k, "missing key");
    get(k, out);
  }
  /// A nested map (absent: an empty section, so its get() keep the defaults).
  Section sub(const std::string& k);
  /// A nested list of maps (absent: empty).
  std::vector<Section> list(const std::string& k);
  /// The keys of this map, in file order (maps of named entries, e.g. sensor sets).
  std::vector<std::string> keys() const;
  bool has(const std::string& k) const { return static_cast<bool>(child(k)); }
  /// A raw node for values that are not scalars (e.g. [lo, hi] lists); marks the key as read.
  YAML::Node node(const std::string& k);

  /// Refuses the value of key `k` of this section.
  [[noreturn]] void fail(const std::string& k, const std::string& problem) const;
  /// Refuses this section as a whole.
  [[noreturn]] void failHere(const std::string& problem) const;
  /// Every key of this map must have been asked for.
  void finish() const;
  std::string path(const std::string& k) const { return prefix_.empty() ? k : prefix_ + "." + k; }
  const Source& source() const { return *source_; }

 private:
  Section(const YAML::Node& node, const Source& source, std::string prefix);
  YAML::Node child(const std::string& k) const;

  template <typename T>
  static const char* typeName() {
    if constexpr (std::is_same_v<T, bool>) return "a boolean";
    if constexpr (std::is_same_v<T, std::string>) return "a string";
    if constexpr (std::is_integral_v<T>) return "an integer";
    return "a number";
  }
  template <typename T>
  void parseInto(const std::string& k, const YAML::Node& v, T& out) const {
    if (!v.IsScalar()) fail(k, "expected a scalar value");
    if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
      // Through long long so that a negative value for an unsigned field is refused, not wrapped.
      long long x = 0;
      try {
        x = v.as<long long>();
      } catch (const YAML::Exception&) {
        fail(k, "cannot parse '" + v.Scalar() + "' as " + typeName<T>());
      }
      if (x < static_cast<long long>(std::numeric_limits<T>::min()) ||
          (x > 0 && static_cast<unsigned long long>(x) >
                        static_cast<unsigned long long>(std::numeric_limits<T>::max()))) {
        fail(k, "value " + v.Scalar() + " out of range");
      }
      out = static_cast<T>(x);
    } else {
      try {
        out = v.as<T>();
      } catch (const YAML::Exception&) {
        fail(k, "cannot parse '" + v.Scalar() + "' as " + typeName<T>());
      }
      if constexpr (std::is_floating_point_v<T>) {
        if (!std::isfinite(out)) fail(k, "must be finite");
      }
    }
  }
  template <typename T>
  void record(const std::string& k, const T& value) const {
    if (source_->log == nullptr) return;
    std::ostringstream s;
    if constexpr (std::is_same_v<T, bool>) {
      s << (value ? "true" : "false");
    } else if constexpr (std::is_floating_point_v<T>) {
      s.precision(17);
      s << value;
    } else if constexpr (std::is_integral_v<T>) {
      s << static_cast<long long>(value);
    } else {
      s << value;
    }
    (*source_->log)[path(k)] = s.str();
  }

  YAML::Node node_;
  const Source* source_;
  std::string prefix_;
  std::vector<std::string> seen_;
};

}  // namespace config
}  // namespace rdogm
