#include "dds/participant.hpp"

#include "core/config.hpp"
#include "core/log.hpp"
#include "dds/rejections.hpp"
#include "dds/security.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/common/Token.h>
#include <fastrtps/utils/IPLocator.h>

#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace swap::dds {

using core::envOr;

class Participant::Discovery : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
    std::lock_guard<std::mutex> lock(mutex_);
    const auto& prefix = info.info.m_guid.guidPrefix;
    if (info.status == Status::REMOVED_PARTICIPANT || info.status == Status::DROPPED_PARTICIPANT) {
      identities_.erase(prefix);
      return;
    }
    // With security on, a participant is only reported once authenticated. Its identity token
    // claims a certificate subject, which Fast DDS does not check; the GUID prefix it checked
    // against the certificate in the handshake decides whether the claim is the certificate's.
    const auto* subject =
        eprosima::fastrtps::rtps::DataHolderHelper::find_property_value(info.info.identity_token_, "dds.cert.sn");
    // Names come from the remote participant: printable and short before they reach logs and pages.
    std::array<uint8_t, 12> bytes{};
    std::copy(std::begin(prefix.value), std::end(prefix.value), bytes.begin());
    if (!subject || subject->empty()) {
      identities_[prefix] = "unauthenticated:" + printable(info.info.m_participantName.to_string());
    } else if (subjectMatchesGuidPrefix(*subject, bytes)) {
      identities_[prefix] = printable(rfc2253(*subject));
    } else {
      identities_[prefix] = "unverified:" + printable(rfc2253(*subject));
      unverified_.record("it claims " + identities_[prefix].substr(11) + ", which its GUID prefix does not derive from");
    }
  }

  void onParticipantAuthentication(fdds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::AUTHENTICATION_STATUS;
    // Fast DDS logs the reason (certificate chain, expiry, signature) just before (see security.cpp).
    if (info.status == Status::UNAUTHORIZED_PARTICIPANT) {
      std::ostringstream guid;
      guid << info.guid.guidPrefix;
      rejected_.record("participant " + guid.str() + " is ignored");
    }
  }

  static std::string printable(const std::string& s) {
    std::string out = s.substr(0, 128);
    for (auto& c : out)
      if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
    return out;
  }

  /// Fast DDS reports subjects in OpenSSL's "/O=swap/OU=operator/CN=operator" form; swap names
  /// identities as the permissions do, "CN=operator,OU=operator,O=swap".
  static std::string rfc2253(const std::string& subject) {
    if (subject.empty() || subject[0] != '/') return subject;
    std::vector<std::string> parts;
    std::stringstream in(subject.substr(1));
    for (std::string part; std::getline(in, part, '/');) parts.push_back(part);
    std::string out;
    for (auto it = parts.rbegin(); it != parts.rend(); ++it) out += (out.empty() ? "" : ",") + *it;
    return out;
  }

  std::string identity(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) const {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = identities_.find(prefix);
    return it == identities_.end() ? "unknown" : it->second;
  }

 private:
  mutable std::mutex mutex_;
  std::map<eprosima::fastrtps::rtps::GuidPrefix_t, std::string> identities_;
  core::RateLimitedWarning rejected_{"DDS-Security: a participant failed authentication", std::chrono::seconds(30)};
  core::RateLimitedWarning unverified_{"DDS-Security: a participant's claimed identity is not believed",
                                       std::chrono::seconds(30)};
};

std::string defaultIdentity(const std::string& participant_name) {
  return participant_name == "swapctl" ? "operator" : core::serviceShortName(participant_name);
}

bool identityOfService(const std::string& identity, const std::string& service) {
  return identity.rfind("CN=" + defaultIdentity(service) + ",", 0) == 0;
}

