// The one config reader (rdogm/common/config.hpp) and the one home of every value:
// 1. the code defaults of every parameter struct equal the shipped YAML file key by key, and the
//    shipped file names every key its reader knows (so a test or bench that starts from the
//    defaults runs the filter dogm_node runs);
// 2. the reader refuses unknown keys, wrong types, non-finite numbers, out-of-range integers and
//    missing required keys with one line naming the file and the full key.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "rdogm/common/config.hpp"
#include "rdogm/dataset/nuscenes.hpp"
#include "rdogm/dogm/object_params.hpp"
#include "rdogm/dogm/params.hpp"
#include "rdogm/static_map/params.hpp"

namespace fs = std::filesystem;
using rdogm::ConfigError;
using rdogm::config::KeyLog;

namespace {

const std::string kConfigDir = RDOGM_CONFIG_DIR;

/// Full paths of the scalar leaves of a YAML document ("grid.size_m").
void leaves(const YAML::Node& n, const std::string& prefix, std::set<std::string>& out) {
  if (n.IsMap()) {
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
      leaves(kv.second, prefix.empty() ? k : prefix + "." + k, out);
    }
  } else if (n.IsScalar()) {
    out.insert(prefix);
  }
}

/// Every key the reader asked for has the same value in the code defaults and the shipped file,
/// and the shipped file has every such key.
void expectShippedEqualsDefaults(const std::string& file, const KeyLog& shipped,
                                 const KeyLog& defaults) {
  std::set<std::string> in_file;
  leaves(YAML::LoadFile(file), "", in_file);
  ASSERT_FALSE(defaults.empty());
  for (const auto& [key, value] : defaults) {
    EXPECT_TRUE(in_file.count(key)) << file << ": key '" << key << "' (code default " << value
                                    << ") is not in the shipped file";
    const auto it = shipped.find(key);
    ASSERT_NE(it, shipped.end()) << key;
    // Numbers agree to 1e-12 (relative): a default in radians read back in degrees is not exact.
    char* end_a = nullptr;
    char* end_b = nullptr;
    const double a = std::strtod(it->second.c_str(), &end_a);
    const double b = std::strtod(value.c_str(), &end_b);
    const bool numbers = !it->second.empty() && !value.empty() && *end_a == '\0' && *end_b == '\0';
    if (numbers) {
      EXPECT_LE(std::abs(a - b), 1e-12 * std::max(1.0, std::abs(b)))
          << file << ": key '" << key << "': shipped " << it->second << ", code default " << value;
    } else {
      EXPECT_EQ(it->second, value)
          << file << ": key '" << key << "': shipped " << it->second << ", code default " << value;
    }
  }
  EXPECT_EQ(shipped.size(), defaults.size());
}

TEST(Config, DogmDefaultsAreTheShippedDogmYaml) {
  const std::string file = kConfigDir + "/dogm.yaml";
  KeyLog shipped, defaults;
  rdogm::dogm::DogmParams::fromYamlFile(file, &shipped);
  const rdogm::config::Source src{"dogm config", "", &defaults};
  rdogm::dogm::DogmParams::fromYaml(YAML::Node(), src);
  expectShippedEqualsDefaults(file, shipped, defaults);
}

TEST(Config, ObjectDefaultsAreTheShippedObjectsYaml) {
  const std::string file = kConfigDir + "/objects.yaml";
  KeyLog shipped, defaults;
  rdogm::dogm::ObjectParams::fromYamlFile(file, &shipped);
  const rdogm::config::Source src{"objects config", "", &defaults};
  rdogm::dogm::ObjectParams::fromYaml(YAML::Node(), src);
  expectShippedEqualsDefaults(file, shipped, defaults);
}

TEST(Config, StaticMapDefaultsAreTheShippedStaticMapYaml) {
  const std::string file = kConfigDir + "/static_map.yaml";
  KeyLog shipped, defaults;
  rdogm::static_map::StaticMapParams::fromYamlFile(file, &shipped);
  const rdogm::config::Source src{"static_map config", "", &defaults};
  rdogm::static_map::StaticMapParams::fromYaml(YAML::Node(), src);
  expectShippedEqualsDefaults(file, shipped, defaults);
}

