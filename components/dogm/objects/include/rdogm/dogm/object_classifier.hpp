// The documented class rule of the object extraction (docs/objects.md): one of the five RadarScenes
// evaluation classes from an object's extent and speed.
#pragma once

#include "rdogm/common/types.hpp"
#include "rdogm/dogm/object_params.hpp"

namespace rdogm::dogm {

/// First matching rule of ObjectClassParams (pedestrian → group → large → two-wheeler → car).
/// length_m ≥ width_m expected (swapped otherwise).
ObjectClass classifyObject(double length_m, double width_m, double speed_mps,
                           const ObjectClassParams& p);

}  // namespace rdogm::dogm
