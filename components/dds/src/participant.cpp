#include "rdogm/dds/participant.hpp"

#include <cstdlib>
#include <fstream>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#ifndef RDOGM_CONFIG_DIR
#define RDOGM_CONFIG_DIR "config"
#endif

namespace rdogm::dds {

namespace fdds = eprosima::fastdds::dds;

int resolveDomainId(std::optional<int> from_cli) {
  int id = 0;
  if (from_cli) {
    id = *from_cli;
  } else if (const char* env = std::getenv("ROS_DOMAIN_ID"); env != nullptr && *env != '\0') {
    char* end = nullptr;
    const long v = std::strtol(env, &end, 10);
    if (end == env || *end != '\0') {
      throw DdsError(std::string("ROS_DOMAIN_ID is not an integer: '") + env + "'");
    }
    id = static_cast<int>(v);
  }
  if (id < 0 || id > 232) {
    throw DdsError("domain id " + std::to_string(id) + " is outside 0..232");
  }
  return id;
}

std::string defaultProfilesFile() {
  if (const char* env = std::getenv("RDOGM_DDS_PROFILES"); env != nullptr && *env != '\0') {
    return env;
  }
  const std::string path = std::string(RDOGM_CONFIG_DIR) + "/dds/shm_large.xml";
  std::ifstream probe(path);
  return probe.good() ? path : std::string();
}

Participant::Participant(const ParticipantOptions& options) : domain_id_(options.domain_id) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
  const std::string profiles =
      options.profiles_file.empty() ? defaultProfilesFile() : options.profiles_file;
  if (!profiles.empty()) {
    std::ifstream probe(profiles);
    if (!probe.good()) {
      throw DdsError("cannot read DDS profiles file " + profiles);
    }
    // Profiles are process-global and keyed by name, and every project file names its participant
    // profile rdogm_participant: a second file would not replace the first. Start from a clean
    // slate whenever the file changes (existing participants keep their copied QoS).
    static std::mutex load_mutex;
    static std::string loaded_file;
    std::lock_guard<std::mutex> lock(load_mutex);
    if (profiles != loaded_file) {
      eprosima::fastrtps::xmlparser::XMLProfileManager::DeleteInstance();
      loaded_file.clear();
      if (factory->load_XML_profiles_file(profiles) != ReturnCode_t::RETCODE_OK) {
        throw DdsError("invalid DDS profiles file " + profiles);
      }
      loaded_file = profiles;
    }
    if (factory->get_participant_qos_from_profile(kParticipantProfile, qos) !=
        ReturnCode_t::RETCODE_OK) {
      throw DdsError("DDS profiles file " + profiles + " has no participant profile '" +
                     kParticipantProfile + "'");
    }
  }
  qos.name(options.name);
  participant_ = factory->create_participant(options.domain_id, qos);
  if (participant_ == nullptr) {
    throw DdsError("cannot create a DDS participant on domain " +
                   std::to_string(options.domain_id));
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw DdsError("cannot create DDS publisher/subscriber");
  }
}

Participant::~Participant() {
  if (participant_ != nullptr) {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

fdds::Topic* Participant::topicWithType(const std::string& name, fdds::TypeSupport type) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto it = topics_.find(name); it != topics_.end()) {
    return it->second;
  }
  const std::string type_name = type.get_type_name();
  if (participant_->find_type(type_name).empty()) {
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw DdsError("cannot register DDS type " + type_name);
    }
  }
  fdds::Topic* topic = participant_->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) {
    throw DdsError("cannot create DDS topic " + name + " of type " + type_name);
  }
  topics_[name] = topic;
  return topic;
}

}  // namespace rdogm::dds
