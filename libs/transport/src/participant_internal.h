#pragma once
/// Shared state behind a Participant handle: the DomainParticipant, its one Publisher and one
/// Subscriber (created on first use), reference-counted topics, and the discovery listener.

#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <typeindex>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include "triprtd/common/result.h"
#include "triprtd/transport/participant.h"

namespace triprtd::transport::internal {

class ParticipantCore final : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  ParticipantCore(std::string profile, std::uint32_t domain_id, std::string files);
  /// Deletes every contained entity, then the participant.
  ~ParticipantCore() override;
  ParticipantCore(const ParticipantCore&) = delete;
  ParticipantCore& operator=(const ParticipantCore&) = delete;

  /// Called once by the factory with the created participant (this object is its listener).
  void Adopt(eprosima::fastdds::dds::DomainParticipant* participant) { participant_ = participant; }

  eprosima::fastdds::dds::DomainParticipant* participant() const { return participant_; }
  const std::string& profile() const { return profile_; }
  std::uint32_t domain_id() const { return domain_id_; }
  /// The profile files loaded when this participant was made, for error messages.
  const std::string& files() const { return files_; }

  Result<eprosima::fastdds::dds::Publisher*> publisher();
  Result<eprosima::fastdds::dds::Subscriber*> subscriber();

  /// The topic `name` of `type` (registered on first use), shared between the endpoints of
  /// this participant. Every successful Acquire is matched by a Release.
  Result<eprosima::fastdds::dds::Topic*> AcquireTopic(
      const std::string& name, std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type);
  void ReleaseTopic(eprosima::fastdds::dds::Topic* topic);

  std::vector<PeerInfo> peers() const;
  bool WaitForPeers(int n, std::chrono::nanoseconds timeout) const;

  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;

 private:
  std::string profile_;
  std::uint32_t domain_id_;
  std::string files_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;

  std::mutex entities_mutex_;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  struct TopicEntry {
    eprosima::fastdds::dds::Topic* topic = nullptr;
    int users = 0;
    std::type_index data_type{typeid(void)};  // which TopicDataType class serves it (raw or typed)
  };
  std::map<std::string, TopicEntry> topics_;

  mutable std::mutex peers_mutex_;
  mutable std::condition_variable peers_changed_;
  std::map<std::string, PeerInfo> peers_;  // by GUID prefix
};

}  // namespace triprtd::transport::internal
