// metrics.json exactly as docs/interfaces.md (dogm_eval): keys, order and value ranges.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "rdogm/eval/metrics.hpp"

namespace rdogm::eval {

/// The metrics.json document. Keys in schema order; exactly the schema's keys (no counts, no
/// per-threshold AP). Every number is finite: NaN/inf become 0; fractions are clamped to [0, 1];
/// negative times/counts become 0.
nlohmann::ordered_json metricsToJson(const Metrics& m);

/// Reads a metrics.json document back (for report regeneration). Throws std::runtime_error naming
/// the missing or mistyped key. Counts and per-threshold detail are not in the file and stay 0.
Metrics metricsFromJson(const nlohmann::json& j);

/// Writes metricsToJson(m) (2-space indent, trailing newline) to `path` via a temporary file
/// renamed into place, so no half-written metrics.json is ever visible. Throws std::runtime_error
/// on I/O failure.
void writeMetricsJson(const Metrics& m, const std::string& path);

/// Reads and parses a metrics.json file. Throws std::runtime_error naming the file.
Metrics readMetricsJson(const std::string& path);

/// Writes `text` to `path` atomically (temporary file in the same directory, then rename).
void writeFileAtomically(const std::string& path, const std::string& text);

}  // namespace rdogm::eval
