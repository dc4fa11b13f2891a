#include "rdogm/radarscenes/sequence_reader.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <sstream>

#include "h5_util.hpp"
#include "json_util.hpp"
#include "rdogm/radarscenes/format_error.hpp"

namespace rdogm::radarscenes {

namespace fs = std::filesystem;

std::string ReadStats::summary() const {
  std::ostringstream s;
  s << "scans " << scans << ", detections " << detections << ", skipped: nonfinite " << nonfinite
    << ", unknown_sensor " << unknown_sensor << ", empty_scan " << empty_scan << ", time_backwards "
    << time_backwards << ", decimated " << decimated;
  if (odometry_skipped > 0) s << ", odometry_skipped " << odometry_skipped;
  if (vr_recomputed > 0) s << ", vr_recomputed " << vr_recomputed;
  if (seq_recomputed > 0) s << ", seq_recomputed " << seq_recomputed;
  s << ", vr_mismatch " << vr_mismatch << " (max |dvr| " << vr_max_abs_diff_mps << " m/s)";
  return s.str();
}

namespace {

struct Scene {
  std::int64_t timestamp_us = 0;
  int sensor_id = 0;
  std::uint64_t begin = 0;
  std::uint64_t end = 0;
  std::int64_t odometry_timestamp_us = 0;
  std::int64_t odometry_index = -1;
  std::string image_name;
  std::size_t scene_index = 0;
};

std::string trimString(const char* s, std::size_t max_len) {
  std::size_t n = 0;
  while (n < max_len && s[n] != '\0') ++n;
  while (n > 0 && s[n - 1] == ' ') --n;
  return std::string(s, n);
}

}  // namespace

struct SequenceReader::Impl {
  std::string name;
  std::string category;
  std::string h5_path;
  std::string scenes_path;
  std::vector<SensorMount> sensors;
  ReaderOptions options;
  std::vector<Scene> plan;  // scenes next() visits
  std::vector<std::int64_t> timestamps;
  std::size_t num_scenes = 0;
  std::vector<OdometrySample> odometry;
  h5::Handle file;
  h5::Handle radar;
  h5::Handle radar_space;
  h5::Handle mem_type;
  std::uint64_t num_rows = 0;
  std::size_t cursor = 0;
  ReadStats open_stats;
  ReadStats stats;
  std::vector<h5::RadarMemRow> buffer;
  // Our own conversion buffers: without them HDF5 allocates and frees 1 MB per H5Dread.
  h5::Handle dxpl;
  std::vector<unsigned char> tconv, bkg;

  const SensorMount* sensor(int id) const {
    for (const auto& s : sensors) {
      if (s.id == id) return &s;
    }
    return nullptr;
  }

  // A corrupt extent asked for more rows than memory can hold (fuzz_radarscenes_hdf5: a
  // std::length_error from the row buffer). Even compressed, a row takes more than 1/64 byte.
  void checkRowCount(hsize_t n, const char* dataset) const {
    std::error_code ec;
    const std::uintmax_t bytes = fs::file_size(h5_path, ec);
    const double max_rows = 64.0 * static_cast<double>(ec ? 0 : bytes) + 1e6;
    if (static_cast<double>(n) > max_rows) {
      throw FormatError(h5_path, std::string(dataset) + " claims " + std::to_string(n) +
                                     " rows in a file of " + std::to_string(ec ? 0 : bytes) +
                                     " bytes (corrupt file)");
    }
  }

  void readOdometry() {
    h5::Handle dset(H5Dopen2(file.get(), "/odometry", H5P_DEFAULT));
    if (!dset.valid()) throw FormatError(h5_path, "no dataset /odometry");
    h5::Handle ftype(H5Dget_type(dset.get()));
    h5::Handle mtype = h5::odometryMemType();
    h5::checkMembers(ftype.get(), mtype.get(), h5_path, "/odometry");
    h5::Handle space(H5Dget_space(dset.get()));
    if (H5Sget_simple_extent_ndims(space.get()) != 1) {
      throw FormatError(h5_path, "/odometry is not one-dimensional");
    }
    hsize_t n = 0;
    H5Sget_simple_extent_dims(space.get(), &n, nullptr);
    checkRowCount(n, "/odometry");
    std::vector<h5::OdometryMemRow> rows(n);
    if (n > 0 && H5Dread(dset.get(), mtype.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, rows.data()) < 0) {
      throw FormatError(h5_path, "cannot read /odometry (truncated or corrupt file)");
    }
    odometry.reserve(n);
    for (const auto& r : rows) {
      const bool finite = std::isfinite(r.x_seq) && std::isfinite(r.y_seq) &&
                          std::isfinite(r.yaw_seq) && std::isfinite(r.vx) &&
                          std::isfinite(r.yaw_rate);
      if (!finite || (!odometry.empty() && r.timestamp <= odometry.back().timestamp_us)) {
        ++open_stats.odometry_skipped;
        continue;
      }
      odometry.push_back({r.timestamp, r.x_seq, r.y_seq, r.yaw_seq, r.vx, r.yaw_rate});
    }
    if (odometry.empty()) throw FormatError(h5_path, "/odometry has no usable row");
  }

