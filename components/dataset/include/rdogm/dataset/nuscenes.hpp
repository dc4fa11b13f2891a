// Reader of one nuScenes scene's radar data (the nuScenes layout: <root>/<version>/*.json tables,
// samples/ and sweeps/ RADAR_* point clouds) as the product's scans, odometry and point labels,
// and its conversion to the RadarScenes layout that every tool reads (docs/nuscenes_io.md).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rdogm/common/config.hpp"
#include "rdogm/common/types.hpp"
#include "rdogm/dataset/radar_pcd.hpp"
#include "rdogm/radarscenes/geometry.hpp"
#include "rdogm/radarscenes/objects_gt.hpp"
#include "rdogm/radarscenes/sequence_reader.hpp"

namespace rdogm::dataset {

/// The five nuScenes radar channels, in the order that gives their sensor ids 1..5.
const std::vector<std::string>& nuScenesRadarChannels();

/// How a scene is read. Defaults are config/nuscenes_reader.yaml's (test_common_config checks it).
struct NuScenesOptions {
  /// Channels to read (a subset of nuScenesRadarChannels()); empty: all five.
  std::vector<std::string> channels;
  /// Read the sweeps (every scan at the radar's native rate) when the scene has them; false: key
  /// frames only.
  bool use_sweeps = true;
  /// The devkit's point filter (on by default).
  RadarPcdFilter filter;
  /// Coverage and noise of every radar (nuScenes gives only the mounting): Continental ARS 408-21
  /// near scan, ±60°, 0.2..70 m, σ 0.10 m, 1°, 0.12 m/s (config/nuscenes_reader.yaml has the
  /// source).
  SensorMount coverage{0,    0.0, 0.0, 0.0, 1.0471975511965976, 70.0, 0.2, 0.017453292519943295,
                       0.10, 0.12};
  /// Compensated range rate from odometry and mounting instead of the file's vx_comp / vy_comp.
  bool recompute_compensated = false;
  /// Ego velocity from the pose sequence: central difference over poses this far apart (s).
  double velocity_window_s = 0.2;
  /// A radar point within this margin (m) outside a moving box still belongs to the box's object.
  double box_margin_m = 0.3;
  /// A cycle.with_rider box counts as moving above this speed (from its annotation sequence).
  double cycle_moving_speed_mps = 0.5;
  /// A vehicle.moving / pedestrian.moving box whose centre moves slower than this to its
  /// neighbouring annotations stands: it counts as static (m/s; 0: the attribute alone).
  double standing_speed_mps = 0.5;
  /// A scan whose timestamp is farther than this from the nearest ego pose is skipped (s).
  double max_pose_gap_s = 0.1;

  /// Reads the options from a YAML file (angles in degrees where the key ends in _deg). Throws
  /// rdogm::ConfigError naming the file and key.
  static NuScenesOptions fromYaml(const std::string& path, config::KeyLog* log = nullptr);
  /// The same from a parsed document (`source` names the file in errors).
  static NuScenesOptions fromYaml(const YAML::Node& root, const config::Source& source);
};

/// What the reader delivered, skipped and measured over the scene.
struct NuScenesStats {
  std::uint64_t scans = 0;             ///< scans delivered
  std::uint64_t detections = 0;        ///< points delivered
  std::uint64_t empty_scans = 0;       ///< scans with no point left after the filter (skipped)
  std::uint64_t pose_not_covered = 0;  ///< scans without an ego pose within max_pose_gap_s
  std::uint64_t time_backwards = 0;    ///< scans not later than the previous one (skipped)
  std::uint64_t labelled_points = 0;   ///< points inside a moving box (carry its instance)
  /// Annotations labelled moving whose box stands (slower than standing_speed_mps): static.
  std::uint64_t standing_annotations = 0;
  RadarPcdStats pcd;                   ///< the point-cloud parser's counters, summed
  /// |file's compensated radial speed − own compensation from odometry| over delivered points.
  double comp_diff_median_mps = 0.0;
  double comp_diff_p95_mps = 0.0;

