#include "h5_util.hpp"

#include <cstddef>
#include <memory>

#include "rdogm/radarscenes/format_error.hpp"

namespace rdogm::radarscenes::h5 {

void Handle::reset() {
  if (id_ < 0) return;
  switch (H5Iget_type(id_)) {
    case H5I_FILE:
      H5Fclose(id_);
      break;
    case H5I_DATASET:
      H5Dclose(id_);
      break;
    case H5I_DATASPACE:
      H5Sclose(id_);
      break;
    case H5I_DATATYPE:
      H5Tclose(id_);
      break;
    case H5I_GROUP:
      H5Gclose(id_);
      break;
    case H5I_GENPROP_LST:
      H5Pclose(id_);
      break;
    default:
      break;
  }
  id_ = H5I_INVALID_HID;
}

void silenceErrors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

static Handle memString(std::size_t size) {
  Handle t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t.get(), size);
  H5Tset_strpad(t.get(), H5T_STR_NULLTERM);
  return t;
}

Handle radarMemType() {
  Handle t(H5Tcreate(H5T_COMPOUND, sizeof(RadarMemRow)));
  const hid_t id = t.get();
  H5Tinsert(id, "timestamp", offsetof(RadarMemRow, timestamp), H5T_NATIVE_INT64);
  H5Tinsert(id, "sensor_id", offsetof(RadarMemRow, sensor_id), H5T_NATIVE_INT32);
  H5Tinsert(id, "range_sc", offsetof(RadarMemRow, range_sc), H5T_NATIVE_DOUBLE);
  H5Tinsert(id, "azimuth_sc", offsetof(RadarMemRow, azimuth_sc), H5T_NATIVE_DOUBLE);
  H5Tinsert(id, "rcs", offsetof(RadarMemRow, rcs), H5T_NATIVE_DOUBLE);
  H5Tinsert(id, "vr", offsetof(RadarMemRow, vr), H5T_NATIVE_DOUBLE);
  H5Tinsert(id, "vr_compensated", offsetof(RadarMemRow, vr_compensated), H5T_NATIVE_DOUBLE);
  H5Tinsert(id, "x_cc", offsetof(RadarMemRow, x_cc), H5T_NATIVE_DOUBLE);
  H5Tinsert(id, "y_cc", offsetof(RadarMemRow, y_cc), H5T_NATIVE_DOUBLE);
  H5Tinsert(id, "x_seq", offsetof(RadarMemRow, x_seq), H5T_NATIVE_DOUBLE);
  H5Tinsert(id, "y_seq", offsetof(RadarMemRow, y_seq), H5T_NATIVE_DOUBLE);
  Handle s = memString(kMemStringLength);
  H5Tinsert(id, "uuid", offsetof(RadarMemRow, uuid), s.get());
  H5Tinsert(id, "track_id", offsetof(RadarMemRow, track_id), s.get());
  H5Tinsert(id, "label_id", offsetof(RadarMemRow, label_id), H5T_NATIVE_INT32);
  return t;
}

Handle odometryMemType() {
  Handle t(H5Tcreate(H5T_COMPOUND, sizeof(OdometryMemRow)));
  const hid_t id = t.get();
  H5Tinsert(id, "timestamp", offsetof(OdometryMemRow, timestamp), H5T_NATIVE_INT64);
  H5Tinsert(id, "x_seq", offsetof(OdometryMemRow, x_seq), H5T_NATIVE_DOUBLE);
  H5Tinsert(id, "y_seq", offsetof(OdometryMemRow, y_seq), H5T_NATIVE_DOUBLE);
  H5Tinsert(id, "yaw_seq", offsetof(OdometryMemRow, yaw_seq), H5T_NATIVE_DOUBLE);
  H5Tinsert(id, "vx", offsetof(OdometryMemRow, vx), H5T_NATIVE_DOUBLE);
  H5Tinsert(id, "yaw_rate", offsetof(OdometryMemRow, yaw_rate), H5T_NATIVE_DOUBLE);
  return t;
}

