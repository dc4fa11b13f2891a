#include "rdogm/common/config.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

namespace rdogm {

namespace {
std::string oneLine(const std::string& config, const std::string& file, const std::string& key,
                    const std::string& problem) {
  std::string m = config + ": ";
  if (!file.empty()) m += "'" + file + "': ";
  if (!key.empty()) m += "key '" + key + "': ";
  m += problem;
  for (char& c : m) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return m;
}
}  // namespace

ConfigError::ConfigError(const std::string& config, const std::string& file, const std::string& key,
                         const std::string& problem)
    : std::runtime_error(oneLine(config, file, key, problem)),
      file_(file),
      key_(key),
      problem_(problem) {}

ConfigError::ConfigError(const std::string& message)
    : std::runtime_error(message), problem_(message) {}

namespace config {

std::string shippedConfigDir(const std::string& compiled_dir) {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("RDOGM_CONFIG_DIR"); env != nullptr && *env != '\0') return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path candidate = exe.parent_path().parent_path().parent_path() / "config";
    if (fs::is_regular_file(candidate / "dogm.yaml", ec)) return candidate.string();
  }
  return compiled_dir;
}

YAML::Node loadFile(const std::string& config, const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(config, "", "", "cannot read file '" + path + "'");
  } catch (const YAML::Exception& e) {
    throw ConfigError(config, path, "", "not valid YAML: " + e.msg);
  }
}

Section::Section(const YAML::Node& node, const Source& source, std::string prefix)
    : node_(node), source_(&source), prefix_(std::move(prefix)) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) failHere("expected a map");
}

YAML::Node Section::child(const std::string& k) const {
  if (!node_ || node_.IsNull()) return YAML::Node(YAML::NodeType::Undefined);
  return node_[k];
}

Section Section::sub(const std::string& k) {
  seen_.push_back(k);
  return Section(child(k), *source_, path(k));
}

std::vector<Section> Section::list(const std::string& k) {
  seen_.push_back(k);
  std::vector<Section> out;
  const YAML::Node v = child(k);
  if (!v || v.IsNull()) return out;
  if (!v.IsSequence()) fail(k, "expected a list");
  for (std::size_t i = 0; i < v.size(); ++i) {
    out.push_back(Section(v[i], *source_, path(k) + "[" + std::to_string(i) + "]"));
  }
  return out;
}

std::vector<std::string> Section::keys() const {
  std::vector<std::string> out;
  if (!node_ || node_.IsNull()) return out;
  for (const auto& kv : node_) out.push_back(kv.first.as<std::string>());
  return out;
}

YAML::Node Section::node(const std::string& k) {
  seen_.push_back(k);
  return child(k);
}

void Section::fail(const std::string& k, const std::string& problem) const {
  throw ConfigError(source_->config, source_->file, path(k), problem);
}

void Section::failHere(const std::string& problem) const {
  throw ConfigError(source_->config, source_->file, prefix_.empty() ? "<root>" : prefix_, problem);
}

void Section::finish() const {
  for (const std::string& k : keys()) {
    if (std::find(seen_.begin(), seen_.end(), k) == seen_.end()) fail(k, "unknown key");
  }
}

}  // namespace config
}  // namespace rdogm
