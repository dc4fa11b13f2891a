// objects_gt.csv: exact ground truth, the project's one extension of the RadarScenes layout.
// Columns: timestamp_us,track_id,label_id,x_seq,y_seq,vx_seq,vy_seq,length,width,yaw_seq
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "rdogm/common/types.hpp"

namespace rdogm::radarscenes {

/// One ground-truth object at one radar scan timestamp (sequence frame, SI units).
struct GtObject {
  std::int64_t timestamp_us = 0;
  std::string track_id;
  int label_id = 0;      ///< RadarScenes label_id
  double x_seq_m = 0.0;  ///< box centre
  double y_seq_m = 0.0;
  double vx_seq_mps = 0.0;
  double vy_seq_mps = 0.0;
  double length_m = 0.0;
  double width_m = 0.0;
  double yaw_seq_rad = 0.0;
};

/// The header line (without newline).
const char* objectsGtHeader();

/// Streams rows into objects_gt.csv (fixed 6-decimal formatting, so output is reproducible).
class ObjectsGtWriter {
 public:
  /// Opens (truncates) the file and writes the header. Throws FormatError.
  explicit ObjectsGtWriter(const std::string& path);
  ~ObjectsGtWriter();
  ObjectsGtWriter(const ObjectsGtWriter&) = delete;
  ObjectsGtWriter& operator=(const ObjectsGtWriter&) = delete;
  void write(const GtObject& object);
  /// Flushes and closes; throws FormatError on a write error.
  void close();

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
};

/// Writes a whole file.
void writeObjectsGt(const std::string& path, const std::vector<GtObject>& objects);

/// Reads objects_gt.csv; columns are found by header name (extra columns ignored). Throws
/// FormatError naming file, line and column.
std::vector<GtObject> readObjectsGt(const std::string& path);

/// Ground truth as an ObjectState (evaluation class from label_id). False for labels without an
/// evaluation class (9, 10, 11).
bool toObjectState(const GtObject& gt, ObjectState& out);

}  // namespace rdogm::radarscenes
