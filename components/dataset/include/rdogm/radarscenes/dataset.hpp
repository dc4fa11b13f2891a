// A RadarScenes-layout dataset: sensors.json, sequences.json and the sequence_<k>/ directories.
#pragma once

#include <string>
#include <vector>

#include "rdogm/common/types.hpp"

namespace rdogm::radarscenes {

/// How a dataset is read. Defaults are the RadarScenes values; `fromYaml` reads
/// config/sim/radarscenes_reader.yaml (or a user's copy).
struct ReaderOptions {
  /// Coverage and noise used for a sensor when sensors.json does not state them (real RadarScenes
  /// files only give id, x, y, yaw). Its id/x/y/yaw are ignored.
  SensorMount coverage_defaults;
  /// Deliver every n-th scan of each sensor (1 = all); the others are counted as `decimated`.
  int decimate = 1;
  /// Replace the stored vr_compensated by the value recomputed from odometry and mounting.
  bool recompute_vr_compensated = false;
  /// A stored vr_compensated further than this from the recomputed value counts as a mismatch.
  double vr_compensated_tolerance_mps = 0.05;
  /// Read each radar_data.h5 once in a child process before reading it here. libhdf5 1.10 trusts
  /// a file's metadata and can crash on a corrupt file (tests/fuzz); the child's crash becomes a
  /// FormatError naming the file. Costs one extra read of the file per open (POSIX fork).
  bool isolate_hdf5 = true;

  /// Reads the options from a YAML file (keys as the field names; angles in degrees where the key
  /// ends in _deg). Throws FormatError naming the file and key.
  static ReaderOptions fromYaml(const std::string& path);
};

/// One entry of sequences.json.
struct SequenceInfo {
  std::string name;      ///< e.g. "sequence_1"
  std::string category;  ///< "train" or "validation"
};

class Dataset {
 public:
  /// Reads sensors.json and sequences.json under `root_dir`. Throws FormatError (file + field).
  static Dataset open(const std::string& root_dir, const ReaderOptions& options = {});

  const std::string& root() const { return root_; }
  const ReaderOptions& options() const { return options_; }
  /// Sensors sorted by id, coverage filled from sensors.json or the options' defaults.
  const std::vector<SensorMount>& sensors() const { return sensors_; }
  /// The sensor with this id, or nullptr.
  const SensorMount* findSensor(int id) const;
  /// Sequences in natural order (sequence_2 before sequence_10).
  const std::vector<SequenceInfo>& sequences() const { return sequences_; }
  /// Names of the sequences of a split: "validation", "train" or "all". Throws on another split.
  std::vector<std::string> sequenceNames(const std::string& split = "all") const;
  /// Category of a listed sequence, or "" when it is not listed.
  std::string category(const std::string& sequence_name) const;
  /// root/<sequence_name>
  std::string sequenceDir(const std::string& sequence_name) const;

 private:
  std::string root_;
  ReaderOptions options_;
  std::vector<SensorMount> sensors_;
  std::vector<SequenceInfo> sequences_;
};

/// Parses sensors.json (keys "radar_<k>" with id, x, y, yaw, and optionally the coverage keys the
/// writer adds). Throws FormatError.
std::vector<SensorMount> readSensorsJson(const std::string& path, const SensorMount& defaults);

}  // namespace rdogm::radarscenes
