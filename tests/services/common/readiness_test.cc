// The readiness handshake (services/common/readiness.h) over DDS (loopback UDP, a test-unique
// domain): a gate opens once its readers have a writer, or after its wait; WaitForHealthy
// waits for HEALTH_OK from the services named and, when they are not ready, names them.
#include "readiness.h"

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "services_test_support.h"
#include "triprtd/transport/endpoint.h"
#include "triprtd/transport/health_publisher.h"

namespace triprtd::services {
namespace {

namespace dds = testing::dds;
using namespace std::chrono_literals;

class ReadinessTest : public ::testing::Test {
 protected:
  transport::ParticipantFactory factory_ = dds::LoadProfiles();
  transport::Participant service_side_ = dds::MakeParticipant(factory_);
  transport::Participant driver_ = dds::MakeParticipant(factory_);
};

TEST_F(ReadinessTest, GateOpensOnceItsReaderHasAWriter) {
  auto reader = transport::Reader<StumbleEvent>::Create(service_side_);
  ASSERT_TRUE(reader) << reader.error().message;
  InputGate gate("test", {{"StumbleEvent", [&] { return reader->matched(); }}}, 60s);
  EXPECT_FALSE(gate.Opens());
  EXPECT_FALSE(gate.open());
  auto writer = transport::Writer<StumbleEvent>::Create(driver_);
  ASSERT_TRUE(writer) << writer.error().message;
  ASSERT_TRUE(reader->WaitForMatched(1, dds::kTimeout));
  EXPECT_TRUE(gate.Opens());
  EXPECT_TRUE(gate.open());
  EXPECT_FALSE(gate.Opens()) << "opens exactly once";
}

TEST_F(ReadinessTest, GateOpensAfterItsWaitWithoutAWriter) {
  int matched = 0;
  InputGate gate("test", {{"A", [&] { return matched; }}, {"B", [] { return 1; }}}, 50ms);
  EXPECT_FALSE(gate.Opens());
  std::this_thread::sleep_for(60ms);
  EXPECT_TRUE(gate.Opens());
  EXPECT_EQ(matched, 0);
}

TEST_F(ReadinessTest, GateWithAWriterCountWaitsForThatManyWriters) {
  auto reader = transport::Reader<PlanResult>::Create(service_side_);
  ASSERT_TRUE(reader) << reader.error().message;
  InputGate gate("test", {{"PlanResult", [&] { return reader->matched(); }, 2}}, 60s);
  transport::Participant second = dds::MakeParticipant(factory_);
  auto first_writer = transport::Writer<PlanResult>::Create(driver_);
  ASSERT_TRUE(first_writer) << first_writer.error().message;
  ASSERT_TRUE(reader->WaitForMatched(1, dds::kTimeout));
  EXPECT_FALSE(gate.Opens()) << "one writer of the two";
  auto second_writer = transport::Writer<PlanResult>::Create(second);
  ASSERT_TRUE(second_writer) << second_writer.error().message;
  ASSERT_TRUE(reader->WaitForMatched(2, dds::kTimeout));
  EXPECT_TRUE(gate.Opens());
}

TEST_F(ReadinessTest, NeedsParseAndBadEntriesAreNamed) {
  auto needs = ParseHealthyNeeds("arbiter,planner_worker*10");
  ASSERT_TRUE(needs) << needs.error().message;
  ASSERT_EQ(needs->size(), 2u);
  EXPECT_EQ((*needs)[0].service, "arbiter");
  EXPECT_EQ((*needs)[0].count, 1);
  EXPECT_EQ((*needs)[1].service, "planner_worker");
  EXPECT_EQ((*needs)[1].count, 10);
  EXPECT_TRUE(ParseHealthyNeeds("")->empty());
  for (const char* bad : {"arbiter*0", "arbiter*x", "*3", "arbiter*2x"}) {
    auto r = ParseHealthyNeeds(bad);
    ASSERT_FALSE(r) << bad;
    EXPECT_NE(r.error().message.find(bad), std::string::npos) << r.error().message;
  }
}

TEST_F(ReadinessTest, WaitsForEveryServiceToSayOkAndNamesThoseThatDoNot) {
  auto a = transport::HealthPublisher::Create(service_side_,
                                              testing::services::HealthFor("arbiter", "arbiter_0"));
  auto w0 = transport::HealthPublisher::Create(
      service_side_, testing::services::HealthFor("planner_worker", "w0"));
  auto w1 = transport::HealthPublisher::Create(
      service_side_, testing::services::HealthFor("planner_worker", "w1"));
  ASSERT_TRUE(a && w0 && w1);
  const std::vector<HealthyNeed> needs{{"arbiter", 1}, {"planner_worker", 2}};
  // All STARTING: not ready, and the error says who and what was seen.
  Result<void> starting = WaitForHealthy(driver_, needs, 1500ms);
  ASSERT_FALSE(starting);
  EXPECT_NE(starting.error().message.find("arbiter (need 1 serving, seen: arbiter_0 STARTING)"),
            std::string::npos)
      << starting.error().message;
  EXPECT_NE(starting.error().message.find("planner_worker (need 2 serving"), std::string::npos)
      << starting.error().message;
  // One worker OK is not enough for two.
  (*a)->SetState(HEALTH_OK, "serving");
  (*w0)->SetState(HEALTH_OK, "serving");
  Result<void> one = WaitForHealthy(driver_, needs, 1500ms);
  ASSERT_FALSE(one);
  EXPECT_EQ(one.error().message.find("arbiter ("), std::string::npos) << one.error().message;
  EXPECT_NE(one.error().message.find("w1 STARTING"), std::string::npos) << one.error().message;
  // DEGRADED serves too; the states published before the reader existed count (transient local).
  (*w1)->SetState(HEALTH_DEGRADED, "late plans");
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_TRUE(WaitForHealthy(driver_, needs, dds::kTimeout));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, dds::kTimeout);
  EXPECT_TRUE(WaitForHealthy(driver_, {}, 0ms)) << "nothing to wait for";
}

TEST_F(ReadinessTest, ReadyKeepsAnEarlierErrorMessage) {
  auto clean =
      transport::HealthPublisher::Create(service_side_, testing::services::HealthFor("a", "a"));
  auto hurt =
      transport::HealthPublisher::Create(service_side_, testing::services::HealthFor("b", "b"));
  ASSERT_TRUE(clean && hurt);
  AnnounceReady(clean->get(), "serving A");
  EXPECT_EQ((*clean)->last().state(), HEALTH_OK);
  EXPECT_EQ((*clean)->last().message().to_string(), "serving A");
  (*hurt)->ReportError("KneeCommand refused: q above q_max");
  AnnounceReady(hurt->get(), "serving B");
  EXPECT_EQ((*hurt)->last().state(), HEALTH_OK);
  EXPECT_EQ((*hurt)->last().message().to_string(), "KneeCommand refused: q above q_max");
  AnnounceReady(nullptr, "nobody");  // no publisher: nothing
}

}  // namespace
}  // namespace triprtd::services
