#pragma once
// A DDS domain participant created from swap's XML profiles, owning its topics, publisher and
// subscriber. Transport (shared memory + UDP with localhost peers) and QoS come from
// config/dds/swap_profiles.xml, never from code.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/common/PortParameters.h>

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "dds/topics.hpp"
#include "dds/type_support.hpp"

namespace swap::dds {

namespace fdds = eprosima::fastdds::dds;

struct ParticipantOptions {
  std::string name = "swap";                       ///< participant name, shown by discovery tools
  std::optional<int> domain;                       ///< default: $SWAP_DOMAIN_ID, else 0
  std::optional<std::filesystem::path> profiles;   ///< default: $SWAP_DDS_PROFILES, else dds/swap_profiles.xml under /etc/swap or the data dir
  std::optional<std::string> profile;              ///< default: $SWAP_DDS_PARTICIPANT, else "swap_participant"
  std::optional<std::string> identity;             ///< DDS-Security identity unless $SWAP_IDENTITY is set; default defaultIdentity(name)
  bool identity_from_environment = true;           ///< false: `identity` even when $SWAP_IDENTITY is set (a second identity)
  bool allow_security = true;                      ///< false: plain DDS whatever $SWAP_SECURITY says (PX4's Agent has no DDS-Security)
  /// The first participant id tried (0..59); later ones follow, skipping those whose ports are
  /// held (participantPortsHeld). Default: the process id mod 60, so that a restarted process
  /// takes a fresh shared-memory port. Needs the profile's maxInitialPeersRange >= 60. -1: the
  /// library's lowest free id (for Fast DDS's own profiles).
  std::optional<int> participant_id;
};

/// Ids a participant can take on one host: below maxInitialPeersRange (64), so that unicast
/// discovery on localhost reaches them.
constexpr int kParticipantIds = 60;
/// Whether participant `id` on `domain` has shared-memory ports in use, or left by a process
/// killed with SIGKILL (their "_el" lock files in /dev/shm). Fast DDS 2.9.1 resets such a port
/// for the next participant that takes the id, but live peers keep writing into the old segment:
/// the new participant never hears from them.
bool participantPortsHeld(int domain, int id, const eprosima::fastrtps::rtps::PortParameters& ports);

/// Adds the comma-separated IPv4 addresses `peers` (e.g. $SWAP_DDS_PEERS, the other host of a
/// robot + ground station pair) to the participant's initial peers: unicast discovery.
/// Throws core::ConfigError naming a malformed address (a service exits with code 2).
void addInitialPeers(const std::string& peers, fdds::DomainParticipantQos& qos);
/// The DDS-Security identity a participant of this name uses by default: "swap_mapping" ->
/// "mapping", "swapctl" -> "operator" (see config/security/access.yaml).
std::string defaultIdentity(const std::string& participant_name);
/// Whether `identity` (a senderIdentity) is the service's own: CN=<defaultIdentity(service)>.
/// A heartbeat counts only from the identity of the service it names.
bool identityOfService(const std::string& identity, const std::string& service);
/// Loads an XML profiles file once per process; throws std::runtime_error naming the file.
void loadProfiles(const std::filesystem::path& file);
/// The profiles file that ParticipantOptions{} resolves to.
std::filesystem::path defaultProfilesFile();
/// The domain that ParticipantOptions{} resolves to ($SWAP_DOMAIN_ID, validated 0..232).
int defaultDomain();

class Participant {
 public:
  explicit Participant(const ParticipantOptions& options = {});
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  fdds::DomainParticipant& get() { return *participant_; }
  fdds::Publisher& publisher() { return *publisher_; }
  fdds::Subscriber& subscriber() { return *subscriber_; }
  int domain() const { return domain_; }

  /// Who wrote a sample: the authenticated identity of the sending participant (its certificate's
  /// subject, e.g. "CN=operator,OU=operator,O=swap", believed only when the participant's GUID
  /// prefix derives from it: see subjectMatchesGuidPrefix) when DDS-Security is on;
  /// "unverified:<claimed subject>" for a claim the prefix does not back;
  /// "unauthenticated:<participant name>" without security; "unknown" for a participant not (yet)
  /// discovered.
  std::string senderIdentity(const fdds::SampleInfo& info) const;
  /// The same for the participant of an endpoint's GUID.
  std::string identityOf(const eprosima::fastrtps::rtps::GUID_t& guid) const;
  /// Counts a sample refused on `topic` (rejections.hpp), by a Reader or by a handler's own rules
  /// (which may run later, on another thread: keep senderIdentity(info) until then).
  void reject(std::string_view topic, const std::string& sender, const std::string& why) const;
  /// True when this participant runs with DDS-Security (authentication, access control, crypto).
  bool secure() const { return secure_; }
  /// One line: DDS-Security on with the identity and its files, or off (dds/security.hpp).
  const std::string& securityState() const { return security_state_; }

  /// The topic `spec.name` (registered on first use, shared afterwards), its type registered with
  /// the safe type support (type_support.hpp).
  template <class PubSubType>
  fdds::Topic& topic(const Topic<PubSubType>& spec) {
    auto* type = new SafeTypeSupport<PubSubType>();
    if (!spec.type_name.empty()) type->setName(std::string(spec.type_name).c_str());
    return topicFor(std::string(spec.name), fdds::TypeSupport(type));
  }
  /// A topic whose samples are passed through as bytes (raw.hpp); takes `type` over.
  /// A topic whose samples are the raw bytes (dds/raw.hpp). A participant cannot hold one topic
  /// both raw and typed (Fast DDS binds the type to the topic name): std::logic_error; raw and
  /// typed endpoints of one topic need two participants.
  fdds::Topic& rawTopic(std::string_view name, fdds::TopicDataType* type) {
    return topicFor(std::string(name), fdds::TypeSupport(type), true);
  }

 private:
  fdds::Topic& topicFor(const std::string& name, fdds::TypeSupport type, bool raw = false);

  class Discovery;  // records the identities of discovered participants

  int domain_ = 0;
  bool secure_ = false;
  std::string security_state_ = "plain DDS (this participant never uses DDS-Security)";
  std::unique_ptr<Discovery> discovery_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, fdds::Topic*> topics_;
  std::map<std::string, bool> raw_topics_;  // per topic: raw bytes (true) or the typed support
};

}  // namespace swap::dds