  void openRadar() {
    radar = h5::Handle(H5Dopen2(file.get(), "/radar_data", H5P_DEFAULT));
    if (!radar.valid()) throw FormatError(h5_path, "no dataset /radar_data");
    h5::Handle ftype(H5Dget_type(radar.get()));
    mem_type = h5::radarMemType();
    h5::checkMembers(ftype.get(), mem_type.get(), h5_path, "/radar_data");
    radar_space = h5::Handle(H5Dget_space(radar.get()));
    if (H5Sget_simple_extent_ndims(radar_space.get()) != 1) {
      throw FormatError(h5_path, "/radar_data is not one-dimensional");
    }
    hsize_t n = 0;
    H5Sget_simple_extent_dims(radar_space.get(), &n, nullptr);
    checkRowCount(n, "/radar_data");
    num_rows = n;
    const std::size_t row_bytes = std::max(H5Tget_size(ftype.get()), sizeof(h5::RadarMemRow));
    tconv.assign(h5::kConversionRows * row_bytes, 0);
    bkg.assign(h5::kConversionRows * row_bytes, 0);
    dxpl = h5::Handle(H5Pcreate(H5P_DATASET_XFER));
    H5Pset_buffer(dxpl.get(), tconv.size(), tconv.data(), bkg.data());
  }

  void readScenes() {
    const auto root = json_util::readFile(scenes_path);
    if (!root.is_object()) throw FormatError(scenes_path, "top level is not a JSON object");
    const auto cat = root.find("category");
    if (cat != root.end() && cat->is_string()) category = cat->get<std::string>();
    const auto& scenes = json_util::member(root, "scenes", scenes_path, "top level");
    if (!scenes.is_object()) throw FormatError(scenes_path, "field 'scenes' is not a JSON object");
    std::int64_t last_ts = std::numeric_limits<std::int64_t>::min();
    std::map<int, std::uint64_t> per_sensor_count;
    std::size_t index = 0;
    for (const auto& [key, value] : scenes.items()) {
      const std::string where = "scene " + key;
      Scene s;
      s.scene_index = index++;
      try {
        std::size_t pos = 0;
        s.timestamp_us = std::stoll(key, &pos);
        if (pos != key.size()) throw std::invalid_argument(key);
      } catch (const std::exception&) {
        throw FormatError(scenes_path, "scene key '" + key + "' is not a timestamp");
      }
      s.sensor_id = static_cast<int>(json_util::integer(value, "sensor_id", scenes_path, where));
      const auto& idx = json_util::member(value, "radar_indices", scenes_path, where);
      if (!idx.is_array() || idx.size() != 2 || !idx[0].is_number_integer() ||
          !idx[1].is_number_integer()) {
        throw FormatError(scenes_path, where + " field 'radar_indices' is not [begin, end]");
      }
      const std::int64_t b = idx[0].get<std::int64_t>();
      const std::int64_t e = idx[1].get<std::int64_t>();
      if (b < 0 || e < b || static_cast<std::uint64_t>(e) > num_rows) {
        throw FormatError(scenes_path, where + " field 'radar_indices' [" + std::to_string(b) +
                                           ", " + std::to_string(e) +
                                           ") out of range (radar_data.h5 /radar_data has " +
                                           std::to_string(num_rows) + " rows)");
      }
      s.begin = static_cast<std::uint64_t>(b);
      s.end = static_cast<std::uint64_t>(e);
      const auto ot = value.find("odometry_timestamp");
      if (ot != value.end() && ot->is_number_integer()) {
        s.odometry_timestamp_us = ot->get<std::int64_t>();
      }
      const auto oi = value.find("odometry_index");
      if (oi != value.end() && oi->is_number_integer()) s.odometry_index = oi->get<std::int64_t>();
      const auto im = value.find("image_name");
      if (im != value.end() && im->is_string()) s.image_name = im->get<std::string>();

      if (s.timestamp_us <= last_ts) {
        ++open_stats.time_backwards;
        continue;
      }
      last_ts = s.timestamp_us;
      if (sensor(s.sensor_id) == nullptr) {
        ++open_stats.unknown_sensor;
        continue;
      }
      const std::uint64_t k = per_sensor_count[s.sensor_id]++;
      if (k % static_cast<std::uint64_t>(std::max(1, options.decimate)) != 0) {
        ++open_stats.decimated;
        continue;
      }
      if (s.begin == s.end) {
        ++open_stats.empty_scan;
        continue;
      }
      plan.push_back(s);
      timestamps.push_back(s.timestamp_us);
    }
    num_scenes = index;
  }

