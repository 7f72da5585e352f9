#include "triprtd/transport/participant.h"

#include <chrono>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "support/dds_fixtures.h"

namespace triprtd::transport {
namespace {

using testing::dds::LoadProfiles;
using testing::dds::MakeParticipant;
using testing::dds::ProfilesFile;
using testing::dds::TestDomainId;

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(TransportParticipantTest, CreatesEveryParticipantProfileOfTheProjectFile) {
  const ParticipantFactory factory = LoadProfiles();
  for (const char* profile : {kLoopbackUdpProfile, kShmProfile}) {
    auto participant = factory.Create(profile, TestDomainId());
    ASSERT_TRUE(participant) << participant.error().message;
    EXPECT_EQ(participant->profile(), profile);
    EXPECT_EQ(participant->domain_id(), TestDomainId());
    EXPECT_EQ(participant->get()->get_domain_id(), TestDomainId());
  }
}

TEST(TransportParticipantTest, LoadingTheSameFileTwiceIsFine) {
  ASSERT_TRUE(ParticipantFactory::Load({ProfilesFile()}));
  ASSERT_TRUE(ParticipantFactory::Load({ProfilesFile()}));
}

TEST(TransportParticipantTest,
     DefaultProfilesFileIsTheSourceTreeOneUnlessTheEnvironmentSaysOtherwise) {
  unsetenv("TRIPRTD_DDS_PROFILES");
  EXPECT_TRUE(DefaultProfilesFile().string().ends_with("deploy/dds/profiles.xml"))
      << DefaultProfilesFile();
  EXPECT_TRUE(std::filesystem::exists(DefaultProfilesFile())) << DefaultProfilesFile();
  setenv("TRIPRTD_DDS_PROFILES", "/somewhere/site.xml", 1);
  EXPECT_EQ(DefaultProfilesFile(), "/somewhere/site.xml");
  unsetenv("TRIPRTD_DDS_PROFILES");
}

TEST(TransportParticipantTest, RefusesAnUnknownProfileNamingItAndTheFile) {
  const ParticipantFactory factory = LoadProfiles();
  auto participant = factory.Create("no_such_profile", TestDomainId());
  ASSERT_FALSE(participant);
  EXPECT_TRUE(Contains(participant.error().message, "no_such_profile"))
      << participant.error().message;
  EXPECT_TRUE(Contains(participant.error().message, ProfilesFile().string()))
      << participant.error().message;
}

TEST(TransportParticipantTest, RefusesAMalformedFileNamingIt) {
  const auto file = testing::dds::WriteTempFile(
      "malformed.xml",
      "<?xml version=\"1.0\"?>\n<dds><profiles><participant profile_name=\"x\">\n");
  auto factory = ParticipantFactory::Load({ProfilesFile(), file});
  ASSERT_FALSE(factory);
  EXPECT_TRUE(Contains(factory.error().message, file.string())) << factory.error().message;
  std::filesystem::remove(file);
}

TEST(TransportParticipantTest, RefusesAnUnknownElementNamingTheFile) {
  const auto file = testing::dds::WriteTempFile(
      "unknown_element.xml",
      "<?xml version=\"1.0\"?>\n<dds "
      "xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\">"
      "<profiles><participant profile_name=\"typo_profile\"><rtps><useBuiltinTransport>false"
      "</useBuiltinTransport></rtps></participant></profiles></dds>\n");
  auto factory = ParticipantFactory::Load({file});
  ASSERT_FALSE(factory);
  EXPECT_TRUE(Contains(factory.error().message, file.string())) << factory.error().message;
  std::filesystem::remove(file);
}

TEST(TransportParticipantTest, RefusesAMissingFileNamingIt) {
  auto factory = ParticipantFactory::Load({"/nonexistent_for_triprtd/profiles.xml"});
  ASSERT_FALSE(factory);
  EXPECT_TRUE(Contains(factory.error().message, "/nonexistent_for_triprtd/profiles.xml"))
      << factory.error().message;
}

TEST(TransportParticipantTest, RefusesADomainIdOutOfRange) {
  const ParticipantFactory factory = LoadProfiles();
  auto participant = factory.Create(kLoopbackUdpProfile, kMaxDomainId + 1);
  ASSERT_FALSE(participant);
  EXPECT_TRUE(Contains(participant.error().message, "233")) << participant.error().message;
}

// The network rule, checked on what the participants announce to each other (the final
// locators, after Fast DDS filled in ports), not only on the profile.
TEST(TransportParticipantTest, LoopbackProfileIsUnicastOnLoopbackOnly) {
  const ParticipantFactory factory = LoadProfiles();
  const std::set<std::string> sockets_before = testing::dds::OwnUdpSocketAddresses();
  const int memberships_before = testing::dds::MulticastMemberships();
  const auto start = std::chrono::steady_clock::now();
  Participant a = MakeParticipant(factory);
  Participant b = MakeParticipant(factory);
  ASSERT_TRUE(a.WaitForPeers(1, testing::dds::kTimeout));
  ASSERT_TRUE(b.WaitForPeers(1, testing::dds::kTimeout));
  testing::dds::ReportMeasured(
      "loopback_discovery_ms",
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());

  // Every socket the participants opened is bound to 127.0.0.1 (Fast DDS's default binds
  // 0.0.0.0 and joins 239.255.0.1 on every interface).
  int new_sockets = 0;
  for (const std::string& address : testing::dds::OwnUdpSocketAddresses()) {
    if (sockets_before.contains(address)) continue;
    ++new_sockets;
    EXPECT_TRUE(address.starts_with("127.0.0.1:")) << address;
  }
  EXPECT_GE(new_sockets, 4);  // metatraffic and user unicast of each participant at least
  EXPECT_EQ(testing::dds::MulticastMemberships(), memberships_before);

  for (const Participant* p : {&a, &b}) {
    const auto& qos = p->get()->get_qos();
    EXPECT_FALSE(qos.transport().use_builtin_transports);
    EXPECT_EQ(qos.transport().user_transports.size(), 1u);
    const auto& builtin = qos.wire_protocol().builtin;
    EXPECT_TRUE(builtin.metatrafficMulticastLocatorList.empty());
    EXPECT_TRUE(qos.wire_protocol().default_multicast_locator_list.empty());
    const std::vector<PeerInfo> peers = p->peers();
    ASSERT_EQ(peers.size(), 1u);
    const PeerInfo& peer = peers[0];
    EXPECT_TRUE(peer.metatraffic_multicast.empty()) << peer.metatraffic_multicast[0];
    EXPECT_TRUE(peer.default_multicast.empty()) << peer.default_multicast[0];
    ASSERT_FALSE(peer.metatraffic_unicast.empty());
    ASSERT_FALSE(peer.default_unicast.empty());
    for (const auto* list : {&peer.metatraffic_unicast, &peer.default_unicast}) {
      for (const std::string& locator : *list) {
        EXPECT_TRUE(Contains(locator, "UDPv4:[127.0.0.1]:")) << locator;
      }
    }
  }
}

// maxInitialPeersRange must cover every participant id on the host.
TEST(TransportParticipantTest, SixteenLoopbackParticipantsDiscoverEachOther) {
  const ParticipantFactory factory = LoadProfiles();
  constexpr int kCount = 16;
  const auto start = std::chrono::steady_clock::now();
  std::vector<Participant> participants;
  for (int i = 0; i < kCount; ++i) participants.push_back(MakeParticipant(factory));
  for (const Participant& p : participants)
    ASSERT_TRUE(p.WaitForPeers(kCount - 1, testing::dds::kTimeout));
  testing::dds::ReportMeasured(
      "loopback_discovery_16_participants_ms",
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
}

// A participant answers a newcomer only with its next periodic announcement (Fast DDS 2.9.1),
// so the profile's 1 s period bounds how late a restarted service is discovered.
TEST(TransportParticipantTest, ALateParticipantIsDiscoveredWithinTheAnnouncementPeriod) {
  const ParticipantFactory factory = LoadProfiles();
  Participant early = MakeParticipant(factory);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // past its initial announcements
  const auto start = std::chrono::steady_clock::now();
  Participant late = MakeParticipant(factory);
  ASSERT_TRUE(late.WaitForPeers(1, std::chrono::milliseconds(2500)));
  ASSERT_TRUE(early.WaitForPeers(1, std::chrono::milliseconds(2500)));
  testing::dds::ReportMeasured(
      "late_joiner_discovery_ms",
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
}

TEST(TransportParticipantTest, ShmParticipantsDiscoverEachOther) {
  const ParticipantFactory factory = LoadProfiles();
  const auto start = std::chrono::steady_clock::now();
  Participant a = MakeParticipant(factory, kShmProfile);
  Participant b = MakeParticipant(factory, kShmProfile);
  ASSERT_TRUE(a.WaitForPeers(1, testing::dds::kTimeout));
  ASSERT_TRUE(b.WaitForPeers(1, testing::dds::kTimeout));
  testing::dds::ReportMeasured(
      "shm_discovery_ms",
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  const std::vector<PeerInfo> peers = a.peers();
  ASSERT_EQ(peers.size(), 1u);
  ASSERT_FALSE(peers[0].metatraffic_unicast.empty());
  for (const std::string& locator : peers[0].metatraffic_unicast)
    EXPECT_TRUE(Contains(locator, "SHM")) << locator;
}

// The template is valid once filled in: here with loopback as "the network".
TEST(TransportParticipantTest, MultiHostTemplateWorksWhenFilledIn) {
  std::string text =
      testing::dds::Slurp(testing::dds::SourceDir() / "deploy" / "dds" / "multi_host.xml.in");
  ASSERT_TRUE(Contains(text, "@HOST_ADDRESS@"));
  ASSERT_TRUE(Contains(text, "@PEER_ADDRESS@"));
  text = testing::dds::ReplaceAll(text, "@HOST_ADDRESS@", "127.0.0.1");
  text = testing::dds::ReplaceAll(text, "@PEER_ADDRESS@", "127.0.0.1");
  const auto file = testing::dds::WriteTempFile("multi_host.xml", text);
  auto factory = ParticipantFactory::Load({ProfilesFile(), file});
  ASSERT_TRUE(factory) << factory.error().message;
  auto a = factory->Create("multi_host_udp", TestDomainId());
  auto b = factory->Create("multi_host_udp", TestDomainId());
  ASSERT_TRUE(a && b);
  ASSERT_TRUE(a->WaitForPeers(1, testing::dds::kTimeout));
  EXPECT_TRUE(a->peers()[0].metatraffic_multicast.empty());
  std::filesystem::remove(file);
}

// Filled with dummy paths the security template must parse and carry the three plugins;
// creating a participant needs real certificates (the security issue).
TEST(TransportParticipantTest, SecurityTemplateParsesWithThePlugins) {
  std::string text =
      testing::dds::Slurp(testing::dds::SourceDir() / "deploy" / "dds" / "security.xml.in");
  for (const char* placeholder : {"@IDENTITY_CA@", "@IDENTITY_CERT@", "@PRIVATE_KEY@",
                                  "@PERMISSIONS_CA@", "@GOVERNANCE@", "@PERMISSIONS@"}) {
    ASSERT_TRUE(Contains(text, placeholder)) << placeholder;
    text = testing::dds::ReplaceAll(text, placeholder, "/nonexistent/security/file.pem");
  }
  const auto file = testing::dds::WriteTempFile("security.xml", text);
  ASSERT_TRUE(ParticipantFactory::Load({ProfilesFile(), file}));
  eprosima::fastdds::dds::DomainParticipantQos qos;
  ASSERT_EQ(eprosima::fastdds::dds::DomainParticipantFactory::get_instance()
                ->get_participant_qos_from_profile("secure_loopback_udp", qos),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  std::map<std::string, std::string> properties;
  for (const auto& property : qos.properties().properties())
    properties[property.name()] = property.value();
  EXPECT_EQ(properties["dds.sec.auth.plugin"], "builtin.PKI-DH");
  EXPECT_EQ(properties["dds.sec.access.plugin"], "builtin.Access-Permissions");
  EXPECT_EQ(properties["dds.sec.crypto.plugin"], "builtin.AES-GCM-GMAC");
  EXPECT_EQ(properties["dds.sec.auth.builtin.PKI-DH.identity_ca"],
            "file:///nonexistent/security/file.pem");
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace triprtd::transport
