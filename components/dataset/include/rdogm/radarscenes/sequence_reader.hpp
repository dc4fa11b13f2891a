// Streaming reader of one RadarScenes-layout sequence: one radar scan at a time.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rdogm/common/types.hpp"
#include "rdogm/radarscenes/dataset.hpp"
#include "rdogm/radarscenes/geometry.hpp"

namespace rdogm::radarscenes {

/// Point labels and world position of one detection (parallel to RadarScanData::detections).
struct DetectionLabel {
  std::string uuid;
  std::string track_id;  ///< object instance id; empty for points without an object
  int label_id = 11;     ///< 0..11 (RadarScenes), 11 = static
  double x_seq_m = 0.0;  ///< sequence (world) frame position as stored
  double y_seq_m = 0.0;
};

/// One scan as delivered to the DOGM plus what the evaluator needs.
struct ScanRecord {
  RadarScanData scan;                      ///< timestamp, mounting, interpolated ego, detections
  std::vector<DetectionLabel> labels;      ///< one per detection
  std::size_t scene_index = 0;             ///< position in scenes.json (file order)
  std::int64_t odometry_timestamp_us = 0;  ///< as stored in scenes.json (0 if absent)
  std::int64_t odometry_index = -1;        ///< as stored in scenes.json (-1 if absent)
  std::string image_name;                  ///< as stored in scenes.json ("" if absent)
};

/// What the reader skipped and why. Units: `nonfinite` counts detection rows, the other skip
/// counters count scans.
struct ReadStats {
  std::uint64_t scans = 0;           ///< scans delivered
  std::uint64_t detections = 0;      ///< detections delivered
  std::uint64_t nonfinite = 0;       ///< rows with NaN/inf in range, azimuth, vr, rcs, x_cc or y_cc
  std::uint64_t unknown_sensor = 0;  ///< scans of a sensor id absent from sensors.json
  std::uint64_t empty_scan = 0;      ///< scans with no (valid) detection
  std::uint64_t time_backwards = 0;  ///< scans not later than an earlier scan in scenes.json
  std::uint64_t decimated = 0;       ///< scans dropped by ReaderOptions::decimate
  std::uint64_t odometry_skipped = 0;  ///< odometry rows non-finite or not increasing in time
  std::uint64_t vr_recomputed = 0;     ///< rows whose stored vr_compensated was non-finite
  std::uint64_t vr_mismatch = 0;       ///< rows with |stored − recomputed| > tolerance
  double vr_max_abs_diff_mps = 0.0;    ///< largest |stored − recomputed vr_compensated|
  std::uint64_t seq_recomputed = 0;    ///< rows whose x_seq/y_seq were non-finite (recomputed)

  /// "scans 812, detections 61234, skipped: nonfinite 0, unknown_sensor 0, empty_scan 1, ..."
  std::string summary() const;
};

class SequenceReader {
 public:
  /// Opens dataset.root()/<name>: parses scenes.json, reads /odometry, opens /radar_data and checks
  /// every scene's radar_indices. Throws FormatError naming file and field.
  static SequenceReader open(const Dataset& dataset, const std::string& sequence_name);

  SequenceReader(SequenceReader&&) noexcept;
  SequenceReader& operator=(SequenceReader&&) noexcept;
  ~SequenceReader();

  /// Reads the next deliverable scan into `out`; false at the end of the sequence. Skipped scans
  /// and rows are counted in stats(). Throws FormatError when the HDF5 file cannot be read.
  bool next(ScanRecord& out);
  /// Starts again at the first scan (read counters reset; open-time counters kept).
  void rewind();

  const std::string& name() const;
  const std::string& category() const;  ///< from scenes.json (or sequences.json)
  /// Timestamps of the scans next() will visit, in order (known sensor, increasing, not decimated,
  /// non-empty radar_indices). A scan whose rows are all non-finite is still listed.
  const std::vector<std::int64_t>& scanTimestamps() const;
  /// Number of scenes listed in scenes.json.
  std::size_t numScenes() const;
  /// Number of scans visited by next() so far (for a progress display against scanTimestamps()).
  std::size_t position() const;
  /// Number of rows of /radar_data.
  std::uint64_t numRows() const;
  /// The usable odometry samples (finite, increasing).
  const std::vector<OdometrySample>& odometry() const;
  /// Interpolated ego state at a time.
  EgoState egoAt(std::int64_t timestamp_us) const;
  const ReadStats& stats() const;

 private:
  struct Impl;
  explicit SequenceReader(std::unique_ptr<Impl> impl);
  static SequenceReader openHere(const Dataset& dataset, const std::string& sequence_name);
  std::unique_ptr<Impl> impl_;
};

}  // namespace rdogm::radarscenes
