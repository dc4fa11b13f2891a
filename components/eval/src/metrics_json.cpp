#include "rdogm/eval/metrics_json.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace rdogm::eval {

namespace {

double finiteOr0(double v) { return std::isfinite(v) ? v : 0.0; }
double fraction(double v) { return std::clamp(finiteOr0(v), 0.0, 1.0); }
double nonNegative(double v) { return std::max(finiteOr0(v), 0.0); }

const nlohmann::json& at(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) {
    throw std::runtime_error("metrics.json: missing key '" + where + key + "'");
  }
  return j.at(key);
}

double number(const nlohmann::json& j, const char* key, const std::string& where) {
  const auto& v = at(j, key, where);
  if (!v.is_number()) throw std::runtime_error("metrics.json: '" + where + key + "' not a number");
  return v.get<double>();
}

std::uint64_t count(const nlohmann::json& j, const char* key, const std::string& where) {
  const auto& v = at(j, key, where);
  if (!v.is_number_integer() || v.get<std::int64_t>() < 0) {
    throw std::runtime_error("metrics.json: '" + where + key + "' not a non-negative integer");
  }
  return v.get<std::uint64_t>();
}

}  // namespace

nlohmann::ordered_json metricsToJson(const Metrics& m) {
  using oj = nlohmann::ordered_json;
  oj j;
  j["mode"] = m.mode;
  j["sequences"] = m.sequences;
  j["frames"] = std::max<std::int64_t>(m.frames, 0);
  j["table1"] = oj{{"dx_m", nonNegative(m.table1.dx_m)},
                   {"dv_mps", nonNegative(m.table1.dv_mps)},
                   {"recall", fraction(m.table1.recall)},
                   {"precision", fraction(m.table1.precision)},
                   {"mean_particles", nonNegative(m.table1.mean_particles)}};
  oj ap = oj::object(), recall = oj::object(), precision = oj::object();
  for (int ci = 0; ci < kNumObjectClasses; ++ci) {
    const char* name = objectClassName(static_cast<ObjectClass>(ci));
    ap[name] = fraction(m.table2.ap[ci]);
    recall[name] = fraction(m.table2.recall[ci]);
    precision[name] = fraction(m.table2.precision[ci]);
  }
  recall["all"] = fraction(m.table2.recall_all);
  precision["all"] = fraction(m.table2.precision_all);
  j["table2"] =
      oj{{"ap", ap}, {"map", fraction(m.table2.map)}, {"recall", recall}, {"precision", precision}};
  j["timing_ms"] = oj{{"cycle_median", nonNegative(m.timing_ms.cycle_median_ms)},
                      {"cycle_p99", nonNegative(m.timing_ms.cycle_p99_ms)}};
  j["input"] = oj{{"scans", m.input.scans},
                  {"detections", m.input.detections},
                  {"skipped", oj{{"nonfinite", m.input.skipped_nonfinite},
                                 {"unknown_sensor", m.input.skipped_unknown_sensor},
                                 {"empty_scan", m.input.skipped_empty_scan},
                                 {"time_backwards", m.input.skipped_time_backwards},
                                 {"decimated", m.input.skipped_decimated}}}};
  return j;
}

Metrics metricsFromJson(const nlohmann::json& j) {
  Metrics m;
  const auto& mode = at(j, "mode", "");
  if (!mode.is_string()) throw std::runtime_error("metrics.json: 'mode' not a string");
  m.mode = mode.get<std::string>();
  const auto& seqs = at(j, "sequences", "");
  if (!seqs.is_array()) throw std::runtime_error("metrics.json: 'sequences' not an array");
  for (const auto& s : seqs) {
    if (!s.is_string()) throw std::runtime_error("metrics.json: 'sequences' entry not a string");
    m.sequences.push_back(s.get<std::string>());
  }
  m.frames = static_cast<std::int64_t>(count(j, "frames", ""));
  const auto& t1 = at(j, "table1", "");
  m.table1.dx_m = number(t1, "dx_m", "table1.");
  m.table1.dv_mps = number(t1, "dv_mps", "table1.");
  m.table1.recall = number(t1, "recall", "table1.");
  m.table1.precision = number(t1, "precision", "table1.");
  m.table1.mean_particles = number(t1, "mean_particles", "table1.");
  const auto& t2 = at(j, "table2", "");
  const auto& ap = at(t2, "ap", "table2.");
  const auto& rec = at(t2, "recall", "table2.");
  const auto& prec = at(t2, "precision", "table2.");
  for (int ci = 0; ci < kNumObjectClasses; ++ci) {
    const char* name = objectClassName(static_cast<ObjectClass>(ci));
    m.table2.ap[ci] = number(ap, name, "table2.ap.");
    m.table2.recall[ci] = number(rec, name, "table2.recall.");
    m.table2.precision[ci] = number(prec, name, "table2.precision.");
  }
  m.table2.recall_all = number(rec, "all", "table2.recall.");
  m.table2.precision_all = number(prec, "all", "table2.precision.");
  m.table2.map = number(t2, "map", "table2.");
  const auto& tm = at(j, "timing_ms", "");
  m.timing_ms.cycle_median_ms = number(tm, "cycle_median", "timing_ms.");
  m.timing_ms.cycle_p99_ms = number(tm, "cycle_p99", "timing_ms.");
  if (j.contains("input")) {  // older files may lack it
    const auto& in = j.at("input");
    m.input.scans = count(in, "scans", "input.");
    m.input.detections = count(in, "detections", "input.");
    const auto& sk = at(in, "skipped", "input.");
    m.input.skipped_nonfinite = count(sk, "nonfinite", "input.skipped.");
    m.input.skipped_unknown_sensor = count(sk, "unknown_sensor", "input.skipped.");
    m.input.skipped_empty_scan = count(sk, "empty_scan", "input.skipped.");
    m.input.skipped_time_backwards = count(sk, "time_backwards", "input.skipped.");
    m.input.skipped_decimated = count(sk, "decimated", "input.skipped.");
  }
  return m;
}

void writeFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot open for writing");
    out << text;
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());
      throw std::runtime_error(path + ": write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename temporary file into place");
  }
}

void writeMetricsJson(const Metrics& m, const std::string& path) {
  writeFileAtomically(path, metricsToJson(m).dump(2) + "\n");
}

Metrics readMetricsJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  nlohmann::json j;
  try {
    in >> j;
    return metricsFromJson(j);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace rdogm::eval
