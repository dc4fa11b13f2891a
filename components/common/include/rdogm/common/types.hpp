// Plain data types shared by the pure cores (DOGM, RadarScenes I/O, simulator, evaluation).
// No DDS, no algorithm. SI units everywhere: metres, seconds, m/s, radians, dBsm.
//
// Frames (REP 103/105): world = the dataset's sequence frame ("odom"); vehicle = base_link, origin at
// the centre of the rear axle, x forward, y left; sensor = radar_<id>, x along boresight, azimuth
// counter-clockwise positive.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rdogm {

/// Mounting and coverage of one radar in the vehicle frame.
struct SensorMount {
  int id = 0;                   ///< sensor id (RadarScenes: 1..4)
  double x_m = 0.0;             ///< mounting position in the vehicle frame
  double y_m = 0.0;
  double yaw_rad = 0.0;         ///< boresight direction in the vehicle frame
  double fov_half_rad = 1.2217; ///< half opening angle of the field of view (RadarScenes: ±70°)
  double max_range_m = 100.0;   ///< maximum detection range
  double min_range_m = 0.5;     ///< blind zone near the sensor
  double azimuth_std_rad = 0.0175;  ///< angular measurement uncertainty (1 σ)
  double range_std_m = 0.15;        ///< range measurement uncertainty (1 σ)
  double range_rate_std_mps = 0.1;  ///< range-rate measurement uncertainty (1 σ)
};

/// Ego state in the world frame at one instant.
struct EgoState {
  double x_m = 0.0;        ///< rear-axle centre in the world frame
  double y_m = 0.0;
  double yaw_rad = 0.0;    ///< heading in the world frame
  double vx_mps = 0.0;     ///< longitudinal speed
  double yaw_rate_rps = 0.0;
};

/// One radar detection.
struct Detection {
  double x_m = 0.0;        ///< position in the vehicle frame
  double y_m = 0.0;
  double range_m = 0.0;    ///< sensor frame
  double azimuth_rad = 0.0;
  double range_rate_mps = 0.0;              ///< raw radial speed (Doppler), negative = approaching
  double range_rate_compensated_mps = 0.0;  ///< ego-motion compensated radial speed (~0 for static)
  double rcs_dbsm = 0.0;
};

/// One scan of one radar: the input of one DOGM update.
struct RadarScanData {
  std::int64_t timestamp_us = 0;
  SensorMount sensor;
  EgoState ego;   ///< ego state at timestamp_us
  std::vector<Detection> detections;
};

/// The five RadarScenes evaluation classes.
enum class ObjectClass : std::uint8_t {
  kCar = 0,
  kLargeVehicle = 1,
  kTwoWheeler = 2,
  kPedestrian = 3,
  kPedestrianGroup = 4,
};
constexpr int kNumObjectClasses = 5;

inline const char* objectClassName(ObjectClass c) {
  switch (c) {
    case ObjectClass::kCar: return "car";
    case ObjectClass::kLargeVehicle: return "large_vehicle";
    case ObjectClass::kTwoWheeler: return "two_wheeler";
    case ObjectClass::kPedestrian: return "pedestrian";
    case ObjectClass::kPedestrianGroup: return "pedestrian_group";
  }
  return "car";
}

/// Parses a class name as written in objects.csv; returns false for an unknown name.
inline bool objectClassFromName(const std::string& name, ObjectClass& out) {
  for (int i = 0; i < kNumObjectClasses; ++i) {
    const auto c = static_cast<ObjectClass>(i);
    if (name == objectClassName(c)) {
      out = c;
      return true;
    }
  }
  return false;
}

/// RadarScenes' label_id of static structure.
inline constexpr int kStaticLabelId = 11;

/// RadarScenes label_id → evaluation class (official mapping). Returns false for static (11),
/// animal / other (9, 10) and anything out of range.
inline bool objectClassFromLabelId(int label_id, ObjectClass& out) {
  switch (label_id) {
    case 0: out = ObjectClass::kCar; return true;
    case 1: case 2: case 3: case 4: out = ObjectClass::kLargeVehicle; return true;
    case 5: case 6: out = ObjectClass::kTwoWheeler; return true;
    case 7: out = ObjectClass::kPedestrian; return true;
    case 8: out = ObjectClass::kPedestrianGroup; return true;
    default: return false;
  }
}

/// An object: a DOGM output, a detector's prediction, or ground truth. World (sequence) frame.
struct ObjectState {
  std::uint32_t id = 0;
  ObjectClass cls = ObjectClass::kCar;
  double score = 0.0;       ///< confidence in [0, 1]
  double x_m = 0.0;         ///< centre, world frame
  double y_m = 0.0;
  double vx_mps = 0.0;      ///< velocity, world frame
  double vy_mps = 0.0;
  double length_m = 0.0;
  double width_m = 0.0;
  double yaw_rad = 0.0;     ///< box orientation, world frame
  double age_s = 0.0;       ///< time since first seen
  std::uint32_t num_particles = 0;
};

/// A flat, read-only snapshot of the dynamic grid, for the converters (DDS message, PNG, exporter).
/// The grid is axis-aligned with the world frame and centred on the ego vehicle. Cell (col, row) has
/// index row * width + col; its lower-left corner is at (origin_x_m + col·res, origin_y_m + row·res).
struct GridSnapshot {
  std::int64_t timestamp_us = 0;
  int sensor_id = 0;             ///< sensor of the scan that produced this state
  int width = 0;                 ///< cells along world x
  int height = 0;                ///< cells along world y
  double resolution_m = 0.2;
  double origin_x_m = 0.0;       ///< world position of the lower-left corner of cell (0, 0)
  double origin_y_m = 0.0;
  EgoState ego;
  // Dense per-cell state probabilities, each in [0, 1], summing to 1 per cell.
  std::vector<float> p_unknown, p_free, p_static, p_dynamic;
  // Sparse per-cell velocity statistics: only cells that hold particles.
  std::vector<std::uint32_t> vel_cells;   ///< cell indices
  std::vector<float> mean_vx, mean_vy;    ///< m/s, world frame, weighted particle mean
  std::vector<float> var_vx, var_vy, cov_vxy;  ///< m²/s²
  std::uint32_t num_particles = 0;
};

}  // namespace rdogm
