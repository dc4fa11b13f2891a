// The evaluation's unit of data: one frame (one radar scan timestamp) with its counted ground truth
// and the predictions scored against it. World (sequence) frame, SI units.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rdogm/common/types.hpp"

namespace rdogm::eval {

/// One ground-truth object that counts in a frame (see gt_window.hpp for the counting rule).
struct GtObject {
  std::string track_id;  ///< RadarScenes track_id (a byte string there; the simulator's integer)
  int label_id = 0;      ///< RadarScenes label_id (0..8 for objects that can count)
  ObjectClass cls = ObjectClass::kCar;
  double x_m = 0.0;  ///< centre, world frame
  double y_m = 0.0;
  double vx_mps = 0.0;  ///< velocity, world frame
  double vy_mps = 0.0;
  bool velocity_known = true;  ///< false: no usable velocity (excluded from Table I dv_mps)
  double length_m = 0.0;       ///< box, length ≥ width
  double width_m = 0.0;
  double yaw_rad = 0.0;  ///< direction of the box's length axis, world frame
};

/// One scored frame. `gt` holds only the ground truth that counts in this frame.
struct EvalFrame {
  std::string sequence;
  std::int64_t timestamp_us = 0;
  std::vector<GtObject> gt;
  std::vector<ObjectState> predictions;
  double num_particles = 0.0;  ///< particle count of the DOGM state scored (0 for --predictions)
};

}  // namespace rdogm::eval
