#pragma once
/// DomainParticipants created only from the project's XML profiles (DESIGN.md §5, network
/// rule): never from PARTICIPANT_QOS_DEFAULT, whose built-in transports multicast out of every
/// interface. Expected failures (missing or malformed file, unknown profile, bad domain id)
/// are values naming the file and profile.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "triprtd/common/result.h"

namespace eprosima::fastdds::dds {
class DomainParticipant;
}

namespace triprtd::transport {

namespace internal {
class ParticipantCore;
}

/// The default participant profile: UDPv4 on 127.0.0.1 only, unicast discovery.
inline constexpr const char* kLoopbackUdpProfile = "loopback_udp";
/// Shared memory only (same host).
inline constexpr const char* kShmProfile = "shm";
/// Largest domain id whose RTPS ports (7400 + 250·domain + …) fit in 16 bits.
inline constexpr std::uint32_t kMaxDomainId = 232;

/// The profiles file used when the caller names none: $TRIPRTD_DDS_PROFILES if set, else
/// deploy/dds/profiles.xml in the source tree this library was built from.
std::filesystem::path DefaultProfilesFile();

/// A participant found by discovery, with the locators it announced ("UDPv4:[127.0.0.1]:7410").
struct PeerInfo {
  std::string name;
  std::string guid_prefix;
  std::vector<std::string> metatraffic_unicast;
  std::vector<std::string> metatraffic_multicast;
  std::vector<std::string> default_unicast;
  std::vector<std::string> default_multicast;
};

/// Shared handle to one DomainParticipant. The participant and everything it contains are
/// deleted when the last handle and the last Writer/Reader/HealthPublisher made from it go.
class Participant {
 public:
  std::uint32_t domain_id() const;
  const std::string& profile() const;
  /// Participants discovered so far (those that left are removed).
  std::vector<PeerInfo> peers() const;
  /// Waits until at least `n` other participants are discovered; false on timeout.
  bool WaitForPeers(int n, std::chrono::nanoseconds timeout) const;
  /// The Fast DDS entity, for service glue that needs more than this library offers.
  eprosima::fastdds::dds::DomainParticipant* get() const;

  const std::shared_ptr<internal::ParticipantCore>& core() const { return core_; }

 private:
  friend class ParticipantFactory;
  explicit Participant(std::shared_ptr<internal::ParticipantCore> core) : core_(std::move(core)) {}
  std::shared_ptr<internal::ParticipantCore> core_;
};

/// Loads XML profile files into Fast DDS (whose profile registry is process-wide) and creates
/// participants from named participant profiles in them.
class ParticipantFactory {
 public:
  /// Loads `files` in order (typically profiles.xml, then a site file such as a filled-in
  /// multi_host.xml). Fails naming the file that is missing or that Fast DDS rejects.
  static Result<ParticipantFactory> Load(std::vector<std::filesystem::path> files);
  /// Loads DefaultProfilesFile().
  static Result<ParticipantFactory> LoadDefault();

  /// A participant on `domain_id` (≤ kMaxDomainId) from the participant profile `profile`.
  Result<Participant> Create(const std::string& profile, std::uint32_t domain_id) const;

  const std::vector<std::filesystem::path>& files() const { return files_; }

 private:
  explicit ParticipantFactory(std::vector<std::filesystem::path> files)
      : files_(std::move(files)) {}
  std::vector<std::filesystem::path> files_;
};

}  // namespace triprtd::transport
