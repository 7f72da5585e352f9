// Safety over the whole step (libs/planner step_safety.h) on the library's fits
// (fits_rabbit.json): the slices' Taylor bounds against the fits themselves, the knee limits
// against the tracker's own envelope check, the clearance enclosure against forward
// kinematics by sampling (k_h, k_p, τ, q0 in the onset region), the rows inside the exact
// feasible set, and bad input.
#include "triprtd/planner/step_safety.h"

#include <gtest/gtest.h>

#include "support/fit_fixtures.h"
#include "triprtd/common/check.h"
#include "triprtd/common/rng.h"
#include "triprtd/planner/planner.h"
#include "triprtd/tracking/knee_trajectory.h"

namespace triprtd::planner {
namespace {

using reach::Subinterval;
using reach::UniformSubinterval;

// A square X_C of side 200 m: the safety rows alone decide.
ConstraintPolytope Everything() {
  ConstraintPolytope loose;
  loose.a.resize(4, 2);
  loose.a << 1, 0, -1, 0, 0, 1, 0, -1;
  loose.b = FacetValues::Constant(4, 100.0);
  return loose;
}

class StepSafetyTest : public testing::RabbitFitsTest {
 protected:
  biped::Vec5 OnsetNear(int s, Rng* rng) const {
    const biped::Vec5 q0 = (*fits_)[s].onset_state.q;
    const biped::Vec5 d = biped::Vec5::Constant(reach::kOnsetAngleTolerance);
    return UniformVector<5>(rng, q0 - d, q0 + d);
  }
  StepSafety Safety(tracking::KneeEnvelope limits = {}) const {
    return StepSafety(model_, *fits_, limits,
                      std::vector<ObstacleGeometry>(fits_->size(), {0.03, 0.07}));
  }
};

TEST_F(StepSafetyTest, SliceBoundsHoldTheFitsPositionAndRate) {
  Rng rng = MakeRng(11);
  long samples = 0;
  for (const stumble::StepLengthFit& fit : *fits_) {
    for (int j = 0; j < biped::kNq; ++j) {
      for (auto [lo, hi] : {std::pair{0.0, 0.125}, std::pair{0.375, 0.5}, std::pair{0.5, 0.55},
                            std::pair{0.9, 1.0}}) {
        const StepSafety::SliceData s = SliceOf(fit.joints[j], lo, hi);
        // At the centre the Taylor value is the fit's own.
        const std::array<double, 2> mid = fit.joints[j].PositionAffine(0.5 * (lo + hi));
        EXPECT_NEAR(s.p.value, mid[0], 1e-12);
        EXPECT_NEAR(s.q.value, mid[1], 1e-12);
        for (int n = 0; n < 200; ++n, ++samples) {
          const double tau = UniformScalar(&rng, lo, hi);
          const std::array<double, 2> pq = fit.joints[j].PositionAffine(tau);
          EXPECT_LE(std::abs(pq[0] - s.p.value), s.p.spread);
          EXPECT_LE(std::abs(pq[1] - s.q.value), s.q.spread);
          // The velocity per unit τ: P' + k Q' at k = 0 and 1 (τ = 0.5 is the catch piece's).
          const double t = s.piece == 1 ? std::max(tau, 0.5 + 1e-15) : tau;
          const double v0 = fit.joints[j].Velocity(t, 0.0), v1 = fit.joints[j].Velocity(t, 1.0);
          EXPECT_LE(std::abs(v0 - s.dp.value), s.dp.spread + 1e-12);
          EXPECT_LE(std::abs(v1 - v0 - s.dq.value), s.dq.spread + 1e-12);
        }
      }
    }
  }
  EXPECT_GT(samples, 10000);
}

// The knee: every k_p the rows allow, at every sampled τ and k_h ∈ K̄h, passes the envelope
// check the tracker itself runs (KneeTrajectory::AtTau, anchored at the onset).
TEST_F(StepSafetyTest, KneeWithinTheEnvelopeWhereverTheRowsAllow) {
  // Tighter than the actuator, so the limits cut: the fits' knee spans about −0.16 … 0.375 rad.
  tracking::KneeEnvelope limits;
  limits.q_max = 0.3;
  limits.rate_max = 4.0;
  const StepSafety safety = Safety(limits);
  Rng rng = MakeRng(12);
  long samples = 0, cut = 0, empty = 0;
  for (int s = 0; s < static_cast<int>(fits_->size()); ++s) {
    for (int ih = 0; ih < 10; ++ih) {
      for (int ip = 0; ip < 10; ++ip) {
        const Subinterval kh = UniformSubinterval(ih, 10), kp = UniformSubinterval(ip, 10);
        const biped::Vec5 q0 = OnsetNear(s, &rng);
        const Result<SafetyRows> rows = safety.Rows(s, q0, kh, kp, {true, false, false});
        ASSERT_TRUE(rows) << rows.error().message;
        if (rows->knee_empty()) {
          ++empty;
          continue;
        }
        cut += rows->k_lo > kp.lo || rows->k_hi < kp.hi;
        for (int n = 0; n < 110; ++n, ++samples) {
          const double k_h = UniformScalar(&rng, kh.lo, kh.hi);
          const double k_p = UniformScalar(&rng, rows->k_lo, rows->k_hi);
          // As the tracker admits a command (from the fit's onset) and as it follows it
          // (anchored at the measured onset).
          const tracking::KneeTrajectory command((*fits_)[s], k_h, k_p);
          const double tau = UniformScalar(&rng, 0.0, 1.0);
          for (const tracking::KneeTrajectory& knee : {command, command.AnchoredAt(q0)}) {
            const tracking::KneeReference r = knee.AtTau(tau);
            EXPECT_GE(r.q, limits.q_min);
            EXPECT_LE(r.q, limits.q_max) << "step " << s << " tau " << tau;
            EXPECT_LE(std::abs(r.rate), limits.rate_max) << "step " << s << " tau " << tau;
          }
        }
      }
    }
  }
  EXPECT_GE(samples, 100000);  // each checked as commanded and as followed
  // The test means something only if the limits cut some K̄p and leave others whole.
  EXPECT_GT(cut + empty, 0);
  EXPECT_LT(empty, 1000);
  std::printf("knee rows: %ld samples, %ld K_p cut, %ld empty of 1000\n", samples, cut, empty);
}

// The clearance enclosure: the foot's true height (forward kinematics of the fitted
// trajectory) lies between each slice's bounds, and its x inside the slice's range.
TEST_F(StepSafetyTest, FootHeightEnclosureHoldsForSampledPoints) {
  const StepSafety safety = Safety();
  Rng rng = MakeRng(13);
  long samples = 0, below = 0, outside_x = 0;
  double tightest = 1e9;
  for (int s = 0; s < static_cast<int>(fits_->size()); ++s) {
    for (int ih = 0; ih < 10; ++ih) {
      for (int ip = 0; ip < 10; ++ip) {
        const Subinterval kh = UniformSubinterval(ih, 10), kp = UniformSubinterval(ip, 10);
        const biped::Vec5 q0 = OnsetNear(s, &rng);
        const Result<SafetyRows> rows = safety.Rows(s, q0, kh, kp, {false, true, false});
        ASSERT_TRUE(rows) << rows.error().message;
        ASSERT_EQ(rows->clearance.size(), 24u);
        for (int n = 0; n < 100; ++n, ++samples) {
          const ClearanceSlice& slice = rows->clearance[n % rows->clearance.size()];
          const double k_h = UniformScalar(&rng, kh.lo, kh.hi);
          const double k_p = UniformScalar(&rng, kp.lo, kp.hi);
          const double tau = UniformScalar(&rng, slice.tau_lo, slice.tau_hi);
          const biped::Vec5 q = q0 + (*fits_)[s].Offset(tau, k_h, k_p);
          const biped::Vec2 foot = model_.Position(biped::Point::kSwingFoot, q, true);
          const double kappa = kp.Factor(k_p);
          const double lower = slice.lower[0] + (slice.lower[1] + slice.lower[2] * kappa) * kappa;
          below += foot.y() < lower;
          outside_x += foot.x() < slice.x_lo || foot.x() > slice.x_hi;
          tightest = std::min(tightest, foot.y() - lower);
        }
      }
    }
  }
  EXPECT_GE(samples, 100000);
  EXPECT_EQ(below, 0);
  EXPECT_EQ(outside_x, 0);
  std::printf("clearance enclosure: %ld samples, smallest room above the bound %.3g m\n", samples,
              tightest);
}

// The rows in the subproblem: the exact feasible set stays inside the knee bounds, matches
// the sign of every row on a grid, and the margin counts the clearance rows.
TEST_F(StepSafetyTest, ExactFeasibleSetRespectsTheSafetyRows) {
  tracking::KneeEnvelope limits;
  limits.q_max = 0.3;
  const StepSafety safety = Safety(limits);
  const reach::HeelStrikeReach reach(model_, *fits_);
  Rng rng = MakeRng(14);
  long checked = 0, mismatches = 0;
  for (int s = 0; s < static_cast<int>(fits_->size()); ++s) {
    for (int ip = 0; ip < 10; ++ip) {
      const Subinterval kh = UniformSubinterval(5, 10), kp = UniformSubinterval(ip, 10);
      const biped::Vec5 q0 = OnsetNear(s, &rng);
      const reach::HeelStrikeSet set = *reach.Compose(s, q0, kh, kp);
      const SafetyRows rows = *safety.Rows(s, q0, kh, kp, {});
      const Constraint c(set, Everything(), &rows);
      ASSERT_EQ(c.rows(), 4 + static_cast<int>(rows.clearance.size()));
      const FeasibleSet intervals = FeasibleIntervals(c);
      for (const auto& [lo, hi] : intervals) {
        EXPECT_GE(lo, rows.k_lo - 1e-12);
        EXPECT_LE(hi, rows.k_hi + 1e-12);
      }
      for (int g = 0; g <= 400; ++g, ++checked) {
        const double k = kp.lo + g * (kp.hi - kp.lo) / 400;
        bool inside = false, near_edge = false;
        for (const auto& [lo, hi] : intervals) {
          inside |= k > lo && k < hi;
          near_edge |= std::abs(k - lo) < 1e-9 || std::abs(k - hi) < 1e-9;
        }
        if (!near_edge && inside != (c.Margin(k) > 0.0)) ++mismatches;
      }
    }
  }
  EXPECT_EQ(mismatches, 0) << "of " << checked;
}

// Ipopt takes the same rows: its answers lie inside the knee bounds and the exact set.
TEST_F(StepSafetyTest, IpoptAnswersRespectTheSafetyRows) {
  tracking::KneeEnvelope limits;
  limits.q_max = 0.3;
  const StepSafety safety = Safety(limits);
  const reach::HeelStrikeReach reach(model_, *fits_);
  const IpoptSolver ipopt;
  int feasible = 0;
  for (int s = 0; s < static_cast<int>(fits_->size()); ++s) {
    for (int ip = 0; ip < 10; ++ip) {
      const Subinterval kh = UniformSubinterval(5, 10), kp = UniformSubinterval(ip, 10);
      const biped::Vec5 q0 = (*fits_)[s].onset_state.q;
      const reach::HeelStrikeSet set = *reach.Compose(s, q0, kh, kp);
      const SafetyRows rows = *safety.Rows(s, q0, kh, kp, safety.DefaultRequest());
      const Constraint c(set, Everything(), &rows);
      const PlanResult plan = ipopt.Solve(c, Cost::Preferred(0.5));
      const FeasibleSet exact = FeasibleIntervals(c);
      EXPECT_EQ(plan.feasible(), !exact.empty()) << "step " << s << " K_p " << ip;
      if (!plan.feasible()) continue;
      ++feasible;
      EXPECT_GE(plan.k_p, rows.k_lo);
      EXPECT_LE(plan.k_p, rows.k_hi);
      EXPECT_GT(c.Margin(plan.k_p), 0.0);
    }
  }
  EXPECT_GT(feasible, 0);
}

TEST_F(StepSafetyTest, BadInputIsRefusedNamingIt) {
  tracking::KneeEnvelope inverted;
  inverted.q_min = 0.5;
  inverted.q_max = -0.5;
  EXPECT_THROW(
      {
        try {
          Safety(inverted);
        } catch (const ContractViolation& e) {
          EXPECT_NE(std::string(e.what()).find("q_min < q_max"), std::string::npos) << e.what();
          throw;
        }
      },
      ContractViolation);
  tracking::KneeEnvelope nan_rate;
  nan_rate.rate_max = std::nan("");
  EXPECT_THROW(Safety(nan_rate), ContractViolation);
  for (auto [settings, key] :
       {std::pair{StepSafetySettings{.knee_slices = 7}, "knee_slices"},
        std::pair{StepSafetySettings{.clearance_slices = 0}, "clearance_slices"},
        std::pair{StepSafetySettings{.clearance_end = 0.4}, "clearance_end"},
        std::pair{StepSafetySettings{.ground_clearance = -0.01}, "ground_clearance"}}) {
    try {
      StepSafety(model_, *fits_, {}, {}, settings);
      ADD_FAILURE() << key << " accepted";
    } catch (const ContractViolation& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(
      StepSafety(model_, *fits_, {}, std::vector<ObstacleGeometry>(fits_->size(), {-0.01, 0.07})),
      ContractViolation);
  EXPECT_THROW(StepSafety(model_, *fits_, {}, {{0.03, 0.07}}), ContractViolation);  // one for ten
  const StepSafety safety = Safety();
  const biped::Vec5 q0 = (*fits_)[0].onset_state.q;
  EXPECT_FALSE(safety.Rows(99, q0, {0, 0.1}, {0, 0.1}, {}));
  EXPECT_FALSE(safety.Rows(0, biped::Vec5::Constant(std::nan("")), {0, 0.1}, {0, 0.1}, {}));
  EXPECT_FALSE(safety.Rows(0, q0, {0.2, 0.1}, {0, 0.1}, {}));
  // The obstacle's clearance on a trip without an obstacle: refused naming the constraint.
  const StepSafety no_obstacle(model_, *fits_, {}, {});
  const Result<SafetyRows> none = no_obstacle.Rows(0, q0, {0, 0.1}, {0, 0.1}, {true, true, true});
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("obstacle_clearance"), std::string::npos);
  EXPECT_TRUE(no_obstacle.Rows(0, q0, {0, 0.1}, {0, 0.1}, no_obstacle.DefaultRequest()));
}

}  // namespace
}  // namespace triprtd::planner
