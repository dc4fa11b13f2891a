// objects.csv (predictions, docs/interfaces.md) and objects_gt.csv (the simulator's exact ground
// truth): strict readers that name file, line and field on error, and writers.
#pragma once

#include <cstdint>
#include <map>
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "rdogm/common/types.hpp"
#include "rdogm/eval/frame.hpp"

namespace rdogm::eval {

inline constexpr const char* kObjectsCsvHeader =
    "sequence,timestamp_us,object_id,x_seq,y_seq,vx_seq,vy_seq,length,width,yaw_seq,class,score";
inline constexpr const char* kObjectsGtCsvHeader =
    "timestamp_us,track_id,label_id,x_seq,y_seq,vx_seq,vy_seq,length,width,yaw_seq";

/// A malformed CSV input. what() reads "<file>:<line>: field '<field>': <problem>" (line 1 is the
/// header; field empty when the problem is the whole line).
class CsvError : public std::runtime_error {
 public:
  CsvError(std::string file, std::size_t line, std::string field, const std::string& problem);
  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }
  const std::string& field() const { return field_; }

 private:
  std::string file_;
  std::size_t line_;
  std::string field_;
};

/// One objects.csv row. Uses object.id, cls, score, x_m, y_m, vx_mps, vy_mps, length_m, width_m,
/// yaw_rad; age_s and num_particles are not in the file (0 after reading).
struct ObjectRow {
  std::string sequence;
  std::int64_t timestamp_us = 0;
  ObjectState object;
};

/// One objects_gt.csv row. gt.cls is derived from label_id when it maps to one of the five classes;
/// `evaluable` is false for label_id 9, 10, 11 (they never count).
struct GtRow {
  std::int64_t timestamp_us = 0;
  GtObject gt;
  bool evaluable = true;
};

/// Parses objects.csv content. Validates: exact header (a UTF-8 BOM and CR line ends are accepted),
/// 12 fields per row, integer timestamp_us and object_id (uint32), finite numbers, length and width
/// ≥ 0, a known class name, a non-empty sequence without quotes. Blank lines are skipped.
/// Throws CsvError.
std::vector<ObjectRow> parseObjectsCsv(std::istream& in, const std::string& file_name);
/// Opens and parses `path`; an unreadable file is a CsvError at line 0.
std::vector<ObjectRow> readObjectsCsv(const std::string& path);

/// Parses objects_gt.csv (label_id 0..11, track_id any non-empty token). Throws CsvError.
std::vector<GtRow> parseObjectsGtCsv(std::istream& in, const std::string& file_name);
std::vector<GtRow> readObjectsGtCsv(const std::string& path);

/// Streams objects.csv: the header on construction, then one row per object. Numbers are written in
/// the shortest form that reads back to the same double.
class ObjectsCsvWriter {
 public:
  explicit ObjectsCsvWriter(std::ostream& out);
  /// Throws std::invalid_argument for a sequence name with ',', '"' or a line break, or non-finite
  /// numbers.
  void write(const ObjectRow& row);
  void write(const std::string& sequence, std::int64_t timestamp_us,
             const std::vector<ObjectState>& objects);

 private:
  std::ostream& out_;
};

/// Writes header + rows to `path` atomically. Throws std::runtime_error / std::invalid_argument.
void writeObjectsCsv(const std::string& path, const std::vector<ObjectRow>& rows);

/// Groups rows into frames: (sequence, timestamp_us) → objects, in file order within a frame.
std::map<std::pair<std::string, std::int64_t>, std::vector<ObjectState>> groupObjectsByFrame(
    const std::vector<ObjectRow>& rows);

}  // namespace rdogm::eval
