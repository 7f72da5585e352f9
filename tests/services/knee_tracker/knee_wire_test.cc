// The knee tracker's edge (services/knee_tracker/knee_wire.h): every field of KneeCommand and
// SensorState reaches the core, an unknown mode is rejected naming it, and the KneeTorque on
// the wire names the source and the command the core followed.
#include "knee_wire.h"

#include <gtest/gtest.h>

#include <limits>

#include "knee_tracker_fixtures.h"
#include "wire_state.h"

namespace triprtd::services {
namespace {

TEST(KneeWireTest, CommandAndStateFieldsReachTheCore) {
  KneeCommand c = Recovery(7, 0.25, 0.75);
  c.valid_from_tick(4);
  c.valid_until_tick(9);
  const online::KneeCommandData d = knee_wire::FromWire(c);
  EXPECT_EQ(d.request_id, 7u);
  EXPECT_EQ(d.trial_id, 1u);
  ASSERT_TRUE(d.mode);
  EXPECT_EQ(*d.mode, online::KneeMode::kRecovery);
  EXPECT_EQ(d.step_length_index, kStep);
  EXPECT_EQ(d.kp_star, 0.25);
  EXPECT_EQ(d.kh_model, 0.75);
  EXPECT_EQ(d.valid_from_tick, 4u);
  EXPECT_EQ(d.valid_until_tick, 9u);
  c.mode(static_cast<KneeMode>(7));
  EXPECT_FALSE(knee_wire::FromWire(c).mode) << "an unknown mode is not guessed";
  EXPECT_EQ(knee_wire::FromWire(c).wire_mode, 7);

  biped::BipedState x;
  x.q << 0.1, 0.2, 0.3, 0.4, 0.5;
  x.qd << 1, 2, 3, 4, 5;
  const online::KneeTick t = knee_wire::FromWire(ToSensorState(x, 3, 11, 0.02, 5));
  EXPECT_EQ(t.trial_id, 3u);
  EXPECT_EQ(t.tick, 11u);
  EXPECT_EQ(t.t_s, 0.02);
  EXPECT_EQ(t.request_id, 5u);
  EXPECT_EQ(t.x.q, x.q);
  EXPECT_EQ(t.x.qd, x.qd);
}

TEST(KneeWireTest, TheTorqueNamesItsSourceAndTheCommandFollowed) {
  const Bundle bundle = FixtureBundle();
  online::KneeTrackerCore core(knee_wire::StepsOf(bundle));
  const stumble::StepLengthFit& fit = bundle.planning->fits()[kStep];
  const auto state = [&](std::uint64_t request, std::uint64_t tick) {
    return knee_wire::FromWire(ToSensorState(fit.StateAt(0.3, 0.45, 0.5), 1, tick, 0.01, request));
  };
  ASSERT_TRUE(core.Accept(knee_wire::FromWire(Recovery(7, 0.5, 0.45))));
  const KneeTorque recovery = knee_wire::ToWire(core.Torque(state(7, 3)));
  EXPECT_EQ(recovery.source(), TORQUE_RECOVERY);
  EXPECT_EQ(recovery.applied_request_id(), 7u);
  EXPECT_EQ(recovery.tick(), 3u);
  EXPECT_EQ(recovery.trial_id(), 1u);
  EXPECT_EQ(knee_wire::ToWire(core.Torque(state(99, 3))).source(), TORQUE_NOMINAL_NO_COMMAND);
  KneeCommand bad = Recovery(8, 0.5, 0.45);
  bad.mode(static_cast<KneeMode>(7));
  const Result<void> refused = core.Accept(knee_wire::FromWire(bad));
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("mode 7"), std::string::npos) << refused.error().message;
  const KneeTorque rejected = knee_wire::ToWire(core.Torque(state(8, 3)));
  EXPECT_EQ(rejected.source(), TORQUE_NOMINAL_REJECTED);
  EXPECT_EQ(rejected.applied_request_id(), 0u);
  SensorState inf = ToSensorState(fit.StateAt(0.3, 0.45, 0.5), 1, 4, 0.01, 7);
  std::array<double, 5> q = inf.q_rad();
  q[2] = std::numeric_limits<double>::infinity();
  inf.q_rad(q);
  const KneeTorque passive = knee_wire::ToWire(core.Torque(knee_wire::FromWire(inf)));
  EXPECT_EQ(passive.source(), TORQUE_PASSIVE_BAD_STATE);
  EXPECT_EQ(passive.torque_nm(), 0.0);
  EXPECT_EQ(knee_wire::ToWire(online::TorqueSource::kNominalStale), TORQUE_NOMINAL_STALE);
  EXPECT_EQ(knee_wire::ToWire(online::TorqueSource::kNominalCommanded), TORQUE_NOMINAL_COMMANDED);
}

}  // namespace
}  // namespace triprtd::services
