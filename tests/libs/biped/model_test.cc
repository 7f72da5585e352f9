#include "triprtd/biped/model.h"

#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "support/biped_fixtures.h"
#include "triprtd/common/check.h"

namespace triprtd::biped {
namespace {

using testing::DirectionalDerivative;
using testing::LightProsthesisModel;
using testing::RandomConfiguration;
using testing::RandomVelocity;

constexpr int kSamples = 1000;

TEST(ModelTest, MassMatrixIsSymmetricPositiveDefinite) {
  const BipedModel model = LightProsthesisModel();
  Rng rng = MakeRng(1);
  for (int i = 0; i < kSamples; ++i) {
    const Vec5 q = RandomConfiguration(&rng);
    for (bool pis : {true, false}) {
      const Mat5 m = model.MassMatrix(q, pis);
      ASSERT_LE((m - m.transpose()).cwiseAbs().maxCoeff(), 1e-12 * m.norm());
      const double min_eig = Eigen::SelfAdjointEigenSolver<Mat5>(m).eigenvalues().minCoeff();
      ASSERT_GT(min_eig, 0.0) << "q = " << q.transpose();
    }
  }
}

TEST(ModelTest, KineticEnergyEqualsSumOfLinkEnergiesFromFiniteDifferences) {
  const BipedModel model = LightProsthesisModel();
  Rng rng = MakeRng(2);
  double worst = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const Vec5 q = RandomConfiguration(&rng);
    const Vec5 qd = RandomVelocity(&rng);
    const bool pis = i % 2 == 0;
    double link_energy = 0.0;
    for (int l = 0; l < kNumLinks; ++l) {
      const Link link = static_cast<Link>(l);
      // Link COM and angular velocities by central differences of positions and angles
      // along the motion q(t) = q + t q̇: independent of the Jacobians and of M.
      const Vec2 v = DirectionalDerivative(
          [&](const Vec5& x) { return model.Position(LinkCom(link), x, pis); }, q, qd, 1e-5);
      const Vec5 w = DirectionalDerivative([&](const Vec5& x) { return BipedModel::LinkAngles(x); },
                                           q, qd, 1e-5);
      link_energy += 0.5 * model.link_mass(link, pis) * v.squaredNorm() +
                     0.5 * model.link_inertia(link, pis) * w[l] * w[l];
    }
    const double ke = model.KineticEnergy(q, qd, pis);
    worst = std::max(worst, std::abs(ke - link_energy) / link_energy);
  }
  testing::ReportMeasured("kinetic_energy_max_relative_error", worst);
  EXPECT_LE(worst, 1e-7);
}

// Joint positions by an explicit walk down the chain with sin/cos of absolute angles.
TEST(ModelTest, ForwardKinematicsMatchesExplicitChain) {
  const BipedModel model(RabbitParams());
  const BipedParams& p = model.params();
  Rng rng = MakeRng(3);
  for (int i = 0; i < kSamples; ++i) {
    const Vec5 q = RandomConfiguration(&rng);
    const double torso = q[kTorso];
    const double stance_femur = torso + q[kStanceHip];
    const double stance_tibia = stance_femur + q[kStanceKnee];
    const double swing_femur = torso + q[kSwingHip];
    const double swing_tibia = swing_femur + q[kSwingKnee];
    auto down = [](double a) { return Vec2(std::sin(a), -std::cos(a)); };
    const Vec2 knee = -p.tibia.length * down(stance_tibia);
    const Vec2 hip = knee - p.femur.length * down(stance_femur);
    const Vec2 head = hip - p.torso.length * down(torso);
    const Vec2 swing_knee = hip + p.femur.length * down(swing_femur);
    const Vec2 swing_foot = swing_knee + p.tibia.length * down(swing_tibia);
    EXPECT_LE((model.Position(Point::kStanceKnee, q, true) - knee).norm(), 1e-14);
    EXPECT_LE((model.Position(Point::kHip, q, true) - hip).norm(), 1e-14);
    EXPECT_LE((model.Position(Point::kHead, q, true) - head).norm(), 1e-14);
    EXPECT_LE((model.Position(Point::kSwingKnee, q, true) - swing_knee).norm(), 1e-14);
    EXPECT_LE((model.Position(Point::kSwingFoot, q, true) - swing_foot).norm(), 1e-14);
    // Whole-body COM as the mass-weighted mean of the link COMs.
    Vec2 com = Vec2::Zero();
    for (int l = 0; l < kNumLinks; ++l) {
      const Link link = static_cast<Link>(l);
      com += model.link_mass(link, true) * model.Position(LinkCom(link), q, true);
    }
    EXPECT_LE((model.Position(Point::kCom, q, true) - com / model.total_mass()).norm(), 1e-14);
  }
}

TEST(ModelTest, JacobiansMatchFiniteDifferences) {
  const BipedModel model = LightProsthesisModel();
  Rng rng = MakeRng(4);
  const double h = 1e-6;
  for (int i = 0; i < 200; ++i) {
    const Vec5 q = RandomConfiguration(&rng);
    const bool pis = i % 2 == 1;
    for (int p = 0; p < kNumPoints; ++p) {
      const Point point = static_cast<Point>(p);
      const Mat2x5 j = model.Jacobian(point, q, pis);
      for (int c = 0; c < kNq; ++c) {
        const Vec2 fd = DirectionalDerivative(
            [&](const Vec5& x) { return model.Position(point, x, pis); }, q, Vec5::Unit(c), h);
        // Central difference error ~ h² |P'''| / 6 plus roundoff ~ eps / h.
        ASSERT_LE((j.col(c) - fd).norm(), 1e-8) << "point " << p << " column " << c;
      }
    }
  }
}

TEST(ModelTest, JacobianDotTimesVelocityMatchesFiniteDifferences) {
  const BipedModel model = LightProsthesisModel();
  Rng rng = MakeRng(5);
  for (int i = 0; i < 200; ++i) {
    const Vec5 q = RandomConfiguration(&rng);
    const Vec5 qd = RandomVelocity(&rng);
    const bool pis = i % 2 == 0;
    for (int p = 0; p < kNumPoints; ++p) {
      const Point point = static_cast<Point>(p);
      // d/dt (J(q(t)) q̇) along q(t) = q + t q̇.
      const Vec2 fd = DirectionalDerivative(
          [&](const Vec5& x) { return (model.Jacobian(point, x, pis) * qd).eval(); }, q, qd, 1e-6);
      const Vec2 jdqd = model.JacobianDotTimesVelocity(point, q, qd, pis);
      ASSERT_LE((jdqd - fd).norm(), 1e-6 * (1.0 + fd.norm())) << "point " << p;
    }
  }
}

// C q̇ = Ṁ q̇ − ½ ∂(q̇ᵀ M q̇)/∂q: the Lagrangian definition, by finite differences of M.
TEST(ModelTest, CoriolisMatchesLagrangianFromMassMatrixDerivatives) {
  const BipedModel model = LightProsthesisModel();
  Rng rng = MakeRng(6);
  for (int i = 0; i < 200; ++i) {
    const Vec5 q = RandomConfiguration(&rng);
    const Vec5 qd = RandomVelocity(&rng);
    const bool pis = i % 2 == 0;
    const Vec5 mdot_qd = DirectionalDerivative(
        [&](const Vec5& x) { return (model.MassMatrix(x, pis) * qd).eval(); }, q, qd, 1e-6);
    Vec5 dT_dq;
    for (int c = 0; c < kNq; ++c) {
      dT_dq[c] = DirectionalDerivative(
          [&](const Vec5& x) {
            return Eigen::Matrix<double, 1, 1>(model.KineticEnergy(x, qd, pis));
          },
          q, Vec5::Unit(c), 1e-6)[0];
    }
    const Vec5 expected = mdot_qd - dT_dq;
    const Vec5 c_qd = model.CoriolisTimesVelocity(q, qd, pis);
    ASSERT_LE((c_qd - expected).norm(), 1e-6 * (1.0 + expected.norm()));
  }
}

TEST(ModelTest, GravityIsGradientOfPotential) {
  const BipedModel model = LightProsthesisModel();
  Rng rng = MakeRng(7);
  for (int i = 0; i < 200; ++i) {
    const Vec5 q = RandomConfiguration(&rng);
    const bool pis = i % 2 == 0;
    Vec5 fd;
    for (int c = 0; c < kNq; ++c) {
      fd[c] = DirectionalDerivative(
          [&](const Vec5& x) { return Eigen::Matrix<double, 1, 1>(model.PotentialEnergy(x, pis)); },
          q, Vec5::Unit(c), 1e-6)[0];
    }
    ASSERT_LE((model.Gravity(q, pis) - fd).norm(), 1e-6 * (1.0 + fd.norm()));
  }
}

TEST(ModelTest, ForwardThenInverseDynamicsReturnsTheTorques) {
  const BipedModel model = LightProsthesisModel();
  Rng rng = MakeRng(8);
  double worst = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const Vec5 q = RandomConfiguration(&rng);
    const Vec5 qd = RandomVelocity(&rng);
    const Torques u = UniformVector<4>(&rng, Vec4::Constant(-100), Vec4::Constant(100));
    const bool pis = i % 2 == 0;
    const Vec5 qdd = model.ForwardDynamics(q, qd, u, pis);
    const Vec5 tau = model.InverseDynamics(q, qd, qdd, pis);
    Vec5 expected = model.InputMatrix() * u;
    worst = std::max(worst, (tau - expected).cwiseAbs().maxCoeff());
  }
  testing::ReportMeasured("forward_inverse_dynamics_max_torque_error_Nm", worst);
  EXPECT_LE(worst, 1e-9);
}

