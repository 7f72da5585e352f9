// KneeTrackerService in process over DDS (loopback UDP, a test-unique domain): ticks of a
// request whose KneeCommand never came wait for it once, then go on with the nominal knee
// without waiting again (one Health error, not one per tick); a command that comes later
// applies from the next tick, with the torque the tracker's own core gives.
#include "knee_tracker_service.h"

#include <bit>
#include <chrono>
#include <memory>
#include <optional>

#include <gtest/gtest.h>

#include "knee_tracker_fixtures.h"
#include "services_test_support.h"
#include "triprtd/transport/health_publisher.h"
#include "wire_state.h"

namespace triprtd::services {
namespace {

namespace dds = testing::dds;
using testing::services::PollThread;
using testing::services::TakeMatching;

constexpr std::chrono::milliseconds kCommandWait{300};
constexpr std::uint64_t kRequest = 77;

class KneeTrackerServiceTest : public testing::services::OneServiceTest {
 protected:
  void SetUp() override {
    ASSERT_NO_FATAL_FAILURE(StartHealth("knee_tracker", "knee_tracker"));
    auto service =
        KneeTrackerService::Create(bundle_, service_side_, health_.get(), {kCommandWait, {}});
    ASSERT_TRUE(service) << service.error().message;
    service_ = std::move(*service);
    auto states = transport::Writer<SensorState>::Create(driver_);
    auto commands = transport::Writer<KneeCommand>::Create(driver_);
    auto torques = transport::Reader<KneeTorque>::Create(driver_);
    ASSERT_TRUE(states && commands && torques);
    states_.emplace(std::move(*states));
    commands_.emplace(std::move(*commands));
    torques_.emplace(std::move(*torques));
    ASSERT_TRUE(states_->WaitForMatched(1, dds::kTimeout));
    ASSERT_TRUE(commands_->WaitForMatched(1, dds::kTimeout));
    ASSERT_TRUE(torques_->WaitForMatched(1, dds::kTimeout));
    poll_ = std::make_unique<PollThread>([this] { service_->Poll(std::chrono::milliseconds(10)); });
  }
  void TearDown() override { poll_.reset(); }

  SensorState State(std::uint64_t tick) const {
    const stumble::StepLengthFit& fit = bundle_.planning->fits()[kStep];
    return ToSensorState(fit.StateAt(0.3 + 0.01 * static_cast<double>(tick), 0.45, 0.5), 1, tick,
                         0.01, kRequest);
  }
  // Lockstep, as the simulator does: one state, then its torque.
  std::optional<KneeTorque> Tick(std::uint64_t tick) {
    EXPECT_TRUE(states_->Write(State(tick)));
    return TakeMatching<KneeTorque>(*torques_,
                                    [&](const KneeTorque& t) { return t.tick() == tick; });
  }

  Bundle bundle_ = FixtureBundle();
  std::unique_ptr<KneeTrackerService> service_;
  std::optional<transport::Writer<SensorState>> states_;
  std::optional<transport::Writer<KneeCommand>> commands_;
  std::optional<transport::Reader<KneeTorque>> torques_;
  std::unique_ptr<PollThread> poll_;  // last: stops before the rest goes
};

TEST_F(KneeTrackerServiceTest, AMissingCommandIsWaitedForOnceThenTheKneeGoesOnNominal) {
  constexpr int kTicks = 10;
  online::KneeTrackerCore nominal(knee_wire::StepsOf(bundle_));
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < kTicks; ++i) {
    const std::optional<KneeTorque> got = Tick(static_cast<std::uint64_t>(i));
    ASSERT_TRUE(got) << "no torque for tick " << i;
    const online::KneeTorqueData want =
        nominal.Torque(knee_wire::FromWire(State(static_cast<std::uint64_t>(i))));
    EXPECT_EQ(want.source, online::TorqueSource::kNominalNoCommand);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(got->torque_nm()),
              std::bit_cast<std::uint64_t>(want.torque_nm))
        << i;
  }
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // One wait, one error: waiting on every tick would take kTicks × 0.3 s = 3 s and count 10.
  EXPECT_EQ(health_->last().errors(), 1u) << health_->last().message().to_string();
  EXPECT_NE(health_->last().message().to_string().find("request 77"), std::string::npos);
  EXPECT_GE(elapsed_s, 0.3);
  EXPECT_LT(elapsed_s, 0.5 * kTicks * 0.3) << "ticks after the first waited again";
  dds::ReportMeasured("10 ticks without a command [s]", elapsed_s);

  // The command comes late: it applies from then on.
  ASSERT_TRUE(commands_->Write(Recovery(kRequest, 0.5, 0.45)));
  online::KneeTrackerCore with_command(knee_wire::StepsOf(bundle_));
  ASSERT_TRUE(with_command.Accept(knee_wire::FromWire(Recovery(kRequest, 0.5, 0.45))));
  // The service saw the trial's ticks so far, tick 0 (the catch, where the recovery
  // trajectory starts) among them: so does this core.
  for (int i = 0; i < kTicks; ++i)
    (void)with_command.Torque(knee_wire::FromWire(State(static_cast<std::uint64_t>(i))));
  const auto bits = [](double torque_nm) { return std::bit_cast<std::uint64_t>(torque_nm); };
  // The command and the next states travel on different writers: tick until it has arrived,
  // each tick nominal until then.
  bool applied = false;
  for (std::uint64_t tick = kTicks; tick < kTicks + 200 && !applied; ++tick) {
    const std::optional<KneeTorque> got = Tick(tick);
    ASSERT_TRUE(got) << "no torque for tick " << tick;
    const online::KneeTorqueData recovery = with_command.Torque(knee_wire::FromWire(State(tick)));
    ASSERT_EQ(recovery.source, online::TorqueSource::kRecovery);
    const online::KneeTorqueData nominal_now = nominal.Torque(knee_wire::FromWire(State(tick)));
    ASSERT_NE(bits(recovery.torque_nm), bits(nominal_now.torque_nm))
        << "recovery and nominal torque agree: nothing to tell apart";
    applied = bits(got->torque_nm()) == bits(recovery.torque_nm);
    if (!applied) {
      EXPECT_EQ(bits(got->torque_nm()), bits(nominal_now.torque_nm)) << tick;
    }
  }
  EXPECT_TRUE(applied) << "the late command never applied";
  EXPECT_EQ(health_->last().errors(), 1u) << "no more waiting once the command came";
}

}  // namespace
}  // namespace triprtd::services
