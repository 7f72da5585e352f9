#include "triprtd/transport/participant.h"

#include <cstdlib>
#include <memory>
#include <mutex>
#include <sstream>

#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutConsumer.hpp>

#include "participant_internal.h"

namespace triprtd::transport {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

std::string Joined(const std::vector<std::filesystem::path>& files) {
  std::string out;
  for (const auto& f : files) out += (out.empty() ? "" : ", ") + f.string();
  return out;
}

std::vector<std::string> ToStrings(
    const eprosima::fastrtps::ResourceLimitedVector<rtps::Locator_t>& locators) {
  std::vector<std::string> out;
  for (const auto& locator : locators) {
    std::ostringstream s;
    s << locator;
    out.push_back(s.str());
  }
  return out;
}

// While profiles load, Fast DDS's log (its XML parser's reasons, several colored lines) goes
// here instead of the terminal, so a refusal is one line that quotes them.
class CapturingConsumer : public dds::LogConsumer {
 public:
  explicit CapturingConsumer(std::shared_ptr<std::vector<std::string>> out)
      : out_(std::move(out)) {}
  void Consume(const dds::Log::Entry& entry) override {
    const std::lock_guard lock(mutex_);
    out_->push_back(entry.message);
  }

 private:
  std::mutex mutex_;
  std::shared_ptr<std::vector<std::string>> out_;
};

class CapturedLog {
 public:
  CapturedLog() : lines_(std::make_shared<std::vector<std::string>>()) {
    dds::Log::Flush();
    dds::Log::ClearConsumers();
    dds::Log::RegisterConsumer(std::make_unique<CapturingConsumer>(lines_));
  }
  ~CapturedLog() {
    dds::Log::Flush();
    dds::Log::ClearConsumers();
    dds::Log::RegisterConsumer(std::make_unique<dds::StdoutConsumer>());  // Fast DDS's default
  }
  // What Fast DDS said so far, "; "-joined.
  std::string Text() const {
    dds::Log::Flush();
    std::string out;
    for (const std::string& line : *lines_) out += (out.empty() ? "" : "; ") + line;
    return out;
  }

 private:
  std::shared_ptr<std::vector<std::string>> lines_;
};

}  // namespace

std::filesystem::path DefaultProfilesFile() {
  if (const char* env = std::getenv("TRIPRTD_DDS_PROFILES"); env != nullptr && *env != '\0') {
    return env;
  }
  return TRIPRTD_DEFAULT_DDS_PROFILES;
}

// ---- Participant ----

std::uint32_t Participant::domain_id() const { return core_->domain_id(); }
const std::string& Participant::profile() const { return core_->profile(); }
std::vector<PeerInfo> Participant::peers() const { return core_->peers(); }
bool Participant::WaitForPeers(int n, std::chrono::nanoseconds timeout) const {
  return core_->WaitForPeers(n, timeout);
}
dds::DomainParticipant* Participant::get() const { return core_->participant(); }

// ---- ParticipantFactory ----

Result<ParticipantFactory> ParticipantFactory::Load(std::vector<std::filesystem::path> files) {
  if (files.empty()) return Fail("DDS profiles: no profile file given");
  auto* factory = dds::DomainParticipantFactory::get_instance();
  for (const auto& file : files) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) {
      return Fail(file.string() + ": no such DDS profiles file");
    }
    // Fast DDS parses a file once per process and answers OK when it is loaded again.
    const CapturedLog log;
    if (factory->load_XML_profiles_file(file.string()) != ReturnCode_t::RETCODE_OK) {
      const std::string said = log.Text();
      return Fail(file.string() +
                  ": Fast DDS rejected these XML profiles (malformed XML, an unknown element or "
                  "value, or a profile name another file already defined)" +
                  (said.empty() ? "" : ": " + said));
    }
  }
  return ParticipantFactory(std::move(files));
}

Result<ParticipantFactory> ParticipantFactory::LoadDefault() {
  return Load({DefaultProfilesFile()});
}

Result<Participant> ParticipantFactory::Create(const std::string& profile,
                                               std::uint32_t domain_id) const {
  if (domain_id > kMaxDomainId) {
    return Fail("DDS domain id " + std::to_string(domain_id) + " out of range [0, " +
                std::to_string(kMaxDomainId) + "] (profile '" + profile + "')");
  }
  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    return Fail("DDS participant profile '" + profile + "' not found in " + Joined(files_));
  }
  auto core = std::make_shared<internal::ParticipantCore>(profile, domain_id, Joined(files_));
  // The core is the listener, for discovery only: StatusMask::none() leaves endpoint statuses
  // to the endpoints' own listeners (on_participant_discovery is not masked).
  dds::DomainParticipant* participant = factory->create_participant_with_profile(
      domain_id, profile, core.get(), dds::StatusMask::none());
  if (participant == nullptr) {
    return Fail("DDS participant from profile '" + profile + "' (" + Joined(files_) +
                ") on domain " + std::to_string(domain_id) +
                ": Fast DDS could not create it (its log says why)");
  }
  core->Adopt(participant);
  return Participant(std::move(core));
}