  void readRows(const Scene& s) {
    const hsize_t start = s.begin;
    const hsize_t count = s.end - s.begin;
    buffer.resize(count);
    h5::Handle fspace(H5Scopy(radar_space.get()));
    H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, &start, nullptr, &count, nullptr);
    h5::Handle mspace(H5Screate_simple(1, &count, nullptr));
    if (H5Dread(radar.get(), mem_type.get(), mspace.get(), fspace.get(), dxpl.get(),
                buffer.data()) < 0) {
      throw FormatError(h5_path, "cannot read /radar_data rows [" + std::to_string(s.begin) + ", " +
                                     std::to_string(s.end) + ") (truncated or corrupt file)");
    }
  }
};

SequenceReader::SequenceReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SequenceReader::SequenceReader(SequenceReader&&) noexcept = default;
SequenceReader& SequenceReader::operator=(SequenceReader&&) noexcept = default;
SequenceReader::~SequenceReader() = default;

namespace {
// Reads the whole sequence in a child process first (ReaderOptions::isolate_hdf5). A child that
// ends normally, or with a FormatError, says nothing: the same deterministic reading follows here
// and reports the same error itself. A child killed by a signal, or ended by a sanitizer (exit
// code 1), met a crash of libhdf5 on this file: refused here before this process reads it.
void checkInChildProcess(const std::string& h5_path, const std::function<void()>& read_all) {
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return;  // no child possible: read in this process as without the option
  if (pid == 0) {
    int code = 0;
    try {
      read_all();
    } catch (...) {
      code = 2;
    }
    _exit(code);  // no atexit handlers, no flush of the parent's buffers
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return;
  }
  if (WIFSIGNALED(status)) {
    throw FormatError(h5_path, "the HDF5 library crashed reading it (signal " +
                                   std::to_string(WTERMSIG(status)) + "): corrupt file");
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) != 0 && WEXITSTATUS(status) != 2) {
    throw FormatError(h5_path, "reading it failed in the checking process (exit " +
                                   std::to_string(WEXITSTATUS(status)) + "): corrupt file");
  }
}
}  // namespace

SequenceReader SequenceReader::open(const Dataset& dataset, const std::string& sequence_name) {
  if (dataset.options().isolate_hdf5) {
    const fs::path h5 = fs::path(dataset.sequenceDir(sequence_name)) / "radar_data.h5";
    checkInChildProcess(h5.string(), [&] {
      SequenceReader r = openHere(dataset, sequence_name);
      ScanRecord rec;
      while (r.next(rec)) {
      }
    });
  }
  return openHere(dataset, sequence_name);
}

