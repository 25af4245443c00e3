#include "dds/participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <unistd.h>

#include <cstdlib>
#include <set>
#include <stdexcept>

namespace swap::dds {

namespace {

std::string envOr(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : fallback;
}

}  // namespace

std::filesystem::path defaultProfilesFile() {
  return envOr("SWAP_DDS_PROFILES", std::string(SWAP_SOURCE_DIR) + "/config/dds/swap_profiles.xml");
}

int defaultDomain() {
  const auto text = envOr("SWAP_DOMAIN_ID", "0");
  char* end = nullptr;
  const long domain = std::strtol(text.c_str(), &end, 10);
  // 232 is the highest domain whose UDP ports (7400 + 250 * domain + ...) stay below 65536.
  if (end == text.c_str() || *end != '\0' || domain < 0 || domain > 232)
    throw std::runtime_error("SWAP_DOMAIN_ID must be a whole number in [0, 232] (got '" + text + "')");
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

Participant::Participant(const ParticipantOptions& options) {
  loadProfiles(options.profiles.value_or(defaultProfilesFile()));
  domain_ = options.domain.value_or(defaultDomain());
  const auto profile = options.profile.value_or(envOr("SWAP_DDS_PARTICIPANT", "swap_participant"));

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(profile, qos) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("DDS participant profile '" + profile + "' not found in the profiles file");
  qos.name(options.name);
  // Participant ids pick the shared-memory port. A process killed with SIGKILL leaves its port
  // behind, and a restarted process that reuses the lowest free id (the library default) may then
  // never receive (Fast DDS 2.9.1). Starting from an id derived from the process id makes a
  // restarted process take a fresh port; ids stay below maxInitialPeersRange (64) so unicast
  // discovery finds them.
  if (options.pid_participant_id && qos.wire_protocol().participant_id < 0) {
    const int first = static_cast<int>(getpid() % 60);
    for (int attempt = 0; attempt < 60 && !participant_; ++attempt) {
      qos.wire_protocol().participant_id = (first + attempt) % 60;
      participant_ = factory->create_participant(domain_, qos);
    }
    qos.wire_protocol().participant_id = -1;
  }
  if (!participant_) participant_ = factory->create_participant(domain_, qos);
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

fdds::Topic& Participant::topicFor(const std::string& name, fdds::TypeSupport type) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto it = topics_.find(name); it != topics_.end()) {
    if (it->second->get_type_name() != type.get_type_name())
      throw std::logic_error("topic '" + name + "' already used with type " + it->second->get_type_name());
    return *it->second;
  }
  if (type.register_type(participant_) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK &&
      !participant_->find_type(type.get_type_name()).get())
    throw std::runtime_error("cannot register DDS type " + type.get_type_name());
  auto* topic = participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (!topic) throw std::runtime_error("cannot create DDS topic '" + name + "'");
  topics_[name] = topic;
  return *topic;
}

}  // namespace swap::dds
