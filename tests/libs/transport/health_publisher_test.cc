#include "triprtd/transport/health_publisher.h"

#include <chrono>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "support/dds_fixtures.h"

namespace triprtd::transport {
namespace {

using namespace std::chrono_literals;
using testing::dds::kTimeout;
using testing::dds::LoadProfiles;
using testing::dds::MakeParticipant;

// Takes samples until `done` holds for one of them, or the timeout.
template <typename Predicate>
std::optional<Health> WaitForHealth(Reader<Health>& reader, Predicate done,
                                    std::chrono::nanoseconds timeout = kTimeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    reader.WaitFor(50ms);
    for (const Health& h : reader.Take()) {
      if (done(h)) return h;
    }
  }
  return std::nullopt;
}

HealthOptions Options(std::chrono::milliseconds period) {
  return HealthOptions{
      .service = "test_service", .instance = "instance_1", .period = period, .endpoint = {}};
}

TEST(TransportHealthTest, PublishesStartingThenPeriodicHeartbeats) {
  const ParticipantFactory factory = LoadProfiles();
  Participant a = MakeParticipant(factory);
  Participant b = MakeParticipant(factory);
  auto reader = Reader<Health>::Create(b);
  ASSERT_TRUE(reader);
  auto health = HealthPublisher::Create(a, Options(50ms));
  ASSERT_TRUE(health) << health.error().message;
  ASSERT_TRUE((*health)->writer().WaitForMatched(1, kTimeout));
  std::vector<Health> seen;
  const auto deadline = std::chrono::steady_clock::now() + kTimeout;
  while (seen.size() < 5 && std::chrono::steady_clock::now() < deadline) {
    reader->WaitFor(100ms);
    for (const Health& h : reader->Take()) seen.push_back(h);
  }
  ASSERT_GE(seen.size(), 5u);
  EXPECT_EQ(seen.front().service(), "test_service");
  EXPECT_EQ(seen.front().instance(), "instance_1");
  EXPECT_EQ(seen.front().state(), HEALTH_STARTING);  // transient local: the first one too
  for (std::size_t i = 1; i < seen.size(); ++i) {
    EXPECT_GT(seen[i].heartbeats(), seen[i - 1].heartbeats());
    EXPECT_GE(seen[i].t_s(), seen[i - 1].t_s());
  }
  EXPECT_GT(seen.back().t_s(), 1.6e9);  // Unix time [s]
}

TEST(TransportHealthTest, StateChangesAndErrorsArePublishedAtOnce) {
  const ParticipantFactory factory = LoadProfiles();
  Participant a = MakeParticipant(factory);
  Participant b = MakeParticipant(factory);
  auto reader = Reader<Health>::Create(b);
  ASSERT_TRUE(reader);
  auto health =
      HealthPublisher::Create(a, Options(std::chrono::hours(1)));  // no heartbeat in the test
  ASSERT_TRUE(health);
  ASSERT_TRUE((*health)->writer().WaitForMatched(1, kTimeout));
  (*health)->SetState(HEALTH_OK, "ready");
  auto ok = WaitForHealth(
      *reader, [](const Health& h) { return h.state() == HEALTH_OK; }, 2s);
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->message(), "ready");
  EXPECT_EQ(ok->errors(), 0u);
  (*health)->ReportError(std::string(300, 'e'));  // longer than string<256>: cut, not lost
  auto error = WaitForHealth(
      *reader, [](const Health& h) { return h.errors() == 1; }, 2s);
  ASSERT_TRUE(error);
  EXPECT_EQ(error->state(), HEALTH_OK);
  EXPECT_EQ(error->message().size(), 256u);
  EXPECT_EQ((*health)->write_failures(), 0u);
}

TEST(TransportHealthTest, AReaderThatStartsLateGetsTheLatestState) {
  const ParticipantFactory factory = LoadProfiles();
  Participant a = MakeParticipant(factory);
  auto health = HealthPublisher::Create(a, Options(std::chrono::hours(1)));
  ASSERT_TRUE(health);
  (*health)->SetState(HEALTH_DEGRADED, "late plans");
  Participant b = MakeParticipant(factory);
  auto reader = Reader<Health>::Create(b);
  ASSERT_TRUE(reader);
  auto latest = WaitForHealth(*reader, [](const Health&) { return true; });
  ASSERT_TRUE(latest);
  EXPECT_EQ(latest->state(), HEALTH_DEGRADED);  // keep last 1: not the STARTING before it
  EXPECT_EQ(latest->message(), "late plans");
}

TEST(TransportHealthTest, PublishesStoppingWhenDestroyed) {
  const ParticipantFactory factory = LoadProfiles();
  Participant a = MakeParticipant(factory);
  Participant b = MakeParticipant(factory);
  auto reader = Reader<Health>::Create(b);
  ASSERT_TRUE(reader);
  {
    auto health = HealthPublisher::Create(a, Options(std::chrono::hours(1)));
    ASSERT_TRUE(health);
    ASSERT_TRUE((*health)->writer().WaitForMatched(1, kTimeout));
    // Reliable delivery of the last sample before the writer goes away.
    ASSERT_TRUE(
        WaitForHealth(*reader, [](const Health& h) { return h.state() == HEALTH_STARTING; }));
  }
  EXPECT_TRUE(WaitForHealth(*reader, [](const Health& h) { return h.state() == HEALTH_STOPPING; }));
}

TEST(TransportHealthTest, RefusesBadOptions) {
  const ParticipantFactory factory = LoadProfiles();
  Participant a = MakeParticipant(factory);
  EXPECT_FALSE(HealthPublisher::Create(a, Options(0ms)));
  HealthOptions long_name = Options(1s);
  long_name.service = std::string(65, 's');
  auto refused = HealthPublisher::Create(a, long_name);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("64"), std::string::npos) << refused.error().message;
}

}  // namespace
}  // namespace triprtd::transport
