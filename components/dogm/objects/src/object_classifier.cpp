#include "rdogm/dogm/object_classifier.hpp"

#include <utility>

namespace rdogm::dogm {

ObjectClass classifyObject(double length_m, double width_m, double speed_mps,
                           const ObjectClassParams& p) {
  if (width_m > length_m) std::swap(length_m, width_m);
  // Speed first: radar extents of slow objects are inflated by neighbouring false dynamic cells,
  // their speed is the more reliable cue (docs/objects.md).
  if (speed_mps < p.pedestrian_max_speed_mps && length_m < p.pedestrian_max_length_m) {
    return ObjectClass::kPedestrian;
  }
  if (speed_mps < p.group_max_speed_mps && length_m < p.group_max_length_m) {
    return ObjectClass::kPedestrianGroup;
  }
  if (length_m >= p.large_min_length_m) return ObjectClass::kLargeVehicle;
  // Faster than walking, slower than traffic: a bicycle (its cluster is as smeared as a car's).
  if (speed_mps < p.two_wheeler_max_speed_mps) return ObjectClass::kTwoWheeler;
  if (length_m < p.two_wheeler_max_length_m && width_m < p.two_wheeler_max_width_m) {
    return ObjectClass::kTwoWheeler;
  }
  return ObjectClass::kCar;
}

}  // namespace rdogm::dogm
