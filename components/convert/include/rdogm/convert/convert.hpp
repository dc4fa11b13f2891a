// The one place where core types (rdogm/common/types.hpp) and DDS message types meet. One
// function pair per message family; nodes call these and nothing else touches message fields.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "builtin_interfaces/msg/Time.h"
#include "nav_msgs/msg/OccupancyGrid.h"
#include "rdogm/common/types.hpp"
#include "rdogm_msgs/msg/DynamicGrid.h"
#include "rdogm_msgs/msg/DynamicObjectArray.h"
#include "rdogm_msgs/msg/RadarScan.h"
#include "visualization_msgs/msg/MarkerArray.h"

namespace rdogm::convert {

inline constexpr const char* kWorldFrame = "odom";

// --- time -------------------------------------------------------------------------------------
/// Microseconds (dataset clock) → ROS time; negative times are floored correctly.
builtin_interfaces::msg::Time toRosTime(std::int64_t timestamp_us);
std::int64_t fromRosTime(const builtin_interfaces::msg::Time& t);

// --- RadarScan ---------------------------------------------------------------------------------
void toMsg(const RadarScanData& scan, rdogm_msgs::msg::RadarScan& msg);
/// Fills `scan` from `msg`. Returns an empty string, or what is wrong with the message as a whole
/// (non-finite ego state or mounting, bad coverage). Non-finite values inside single detections
/// are passed through: the filter rejects and counts them.
std::string fromMsg(const rdogm_msgs::msg::RadarScan& msg, RadarScanData& scan);

// --- DynamicGrid -------------------------------------------------------------------------------
/// Probabilities are quantised to uint8 (value = round(255 · p)), velocities copied as float.
void toMsg(const GridSnapshot& grid, rdogm_msgs::msg::DynamicGrid& msg);
/// Returns an empty string, or why the message is inconsistent (array sizes, geometry).
std::string fromMsg(const rdogm_msgs::msg::DynamicGrid& msg, GridSnapshot& grid);

// --- nav_msgs/OccupancyGrid view ---------------------------------------------------------------
/// −1 where unknown is the most probable state, else round(100 · (P_static + P_dynamic)).
void toOccupancyGrid(const GridSnapshot& grid, nav_msgs::msg::OccupancyGrid& msg);
std::int8_t occupancyValue(float p_unknown, float p_free, float p_static, float p_dynamic);

// --- DynamicObjectArray and markers ------------------------------------------------------------
void toMsg(const std::vector<ObjectState>& objects, std::int64_t timestamp_us,
           rdogm_msgs::msg::DynamicObjectArray& msg);
/// Returns an empty string, or what is wrong (unknown class id, non-finite values).
std::string fromMsg(const rdogm_msgs::msg::DynamicObjectArray& msg,
                    std::vector<ObjectState>& objects, std::int64_t& timestamp_us);

/// rviz2 markers: a DELETEALL first (so markers of vanished objects never linger), then per object
/// a box (CUBE), a velocity arrow (ARROW, length = speed · 1 s) and a text label "class id".
void toMarkers(const std::vector<ObjectState>& objects, std::int64_t timestamp_us,
               visualization_msgs::msg::MarkerArray& msg);

}  // namespace rdogm::convert
