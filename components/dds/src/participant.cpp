#include "rdogm/dds/participant.hpp"

#include <cstdio>
#include <mutex>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "rdogm/dds/link_emulation.hpp"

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

std::vector<std::pair<std::string, std::string>> securityProperties(
    const std::string& security_dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path dir = fs::absolute(security_dir, ec);
  if (security_dir.empty() || ec || !fs::is_directory(dir)) {
    throw DdsError("security folder '" + security_dir + "' does not exist");
  }
  std::vector<std::string> uris;
  for (const char* name : kSecurityFiles) {
    const fs::path file = dir / name;
    std::ifstream probe(file);
    if (!probe.good()) {
      throw DdsError("security folder '" + security_dir + "': cannot read " + name);
    }
    uris.push_back("file://" + file.lexically_normal().string());
  }
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  return {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {auth + "identity_ca", uris[0]},
      {auth + "identity_certificate", uris[1]},
      {auth + "private_key", uris[2]},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {access + "permissions_ca", uris[3]},
      {access + "governance", uris[4]},
      {access + "permissions", uris[5]},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
}

namespace {

/// Sets (or replaces) the participant properties that enable security.
void applySecurity(const std::string& security_dir, fdds::DomainParticipantQos& qos) {
  auto& properties = qos.properties().properties();
  for (const auto& [name, value] : securityProperties(security_dir)) {
    bool replaced = false;
    for (auto& p : properties) {
      if (p.name() == name) {
        p.value() = value;
        replaced = true;
      }
    }
    if (!replaced) {
      properties.emplace_back(name, value);
    }
  }
}

}  // namespace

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
  if (const std::string link = applyLinkEmulationFromEnvironment(qos); !link.empty()) {
    static std::once_flag said;
    std::call_once(said, [&] {
      std::fprintf(stderr, "%s: DDS link emulation on (RDOGM_DDS_LINK_EMULATION=%s)\n",
                   options.name.c_str(), link.c_str());
    });
  }
  if (!options.security_dir.empty()) {
    applySecurity(options.security_dir, qos);
  }
  participant_ = factory->create_participant(options.domain_id, qos);
  if (participant_ == nullptr) {
    throw DdsError("cannot create a DDS participant on domain " +
                   std::to_string(options.domain_id) +
                   (options.security_dir.empty()
                        ? std::string()
                        : " with the security files of '" + options.security_dir +
                              "' (certificate not signed by the identity CA, a document not "
                              "signed by the permissions CA, expired, or the domain not "
                              "granted?)"));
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