// ---- ParticipantCore ----

namespace internal {

ParticipantCore::ParticipantCore(std::string profile, std::uint32_t domain_id, std::string files)
    : profile_(std::move(profile)), domain_id_(domain_id), files_(std::move(files)) {}

ParticipantCore::~ParticipantCore() {
  if (participant_ == nullptr) return;
  participant_->set_listener(nullptr);  // no discovery callbacks into a half-destroyed listener
  // Endpoints are gone (they hold this core); what is left is the publisher, subscriber and
  // any topic, which delete_contained_entities removes. Deleting the participant releases its
  // sockets and /dev/shm segments.
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

Result<dds::Publisher*> ParticipantCore::publisher() {
  std::lock_guard lock(entities_mutex_);
  if (publisher_ == nullptr)
    publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  if (publisher_ == nullptr)
    return Fail("DDS: could not create a publisher (profile '" + profile_ + "')");
  return publisher_;
}

Result<dds::Subscriber*> ParticipantCore::subscriber() {
  std::lock_guard lock(entities_mutex_);
  if (subscriber_ == nullptr)
    subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (subscriber_ == nullptr)
    return Fail("DDS: could not create a subscriber (profile '" + profile_ + "')");
  return subscriber_;
}

Result<dds::Topic*> ParticipantCore::AcquireTopic(const std::string& name,
                                                  std::unique_ptr<dds::TopicDataType> type) {
  const dds::TopicDataType& instance = *type;
  const std::type_index data_type(typeid(instance));
  dds::TypeSupport support(type.release());
  std::lock_guard lock(entities_mutex_);
  auto it = topics_.find(name);
  if (it != topics_.end()) {
    if (it->second.topic->get_type_name() != support.get_type_name()) {
      return Fail("DDS topic '" + name + "' already has type " + it->second.topic->get_type_name() +
                  ", not " + support.get_type_name());
    }
    if (it->second.data_type != data_type) {
      // Same type name, other serialisation (a raw endpoint beside a typed one): the topic's
      // registered TopicDataType would hand this endpoint samples of the wrong C++ type.
      return Fail("DDS topic '" + name + "': raw and typed endpoints of " +
                  support.get_type_name() +
                  " cannot share a participant; use a second participant");
    }
    ++it->second.users;
    return it->second.topic;
  }
  if (support.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    return Fail("DDS topic '" + name + "': could not register type " + support.get_type_name());
  }
  dds::Topic* topic =
      participant_->create_topic(name, support.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) {
    return Fail("DDS topic '" + name + "' (type " + support.get_type_name() +
                "): could not create it");
  }
  topics_[name] = TopicEntry{topic, 1, data_type};
  return topic;
}

void ParticipantCore::ReleaseTopic(dds::Topic* topic) {
  std::lock_guard lock(entities_mutex_);
  for (auto it = topics_.begin(); it != topics_.end(); ++it) {
    if (it->second.topic != topic) continue;
    if (--it->second.users == 0) {
      participant_->delete_topic(topic);
      topics_.erase(it);
    }
    return;
  }
}

std::vector<PeerInfo> ParticipantCore::peers() const {
  std::lock_guard lock(peers_mutex_);
  std::vector<PeerInfo> out;
  out.reserve(peers_.size());
  for (const auto& [guid, peer] : peers_) out.push_back(peer);
  return out;
}

bool ParticipantCore::WaitForPeers(int n, std::chrono::nanoseconds timeout) const {
  std::unique_lock lock(peers_mutex_);
  return peers_changed_.wait_for(lock, timeout,
                                 [&] { return static_cast<int>(peers_.size()) >= n; });
}

void ParticipantCore::on_participant_discovery(dds::DomainParticipant* /*participant*/,
                                               rtps::ParticipantDiscoveryInfo&& info) {
  std::ostringstream guid;
  guid << info.info.m_guid.guidPrefix;
  std::lock_guard lock(peers_mutex_);
  switch (info.status) {
    case rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT:
    case rtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT: {
      PeerInfo peer;
      peer.name = info.info.m_participantName.to_string();
      peer.guid_prefix = guid.str();
      peer.metatraffic_unicast = ToStrings(info.info.metatraffic_locators.unicast);
      peer.metatraffic_multicast = ToStrings(info.info.metatraffic_locators.multicast);
      peer.default_unicast = ToStrings(info.info.default_locators.unicast);
      peer.default_multicast = ToStrings(info.info.default_locators.multicast);
      peers_[peer.guid_prefix] = std::move(peer);
      break;
    }
    default:  // removed, dropped (and, with security, ignored)
      peers_.erase(guid.str());
      break;
  }
  peers_changed_.notify_all();
}

}  // namespace internal
}  // namespace triprtd::transport
