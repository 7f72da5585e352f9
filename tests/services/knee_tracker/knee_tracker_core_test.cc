// The knee tracker's decisions (services/knee_tracker/knee_tracker_core.h) on the fixtures:
// a RECOVERY command's torque is the in-process tracker's to the bit; malformed commands are
// rejected with the field named and their ticks get the nominal knee; unknown requests and
// stale ticks get the nominal knee; a non-finite state gets a passive knee.
#include "knee_tracker_core.h"

#include <gtest/gtest.h>

#include <limits>

#include "knee_tracker_fixtures.h"
#include "wire_state.h"

namespace triprtd::services {
namespace {

class KneeTrackerCoreTest : public ::testing::Test {
 protected:
  Bundle bundle_ = FixtureBundle();
  KneeTrackerCore core_{bundle_};
  const stumble::StepLengthFit& fit() const { return bundle_.planning->fits()[kStep]; }
  SensorState State(double tau, std::uint64_t request, std::uint64_t tick = 3) const {
    return ToSensorState(fit().StateAt(tau, 0.45, 0.5), 1, tick, 0.01, request);
  }
};

TEST_F(KneeTrackerCoreTest, RecoveryTorqueIsTheInProcessTrackersToTheBit) {
  ASSERT_TRUE(core_.Accept(Recovery(7, 0.5, 0.45)));
  const tracking::KneeTrackingSettings k = offline::KneeTrackingFor(bundle_.config, fit().step_length);
  const tracking::KneeTracker tracker(bundle_.GaitOf(kStep), k.gains, k.envelope);
  const tracking::KneeTrajectory trajectory(fit(), 0.45, 0.5);
  for (double tau : {0.05, 0.3, 0.6, 0.95}) {
    KneeTrackerCore::Source source;
    const SensorState s = State(tau, 7);
    const KneeTorque wire = core_.Torque(s, &source);
    EXPECT_EQ(source, KneeTrackerCore::Source::kRecovery);
    EXPECT_EQ(wire.torque_nm(), tracker.Torque(trajectory, ToBipedState(s)).torque);  // bit for bit
    EXPECT_EQ(wire.tick(), 3u);
    EXPECT_EQ(wire.applied_request_id(), 7u) << "the wire names the command it followed";
    EXPECT_EQ(wire.source(), TORQUE_RECOVERY);
  }
}

TEST_F(KneeTrackerCoreTest, MalformedCommandsAreRejectedNamingTheFieldAndGetTheNominalKnee) {
  struct Case {
    KneeCommand command;
    const char* field;
  };
  std::vector<Case> cases;
  cases.push_back({Recovery(10, std::nan(""), 0.5), "kp_star"});
  cases.push_back({Recovery(11, 1.5, 0.5), "kp_star"});
  cases.push_back({Recovery(12, 0.5, -0.1), "kh_model"});
  KneeCommand step = Recovery(13, 0.5, 0.5);
  step.step_length_index(99);
  cases.push_back({step, "step_length_index"});
  KneeCommand window = Recovery(14, 0.5, 0.5);
  window.valid_from_tick(10);
  window.valid_until_tick(5);
  cases.push_back({window, "valid_from_tick"});
  KneeCommand mode = Recovery(15, 0.5, 0.5);
  mode.mode(static_cast<KneeMode>(7));
  cases.push_back({mode, "mode"});
  for (const Case& c : cases) {
    const Result<void> r = core_.Accept(c.command);
    ASSERT_FALSE(r) << c.field;
    EXPECT_NE(r.error().message.find(c.field), std::string::npos) << r.error().message;
    KneeTrackerCore::Source source;
    const KneeTorque t = core_.Torque(State(0.3, c.command.request_id()), &source);
    EXPECT_EQ(source, KneeTrackerCore::Source::kNominalRejected) << c.field;
    EXPECT_EQ(t.source(), TORQUE_NOMINAL_REJECTED) << c.field;
    EXPECT_EQ(t.applied_request_id(), 0u) << "a refused command is not applied";
    EXPECT_TRUE(std::isfinite(t.torque_nm()));
  }
  EXPECT_EQ(core_.stats().rejected, cases.size());
}

TEST_F(KneeTrackerCoreTest, UnknownRequestsStaleTicksAndBadStates) {
  KneeTrackerCore::Source source;
  const KneeTorque unknown = core_.Torque(State(0.3, 99), &source);
  EXPECT_EQ(source, KneeTrackerCore::Source::kNominalNoCommand);
  EXPECT_EQ(unknown.source(), TORQUE_NOMINAL_NO_COMMAND);
  EXPECT_EQ(unknown.applied_request_id(), 0u) << "asked for request 99, followed none";
  KneeCommand c = Recovery(20, 0.5, 0.5);
  c.valid_from_tick(0);
  c.valid_until_tick(10);
  ASSERT_TRUE(core_.Accept(c));
  core_.Torque(State(0.3, 20, 10), &source);
  EXPECT_EQ(source, KneeTrackerCore::Source::kRecovery);
  const KneeTorque stale = core_.Torque(State(0.3, 20, 11), &source);
  EXPECT_EQ(source, KneeTrackerCore::Source::kNominalStale);
  EXPECT_EQ(stale.source(), TORQUE_NOMINAL_STALE);
  EXPECT_EQ(stale.applied_request_id(), 0u);
  SensorState bad = State(0.3, 20, 5);
  std::array<double, 5> q = bad.q_rad();
  q[2] = std::numeric_limits<double>::infinity();
  bad.q_rad(q);
  const KneeTorque passive = core_.Torque(bad, &source);
  EXPECT_EQ(source, KneeTrackerCore::Source::kBadState);
  EXPECT_EQ(passive.torque_nm(), 0.0);
  EXPECT_EQ(passive.source(), TORQUE_PASSIVE_BAD_STATE);
  EXPECT_EQ(core_.stats().bad_states, 1u);
}

}  // namespace
}  // namespace triprtd::services
