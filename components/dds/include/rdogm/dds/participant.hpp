// RAII DomainParticipant with its publisher, subscriber and topics.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

namespace rdogm::dds {

struct DdsError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The participant profile name the project's XML files define (config/dds/*.xml).
inline constexpr const char* kParticipantProfile = "rdogm_participant";

struct ParticipantOptions {
  int domain_id = 0;
  std::string name = "rdogm";
  /// Fast DDS XML profiles file. Empty: use RDOGM_DDS_PROFILES, then the project's default
  /// (config/dds/shm_large.xml of the source tree); a missing default falls back to Fast DDS's own.
  std::string profiles_file;
  /// DDS Security (docs/security.md): the folder of one identity, as written by
  /// config/security/make_test_pki.sh. Empty: no security properties are added (the profiles file
  /// may still enable security itself, as config/dds/secure.xml does).
  std::string security_dir;
};

/// The help text of every component's --secure option (one wording everywhere).
inline constexpr const char* kSecureOptionHelp =
    "DDS Security: folder of this component's identity (identity_ca.cert.pem, cert.pem, key.pem, "
    "permissions_ca.cert.pem, governance.p7s, permissions.p7s; docs/security.md)";

/// The files a security folder holds, in this order: identity CA, certificate, private key,
/// permissions CA, governance, permissions.
inline constexpr const char* kSecurityFiles[] = {
    "identity_ca.cert.pem",    "cert.pem",       "key.pem",
    "permissions_ca.cert.pem", "governance.p7s", "permissions.p7s"};

/// The participant properties that enable Fast DDS's builtin security plugins (PKI-DH
/// authentication, Access-Permissions access control, AES-GCM-GMAC cryptography) with the files
/// of `security_dir`, as file:// URIs of absolute paths. Throws DdsError naming the first
/// unreadable file.
std::vector<std::pair<std::string, std::string>> securityProperties(
    const std::string& security_dir);

/// Resolves the domain id as every component does: the command line if given, else ROS_DOMAIN_ID,
/// else 0. Throws DdsError for a value outside 0..232 (UDP ports stay valid up to 232).
int resolveDomainId(std::optional<int> from_cli);

/// The profiles file a component uses when --profiles is not given (see ParticipantOptions).
std::string defaultProfilesFile();

class Participant {
 public:
  explicit Participant(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  eprosima::fastdds::dds::DomainParticipant* get() const { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }
  int domainId() const { return domain_id_; }

  /// Registers the type (once) and returns the topic (created once per name).
  template <class PubSubType>
  eprosima::fastdds::dds::Topic* topic(const std::string& name) {
    eprosima::fastdds::dds::TypeSupport type(new PubSubType());
    return topicWithType(name, type);
  }

 private:
  eprosima::fastdds::dds::Topic* topicWithType(const std::string& name,
                                               eprosima::fastdds::dds::TypeSupport type);

  int domain_id_ = 0;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace rdogm::dds