TEST(Config, NuScenesReaderDefaultsAreTheShippedNuScenesReaderYaml) {
  const std::string file = kConfigDir + "/nuscenes_reader.yaml";
  KeyLog shipped, defaults;
  const rdogm::dataset::NuScenesOptions from_file =
      rdogm::dataset::NuScenesOptions::fromYaml(file, &shipped);
  const rdogm::config::Source src{"nuScenes reader config", "", &defaults};
  const rdogm::dataset::NuScenesOptions code =
      rdogm::dataset::NuScenesOptions::fromYaml(YAML::Node(), src);
  expectShippedEqualsDefaults(file, shipped, defaults);
  // The lists (not in the key log): channels, and the filter's kept states.
  EXPECT_EQ(from_file.channels, code.channels);
  EXPECT_EQ(from_file.filter.invalid_states, code.filter.invalid_states);
  EXPECT_EQ(from_file.filter.ambig_states, code.filter.ambig_states);
}

/// The message of the ConfigError that reading `text` (as a file) throws.
std::string refusal(const std::string& text) {
  const fs::path file =
      fs::temp_directory_path() / ("rdogm_config_test_" + std::to_string(::getpid()) + ".yaml");
  {
    std::ofstream out(file);
    out << text;
  }
  std::string what;
  try {
    const YAML::Node root = rdogm::config::loadFile("test config", file.string());
    const rdogm::config::Source src{"test config", file.string(), nullptr};
    rdogm::config::Section r(root, src);
    double d = 1.0;
    unsigned u = 1;
    int i = 1;
    bool b = false;
    r.get("ratio", d);
    r.get("count", u);
    r.get("flag", b);
    rdogm::config::Section s = r.sub("inner");
    s.require("level", i);
    s.finish();
    for (rdogm::config::Section& e : r.list("items")) {
      e.require("x_m", d);
      e.finish();
    }
    r.finish();
  } catch (const ConfigError& e) {
    what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_NE(what.find("'" + file.string() + "'"), std::string::npos) << what;
  }
  fs::remove(file);
  return what;
}

TEST(Config, RefusalsNameTheFileTheFullKeyAndTheProblem) {
  EXPECT_EQ(refusal("inner: {level: 2}\n"), "");
  EXPECT_NE(refusal("inner: {level: 2}\nratoi: 3\n").find("key 'ratoi': unknown key"),
            std::string::npos);
  EXPECT_NE(refusal("inner: {level: 2, extra: 1}\n").find("key 'inner.extra': unknown key"),
            std::string::npos);
  EXPECT_NE(refusal("inner: {}\n").find("key 'inner.level': missing key"), std::string::npos);
  EXPECT_NE(refusal("inner: {level: two}\n").find("key 'inner.level': cannot parse 'two'"),
            std::string::npos);
  EXPECT_NE(refusal("inner: {level: 2}\nratio: .nan\n").find("key 'ratio': must be finite"),
            std::string::npos);
  EXPECT_NE(refusal("inner: {level: 2}\ncount: -1\n").find("key 'count': value -1 out of range"),
            std::string::npos);
  EXPECT_NE(refusal("inner: {level: 2}\nflag: maybe\n").find("key 'flag'"), std::string::npos);
  EXPECT_NE(refusal("inner: 5\n").find("key 'inner': expected a map"), std::string::npos);
  EXPECT_NE(refusal("inner: {level: 2}\nitems: [{x_m: 1}, {y_m: 2}]\n")
                .find("key 'items[1].x_m': missing key"),
            std::string::npos);
  EXPECT_NE(refusal("inner: {level: 2}\nratio: [1, 2]\n").find("key 'ratio': expected a scalar"),
            std::string::npos);
  EXPECT_NE(refusal("inner: [unclosed\n").find("not valid YAML"), std::string::npos);
}

TEST(Config, AnUnreadableFileIsNamed) {
  try {
    rdogm::config::loadFile("dogm config", "/nonexistent/dogm.yaml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "dogm config: cannot read file '/nonexistent/dogm.yaml'");
  }
}

// A value the shipped defaults do not pass is refused with the file named (validation runs after
// the keys are read, and the error still names the file).
TEST(Config, AValidationRefusalNamesTheFile) {
  const fs::path file =
      fs::temp_directory_path() / ("rdogm_dogm_" + std::to_string(::getpid()) + ".yaml");
  {
    std::ofstream out(file);
    out << "correction: {s_l: 1.5}\n";
  }
  try {
    rdogm::dogm::DogmParams::fromYamlFile(file.string());
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("dogm config: '" + file.string() + "': key 'correction.s_l': ", 0), 0u)
        << what;
  }
  fs::remove(file);
}

}  // namespace
