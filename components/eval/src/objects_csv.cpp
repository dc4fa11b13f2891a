#include "rdogm/eval/objects_csv.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <system_error>

#include "rdogm/eval/metrics_json.hpp"  // writeFileAtomically

namespace rdogm::eval {

CsvError::CsvError(std::string file, std::size_t line, std::string field,
                   const std::string& problem)
    : std::runtime_error(file + ":" + std::to_string(line) + ": " +
                         (field.empty() ? std::string() : "field '" + field + "': ") + problem),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)) {}

namespace {

constexpr const char* kObjectsFields[] = {"sequence", "timestamp_us", "object_id", "x_seq",
                                          "y_seq",    "vx_seq",       "vy_seq",    "length",
                                          "width",    "yaw_seq",      "class",     "score"};
constexpr const char* kGtFields[] = {"timestamp_us", "track_id", "label_id", "x_seq", "y_seq",
                                     "vx_seq",       "vy_seq",   "length",   "width", "yaw_seq"};

std::vector<std::string> splitComma(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t pos = line.find(',', start);
    if (pos == std::string::npos) {
      out.push_back(line.substr(start));
      break;
    }
    out.push_back(line.substr(start, pos - start));
    start = pos + 1;
  }
  return out;
}

std::string trimSpaces(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t')) --b;
  return s.substr(a, b - a);
}

// Reads lines, handling BOM and CR; calls row(fields, line_no) for non-blank data lines.
class LineReader {
 public:
  LineReader(std::istream& in, std::string file) : in_(in), file_(std::move(file)) {}

  void checkHeader(const char* expected) {
    std::string line;
    if (!next(line))
      throw CsvError(file_, 1, "", "empty file, expected header '" + std::string(expected) + "'");
    if (line.size() >= 3 && static_cast<unsigned char>(line[0]) == 0xEF &&
        static_cast<unsigned char>(line[1]) == 0xBB &&
        static_cast<unsigned char>(line[2]) == 0xBF) {
      line.erase(0, 3);
    }
    if (line != expected) {
      throw CsvError(file_, line_no_, "",
                     "bad header '" + line + "', expected '" + std::string(expected) + "'");
    }
  }

  bool next(std::string& line) {
    while (std::getline(in_, line)) {
      ++line_no_;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line_no_ > 1 && trimSpaces(line).empty()) continue;
      return true;
    }
    if (in_.bad()) throw CsvError(file_, line_no_, "", "read error");
    return false;
  }

  std::size_t line() const { return line_no_; }
  const std::string& file() const { return file_; }

 private:
  std::istream& in_;
  std::string file_;
  std::size_t line_no_ = 0;
};

struct FieldParser {
  const std::string& file;
  std::size_t line;

  [[noreturn]] void fail(const char* field, const std::string& value, const char* what) const {
    throw CsvError(file, line, field, std::string(what) + " ('" + value + "')");
  }

  std::int64_t int64(const char* field, const std::string& raw) const {
    const std::string v = trimSpaces(raw);
    std::int64_t out = 0;
    const auto res = std::from_chars(v.data(), v.data() + v.size(), out);
    if (v.empty() || res.ec != std::errc() || res.ptr != v.data() + v.size()) {
      fail(field, raw, "not an integer");
    }
    return out;
  }

  double finite(const char* field, const std::string& raw) const {
    const std::string v = trimSpaces(raw);
    double out = 0.0;
    const char* b = v.data();
    if (!v.empty() && *b == '+') ++b;  // from_chars does not take a leading '+'
    const auto res = std::from_chars(b, v.data() + v.size(), out);
    if (v.empty() || res.ec != std::errc() || res.ptr != v.data() + v.size()) {
      fail(field, raw, "not a number");
    }
    if (!std::isfinite(out)) fail(field, raw, "not a finite number");
    return out;
  }

  double nonNegative(const char* field, const std::string& raw) const {
    const double v = finite(field, raw);
    if (v < 0.0) fail(field, raw, "negative");
    return v;
  }
};

void checkFieldCount(const LineReader& r, const std::vector<std::string>& f, std::size_t n) {
  if (f.size() != n) {
    throw CsvError(r.file(), r.line(), "",
                   "expected " + std::to_string(n) + " fields, got " + std::to_string(f.size()));
  }
}

void appendNumber(std::string& s, double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  s.append(buf, res.ptr);
}

}  // namespace

