// A clean shutdown leaves nothing in /dev/shm (DESIGN.md §5: a killed participant does).
// Other test processes may create and remove segments meanwhile, so the check is about the
// segments this process mapped, plus their lock and semaphore companions.

#include <set>
#include <string>

#include <gtest/gtest.h>

#include "sample_values.h"
#include "support/dds_fixtures.h"
#include "triprtd/transport/endpoint.h"

namespace triprtd::transport {
namespace {

using testing::dds::kTimeout;
using testing::dds::LoadProfiles;
using testing::dds::MakeParticipant;
using testing::dds::MakeSample;

// Segments (and companions) that appeared since `before` and belong to a segment in `mapped`.
std::set<std::string> Ours(const std::set<std::string>& before, const std::set<std::string>& mapped,
                           const std::set<std::string>& now) {
  std::set<std::string> out;
  for (const std::string& name : now) {
    if (before.contains(name)) continue;
    for (const std::string& m : mapped) {
      if (name == m || name.starts_with(m + "_") || name == "sem." + m + "_mutex") out.insert(name);
    }
  }
  return out;
}

void ExchangeOneSample(const Participant& a, const Participant& b) {
  auto writer = Writer<KneeTorque>::Create(a);
  auto reader = Reader<KneeTorque>::Create(b);
  ASSERT_TRUE(writer && reader);
  ASSERT_TRUE(writer->WaitForMatched(1, kTimeout));
  ASSERT_TRUE(writer->Write(MakeSample<KneeTorque>()));
  ASSERT_TRUE(reader->WaitFor(kTimeout));
  EXPECT_EQ(reader->Take().size(), 1u);
}

TEST(TransportShmTest, ShutdownRemovesTheSegmentsOfThisProcesssParticipants) {
  const std::set<std::string> before = testing::dds::ShmEntries();
  std::set<std::string> mapped;
  std::set<std::string> while_alive;
  {
    const ParticipantFactory factory = LoadProfiles();
    Participant a = MakeParticipant(factory, kShmProfile);
    Participant b = MakeParticipant(factory, kShmProfile);
    ExchangeOneSample(a, b);
    mapped = testing::dds::ShmMappedBySelf();
    while_alive = testing::dds::ShmEntries();
  }
  const std::set<std::string> ours_alive = Ours(before, mapped, while_alive);
  ASSERT_FALSE(ours_alive.empty()) << "the SHM participants mapped no /dev/shm segment?";
  std::cout << "[ measured ] shm_segments_while_alive = " << ours_alive.size() << std::endl;
  const std::set<std::string> left = Ours(before, mapped, testing::dds::ShmEntries());
  for (const std::string& name : left) ADD_FAILURE() << "left in /dev/shm: " << name;
}

// Loopback UDP with data sharing off uses no shared memory at all.
TEST(TransportShmTest, LoopbackUdpMapsNoSharedMemory) {
  const ParticipantFactory factory = LoadProfiles();
  const std::set<std::string> mapped_before = testing::dds::ShmMappedBySelf();
  Participant a = MakeParticipant(factory);
  Participant b = MakeParticipant(factory);
  ExchangeOneSample(a, b);
  for (const std::string& name : testing::dds::ShmMappedBySelf()) {
    EXPECT_TRUE(mapped_before.contains(name)) << "mapped: /dev/shm/" << name;
  }
}

}  // namespace
}  // namespace triprtd::transport
