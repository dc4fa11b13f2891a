// Crash-safe file replacement: a reader (or a restarted process) sees the old file or the new one,
// never a half-written one.
#pragma once

#include <string>

namespace rdogm::static_map {

/// Writes `bytes` to PATH.tmp, fsyncs it, renames it over PATH and fsyncs the folder. Returns ""
/// or what failed (with errno text); on failure PATH is untouched and PATH.tmp removed.
std::string writeFileAtomic(const std::string& path, const std::string& bytes);

}  // namespace rdogm::static_map