// Westervelt, Grizzle et al. (textbook) RABBIT impact pose: swing foot at (0.439, 0) m.
TEST(ModelTest, TextbookSpotCheckSwingFootPosition) {
  const BipedModel model(RabbitParams());
  const Vec5 q = testing::TextbookImpactConfiguration();
  const Vec2 foot = model.Position(Point::kSwingFoot, q, true);
  testing::ReportMeasured("textbook_swing_foot_x_m", foot.x());
  testing::ReportMeasured("textbook_swing_foot_y_m", foot.y());
  EXPECT_NEAR(foot.x(), 0.439, 1e-3);
  EXPECT_NEAR(foot.y(), 0.000, 1e-3);
}

TEST(ModelTest, GroundReactionSatisfiesNewtonForTheCom) {
  const BipedModel model = LightProsthesisModel();
  // Standing still, straight: the foot carries the weight and nothing else.
  const Vec2 standing = model.StanceGroundReaction(Vec5::Zero(), Vec5::Zero(), Vec5::Zero(), true);
  EXPECT_NEAR(standing.x(), 0.0, 1e-12);
  EXPECT_NEAR(standing.y(), model.total_mass() * model.params().gravity, 1e-9);
  // In motion: F = m (a_com + g ŷ), with a_com from second differences of the COM position.
  Rng rng = MakeRng(9);
  for (int i = 0; i < 50; ++i) {
    const Vec5 q = RandomConfiguration(&rng);
    const Vec5 qd = RandomVelocity(&rng, 1.0);
    const Vec5 qdd = RandomVelocity(&rng, 5.0);
    const double h = 1e-4;
    auto com_at = [&](double t) {
      return model.Position(Point::kCom, q + t * qd + 0.5 * t * t * qdd, true);
    };
    const Vec2 a_com = (com_at(h) - 2.0 * com_at(0.0) + com_at(-h)) / (h * h);
    const Vec2 expected = model.total_mass() * (a_com + Vec2(0.0, model.params().gravity));
    EXPECT_LE((model.StanceGroundReaction(q, qd, qdd, true) - expected).norm(), 1e-4);
  }
}

