// The one error type of a refused configuration, and what a config reader is told about its
// source (rdogm/common/config.hpp reads the files). Light: no YAML include.
#pragma once

#include <map>
#include <stdexcept>
#include <string>

namespace rdogm {

/// A refused configuration. what() is one line: "<config>: '<file>': key '<key>': <problem>"
/// (the file part when the config came from a file, the key part when one key is at fault).
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& config, const std::string& file, const std::string& key,
              const std::string& problem);
  /// A message that is already one line (kept for callers that compose their own).
  explicit ConfigError(const std::string& message);
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_, key_, problem_;
};

namespace config {

/// Every key a reader asked for ("grid.size_m") with the value in effect afterwards, as text.
using KeyLog = std::map<std::string, std::string>;

/// What a section belongs to: the config's name in messages ("dogm config"), its file (may be
/// empty) and an optional key log.
struct Source {
  std::string config;
  std::string file;
  KeyLog* log = nullptr;
};

}  // namespace config
}  // namespace rdogm