  /// One line: "scans 205, detections 6993, skipped: empty 0, pose 0, ...; vr_comp vs odometry
  /// median 0.05 m/s, p95 0.21 m/s; pcd: ..."
  std::string summary() const;
};

/// One moving-object box at a time (global frame). `label_id` is the RadarScenes label.
struct NuScenesBox {
  std::string instance;  ///< instance token (the point labels' track_id)
  std::string category;  ///< nuScenes category name
  int label_id = 11;
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;
  double length_m = 0.0, width_m = 0.0, height_m = 0.0;
  double yaw_rad = 0.0;
  double vx_mps = 0.0, vy_mps = 0.0;
};

/// RadarScenes label_id of a nuScenes category (docs/nuscenes_io.md has the table); 11 (static) for
/// categories without a moving class (barriers, cones, racks, ...).
int radarScenesLabelOf(const std::string& nuscenes_category);

/// The version folder of a nuScenes root (the one holding scene.json: v1.0-mini, v1.0-trainval,
/// ...), or "" when `root` is not a nuScenes root.
std::string nuScenesVersionDir(const std::string& root);

/// Scene names of a nuScenes root, in the table's order. Throws FormatError.
std::vector<std::string> nuScenesSceneNames(const std::string& root);

class NuScenesScene {
 public:
  /// Reads the tables of `root` for scene `scene_name`, the mountings, ego poses and annotations,
  /// and lists the scene's radar scans in time order. Throws radarscenes::FormatError naming the
  /// file or token on any structural problem (missing table, token that points nowhere, unknown
  /// channel, missing sample file).
  static NuScenesScene open(const std::string& root, const std::string& scene_name,
                            const NuScenesOptions& options = {});

  NuScenesScene(NuScenesScene&&) noexcept;
  NuScenesScene& operator=(NuScenesScene&&) noexcept;
  ~NuScenesScene();

  const std::string& name() const;
  /// True when the scans are the sweeps (native rate), false when key frames only.
  bool sweeps() const;
  /// One mount per read channel, ids 1..5 by nuScenesRadarChannels() order.
  const std::vector<SensorMount>& sensors() const;
  /// Channel name of a sensor id ("" when unknown).
  std::string channelOf(int sensor_id) const;
  /// Ego poses (global frame, rear-axle centre) with the speed and yaw rate from the pose sequence.
  const std::vector<radarscenes::OdometrySample>& odometry() const;
  /// Timestamps of the listed scans (before the per-scan skips), in order.
  const std::vector<std::int64_t>& scanTimestamps() const;

  /// Reads the next scan: detections in the vehicle frame (range, azimuth in the sensor frame,
  /// raw and compensated range rate), ego state interpolated at its time, one label per detection
  /// (instance of the moving box it lies in, or static). False at the end. Throws FormatError
  /// when a point-cloud file cannot be read or parsed.
  bool next(radarscenes::ScanRecord& out);
  /// The moving boxes at `timestamp_us`, interpolated between the bracketing annotations of each
  /// instance (only instances annotated on both sides of the time, or exactly at it).
  std::vector<NuScenesBox> movingBoxesAt(std::int64_t timestamp_us) const;
  const NuScenesStats& stats() const;

 private:
  struct Impl;
  explicit NuScenesScene(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// What convertNuScenesScene wrote.
struct NuScenesConversion {
  std::string sequence_dir;
  std::size_t scans = 0;
  std::uint64_t rows = 0;
  std::size_t gt_rows = 0;  ///< objects_gt.csv rows (0 when not written)
};

/// Writes the scene as a RadarScenes-layout dataset under `out_root` (sensors.json, sequences.json,
/// <scene>/radar_data.h5 and scenes.json; category "validation"). With `boxes_gt`, also
/// <scene>/objects_gt.csv: every moving box at every scan time (otherwise the evaluation derives
/// ground truth from the point labels). Reads the scene to its end.
NuScenesConversion convertNuScenesScene(NuScenesScene& scene, const std::string& out_root,
                                        bool boxes_gt = false);

}  // namespace rdogm::dataset
