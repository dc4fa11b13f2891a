// QoS presets for the project's topics. Every policy is set explicitly: Fast DDS 2.9 defaults differ
// from the DDS specification and from ROS 2 (writers default to transient local, readers to best
// effort), so nothing here relies on a default.
#pragma once

#include <cstdint>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace rdogm::dds {

enum class Reliability { kReliable, kBestEffort };
enum class Durability { kVolatile, kTransientLocal };

/// The part of a topic's QoS that differs between the project's topics.
struct TopicQos {
  Reliability reliability = Reliability::kReliable;
  Durability durability = Durability::kVolatile;
  std::int32_t depth = 10;  ///< KEEP_LAST depth
  /// Writer heartbeat period: how soon a lost fragment of a large sample is repaired.
  double heartbeat_period_s = 0.1;
  /// KEEP_ALL instead of KEEP_LAST, bounded by `depth` samples: lossless flow control. A full
  /// KEEP_ALL reader stops acknowledging until the application takes, and a KEEP_ALL writer's
  /// write() then blocks (up to max_blocking_time_s) instead of dropping the oldest sample.
  /// History kind is not part of QoS matching: such endpoints match KEEP_LAST peers too.
  bool keep_all = false;
  double max_blocking_time_s = 1.0;

  /// ROS 2 default QoS: reliable, volatile, keep last 10.
  static TopicQos ros2Default(std::int32_t depth = 10);
  /// ROS 2 "sensor data" QoS: best effort, volatile, keep last 5.
  static TopicQos ros2SensorData(std::int32_t depth = 5);
  /// Maps and other state: reliable, transient local, keep last 1 (late joiners get the last one).
  static TopicQos mapState();
  /// Reliable, volatile, keep last `depth` (the project's stream topics).
  static TopicQos reliableVolatile(std::int32_t depth);
  /// Reliable, volatile, KEEP_ALL bounded by `max_samples`: nothing is ever dropped.
  static TopicQos lossless(std::int32_t max_samples);
};

eprosima::fastdds::dds::DataWriterQos toWriterQos(const TopicQos& q);
eprosima::fastdds::dds::DataReaderQos toReaderQos(const TopicQos& q);

}  // namespace rdogm::dds
