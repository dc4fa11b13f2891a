// Internal HDF5 helpers: handles, the native memory row types and the on-disk types we write.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <utility>

namespace rdogm::radarscenes::h5 {

/// Owns one HDF5 identifier; closes it with the matching H5*close.
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
    }
    return *this;
  }
  ~Handle() { reset(); }
  void reset();
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

/// Turns off HDF5's automatic error printing (errors become FormatError with our own message).
void silenceErrors();

/// Fixed string length of the in-memory row (longer file strings are truncated by HDF5).
constexpr int kMemStringLength = 64;

/// Rows per type-conversion buffer handed to HDF5 (larger selections are converted in strips).
constexpr std::size_t kConversionRows = 4096;

/// /radar_data row in memory; HDF5 converts each file member into it by name.
struct RadarMemRow {
  std::int64_t timestamp;
  std::int32_t sensor_id;
  double range_sc;
  double azimuth_sc;
  double rcs;
  double vr;
  double vr_compensated;
  double x_cc;
  double y_cc;
  double x_seq;
  double y_seq;
  char uuid[kMemStringLength];
  char track_id[kMemStringLength];
  std::int32_t label_id;
};

/// /odometry row in memory.
struct OdometryMemRow {
  std::int64_t timestamp;
  double x_seq;
  double y_seq;
  double yaw_seq;
  double vx;
  double yaw_rate;
};

Handle radarMemType();
Handle odometryMemType();
/// The packed on-disk types we write (RadarScenes dtypes).
Handle radarFileType(int string_length);
Handle odometryFileType();

/// Member kinds the reader requires of a file's compound type.
enum class MemberKind { kNumber, kString };

/// Checks that `file_type` is a compound with every member of `mem_type` present with a compatible
/// class (numbers: integer or float; strings: fixed-length). Throws FormatError naming `file` and
/// the dataset / member.
void checkMembers(hid_t file_type, hid_t mem_type, const std::string& file,
                  const std::string& dataset);

}  // namespace rdogm::radarscenes::h5
