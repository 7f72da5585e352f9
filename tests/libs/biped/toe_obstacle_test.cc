// The toe's contact with a trip obstacle against oracles: the constraint it imposes, the
// equations of motion (inverse dynamics), the angular momentum about the stance foot (the
// only external moments are gravity's and the face's), and the plastic impact.
#include "triprtd/biped/toe_obstacle.h"

#include <gtest/gtest.h>

#include "support/biped_fixtures.h"
#include "triprtd/biped/impact.h"
#include "triprtd/common/check.h"
#include "triprtd/common/rng.h"

namespace triprtd::biped {
namespace {

using testing::LightProsthesisModel;

BipedState RandomState(Rng* rng, bool prosthesis_in_stance) {
  BipedState s;
  s.q = testing::RandomConfiguration(rng);
  s.qd = testing::RandomVelocity(rng, 2.0);
  s.prosthesis_in_stance = prosthesis_in_stance;
  return s;
}

// Angular momentum about the (pinned) stance foot, the origin.
double MomentumAboutStanceFoot(const BipedModel& model, const Vec5& q, const Vec5& qd, bool pis) {
  Vec7 qe = Vec7::Zero();
  qe.head<5>() = qd;
  return AngularMomentumAbout(model, q, qe, pis, Vec2::Zero());
}

TEST(ToeObstacleTest, ConstrainedDynamicsHoldTheToeAndSolveTheEquationsOfMotion) {
  const BipedModel model = LightProsthesisModel();
  Rng rng = MakeRng(71);
  double worst_constraint = 0, worst_balance = 0;
  for (int i = 0; i < 300; ++i) {
    const BipedState s = RandomState(&rng, i % 2 == 0);
    const bool pis = s.prosthesis_in_stance;
    const Torques u = UniformVector<4>(&rng, Torques::Constant(-60), Torques::Constant(60));
    const ToeContactDynamics held = ConstrainedToeDynamics(model, s.q, s.qd, u, pis);
    // The toe's horizontal acceleration is zero: ẍ = j q̈ + j̇ q̇.
    const double toe_ax = model.Jacobian(Point::kSwingFoot, s.q, pis).row(0).dot(held.qdd) +
                          model.JacobianDotTimesVelocity(Point::kSwingFoot, s.q, s.qd, pis).x();
    worst_constraint = std::max(worst_constraint, std::abs(toe_ax));
    // M q̈ + C q̇ + G − B u is exactly the face's generalized force jᵀ λ.
    const Vec5 residual =
        model.InverseDynamics(s.q, s.qd, held.qdd, pis) - BipedModel::InputMatrix() * u;
    const Vec5 face = model.Jacobian(Point::kSwingFoot, s.q, pis).row(0).transpose() * held.force_x;
    worst_balance = std::max(worst_balance, (residual - face).cwiseAbs().maxCoeff());
  }
  testing::ReportMeasured("toe_contact_max_toe_x_acceleration_mps2", worst_constraint);
  testing::ReportMeasured("toe_contact_max_equation_residual_Nm", worst_balance);
  EXPECT_LT(worst_constraint, 1e-9);
  EXPECT_LT(worst_balance, 1e-9);
}

TEST(ToeObstacleTest, TheFaceForceBalancesTheAngularMomentumChangeAboutTheStanceFoot) {
  // dH/dt about the stance foot = gravity's moment + the face's (the stance reaction acts at
  // the foot; joint torques are internal). H is differentiated along the flow numerically.
  const BipedModel model = LightProsthesisModel();
  Rng rng = MakeRng(72);
  const double g = model.params().gravity;
  double worst = 0;
  for (int i = 0; i < 100; ++i) {
    const BipedState s = RandomState(&rng, i % 2 == 1);
    const bool pis = s.prosthesis_in_stance;
    const Torques u = UniformVector<4>(&rng, Torques::Constant(-60), Torques::Constant(60));
    const ToeContactDynamics held = ConstrainedToeDynamics(model, s.q, s.qd, u, pis);
    const double h = 1e-6;
    const double dh_dt =
        (MomentumAboutStanceFoot(model, s.q + h * s.qd, s.qd + h * held.qdd, pis) -
         MomentumAboutStanceFoot(model, s.q - h * s.qd, s.qd - h * held.qdd, pis)) /
        (2 * h);
    // r × F in the plane: r_x F_y − r_y F_x; gravity (0, −m g) at the COM, the face (λ, 0) at the
    // toe.
    const Vec2 com = model.Position(Point::kCom, s.q, pis);
    const Vec2 toe = model.Position(Point::kSwingFoot, s.q, pis);
    const double moments = -com.x() * model.total_mass() * g - toe.y() * held.force_x;
    worst = std::max(worst, std::abs(dh_dt - moments) / std::max(1.0, std::abs(moments)));
  }
  testing::ReportMeasured("toe_contact_max_relative_momentum_balance_error", worst);
  EXPECT_LT(worst, 1e-6);
}

TEST(ToeObstacleTest, TheImpactStopsTheToeInXPushesOnlyAndDissipates) {
  const BipedModel model = LightProsthesisModel();
  Rng rng = MakeRng(73);
  int pushed = 0, left_alone = 0;
  for (int i = 0; i < 300; ++i) {
    const BipedState pre = RandomState(&rng, i % 2 == 0);
    const bool pis = pre.prosthesis_in_stance;
    const ToeImpactResult r = ApplyToeImpact(model, pre);
    const Mat2x5 j = model.Jacobian(Point::kSwingFoot, pre.q, pis);
    const double vx_before = j.row(0).dot(pre.qd), vx_after = j.row(0).dot(r.post.qd);
    ASSERT_LE(r.impulse_x, 0.0);  // never a pull
    if (vx_before <= 0.0) {
      // Moving away from the face: no impulse, nothing changes.
      ++left_alone;
      EXPECT_EQ(r.impulse_x, 0.0);
      EXPECT_EQ((r.post.qd - pre.qd).norm(), 0.0);
      continue;
    }
    ++pushed;
    EXPECT_NEAR(vx_after, 0.0, 1e-12);
    // Momentum: the toe's impulse is the only external impulse with a moment about the foot.
    const Vec2 toe = model.Position(Point::kSwingFoot, pre.q, pis);
    const double dh = MomentumAboutStanceFoot(model, pre.q, r.post.qd, pis) -
                      MomentumAboutStanceFoot(model, pre.q, pre.qd, pis);
    EXPECT_NEAR(dh, -toe.y() * r.impulse_x, 1e-10);
    // The stance foot takes the rest of the linear momentum change.
    const Vec2 dp = model.total_mass() * (model.Velocity(Point::kCom, pre.q, r.post.qd, pis) -
                                          model.Velocity(Point::kCom, pre.q, pre.qd, pis));
    EXPECT_LT((dp - (r.stance_impulse + Vec2(r.impulse_x, 0.0))).norm(), 1e-10);
    // Plastic: kinetic energy does not grow.
    EXPECT_LE(model.KineticEnergy(pre.q, r.post.qd, pis),
              model.KineticEnergy(pre.q, pre.qd, pis) + 1e-12);
  }
  EXPECT_GT(pushed, 50);
  EXPECT_GT(left_alone, 50);
  BipedState bad = RandomState(&rng, true);
  bad.qd[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ApplyToeImpact(model, bad), ContractViolation);
}

}  // namespace
}  // namespace triprtd::biped
