// Parser of the nuScenes radar point clouds (samples/RADAR_*/*.pcd, sweeps/RADAR_*/*.pcd): PCD
// v0.7, DATA binary, little-endian, one row per point. Our own reader (no PCL), with the nuScenes
// devkit's default point filters (RadarPointCloud: invalid_state 0, dyn_prop 0..6, ambig_state 3).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace rdogm::dataset {

/// One radar point as stored, in SI units, sensor frame (x forward, y left, z up).
struct RadarPcdPoint {
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;     ///< 0 when the file has no z (RadarPcd::has_z)
  double vx_mps = 0.0;  ///< velocity in the sensor frame (radial, not the full velocity)
  double vy_mps = 0.0;
  double vx_comp_mps = 0.0;  ///< ego-motion compensated; 0 when absent (has_compensated_velocity)
  double vy_comp_mps = 0.0;
  double rcs_dbsm = 0.0;
  int dyn_prop = -1;       ///< dynamic property 0..7 (ARS 408 cluster); -1 when absent
  int ambig_state = -1;    ///< Doppler ambiguity state 0..4 (3 = unambiguous); -1 when absent
  int invalid_state = -1;  ///< cluster validity state 0..17 (0 = valid); -1 when absent
};

/// The devkit's point filter (nuscenes.utils.data_classes.RadarPointCloud defaults). A rule whose
/// field the file lacks is not applied.
struct RadarPcdFilter {
  bool enabled = true;                 ///< false: keep every finite point
  std::vector<int> invalid_states{0};  ///< kept invalid_state values
  int dyn_prop_min = 0;                ///< kept dyn_prop range, inclusive
  int dyn_prop_max = 6;
  std::vector<int> ambig_states{3};  ///< kept ambig_state values

  /// Every point kept (only non-finite ones are dropped).
  static RadarPcdFilter none();
};

/// What the parser decoded and dropped. Rules apply in the devkit's order (invalid_state, dyn_prop,
/// ambig_state) and a point is counted by the first that drops it, so points = kept + nonfinite +
/// the three dropped_* counters.
struct RadarPcdStats {
  std::uint64_t files = 0;                  ///< files (buffers) parsed
  std::uint64_t points = 0;                 ///< rows decoded (POINTS of the header)
  std::uint64_t kept = 0;                   ///< points delivered
  std::uint64_t nonfinite = 0;              ///< NaN/inf in x, y, z, vx, vy, vx_comp, vy_comp or rcs
  std::uint64_t dropped_invalid_state = 0;  ///< invalid_state not in RadarPcdFilter::invalid_states
  std::uint64_t dropped_dyn_prop = 0;       ///< dyn_prop outside [dyn_prop_min, dyn_prop_max]
  std::uint64_t dropped_ambig_state = 0;    ///< ambig_state not in RadarPcdFilter::ambig_states
  std::uint64_t padding_bytes = 0;  ///< zero bytes after the rows (nuScenes pads every file)

  /// Adds another file's counters (totals over a scene).
  RadarPcdStats& operator+=(const RadarPcdStats& other);
  /// "files 1, points 124, kept 87, dropped: nonfinite 0, invalid_state 3, dyn_prop 0, ..."
  std::string summary() const;
};

/// A parsed radar PCD file.
struct RadarPcd {
  std::vector<RadarPcdPoint> points;  ///< kept points, in file order
  RadarPcdStats stats;
  std::vector<std::string> fields;  ///< FIELDS of the header
  std::uint64_t width = 0;          ///< WIDTH of the header
  std::uint64_t height = 0;         ///< HEIGHT of the header
  bool has_z = false;
  bool has_compensated_velocity = false;  ///< both vx_comp and vy_comp are present
  bool has_dyn_prop = false;
  bool has_ambig_state = false;
  bool has_invalid_state = false;
};

/// Zero bytes accepted after the rows: nuScenes pads each file so that header + padding is 4096
/// bytes. Any non-zero trailing byte, or this many zeros or more, is refused.
inline constexpr std::size_t kRadarPcdMaxPaddingBytes = 4096;

/// Parses a whole PCD file held in `bytes`; `file` names it in errors. Throws
/// rdogm::radarscenes::FormatError (one line: file and problem) on any malformed input.
RadarPcd parseRadarPcd(std::string_view bytes, const std::string& file,
                       const RadarPcdFilter& filter = {});

/// Reads and parses the PCD file at `path`. Throws FormatError when it cannot be read or parsed.
RadarPcd readRadarPcd(const std::string& path, const RadarPcdFilter& filter = {});

}  // namespace rdogm::dataset
