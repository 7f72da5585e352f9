// The knee tracker's decisions (online::KneeTrackerCore) on the fixtures: a recovery
// command's torque is the in-process tracker's to the bit and names the command it followed;
// malformed commands are rejected with the field named and their ticks get the nominal knee;
// unknown requests and stale ticks get the nominal knee; a non-finite state gets a passive knee.
#include "triprtd/online/knee_tracker_core.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "online_fixtures.h"
#include "triprtd/config/offline_config.h"
#include "triprtd/gait/gait_io.h"

namespace triprtd::online {
namespace {

constexpr int kStep = 5;  // 0.439 m, the step length of the fixture gait

KneeCommandData Recovery(std::uint64_t id, double kp, double kh) {
  KneeCommandData c;
  c.request_id = id;
  c.trial_id = 1;
  c.mode = KneeMode::kRecovery;
  c.kp_star = kp;
  c.kh_model = kh;
  c.step_length_index = kStep;
  c.valid_from_tick = 0;
  c.valid_until_tick = std::numeric_limits<std::uint64_t>::max();
  return c;
}

class KneeTrackerCoreTest : public ::testing::Test {
 protected:
  // The fixtures hold one gait (0.439 m); every step length uses it, which is right for step
  // length 5 and only used by it here.
  static std::vector<KneeStep> Steps(const config::OfflineConfig& c, const gait::Gait& g,
                                     const std::vector<stumble::StepLengthFit>& fits) {
    std::vector<KneeStep> steps;
    for (const stumble::StepLengthFit& f : fits) {
      steps.push_back({&g, &f, config::KneeTrackingFor(c, f.step_length), c.toe_catch.nominal});
    }
    return steps;
  }
  static config::OfflineConfig Config() {
    Result<config::OfflineConfig> c =
        config::LoadOfflineConfig(testing::SourceDir() / "deploy/config/offline.yaml");
    if (!c) throw std::runtime_error(c.error().message);
    return *c;
  }
  static gait::Gait Gait() {
    Result<std::vector<gait::Gait>> g =
        gait::LoadGaitLibrary(testing::FixtureDir() / "gait_0439.json");
    if (!g) throw std::runtime_error(g.error().message);
    return (*g)[0];
  }

