#include "rdogm/dds/qos.hpp"

#include <cmath>

namespace rdogm::dds {

namespace fdds = eprosima::fastdds::dds;

TopicQos TopicQos::ros2Default(std::int32_t depth) {
  return TopicQos{Reliability::kReliable, Durability::kVolatile, depth, 0.1};
}
TopicQos TopicQos::ros2SensorData(std::int32_t depth) {
  return TopicQos{Reliability::kBestEffort, Durability::kVolatile, depth, 0.1};
}
TopicQos TopicQos::mapState() {
  return TopicQos{Reliability::kReliable, Durability::kTransientLocal, 1, 0.1};
}
TopicQos TopicQos::reliableVolatile(std::int32_t depth) {
  return TopicQos{Reliability::kReliable, Durability::kVolatile, depth, 0.1};
}
TopicQos TopicQos::lossless(std::int32_t max_samples) {
  TopicQos q = reliableVolatile(max_samples);
  q.keep_all = true;
  return q;
}

namespace {

template <class QosT>
void applyCommon(const TopicQos& q, QosT& qos) {
  qos.reliability().kind = q.reliability == Reliability::kReliable
                               ? fdds::RELIABLE_RELIABILITY_QOS
                               : fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = q.durability == Durability::kTransientLocal
                              ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS
                              : fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = q.keep_all ? fdds::KEEP_ALL_HISTORY_QOS : fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = q.depth;
  // Unbounded sequences: preallocate and grow as needed rather than reserve the worst case.
  qos.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  qos.resource_limits().max_samples = q.depth;
  qos.resource_limits().max_instances = 1;
  qos.resource_limits().max_samples_per_instance = q.depth;
  qos.resource_limits().allocated_samples = q.depth;
  // ROS message types are never eligible for data sharing; say so instead of relying on AUTO.
  qos.data_sharing().off();
}

eprosima::fastrtps::Duration_t toDuration(double seconds) {
  const double whole = std::floor(seconds);
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(whole),
                                         static_cast<std::uint32_t>((seconds - whole) * 1e9));
}

}  // namespace

fdds::DataWriterQos toWriterQos(const TopicQos& q) {
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  applyCommon(q, qos);
  qos.publish_mode().kind = fdds::SYNCHRONOUS_PUBLISH_MODE;
  qos.reliable_writer_qos().times.heartbeatPeriod = toDuration(q.heartbeat_period_s);
  qos.reliable_writer_qos().times.nackResponseDelay = toDuration(0.0);
  qos.reliability().max_blocking_time = toDuration(q.max_blocking_time_s);
  return qos;
}

fdds::DataReaderQos toReaderQos(const TopicQos& q) {
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  applyCommon(q, qos);
  qos.reliable_reader_qos().times.heartbeatResponseDelay = toDuration(0.0);
  return qos;
}

}  // namespace rdogm::dds