Handle radarFileType(int string_length) {
  const std::size_t f32 = 4;
  const std::size_t strlen = static_cast<std::size_t>(string_length);
  const std::size_t size = 8 + 1 + 9 * f32 + 2 * strlen + 1;
  Handle t(H5Tcreate(H5T_COMPOUND, size));
  const hid_t id = t.get();
  std::size_t off = 0;
  H5Tinsert(id, "timestamp", off, H5T_STD_I64LE);
  off += 8;
  H5Tinsert(id, "sensor_id", off, H5T_STD_U8LE);
  off += 1;
  for (const char* name : {"range_sc", "azimuth_sc", "rcs", "vr", "vr_compensated", "x_cc", "y_cc",
                           "x_seq", "y_seq"}) {
    H5Tinsert(id, name, off, H5T_IEEE_F32LE);
    off += f32;
  }
  Handle s(H5Tcopy(H5T_C_S1));
  H5Tset_size(s.get(), strlen);
  H5Tset_strpad(s.get(), H5T_STR_NULLPAD);
  H5Tinsert(id, "uuid", off, s.get());
  off += strlen;
  H5Tinsert(id, "track_id", off, s.get());
  off += strlen;
  H5Tinsert(id, "label_id", off, H5T_STD_U8LE);
  return t;
}

Handle odometryFileType() {
  Handle t(H5Tcreate(H5T_COMPOUND, 8 + 5 * 8));
  const hid_t id = t.get();
  std::size_t off = 0;
  H5Tinsert(id, "timestamp", off, H5T_STD_I64LE);
  off += 8;
  for (const char* name : {"x_seq", "y_seq", "yaw_seq", "vx", "yaw_rate"}) {
    H5Tinsert(id, name, off, H5T_IEEE_F64LE);
    off += 8;
  }
  return t;
}

void checkMembers(hid_t file_type, hid_t mem_type, const std::string& file,
                  const std::string& dataset) {
  if (H5Tget_class(file_type) != H5T_COMPOUND) {
    throw FormatError(file, dataset + " is not a compound dataset");
  }
  // Every member inside the row: HDF5 1.10 does not check a member offset read from the file and
  // its conversion then reads outside its buffer (tests/fuzz, fuzz_radarscenes_hdf5 crash-16003d12:
  // a member at offset 2097151999 of a 48-byte row crashed inside H5Dread).
  const std::size_t row_size = H5Tget_size(file_type);
  const int nf = H5Tget_nmembers(file_type);
  if (row_size == 0 || nf < 0) throw FormatError(file, dataset + " has a corrupt row type");
  // The reader sizes its conversion buffers from the row (kConversionRows rows): a corrupt size
  // asked for 1.9 GB (fuzz_radarscenes_hdf5, out-of-memory). A RadarScenes row is ~140 bytes.
  constexpr std::size_t kMaxRowBytes = 64 * 1024;
  if (row_size > kMaxRowBytes) {
    throw FormatError(file, dataset + " rows of " + std::to_string(row_size) +
                                " bytes (more than " + std::to_string(kMaxRowBytes) +
                                ": corrupt file)");
  }
  for (int i = 0; i < nf; ++i) {
    Handle mt(H5Tget_member_type(file_type, static_cast<unsigned>(i)));
    const std::size_t off = H5Tget_member_offset(file_type, static_cast<unsigned>(i));
    const std::size_t size = mt.valid() ? H5Tget_size(mt.get()) : 0;
    if (size == 0 || off > row_size || size > row_size - off) {
      throw FormatError(file, dataset + " member " + std::to_string(i) + " lies outside its " +
                                  std::to_string(row_size) + "-byte row (corrupt file)");
    }
  }
  const int n = H5Tget_nmembers(mem_type);
  for (int i = 0; i < n; ++i) {
    std::unique_ptr<char, decltype(&H5free_memory)> name(
        H5Tget_member_name(mem_type, static_cast<unsigned>(i)), &H5free_memory);
    const H5T_class_t want = H5Tget_member_class(mem_type, static_cast<unsigned>(i));
    const int idx = H5Tget_member_index(file_type, name.get());
    if (idx < 0) {
      throw FormatError(file, dataset + " has no member '" + name.get() + "'");
    }
    const H5T_class_t have = H5Tget_member_class(file_type, static_cast<unsigned>(idx));
    if (want == H5T_STRING) {
      if (have != H5T_STRING) {
        throw FormatError(file,
                          dataset + " member '" + name.get() + "' is not a fixed-length string");
      }
      Handle mt(H5Tget_member_type(file_type, static_cast<unsigned>(idx)));
      if (H5Tis_variable_str(mt.get()) > 0) {
        throw FormatError(file, dataset + " member '" + name.get() +
                                    "' is a variable-length string (fixed-length expected)");
      }
    } else if (have != H5T_INTEGER && have != H5T_FLOAT) {
      throw FormatError(file, dataset + " member '" + name.get() + "' is not numeric");
    }
  }
}

}  // namespace rdogm::radarscenes::h5