SequenceReader SequenceReader::openHere(const Dataset& dataset, const std::string& sequence_name) {
  h5::silenceErrors();
  auto impl = std::make_unique<Impl>();
  impl->name = sequence_name;
  impl->category = dataset.category(sequence_name);
  impl->sensors = dataset.sensors();
  impl->options = dataset.options();
  const fs::path dir = dataset.sequenceDir(sequence_name);
  if (!fs::is_directory(dir)) throw FormatError(dir.string(), "no such sequence directory");
  impl->h5_path = (dir / "radar_data.h5").string();
  impl->scenes_path = (dir / "scenes.json").string();
  if (!fs::is_regular_file(impl->h5_path)) throw FormatError(impl->h5_path, "no such file");
  if (H5Fis_hdf5(impl->h5_path.c_str()) <= 0) {
    throw FormatError(impl->h5_path, "not an HDF5 file");
  }
  impl->file = h5::Handle(H5Fopen(impl->h5_path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!impl->file.valid()) {
    throw FormatError(impl->h5_path, "cannot open HDF5 file (truncated or corrupt)");
  }
  impl->readOdometry();
  impl->openRadar();
  impl->readScenes();
  impl->stats = impl->open_stats;
  return SequenceReader(std::move(impl));
}

bool SequenceReader::next(ScanRecord& out) {
  Impl& m = *impl_;
  while (m.cursor < m.plan.size()) {
    const Scene& s = m.plan[m.cursor++];
    const SensorMount& mount = *m.sensor(s.sensor_id);
    m.readRows(s);
    out.scan.timestamp_us = s.timestamp_us;
    out.scan.sensor = mount;
    out.scan.ego = interpolateEgo(m.odometry, s.timestamp_us);
    out.scan.detections.clear();
    out.labels.clear();
    out.scan.detections.reserve(m.buffer.size());
    out.labels.reserve(m.buffer.size());
    out.scene_index = s.scene_index;
    out.odometry_timestamp_us = s.odometry_timestamp_us;
    out.odometry_index = s.odometry_index;
    out.image_name = s.image_name;
    for (const auto& r : m.buffer) {
      if (!(std::isfinite(r.range_sc) && std::isfinite(r.azimuth_sc) && std::isfinite(r.vr) &&
            std::isfinite(r.rcs) && std::isfinite(r.x_cc) && std::isfinite(r.y_cc))) {
        ++m.stats.nonfinite;
        continue;
      }
      Detection d;
      d.x_m = r.x_cc;
      d.y_m = r.y_cc;
      d.range_m = r.range_sc;
      d.azimuth_rad = r.azimuth_sc;
      d.range_rate_mps = r.vr;
      d.rcs_dbsm = r.rcs;
      const double recomputed = compensateRangeRate(mount, out.scan.ego, r.vr, r.azimuth_sc);
      if (!std::isfinite(r.vr_compensated)) {
        ++m.stats.vr_recomputed;
        d.range_rate_compensated_mps = recomputed;
      } else {
        const double diff = std::fabs(r.vr_compensated - recomputed);
        m.stats.vr_max_abs_diff_mps = std::max(m.stats.vr_max_abs_diff_mps, diff);
        if (diff > m.options.vr_compensated_tolerance_mps) ++m.stats.vr_mismatch;
        d.range_rate_compensated_mps =
            m.options.recompute_vr_compensated ? recomputed : r.vr_compensated;
      }
      DetectionLabel label;
      label.uuid = trimString(r.uuid, sizeof(r.uuid));
      label.track_id = trimString(r.track_id, sizeof(r.track_id));
      label.label_id = r.label_id;
      if (std::isfinite(r.x_seq) && std::isfinite(r.y_seq)) {
        label.x_seq_m = r.x_seq;
        label.y_seq_m = r.y_seq;
      } else {
        ++m.stats.seq_recomputed;
        rdogm::vehicleToWorld(out.scan.ego, r.x_cc, r.y_cc, label.x_seq_m, label.y_seq_m);
      }
      out.scan.detections.push_back(d);
      out.labels.push_back(std::move(label));
    }
    if (out.scan.detections.empty()) {
      ++m.stats.empty_scan;
      continue;
    }
    ++m.stats.scans;
    m.stats.detections += out.scan.detections.size();
    return true;
  }
  return false;
}

void SequenceReader::rewind() {
  impl_->cursor = 0;
  impl_->stats = impl_->open_stats;
}

const std::string& SequenceReader::name() const { return impl_->name; }
const std::string& SequenceReader::category() const { return impl_->category; }
const std::vector<std::int64_t>& SequenceReader::scanTimestamps() const {
  return impl_->timestamps;
}
std::size_t SequenceReader::numScenes() const { return impl_->num_scenes; }
std::size_t SequenceReader::position() const { return impl_->cursor; }
std::uint64_t SequenceReader::numRows() const { return impl_->num_rows; }
const std::vector<OdometrySample>& SequenceReader::odometry() const { return impl_->odometry; }
EgoState SequenceReader::egoAt(std::int64_t timestamp_us) const {
  return interpolateEgo(impl_->odometry, timestamp_us);
}
const ReadStats& SequenceReader::stats() const { return impl_->stats; }

}  // namespace rdogm::radarscenes
