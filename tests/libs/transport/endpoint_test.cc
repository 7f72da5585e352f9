#include "triprtd/transport/endpoint.h"

#include <chrono>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "sample_values.h"
#include "support/dds_fixtures.h"

namespace triprtd::transport {
namespace {

using testing::dds::kTimeout;
using testing::dds::LoadProfiles;
using testing::dds::MakeParticipant;
using testing::dds::MakeSample;

// Writes until the reader has a sample (best effort may drop the first one) and returns it.
template <typename T>
std::optional<T> SendOne(Writer<T>& writer, Reader<T>& reader, const T& sample) {
  for (int attempt = 0; attempt < 20; ++attempt) {
    if (!writer.Write(sample)) return std::nullopt;
    if (reader.WaitFor(std::chrono::milliseconds(500))) {
      auto received = reader.Take();
      if (!received.empty()) return received.front();
    }
  }
  return std::nullopt;
}

template <typename T>
void ExpectRoundTrip(const std::string& profile) {
  const ParticipantFactory factory = LoadProfiles();
  Participant a = MakeParticipant(factory, profile);
  Participant b = MakeParticipant(factory, profile);
  auto writer = Writer<T>::Create(a);
  ASSERT_TRUE(writer) << writer.error().message;
  auto reader = Reader<T>::Create(b);
  ASSERT_TRUE(reader) << reader.error().message;
  EXPECT_EQ(writer->topic(), TopicTraits<T>::kTopic);
  ASSERT_TRUE(writer->WaitForMatched(1, kTimeout));
  ASSERT_TRUE(reader->WaitForMatched(1, kTimeout));
  EXPECT_EQ(writer->matched(), 1);
  const T sent = MakeSample<T>();
  const std::optional<T> received = SendOne(*writer, *reader, sent);
  ASSERT_TRUE(received.has_value()) << "nothing received on " << writer->topic();
  EXPECT_TRUE(*received == sent) << "fields differ after the round trip on " << writer->topic();
}

template <typename T>
class TransportEndpointTypedTest : public ::testing::Test {};

using testing::dds::WireTypes;
TYPED_TEST_SUITE(TransportEndpointTypedTest, WireTypes);

TYPED_TEST(TransportEndpointTypedTest, RoundTripsEveryFieldOverLoopbackUdp) {
  ExpectRoundTrip<TypeParam>(kLoopbackUdpProfile);
}

TEST(TransportEndpointTest, RoundTripsOverShm) { ExpectRoundTrip<PlanResult>(kShmProfile); }

TEST(TransportEndpointTest, RefusesAnUnknownQosProfileNamingIt) {
  const ParticipantFactory factory = LoadProfiles();
  Participant a = MakeParticipant(factory);
  auto writer = Writer<KneeTorque>::Create(a, {.topic = "", .qos_profile = "no_such_qos"});
  ASSERT_FALSE(writer);
  EXPECT_NE(writer.error().message.find("no_such_qos"), std::string::npos)
      << writer.error().message;
  EXPECT_NE(writer.error().message.find("KneeTorque"), std::string::npos) << writer.error().message;
  auto reader = Reader<KneeTorque>::Create(a, {.topic = "", .qos_profile = "no_such_qos"});
  ASSERT_FALSE(reader);
  EXPECT_NE(reader.error().message.find("no_such_qos"), std::string::npos)
      << reader.error().message;
}

// Fast DDS 2.9 would send a sequence beyond its bound: the check is the Writer's.
TEST(TransportEndpointTest, RefusesASequenceBeyondItsIdlBound) {
  const ParticipantFactory factory = LoadProfiles();
  Participant a = MakeParticipant(factory);
  auto writer = Writer<PlanResult>::Create(a);
  ASSERT_TRUE(writer);
  PlanResult result = MakeSample<PlanResult>();
  result.feasible(std::vector<Interval>(16));
  EXPECT_TRUE(writer->Write(result));
  result.feasible(std::vector<Interval>(17));  // sequence<Interval, 16>
  auto refused = writer->Write(result);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("feasible has 17 > 16"), std::string::npos)
      << refused.error().message;
  EXPECT_NE(refused.error().message.find("PlanResult"), std::string::npos)
      << refused.error().message;
}

TEST(TransportEndpointTest, EndpointsOfOneParticipantShareTheTopic) {
  const ParticipantFactory factory = LoadProfiles();
  Participant a = MakeParticipant(factory);
  Participant b = MakeParticipant(factory);
  auto writer = Writer<KneeCommand>::Create(a);
  auto first = Reader<KneeCommand>::Create(b);
  auto second = Reader<KneeCommand>::Create(b);
  ASSERT_TRUE(writer && first && second);
  ASSERT_TRUE(writer->WaitForMatched(2, kTimeout));
  ASSERT_TRUE(writer->Write(MakeSample<KneeCommand>()));
  for (auto* reader : {&*first, &*second}) {
    ASSERT_TRUE(reader->WaitFor(kTimeout));
    EXPECT_EQ(reader->Take().size(), 1u);
  }
}

TEST(TransportEndpointTest, WaitForTimesOutWithoutData) {
  const ParticipantFactory factory = LoadProfiles();
  Participant a = MakeParticipant(factory);
  auto reader = Reader<TrialOutcome>::Create(a);
  ASSERT_TRUE(reader);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(reader->WaitFor(std::chrono::milliseconds(100)));
  EXPECT_GE(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(90));
  EXPECT_TRUE(reader->Take().empty());
}

TEST(TransportEndpointTest, MatchedCountFallsWhenTheReaderGoes) {
  const ParticipantFactory factory = LoadProfiles();
  Participant a = MakeParticipant(factory);
  Participant b = MakeParticipant(factory);
  auto writer = Writer<PlanRequest>::Create(a);
  ASSERT_TRUE(writer);
  {
    auto reader = Reader<PlanRequest>::Create(b);
    ASSERT_TRUE(reader);
    ASSERT_TRUE(writer->WaitForMatched(1, kTimeout));
  }
  const auto deadline = std::chrono::steady_clock::now() + kTimeout;
  while (writer->matched() > 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(writer->matched(), 0);
}

// Keyed by worker: results from several workers do not displace each other at the reader.
TEST(TransportEndpointTest, PlanResultsOfDifferentWorkersAreSeparateInstances) {
  const ParticipantFactory factory = LoadProfiles();
  Participant a = MakeParticipant(factory);
  Participant b = MakeParticipant(factory);
  auto writer = Writer<PlanResult>::Create(a);
  auto reader = Reader<PlanResult>::Create(b);
  ASSERT_TRUE(writer && reader);
  ASSERT_TRUE(writer->WaitForMatched(1, kTimeout));
  constexpr int kWorkers = 20;  // more than Fast DDS's default of 10 instances
  for (int w = 0; w < kWorkers; ++w) {
    PlanResult result = MakeSample<PlanResult>();
    result.worker_id(static_cast<uint32_t>(w));
    ASSERT_TRUE(writer->Write(result));
  }
  std::set<uint32_t> workers;
  const auto deadline = std::chrono::steady_clock::now() + kTimeout;
  while (static_cast<int>(workers.size()) < kWorkers &&
         std::chrono::steady_clock::now() < deadline) {
    reader->WaitFor(std::chrono::milliseconds(100));
    for (const PlanResult& r : reader->Take()) workers.insert(r.worker_id());
  }
  EXPECT_EQ(static_cast<int>(workers.size()), kWorkers);
}

}  // namespace
}  // namespace triprtd::transport
