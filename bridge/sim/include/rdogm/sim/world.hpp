// The simulated world: ego trajectory (odometry), moving objects with exact states, static boxes.
#pragma once

#include <string>
#include <vector>

#include "rdogm/radarscenes/geometry.hpp"
#include "rdogm/sim/rng.hpp"
#include "rdogm/sim/sim_config.hpp"

namespace rdogm::sim {

/// An oriented rectangle in the sequence (world) frame.
struct Box {
  double cx_m = 0.0;
  double cy_m = 0.0;
  double yaw_rad = 0.0;
  double length_m = 0.0;  ///< along yaw
  double width_m = 0.0;
};

/// Exact state of an object at one instant (world frame).
struct TargetState {
  Box box;
  double vx_mps = 0.0;
  double vy_mps = 0.0;
  double yaw_rate_rps = 0.0;
};

/// A moving object: constant speed and turn rate from its pose at t = moves_from_s (world frame);
/// before that it stands at that pose (stop-and-go: it is static then, as in nuScenes' ground
/// truth).
struct MovingObject {
  ObjectProfile profile;
  std::string track_id;
  Pose2 pose0;
  double speed_mps = 0.0;
  double yaw_rate_rps = 0.0;
  double start_s = 0.0;
  double end_s = 1e9;
  double moves_from_s = 0.0;
  double length_m = 0.0;
  double width_m = 0.0;

  bool activeAt(double t_s) const { return t_s >= start_s && t_s <= end_s; }
  bool standingAt(double t_s) const { return t_s < moves_from_s; }
  TargetState stateAt(double t_s) const;
};

struct StaticObject {
  ObjectProfile profile;
  Box box;
};

struct World {
  std::vector<MovingObject> moving;
  std::vector<StaticObject> statics;
  /// Ego odometry at odometry_rate_hz from t = 0 to past the duration (timestamps in µs on the
  /// sequence clock).
  std::vector<radarscenes::OdometrySample> odometry;
};

/// Builds the world of a scenario: transforms specs from the ego start frame to the sequence frame,
/// generates the street and traffic (drawing from `rng`), integrates the ego trajectory.
World buildWorld(const ScenarioConfig& scenario, const SensorsConfig& sensors, double duration_s,
                 Rng& rng);

}  // namespace rdogm::sim
