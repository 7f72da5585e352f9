#include "triprtd/biped/impact.h"

#include <gtest/gtest.h>

#include "support/biped_fixtures.h"
#include "triprtd/biped/phase.h"
#include "triprtd/common/check.h"

namespace triprtd::biped {
namespace {

using testing::LightProsthesisModel;

// Textbook impact pose with the body rotating forward about the stance foot.
BipedState ForwardImpactState(double rate = -1.3) {
  BipedState s;
  s.q = testing::TextbookImpactConfiguration();
  s.qd << rate, 0, 0, 0, 0;
  s.prosthesis_in_stance = true;
  return s;
}

TEST(ImpactTest, NewStanceFootStopsAndAngularMomentumAboutItIsConserved) {
  const BipedModel model = LightProsthesisModel();
  Rng rng = MakeRng(21);
  double worst_foot_speed = 0.0, worst_momentum = 0.0;
  for (int i = 0; i < 200; ++i) {
    BipedState pre = ForwardImpactState(-UniformScalar(&rng, 0.5, 2.5));
    pre.qd += testing::RandomVelocity(&rng, 0.5);
    pre.prosthesis_in_stance = i % 2 == 0;
    const ImpactResult r = ApplyImpact(model, pre);
    const bool pis = pre.prosthesis_in_stance;
    // Velocity of the (old) swing foot after impact, extended model: J q̇⁺ + ṗ⁺ = 0.
    const Vec2 new_stance_velocity =
        model.Velocity(Point::kSwingFoot, pre.q, r.qe_dot_plus.head<5>(), pis) +
        r.qe_dot_plus.tail<2>();
    ASSERT_LE(new_stance_velocity.norm(), 1e-12);
    worst_foot_speed = std::max(worst_foot_speed, new_stance_velocity.norm());

    const Vec2 contact = model.Position(Point::kSwingFoot, pre.q, pis);
    Vec7 qe_minus = Vec7::Zero();
    qe_minus.head<5>() = pre.qd;
    const double h_minus = AngularMomentumAbout(model, pre.q, qe_minus, pis, contact);
    const double h_plus = AngularMomentumAbout(model, pre.q, r.qe_dot_plus, pis, contact);
    ASSERT_NEAR(h_plus, h_minus, 1e-10 * std::max(1.0, std::abs(h_minus)));
    worst_momentum = std::max(worst_momentum, std::abs(h_plus - h_minus) / std::abs(h_minus));

    // A plastic impact dissipates energy.
    const double ke_minus = model.KineticEnergy(pre.q, pre.qd, pis);
    const double ke_plus =
        0.5 * r.qe_dot_plus.dot(ExtendedMassMatrix(model, pre.q, pis) * r.qe_dot_plus);
    ASSERT_LE(ke_plus, ke_minus + 1e-12);
    // The relabelled pinned model sees the same kinetic energy (new foot at rest).
    ASSERT_NEAR(model.KineticEnergy(r.post.q, r.post.qd, r.post.prosthesis_in_stance), ke_plus,
                1e-10 * ke_plus);
  }
  testing::ReportMeasured("impact_new_stance_foot_max_speed_mps", worst_foot_speed);
  testing::ReportMeasured("impact_angular_momentum_max_relative_change", worst_momentum);
}

TEST(ImpactTest, ExtendedMassMatrixReducesToPinnedModel) {
  const BipedModel model = LightProsthesisModel();
  const Vec5 q = testing::TextbookImpactConfiguration();
  const Mat7 de = ExtendedMassMatrix(model, q, false);
  EXPECT_LE((de.topLeftCorner<5, 5>() - model.MassMatrix(q, false)).norm(), 1e-14);
  EXPECT_NEAR(de(5, 5), model.total_mass(), 1e-14);
  EXPECT_LE((de - de.transpose()).norm(), 1e-14);
}

TEST(ImpactTest, RelabelIsAnInvolutionAndSwapsLegs) {
  const BipedModel model = LightProsthesisModel();
  Rng rng = MakeRng(22);
  for (int i = 0; i < 100; ++i) {
    BipedState s{testing::RandomConfiguration(&rng), testing::RandomVelocity(&rng), i % 2 == 0};
    const BipedState once = Relabel(s);
    const BipedState twice = Relabel(once);
    EXPECT_EQ(twice.q, s.q);
    EXPECT_EQ(twice.qd, s.qd);
    EXPECT_EQ(twice.prosthesis_in_stance, s.prosthesis_in_stance);
    EXPECT_NE(once.prosthesis_in_stance, s.prosthesis_in_stance);
    EXPECT_EQ(once.q[kStanceHip], s.q[kSwingHip]);
    EXPECT_EQ(once.q[kStanceKnee], s.q[kSwingKnee]);
    EXPECT_EQ(once.q[kTorso], s.q[kTorso]);
    // Same physical pose seen from the other foot.
    const Vec2 other_foot = model.Position(Point::kSwingFoot, s.q, s.prosthesis_in_stance);
    EXPECT_LE(
        (model.Position(Point::kSwingFoot, once.q, once.prosthesis_in_stance) + other_foot).norm(),
        1e-12);
    EXPECT_LE((model.Position(Point::kHip, once.q, once.prosthesis_in_stance) -
               (model.Position(Point::kHip, s.q, s.prosthesis_in_stance) - other_foot))
                  .norm(),
              1e-12);
  }
}

TEST(ImpactTest, ForwardWalkingImpactIsAdmissible) {
  const BipedModel model(RabbitParams());
  const ImpactResult r = ApplyImpact(model, ForwardImpactState());
  EXPECT_TRUE(r.normal_impulse_positive);
  EXPECT_TRUE(r.within_friction_cone);
  EXPECT_TRUE(r.old_stance_lifts_off);
  EXPECT_TRUE(r.admissible());
  EXPECT_FALSE(r.post.prosthesis_in_stance);
  EXPECT_GT(PhaseRate(r.post.qd), 0.0) << "still moving forward on the new stance leg";
}

TEST(ImpactTest, FootMovingUpwardGivesNegativeNormalImpulse) {
  const BipedModel model(RabbitParams());
  // Body rotating backward: the swing foot leaves the ground; a plastic impact would have to
  // pull it down.
  const ImpactResult r = ApplyImpact(model, ForwardImpactState(+1.3));
  EXPECT_FALSE(r.normal_impulse_positive);
  EXPECT_FALSE(r.admissible());
}

TEST(ImpactTest, FastForwardFootSweepViolatesFriction) {
  const BipedModel model(RabbitParams());
  BipedState pre = ForwardImpactState();
  pre.qd << 0, 0, 0, 3, 0;  // swing knee extending: the foot sweeps forward along the ground
  const ImpactResult r = ApplyImpact(model, pre);
  EXPECT_TRUE(r.normal_impulse_positive);
  EXPECT_FALSE(r.within_friction_cone) << "impulse " << r.impulse.transpose();
  EXPECT_TRUE(r.old_stance_lifts_off);
  EXPECT_FALSE(r.admissible());
}

TEST(ImpactTest, OldStanceFootPushedDownIsFlagged) {
  const BipedModel model(RabbitParams());
  // Found by sampling: a crouched pose with a large backward foot impulse drives the old
  // stance foot into the ground although the normal impulse is positive.
  BipedState pre;
  pre.q << 0.04887, -0.6531, 0.1489, -0.8046, 0.399;
  pre.qd << -1.998, -2.908, 0.8796, 1.727, -2.385;
  const ImpactResult r = ApplyImpact(model, pre);
  EXPECT_TRUE(r.normal_impulse_positive);
  EXPECT_FALSE(r.old_stance_lifts_off)
      << "old foot velocity " << r.old_stance_foot_velocity.transpose();
  EXPECT_FALSE(r.admissible());
}

TEST(ImpactTest, NonFiniteStateThrows) {
  const BipedModel model(RabbitParams());
  BipedState pre = ForwardImpactState();
  pre.qd[kSwingKnee] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ApplyImpact(model, pre), ContractViolation);
}

}  // namespace
}  // namespace triprtd::biped