  const config::OfflineConfig config_ = Config();
  const gait::Gait gait_ = Gait();
  const std::vector<stumble::StepLengthFit> fits_ = testing::FixtureFits();
  KneeTrackerCore core_{Steps(config_, gait_, fits_)};
  const stumble::StepLengthFit& fit() const { return fits_[kStep]; }
  KneeTick State(double tau, std::uint64_t request, std::uint64_t tick = 3) const {
    return {1, tick, 0.01, request, fit().StateAt(tau, 0.45, 0.5)};
  }
};

TEST_F(KneeTrackerCoreTest, RecoveryTorqueIsTheInProcessTrackersToTheBit) {
  ASSERT_TRUE(core_.Accept(Recovery(7, 0.5, 0.45)));
  const tracking::KneeTrackingSettings k = config::KneeTrackingFor(config_, fit().step_length);
  const tracking::KneeTracker tracker(gait_, k.gains, k.envelope);
  const tracking::KneeTrajectory trajectory(fit(), 0.45, 0.5);
  for (double tau : {0.05, 0.3, 0.6, 0.95}) {
    const KneeTick s = State(tau, 7);
    const KneeTorqueData t = core_.Torque(s);
    EXPECT_EQ(t.source, TorqueSource::kRecovery);
    EXPECT_EQ(t.torque_nm, tracker.Torque(trajectory, s.x).torque);  // bit for bit
    EXPECT_EQ(t.tick, 3u);
    EXPECT_EQ(t.applied_request_id, 7u) << "the torque names the command it followed";
  }
}

// The trial's tick 0 is its catch: from then on its recovery trajectory starts at that state
// (as TrackedKneeStumble anchors it in process); another trial, whose tick 0 this core did not
// see, tracks the fit's own onset.
TEST_F(KneeTrackerCoreTest, TheRecoveryStartsFromTheTrialsTickZero) {
  ASSERT_TRUE(core_.Accept(Recovery(8, 0.5, 0.45)));
  const tracking::KneeTrackingSettings k = config::KneeTrackingFor(config_, fit().step_length);
  const tracking::KneeTracker tracker(gait_, k.gains, k.envelope);
  const tracking::KneeTrajectory trajectory(fit(), 0.45, 0.5);
  KneeTick catch_tick = State(0.0, 8, 0);
  catch_tick.x.q += biped::Vec5(0.01, -0.01, 0.02, 0.0, 0.015);
  (void)core_.Torque(catch_tick);
  const KneeTick later = State(0.4, 8, 40);
  EXPECT_EQ(core_.Torque(later).torque_nm,
            tracker.Torque(trajectory.AnchoredAt(catch_tick.x.q), later.x).torque);
  KneeTick other = later;
  other.trial_id = 2;
  EXPECT_EQ(core_.Torque(other).torque_nm, tracker.Torque(trajectory, other.x).torque);
  EXPECT_NE(core_.Torque(later).torque_nm, core_.Torque(other).torque_nm);
}

TEST_F(KneeTrackerCoreTest, MalformedCommandsAreRejectedNamingTheFieldAndGetTheNominalKnee) {
  struct Case {
    KneeCommandData command;
    const char* field;
  };
  std::vector<Case> cases;
  cases.push_back({Recovery(10, std::nan(""), 0.5), "kp_star"});
  cases.push_back({Recovery(11, 1.5, 0.5), "kp_star"});
  cases.push_back({Recovery(12, 0.5, -0.1), "kh_model"});
  KneeCommandData step = Recovery(13, 0.5, 0.5);
  step.step_length_index = 99;
  cases.push_back({step, "step_length_index"});
  KneeCommandData window = Recovery(14, 0.5, 0.5);
  window.valid_from_tick = 10;
  window.valid_until_tick = 5;
  cases.push_back({window, "valid_from_tick"});
  KneeCommandData mode = Recovery(15, 0.5, 0.5);
  mode.mode.reset();
  mode.wire_mode = 7;
  cases.push_back({mode, "mode 7"});
  for (const Case& c : cases) {
    const Result<void> r = core_.Accept(c.command);
    ASSERT_FALSE(r) << c.field;
    EXPECT_NE(r.error().message.find(c.field), std::string::npos) << r.error().message;
    const KneeTorqueData t = core_.Torque(State(0.3, c.command.request_id));
    EXPECT_EQ(t.source, TorqueSource::kNominalRejected) << c.field;
    EXPECT_EQ(t.applied_request_id, 0u) << "a refused command is not applied";
    EXPECT_TRUE(std::isfinite(t.torque_nm));
  }
  EXPECT_EQ(core_.stats().rejected, cases.size());
}

TEST_F(KneeTrackerCoreTest, UnknownRequestsStaleTicksAndBadStates) {
  const KneeTorqueData unknown = core_.Torque(State(0.3, 99));
  EXPECT_EQ(unknown.source, TorqueSource::kNominalNoCommand);
  EXPECT_EQ(unknown.applied_request_id, 0u) << "asked for request 99, followed none";
  KneeCommandData c = Recovery(20, 0.5, 0.5);
  c.valid_from_tick = 0;
  c.valid_until_tick = 10;
  ASSERT_TRUE(core_.Accept(c));
  EXPECT_EQ(core_.Torque(State(0.3, 20, 10)).source, TorqueSource::kRecovery);
  const KneeTorqueData stale = core_.Torque(State(0.3, 20, 11));
  EXPECT_EQ(stale.source, TorqueSource::kNominalStale);
  EXPECT_EQ(stale.applied_request_id, 0u);
  KneeTick bad = State(0.3, 20, 5);
  bad.x.q[2] = std::numeric_limits<double>::infinity();
  const KneeTorqueData passive = core_.Torque(bad);
  EXPECT_EQ(passive.source, TorqueSource::kBadState);
  EXPECT_EQ(passive.torque_nm, 0.0);
  EXPECT_EQ(core_.stats().bad_states, 1u);
}

TEST_F(KneeTrackerCoreTest, ACommandForTheNominalKneeIsFollowedAndNamed) {
  KneeCommandData c = Recovery(30, 0.5, 0.5);
  c.mode = KneeMode::kFallback;
  ASSERT_TRUE(core_.Accept(c));
  const KneeTorqueData t = core_.Torque(State(0.3, 30));
  EXPECT_EQ(t.source, TorqueSource::kNominalCommanded);
  EXPECT_EQ(t.applied_request_id, 30u);
  EXPECT_EQ(t.torque_nm, core_.Torque(State(0.3, 31)).torque_nm)
      << "the same nominal knee as without a command";
}

}  // namespace
}  // namespace triprtd::online
