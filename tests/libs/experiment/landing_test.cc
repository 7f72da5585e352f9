// Where a trial lands: signed distances against a dense boundary sampling, X_R(k_p*; K̄h)
// against the fitted trajectories' exact heel strikes (tests/fixtures/fits_rabbit.json), and
// the landing point of a simulated stumble against the fit it was made from.
#include "triprtd/experiment/landing.h"

#include <cmath>

#include <gtest/gtest.h>

#include "support/biped_fixtures.h"
#include "support/fit_fixtures.h"
#include "triprtd/common/check.h"
#include "triprtd/common/rng.h"
#include "triprtd/stumble/stumble_io.h"
#include "triprtd/targetset/target_set.h"

namespace triprtd::experiment {
namespace {

using targetset::Point2;

// The distance from x to the polygon's boundary, by 4000 points on each edge.
double BoundaryDistance(const std::vector<Point2>& v, const Point2& x) {
  double best = 1e300;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Point2& a = v[i];
    const Point2& b = v[(i + 1) % v.size()];
    for (int k = 0; k <= 4000; ++k)
      best = std::min(best, (x - (a + (b - a) * (k / 4000.0))).norm());
  }
  return best;
}

TEST(LandingTest, SignedDistanceMatchesADenseBoundaryAndTheContainmentTest) {
  const std::vector<Point2> square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_NEAR(SignedDistance(square, {0.25, 0.5}), -0.25, 1e-12);
  EXPECT_NEAR(SignedDistance(square, {2.0, 0.5}), 1.0, 1e-12);
  EXPECT_NEAR(SignedDistance(square, {2.0, 2.0}), std::sqrt(2.0), 1e-12);
  const std::vector<Point2> pentagon = {{0, 0}, {2, -0.5}, {3, 1}, {1.5, 2.5}, {-0.5, 1.5}};
  const targetset::ConvexPolygon polygon = targetset::FromVertices(pentagon);
  Rng rng = MakeRng(7);
  int inside = 0;
  for (int i = 0; i < 500; ++i) {
    const Point2 x(UniformScalar(&rng, -1.5, 4.0), UniformScalar(&rng, -1.5, 3.5));
    const double d = SignedDistance(pentagon, x);
    EXPECT_EQ(d <= 0.0, polygon.Contains(x)) << x.transpose();
    EXPECT_NEAR(std::abs(d), BoundaryDistance(pentagon, x), 2e-3) << x.transpose();
    inside += d <= 0.0;
  }
  EXPECT_GT(inside, 50);  // both sides were tried
  EXPECT_LT(inside, 450);
  // A degenerate set (a segment) has no inside: the distance to it.
  EXPECT_NEAR(SignedDistance({{0, 0}, {1, 0}}, {0.5, 1.0}), 1.0, 1e-12);
  EXPECT_NEAR(SignedDistance({{0, 0}, {1, 0}}, {0.5, 0.0}), 0.0, 1e-12);
  EXPECT_THROW(SignedDistance({}, {0, 0}), ContractViolation);
}

class LandingFitTest : public testing::RabbitFitsTest {};

// The paper's claim at the plan: every k_h of K̄h with the knee at k_p* lands in X_R(k_p*; K̄h).
TEST_F(LandingFitTest, TheFittedHeelStrikesAtThePlanLieInReachAtPlan) {
  const reach::HeelStrikeReach reach(model_, *fits_);
  Rng rng = MakeRng(11);
  int checked = 0;
  for (int s = 0; s < reach.step_lengths(); s += 3) {
    const stumble::StepLengthFit& fit = reach.fit(s);
    for (int ih = 0; ih < 10; ih += 3) {
      const reach::Subinterval kh = reach::UniformSubinterval(ih, 10);
      const reach::Subinterval kp = reach::UniformSubinterval(ih, 10);
      Result<reach::HeelStrikeSet> set = reach.Compose(s, fit.onset_state.q, kh, kp);
      ASSERT_TRUE(set) << set.error().message;
      const double k_p = UniformScalar(&rng, kp.lo, kp.hi);
      const std::vector<Point2> xr = ReachAtPlan(*set, k_p);
      for (int m = 0; m < 20; ++m) {
        const double k_h = kh.lo + (kh.hi - kh.lo) * m / 19.0;
        const Point2 exact = targetset::TargetCoordinates(
            model_, fit.onset_state.q + fit.Offset(1.0, k_h, k_p),
            fit.VelocityPerTau(1.0, k_h, k_p), fit.onset_state.prosthesis_in_stance);
        EXPECT_LE(SignedDistance(xr, exact), 1e-9) << "step " << s << " k_h " << k_h;
        ++checked;
      }
      EXPECT_THROW(ReachAtPlan(*set, kp.hi + 0.05), ContractViolation);
    }
  }
  EXPECT_EQ(checked, 4 * 4 * 20);
}

TEST(LandingPointTest, NoHeelStrikeNoPoint) {
  const biped::BipedModel model{biped::RabbitParams()};
  stumble::StumbleOutcome fell;
  fell.completed_stumble_step = false;
  EXPECT_FALSE(LandingPoint(model, fell).has_value());
}

// τ is timed by the trial's own release and strike: the same state reached twice as slowly
// has half the velocity per second and the same velocity per unit τ.
TEST(LandingPointTest, VelocityIsPerUnitTauOfTheTrial) {
  const biped::BipedModel model{biped::RabbitParams()};
  stumble::StumbleOutcome o;
  o.completed_stumble_step = true;
  o.times = {0.0, 0.1, 0.4};
  o.pre_impact.q << 0.05, 2.9, 3.5, 0.3, 0.1;
  o.pre_impact.qd << -0.2, 0.5, 1.5, -1.0, 0.4;
  o.pre_impact.prosthesis_in_stance = true;
  const std::optional<Point2> fast = LandingPoint(model, o);
  stumble::StumbleOutcome slow = o;
  slow.times.strike = 0.1 + 2.0 * 0.3;
  slow.pre_impact.qd = o.pre_impact.qd / 2.0;
  const std::optional<Point2> slower = LandingPoint(model, slow);
  ASSERT_TRUE(fast && slower);
  EXPECT_NEAR((*fast - *slower).norm(), 0.0, 1e-12);
  // The position coordinate is the kinematics alone; the rate one is (J_com q̇)_x · Δt / (1 − τ_r).
  const double com_rate =
      (model.Jacobian(biped::Point::kCom, o.pre_impact.q, true) * o.pre_impact.qd).x();
  EXPECT_NEAR(fast->y(), com_rate * 0.3 / 0.5, 1e-12);
}

}  // namespace
}  // namespace triprtd::experiment
