#include "rdogm/radarscenes/objects_gt.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "rdogm/radarscenes/format_error.hpp"

namespace rdogm::radarscenes {

const char* objectsGtHeader() {
  return "timestamp_us,track_id,label_id,x_seq,y_seq,vx_seq,vy_seq,length,width,yaw_seq";
}

ObjectsGtWriter::ObjectsGtWriter(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) throw FormatError(path, "cannot create file");
  std::fprintf(file_, "%s\n", objectsGtHeader());
}

ObjectsGtWriter::~ObjectsGtWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

void ObjectsGtWriter::write(const GtObject& o) {
  if (file_ == nullptr) throw FormatError(path_, "write after close");
  if (o.track_id.find_first_of(",\n\r\"") != std::string::npos) {
    throw FormatError(path_, "field 'track_id' contains a separator: " + o.track_id);
  }
  std::fprintf(file_, "%lld,%s,%d,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n",
               static_cast<long long>(o.timestamp_us), o.track_id.c_str(), o.label_id, o.x_seq_m,
               o.y_seq_m, o.vx_seq_mps, o.vy_seq_mps, o.length_m, o.width_m, o.yaw_seq_rad);
}

void ObjectsGtWriter::close() {
  if (file_ == nullptr) return;
  const bool bad = std::ferror(file_) != 0;
  const int rc = std::fclose(file_);
  file_ = nullptr;
  if (bad || rc != 0) throw FormatError(path_, "write failed");
}

void writeObjectsGt(const std::string& path, const std::vector<GtObject>& objects) {
  ObjectsGtWriter w(path);
  for (const auto& o : objects) w.write(o);
  w.close();
}

namespace {

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur.push_back(c);
    }
  }
  out.push_back(cur);
  return out;
}

}  // namespace

std::vector<GtObject> readObjectsGt(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw FormatError(path, "cannot open file");
  std::string line;
  if (!std::getline(in, line)) throw FormatError(path, "empty file (no header)");
  const auto header = splitCsv(line);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  const char* names[] = {"timestamp_us", "track_id", "label_id", "x_seq", "y_seq",
                         "vx_seq",       "vy_seq",   "length",   "width", "yaw_seq"};
  std::size_t idx[10];
  for (int k = 0; k < 10; ++k) {
    const auto it = col.find(names[k]);
    if (it == col.end())
      throw FormatError(path, std::string("header has no column '") + names[k] + "'");
    idx[k] = it->second;
  }
  std::vector<GtObject> out;
  std::size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    const auto f = splitCsv(line);
    const std::string where = "line " + std::to_string(line_no);
    if (f.size() < header.size()) {
      throw FormatError(path, where + ": " + std::to_string(f.size()) + " fields, expected " +
                                  std::to_string(header.size()));
    }
    const auto number = [&](int k) {
      const std::string& s = f[idx[k]];
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(s.c_str(), &end);
      if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE) {
        throw FormatError(path, where + " column '" + names[k] + "': not a number: '" + s + "'");
      }
      return v;
    };
    const auto integer = [&](int k) {
      const std::string& s = f[idx[k]];
      char* end = nullptr;
      errno = 0;
      const long long v = std::strtoll(s.c_str(), &end, 10);
      if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE) {
        throw FormatError(path, where + " column '" + names[k] + "': not an integer: '" + s + "'");
      }
      return v;
    };
    GtObject o;
    o.timestamp_us = integer(0);
    o.track_id = f[idx[1]];
    o.label_id = static_cast<int>(integer(2));
    o.x_seq_m = number(3);
    o.y_seq_m = number(4);
    o.vx_seq_mps = number(5);
    o.vy_seq_mps = number(6);
    o.length_m = number(7);
    o.width_m = number(8);
    o.yaw_seq_rad = number(9);
    out.push_back(std::move(o));
  }
  return out;
}

bool toObjectState(const GtObject& gt, ObjectState& out) {
  ObjectClass cls;
  if (!objectClassFromLabelId(gt.label_id, cls)) return false;
  out = ObjectState{};
  out.cls = cls;
  out.score = 1.0;
  out.x_m = gt.x_seq_m;
  out.y_m = gt.y_seq_m;
  out.vx_mps = gt.vx_seq_mps;
  out.vy_mps = gt.vy_seq_mps;
  out.length_m = gt.length_m;
  out.width_m = gt.width_m;
  out.yaw_rad = gt.yaw_seq_rad;
  return true;
}

}  // namespace rdogm::radarscenes