TEST(ModelTest, ProsthesisFlagSelectsTheShankParameters) {
  const BipedModel model = LightProsthesisModel();
  EXPECT_DOUBLE_EQ(model.link_mass(Link::kStanceTibia, true), 2.0);
  EXPECT_DOUBLE_EQ(model.link_mass(Link::kSwingTibia, true), 3.2);
  EXPECT_DOUBLE_EQ(model.link_mass(Link::kStanceTibia, false), 3.2);
  EXPECT_DOUBLE_EQ(model.link_mass(Link::kSwingTibia, false), 2.0);
  EXPECT_DOUBLE_EQ(model.total_mass(), 12.0 + 2 * 6.8 + 3.2 + 2.0);
  const Vec5 q = testing::TextbookImpactConfiguration();
  EXPECT_GT((model.MassMatrix(q, true) - model.MassMatrix(q, false)).norm(), 1e-3);
}

TEST(ModelTest, InvalidParametersThrowNamingTheField) {
  BipedParams p = RabbitParams();
  p.femur.mass = -1.0;
  try {
    BipedModel model(p);
    FAIL() << "no throw";
  } catch (const ContractViolation& e) {
    EXPECT_NE(std::string(e.what()).find("femur.mass"), std::string::npos) << e.what();
  }
}

TEST(ModelTest, LinkAngleMapsAreInverseAndMatchTheExplicitForms) {
  EXPECT_EQ(BipedModel::InverseLinkAngleMap() * BipedModel::LinkAngleMap(), Mat5::Identity());
  Rng rng = MakeRng(10);
  for (int i = 0; i < 100; ++i) {
    const Vec5 q = testing::RandomConfiguration(&rng);
    EXPECT_LE((BipedModel::LinkAngles(q) - BipedModel::LinkAngleMap() * q).norm(), 1e-15);
  }
}

TEST(ModelTest, ForwardDynamicsSolvesTheMassMatrixSystem) {
  // The link-space fast path against the textbook solve M q̈ = B u − C q̇ − G with Eigen.
  const BipedModel model = LightProsthesisModel();
  Rng rng = MakeRng(13);
  for (int i = 0; i < 500; ++i) {
    const Vec5 q = testing::RandomConfiguration(&rng);
    const Vec5 qd = testing::RandomVelocity(&rng);
    const Torques u = UniformVector<4>(&rng, Vec4::Constant(-100), Vec4::Constant(100));
    const bool pis = i % 2 == 0;
    const DynamicsTerms d = model.Dynamics(q, qd, pis);
    const Vec5 reference =
        d.mass_matrix.ldlt().solve(BipedModel::InputMatrix() * u - d.coriolis - d.gravity);
    ASSERT_LE((model.ForwardDynamics(q, qd, u, pis) - reference).norm(),
              1e-9 * (1.0 + reference.norm()));
  }
}

}  // namespace
}  // namespace triprtd::biped
