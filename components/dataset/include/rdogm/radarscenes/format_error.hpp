// Errors raised by the RadarScenes-layout reader and writer.
#pragma once

#include <stdexcept>
#include <string>

namespace rdogm::radarscenes {

/// A refused input or an output that cannot be written. `what()` is one line naming the file and,
/// where there is one, the field: tools print it and exit with code 2.
class FormatError : public std::runtime_error {
 public:
  FormatError(const std::string& file, const std::string& message)
      : std::runtime_error(file + ": " + message), file_(file) {}
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

}  // namespace rdogm::radarscenes