void addInitialPeers(const std::string& peers, fdds::DomainParticipantQos& qos) {
  std::stringstream list(peers);
  for (std::string address; std::getline(list, address, ',');) {
    address.erase(0, address.find_first_not_of(" \t"));
    address.erase(address.find_last_not_of(" \t") + 1);
    if (address.empty()) continue;
    eprosima::fastrtps::rtps::Locator_t locator;
    if (!eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, address) ||
        eprosima::fastrtps::rtps::IPLocator::isAny(locator))
      throw core::ConfigError("environment", "SWAP_DDS_PEERS", "'" + address + "' is not an IPv4 address");
    qos.wire_protocol().builtin.initialPeersList.push_back(locator);
  }
}

std::filesystem::path defaultProfilesFile() {
  if (const auto env = envOr("SWAP_DDS_PROFILES", ""); !env.empty()) return env;
  return core::dataFile("dds/swap_profiles.xml");
}

int defaultDomain() {
  const auto text = envOr("SWAP_DOMAIN_ID", "0");
  char* end = nullptr;
  const long domain = std::strtol(text.c_str(), &end, 10);
  // 232 is the highest domain whose UDP ports (7400 + 250 * domain + ...) stay below 65536.
  if (end == text.c_str() || *end != '\0' || domain < 0 || domain > 232)
    throw core::ConfigError("environment", "SWAP_DOMAIN_ID", "must be a whole number in [0, 232] (got '" + text + "')");
  return static_cast<int>(domain);
}

void loadProfiles(const std::filesystem::path& file) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  std::lock_guard<std::mutex> lock(mutex);
  const auto key = std::filesystem::absolute(file).string();
  if (loaded.count(key)) return;
  if (!std::filesystem::exists(file)) throw std::runtime_error("DDS profiles file not found: " + key);
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(key) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("DDS profiles file could not be parsed: " + key);
  loaded.insert(key);
}

bool participantPortsHeld(int domain, int id, const eprosima::fastrtps::rtps::PortParameters& ports) {
  const uint32_t base = ports.portBase + ports.domainIDGain * static_cast<uint32_t>(domain) +
                        ports.participantIDGain * static_cast<uint32_t>(id);
  std::error_code ec;
  for (const uint32_t port : {base + ports.offsetd1, base + ports.offsetd3})  // metatraffic, user unicast
    if (std::filesystem::exists("/dev/shm/fastrtps_port" + std::to_string(port) + "_el", ec)) return true;
  return false;
}