std::vector<ObjectRow> parseObjectsCsv(std::istream& in, const std::string& file_name) {
  LineReader r(in, file_name);
  r.checkHeader(kObjectsCsvHeader);
  std::vector<ObjectRow> rows;
  std::string line;
  while (r.next(line)) {
    const auto f = splitComma(line);
    checkFieldCount(r, f, 12);
    const FieldParser p{r.file(), r.line()};
    ObjectRow row;
    row.sequence = trimSpaces(f[0]);
    if (row.sequence.size() >= 2 && row.sequence.front() == '"' && row.sequence.back() == '"') {
      row.sequence = row.sequence.substr(1, row.sequence.size() - 2);
    }
    if (row.sequence.empty()) p.fail(kObjectsFields[0], f[0], "empty");
    if (row.sequence.find('"') != std::string::npos) p.fail(kObjectsFields[0], f[0], "quote");
    row.timestamp_us = p.int64(kObjectsFields[1], f[1]);
    const std::int64_t id = p.int64(kObjectsFields[2], f[2]);
    if (id < 0 || id > std::numeric_limits<std::uint32_t>::max()) {
      p.fail(kObjectsFields[2], f[2], "out of range 0..4294967295");
    }
    auto& o = row.object;
    o.id = static_cast<std::uint32_t>(id);
    o.x_m = p.finite(kObjectsFields[3], f[3]);
    o.y_m = p.finite(kObjectsFields[4], f[4]);
    o.vx_mps = p.finite(kObjectsFields[5], f[5]);
    o.vy_mps = p.finite(kObjectsFields[6], f[6]);
    o.length_m = p.nonNegative(kObjectsFields[7], f[7]);
    o.width_m = p.nonNegative(kObjectsFields[8], f[8]);
    o.yaw_rad = p.finite(kObjectsFields[9], f[9]);
    if (!objectClassFromName(trimSpaces(f[10]), o.cls)) {
      p.fail(kObjectsFields[10], f[10],
             "unknown class (car, large_vehicle, two_wheeler, pedestrian, pedestrian_group)");
    }
    o.score = p.finite(kObjectsFields[11], f[11]);
    rows.push_back(std::move(row));
  }
  return rows;
}

std::vector<ObjectRow> readObjectsCsv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CsvError(path, 0, "", "cannot open");
  return parseObjectsCsv(in, path);
}

std::vector<GtRow> parseObjectsGtCsv(std::istream& in, const std::string& file_name) {
  LineReader r(in, file_name);
  r.checkHeader(kObjectsGtCsvHeader);
  std::vector<GtRow> rows;
  std::string line;
  while (r.next(line)) {
    const auto f = splitComma(line);
    checkFieldCount(r, f, 10);
    const FieldParser p{r.file(), r.line()};
    GtRow row;
    row.timestamp_us = p.int64(kGtFields[0], f[0]);
    auto& g = row.gt;
    g.track_id = trimSpaces(f[1]);
    if (g.track_id.empty()) p.fail(kGtFields[1], f[1], "empty");
    const std::int64_t label = p.int64(kGtFields[2], f[2]);
    if (label < 0 || label > 11) p.fail(kGtFields[2], f[2], "out of range 0..11");
    g.label_id = static_cast<int>(label);
    row.evaluable = objectClassFromLabelId(g.label_id, g.cls);
    g.x_m = p.finite(kGtFields[3], f[3]);
    g.y_m = p.finite(kGtFields[4], f[4]);
    g.vx_mps = p.finite(kGtFields[5], f[5]);
    g.vy_mps = p.finite(kGtFields[6], f[6]);
    g.velocity_known = true;
    g.length_m = p.nonNegative(kGtFields[7], f[7]);
    g.width_m = p.nonNegative(kGtFields[8], f[8]);
    g.yaw_rad = p.finite(kGtFields[9], f[9]);
    rows.push_back(std::move(row));
  }
  return rows;
}

std::vector<GtRow> readObjectsGtCsv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CsvError(path, 0, "", "cannot open");
  return parseObjectsGtCsv(in, path);
}

ObjectsCsvWriter::ObjectsCsvWriter(std::ostream& out) : out_(out) {
  out_ << kObjectsCsvHeader << '\n';
}

void ObjectsCsvWriter::write(const ObjectRow& row) {
  if (row.sequence.empty() || row.sequence.find_first_of(",\"\r\n") != std::string::npos) {
    throw std::invalid_argument("objects.csv: unusable sequence name '" + row.sequence + "'");
  }
  const auto& o = row.object;
  const double nums[] = {o.x_m,      o.y_m,     o.vx_mps,  o.vy_mps,
                         o.length_m, o.width_m, o.yaw_rad, o.score};
  for (double v : nums) {
    if (!std::isfinite(v)) throw std::invalid_argument("objects.csv: non-finite value");
  }
  std::string s = row.sequence;
  s += ',';
  s += std::to_string(row.timestamp_us);
  s += ',';
  s += std::to_string(o.id);
  for (int i = 0; i < 7; ++i) {
    s += ',';
    appendNumber(s, nums[i]);
  }
  s += ',';
  s += objectClassName(o.cls);
  s += ',';
  appendNumber(s, o.score);
  s += '\n';
  out_ << s;
}

void ObjectsCsvWriter::write(const std::string& sequence, std::int64_t timestamp_us,
                             const std::vector<ObjectState>& objects) {
  for (const auto& o : objects) write(ObjectRow{sequence, timestamp_us, o});
}

void writeObjectsCsv(const std::string& path, const std::vector<ObjectRow>& rows) {
  std::ostringstream ss;
  ObjectsCsvWriter w(ss);
  for (const auto& r : rows) w.write(r);
  writeFileAtomically(path, ss.str());
}

std::map<std::pair<std::string, std::int64_t>, std::vector<ObjectState>> groupObjectsByFrame(
    const std::vector<ObjectRow>& rows) {
  std::map<std::pair<std::string, std::int64_t>, std::vector<ObjectState>> out;
  for (const auto& r : rows) out[{r.sequence, r.timestamp_us}].push_back(r.object);
  return out;
}

}  // namespace rdogm::eval