Participant::Participant(const ParticipantOptions& options) {
  loadProfiles(options.profiles.value_or(defaultProfilesFile()));
  domain_ = options.domain.value_or(defaultDomain());
  const auto profile = options.profile.value_or(envOr("SWAP_DDS_PARTICIPANT", "swap_participant"));

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  discovery_ = std::make_unique<Discovery>();
  const fdds::StatusMask discovery_only = fdds::StatusMask::none();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(profile, qos) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("DDS participant profile '" + profile + "' not found in the profiles file");
  qos.name(options.name);
  const auto peers = envOr("SWAP_DDS_PEERS", "");
  // The two-host profiles discover the other host by unicast only: without its address a
  // process would run alone, silently.
  if (peers.empty() && (profile == "swap_robot" || profile == "swap_ground" || profile == "swap_participant_two_hosts"))
    throw core::ConfigError("environment", "SWAP_DDS_PEERS",
                            "profile '" + profile + "' needs the other host's address (e.g. SWAP_DDS_PEERS=192.0.2.20)");
  addInitialPeers(peers, qos);
  // DDS-Security from the environment (SWAP_SECURITY, SWAP_PKI_DIR, SWAP_IDENTITY). A missing,
  // expired or foreign identity is a configuration error naming the file (exit code 2).
  auto security = options.allow_security ? securityFromEnvironment(options.identity.value_or(defaultIdentity(options.name)))
                                         : SecurityOptions{};
  if (!options.identity_from_environment && options.identity) security.identity = *options.identity;
  security.domain = domain_;
  if (security.enabled) logFastddsSecurityEvents();
  applySecurity(security, qos);
  secure_ = security.enabled;
  // The private key is in this process's memory from now on: no other process of the same user
  // (another swap service) may read it through /proc/PID/mem, /proc/PID/root or ptrace, and no
  // core dump may write it out.
  if (secure_ && prctl(PR_SET_DUMPABLE, 0, 0, 0, 0) != 0)
    spdlog::warn("DDS-Security: cannot make the process non-dumpable ({})", std::strerror(errno));
  if (options.allow_security) {
    security_state_ = describeSecurity(security);
    if (secure_) spdlog::info("{}", security_state_);
    else spdlog::warn("{}", security_state_);
  }
  // Participant ids pick the shared-memory ports. Skip those a killed process left (see
  // participantPortsHeld); if every id is held (many kills since boot), take any the library can.
  const int first = options.participant_id.value_or(static_cast<int>(getpid() % kParticipantIds));
  if (first >= 0 && qos.wire_protocol().participant_id < 0) {
    const auto& ports = qos.wire_protocol().port;
    // Under DDS-Security a failure is most likely the identity, not a taken port: few retries.
    int attempts = secure_ ? 3 : kParticipantIds;
    for (int k = 0; k < kParticipantIds && attempts > 0 && !participant_; ++k) {
      const int id = (first + k) % kParticipantIds;
      if (participantPortsHeld(domain_, id, ports)) continue;
      qos.wire_protocol().participant_id = id;
      participant_ = factory->create_participant(domain_, qos, discovery_.get(), discovery_only);
      --attempts;
    }
    qos.wire_protocol().participant_id = -1;
  }
  if (!participant_) participant_ = factory->create_participant(domain_, qos, discovery_.get(), discovery_only);
  // The identity's files were checked above (a bad one is a ConfigError, exit 2); a failure here
  // may be transient (ports, transports), so it is a setup error that a restart may fix.
  if (!participant_ && secure_)
    throw std::runtime_error("cannot create the secure DDS participant for identity '" + security.identity +
                             "' on domain " + std::to_string(domain_) + " (see the Fast DDS messages above)");
  if (!participant_)
    throw std::runtime_error("cannot create DDS participant on domain " + std::to_string(domain_) +
                             " with profile '" + profile + "'");
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw std::runtime_error("cannot create DDS publisher/subscriber");
}

Participant::~Participant() {
  if (!participant_) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

std::string Participant::senderIdentity(const fdds::SampleInfo& info) const {
  return discovery_->identity(info.sample_identity.writer_guid().guidPrefix);
}

std::string Participant::identityOf(const eprosima::fastrtps::rtps::GUID_t& guid) const {
  return discovery_->identity(guid.guidPrefix);
}

void Participant::reject(std::string_view topic, const std::string& sender, const std::string& why) const {
  Rejections::process().record(topic, sender, why);
}

fdds::Topic& Participant::topicFor(const std::string& name, fdds::TypeSupport type, bool raw) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto it = topics_.find(name); it != topics_.end()) {
    if (it->second->get_type_name() != type.get_type_name())
      throw std::logic_error("topic '" + name + "' already used with type " + it->second->get_type_name());
    // The type registered first decodes every sample of the topic: raw bytes into a typed
    // sample (or the reverse) would be read into the wrong memory.
    if (raw_topics_[name] != raw)
      throw std::logic_error("topic '" + name + "' already used " + (raw ? "typed" : "raw") +
                             " in this participant: raw and typed endpoints need two participants");
    return *it->second;
  }
  raw_topics_[name] = raw;
  if (type.register_type(participant_) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK &&
      !participant_->find_type(type.get_type_name()).get())
    throw std::runtime_error("cannot register DDS type " + type.get_type_name());
  auto* topic = participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (!topic) throw std::runtime_error("cannot create DDS topic '" + name + "'");
  topics_[name] = topic;
  return *topic;
}

}  // namespace swap::dds
