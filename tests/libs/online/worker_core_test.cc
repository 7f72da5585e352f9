// WorkerCore against the planner it wraps: on every subproblem of the fixtures its decision is
// planner::PlanSubproblem's, bit for bit, on a reach built the way libs/experiment builds it;
// malformed requests come back as kBadInput naming the field; Ipopt answers lie in the exact
// feasible set; and ten workers plus the arbiter pick what the in-process experiment picks.
#include "triprtd/online/worker_core.h"

#include <bit>
#include <cmath>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>

#include "online_fixtures.h"
#include "triprtd/common/check.h"
#include "triprtd/online/arbiter_core.h"

namespace triprtd::online {
namespace {

constexpr int kSubintervals = 10;

// "s3 ih4 ip5" (a stream: GCC 12 warns falsely on "literal" + std::to_string(...) at -O3).
std::string Where(int s, int ih, int ip) {
  std::ostringstream out;
  out << "s" << s << " ih" << ih << " ip" << ip;
  return out.str();
}

bool SameBits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

class OnlineWorkerCoreTest : public ::testing::Test {
 protected:
  const PlanningContext& context_ = testing::FixtureContext();
  // Built exactly as libs/experiment's RunExperiment builds its own.
  const reach::HeelStrikeReach experiment_reach_{context_.model(), context_.fits(), kSubintervals};

  PlanRequestData Request(int s, int ih) const {
    PlanRequestData r;
    r.request_id = 1000 + 10 * s + ih;
    r.trial_id = 7;
    r.q0 = context_.fits()[s].onset_state.q;
    r.step_length_index = s;
    const reach::Subinterval kh = reach::UniformSubinterval(ih, kSubintervals);
    r.kh_lo = kh.lo;
    r.kh_hi = kh.hi;
    return r;
  }
  // The request's constraints over the whole step, as the worker builds them.
  planner::SafetyRows Rows(const PlanRequestData& r, const reach::Subinterval& kp) const {
    return *context_.safety().Rows(r.step_length_index, r.q0, {r.kh_lo, r.kh_hi}, kp, r.safety);
  }
  planner::PlanResult Reference(const PlanRequestData& r, const reach::Subinterval& kp,
                                const planner::Cost& cost) const {
    const reach::HeelStrikeSet set =
        *experiment_reach_.Compose(r.step_length_index, r.q0, {r.kh_lo, r.kh_hi}, kp);
    const planner::SafetyRows rows = Rows(r, kp);
    return planner::PlanSubproblem(set, context_.target(r.step_length_index), cost,
                                   planner::ExactSolver(), &rows);
  }
};

void ExpectSameDecision(const PlanResultData& got, const planner::PlanResult& want,
                        const std::string& where) {
  EXPECT_EQ(got.status, want.status) << where;
  EXPECT_TRUE(SameBits(got.kp_star, want.k_p))
      << where << ": k_p " << got.kp_star << " vs " << want.k_p;
  EXPECT_TRUE(SameBits(got.margin, want.margin))
      << where << ": margin " << got.margin << " vs " << want.margin;
  EXPECT_TRUE(SameBits(got.cost, want.cost)) << where;
  EXPECT_EQ(got.detail, want.detail.c_str()) << where;
}

TEST_F(OnlineWorkerCoreTest, EqualsPlanSubproblemBitForBitOnEverySubproblem) {
  int feasible = 0, compared = 0;
  for (int ip = 0; ip < kSubintervals; ++ip) {
    const WorkerCore worker(context_, ip, reach::UniformSubinterval(ip, kSubintervals));
    for (int s = 0; s < context_.step_lengths(); ++s) {
      for (int ih = 0; ih < kSubintervals; ++ih) {
        const PlanRequestData request = Request(s, ih);
        const PlanResultData got = worker.Handle(request);
        const std::string where = Where(s, ih, ip);
        ExpectSameDecision(got, Reference(request, worker.kp(), planner::Cost::Zero()), where);
        EXPECT_EQ(got.request_id, request.request_id);
        EXPECT_EQ(got.worker_id, ip);
        EXPECT_EQ(got.kp_lo, worker.kp().lo);
        EXPECT_EQ(got.kp_hi, worker.kp().hi);
        EXPECT_GE(got.reach_us, 0.0);
        EXPECT_GE(got.total_us + 1e-6, got.reach_us + got.constraint_us + got.solve_us);
        if (got.feasible()) {
          ++feasible;
          EXPECT_GT(got.margin, 0.0);
          bool inside = false;
          for (const auto& [lo, hi] : got.feasible_set)
            inside |= got.kp_star > lo && got.kp_star < hi;
          EXPECT_TRUE(inside) << where;
        }
        ++compared;
      }
    }
  }
  testing::ReportMeasured("subproblems compared", compared);
  testing::ReportMeasured("feasible subproblems", feasible);
  EXPECT_EQ(compared, 1000);
  EXPECT_GT(feasible, 0);
}

TEST_F(OnlineWorkerCoreTest, FeasibleSetIsThePlannersExactSet) {
  for (int s : {0, 5, 9}) {
    for (int ip : {0, 3, 6, 9}) {
      const WorkerCore worker(context_, ip, reach::UniformSubinterval(ip, kSubintervals));
      const PlanRequestData request = Request(s, 4);
      const PlanResultData got = worker.Handle(request);
      const reach::HeelStrikeSet set =
          *experiment_reach_.Compose(s, request.q0, {request.kh_lo, request.kh_hi}, worker.kp());
      planner::ConstraintPolytope xc =
          planner::PontryaginDifference(context_.target(s), set.buffer);
      if (xc.empty()) {
        EXPECT_EQ(got.status, planner::PlanStatus::kEmptyConstraintSet);
        EXPECT_TRUE(got.feasible_set.empty());
        continue;
      }
      const planner::SafetyRows rows = Rows(request, worker.kp());
      const auto want = planner::FeasibleIntervals(planner::Constraint(set, std::move(xc), &rows));
      ASSERT_EQ(got.feasible_set.size(), want.size());
      for (size_t i = 0; i < want.size(); ++i) {
        EXPECT_TRUE(SameBits(got.feasible_set[i].first, want[i].first));
        EXPECT_TRUE(SameBits(got.feasible_set[i].second, want[i].second));
      }
      EXPECT_EQ(got.feasible(), !want.empty());
    }
  }
}

TEST_F(OnlineWorkerCoreTest, OtherCostsEqualPlanSubproblemToo) {
  int feasible = 0;
  for (int s : {2, 7}) {
    const planner::Cost work =
        planner::Cost::KneeWork(context_.fits()[s].joints[biped::kStanceKnee]);
    for (int ih = 0; ih < kSubintervals; ++ih) {
      for (int ip = 0; ip < kSubintervals; ++ip) {
        const WorkerCore worker(context_, ip, reach::UniformSubinterval(ip, kSubintervals));
        PlanRequestData request = Request(s, ih);
        request.cost_kind = planner::Cost::Kind::kPreferred;
        request.preferred_kp = 0.42;
        const PlanResultData preferred = worker.Handle(request);
        ExpectSameDecision(preferred,
                           Reference(request, worker.kp(), planner::Cost::Preferred(0.42)),
                           "preferred");
        request.cost_kind = planner::Cost::Kind::kKneeWork;
        const PlanResultData knee = worker.Handle(request);
        ExpectSameDecision(knee, Reference(request, worker.kp(), work), "knee work");
        feasible += knee.feasible();
      }
    }
  }
  testing::ReportMeasured("feasible knee-work subproblems (of 200)", feasible);
  EXPECT_GT(feasible, 0);
}

TEST_F(OnlineWorkerCoreTest, BadInputIsAStatusNamingTheField) {
  const WorkerCore worker(context_, 3, reach::UniformSubinterval(3, kSubintervals));
  const PlanRequestData good = Request(4, 5);
  struct Case {
    const char* field;
    PlanRequestData request;
  };
  std::vector<Case> cases;
  auto add = [&](const char* field, auto mutate) {
    PlanRequestData r = good;
    mutate(r);
    cases.push_back({field, r});
  };
  const double nan = std::numeric_limits<double>::quiet_NaN(),
               inf = std::numeric_limits<double>::infinity();
  add("q0[2]", [&](PlanRequestData& r) { r.q0[2] = nan; });
  add("q0[0]", [&](PlanRequestData& r) { r.q0[0] = inf; });
  add("kh_lo", [&](PlanRequestData& r) { r.kh_lo = nan; });
  add("kh_hi", [&](PlanRequestData& r) { r.kh_hi = -inf; });
  add("kh_lo > kh_hi", [](PlanRequestData& r) {
    r.kh_lo = 0.6;
    r.kh_hi = 0.4;
  });
  add("kh_hi", [](PlanRequestData& r) { r.kh_hi = 1.5; });
  add("kh_lo", [](PlanRequestData& r) { r.kh_lo = -0.1; });
  add("step_length_index", [](PlanRequestData& r) { r.step_length_index = 10; });
  add("step_length_index", [](PlanRequestData& r) { r.step_length_index = -1; });
  add("deadline_s", [](PlanRequestData& r) { r.deadline_s = 0.0; });
  add("deadline_s", [&](PlanRequestData& r) { r.deadline_s = nan; });
  add("deadline_s", [&](PlanRequestData& r) { r.deadline_s = inf; });
  add("deadline_s", [](PlanRequestData& r) { r.deadline_s = -1.0; });
  add("cost_kind", [](PlanRequestData& r) { r.cost_kind = static_cast<planner::Cost::Kind>(7); });
  add("preferred_kp", [&](PlanRequestData& r) {
    r.cost_kind = planner::Cost::Kind::kPreferred;
    r.preferred_kp = nan;
  });
  add("preferred_kp", [](PlanRequestData& r) {
    r.cost_kind = planner::Cost::Kind::kPreferred;
    r.preferred_kp = 1.2;
  });
  add("solver", [](PlanRequestData& r) { r.solver = static_cast<PlanRequestData::SolverKind>(5); });
  // Outside the onset region the reachable sets hold for, the worker refuses.
  add("q0 outside the onset region",
      [](PlanRequestData& r) { r.q0[biped::kSwingHip] += 1.1 * reach::kOnsetAngleTolerance; });
  for (const Case& c : cases) {
    PlanResultData got;
    ASSERT_NO_THROW(got = worker.Handle(c.request)) << c.field;
    EXPECT_EQ(got.status, planner::PlanStatus::kBadInput) << c.field;
    EXPECT_EQ(got.detail.rfind(c.field, 0), 0u)
        << "detail \"" << got.detail << "\" should start with " << c.field;
    EXPECT_EQ(got.request_id, good.request_id);
    EXPECT_EQ(got.worker_id, 3);
    EXPECT_TRUE(got.feasible_set.empty());
  }
  // The unmodified request is fine.
  EXPECT_NE(worker.Handle(good).status, planner::PlanStatus::kBadInput);
}

// The constraints over the whole step: a constraint the bundle has no data for (the obstacle's,
// on a context without one) is a bad-input status naming it; with the knee limits tightened the
// answer changes, stays inside them and still equals the planner's.
TEST_F(OnlineWorkerCoreTest, StepSafetyIsPartOfTheRequest) {
  const WorkerCore worker(context_, 3, reach::UniformSubinterval(3, kSubintervals));
  PlanRequestData request = Request(4, 5);
  request.safety.obstacle_clearance = true;
  const PlanResultData refused = worker.Handle(request);
  EXPECT_EQ(refused.status, planner::PlanStatus::kBadInput);
  EXPECT_NE(refused.detail.find("obstacle_clearance"), std::string::npos) << refused.detail;

  PlanningContext tight = PlanningContext::FromParts(biped::RabbitParams(), testing::FixtureFits(),
                                                     testing::FixtureTargetSets());
  tracking::KneeEnvelope limits;
  limits.rate_max = 1.0;  // far below the fits' knee rates: no k_p keeps it
  ASSERT_TRUE(tight.ConfigureSafety(limits, {}));
  int changed = 0;
  for (int s = 0; s < context_.step_lengths(); ++s) {
    for (int ip = 0; ip < kSubintervals; ++ip) {
      const reach::Subinterval kp = reach::UniformSubinterval(ip, kSubintervals);
      const WorkerCore loose_worker(context_, ip, kp), tight_worker(tight, ip, kp);
      PlanRequestData r = Request(s, 5);
      const PlanResultData with = tight_worker.Handle(r);
      r.safety = {false, false, false};
      const PlanResultData without = loose_worker.Handle(r);
      changed += with.feasible() != without.feasible();
      EXPECT_FALSE(with.feasible() && !without.feasible()) << Where(s, 5, ip);
      for (const auto& [lo, hi] : with.feasible_set) {
        const planner::SafetyRows rows = *tight.safety().Rows(
            s, r.q0, {r.kh_lo, r.kh_hi}, kp, planner::SafetyRequest{true, false, false});
        EXPECT_GE(lo, rows.k_lo - 1e-12) << Where(s, 5, ip);
        EXPECT_LE(hi, rows.k_hi + 1e-12) << Where(s, 5, ip);
      }
    }
  }
  EXPECT_GT(changed, 0) << "the tightened knee limits never changed an answer";
  EXPECT_FALSE(tight.ConfigureSafety(tracking::KneeEnvelope{.q_min = 1, .q_max = -1}, {}));
}

TEST_F(OnlineWorkerCoreTest, ConstructionRejectsBadConfiguration) {
  EXPECT_THROW(WorkerCore(context_, -1, {0.0, 0.1}), ContractViolation);
  EXPECT_THROW(WorkerCore(context_, 0, {0.5, 0.4}), ContractViolation);
  EXPECT_THROW(WorkerCore(context_, 0, {-0.1, 0.1}), ContractViolation);
  EXPECT_THROW(WorkerCore(context_, 0, {0.9, std::numeric_limits<double>::quiet_NaN()}),
               ContractViolation);
}

TEST_F(OnlineWorkerCoreTest, IpoptAnswersLieInTheReportedFeasibleSet) {
  int solved = 0, deadlines = 0;
  for (int s = 0; s < context_.step_lengths() && solved < 6; ++s) {
    for (int ih = 2; ih < 8 && solved < 6; ih += 2) {
      for (int ip = 0; ip < kSubintervals && solved < 6; ++ip) {
        const WorkerCore worker(context_, ip, reach::UniformSubinterval(ip, kSubintervals));
        PlanRequestData request = Request(s, ih);
        if (!worker.Handle(request).feasible()) continue;
        request.solver = PlanRequestData::kIpopt;
        request.deadline_s = 0.5;  // generous: the check is about where, not how fast
        const PlanResultData got = worker.Handle(request);
        if (got.status == planner::PlanStatus::kDeadline) {
          ++deadlines;
          continue;
        }
        ASSERT_TRUE(got.feasible()) << got.detail;
        bool inside = false;
        for (const auto& [lo, hi] : got.feasible_set)
          inside |= got.kp_star >= lo && got.kp_star <= hi;
        EXPECT_TRUE(inside) << "s" << s << " ih" << ih << " ip" << ip << " k_p " << got.kp_star;
        EXPECT_GT(got.margin, 0.0);
        EXPECT_GT(got.solve_us, 0.0);
        ++solved;
      }
    }
  }
  testing::ReportMeasured("Ipopt solves checked", solved);
  testing::ReportMeasured("Ipopt deadlines", deadlines);
  EXPECT_GT(solved, 0);
}

// Ten workers (one per K̄p) and the arbiter, fed in order, decide what RunExperiment decides:
// the first feasible K̄p in order, with the same k_p* and margin.
TEST_F(OnlineWorkerCoreTest, WorkersAndArbiterReproduceTheInProcessExperiment) {
  std::vector<WorkerCore> workers;
  for (int ip = 0; ip < kSubintervals; ++ip)
    workers.emplace_back(context_, ip, reach::UniformSubinterval(ip, kSubintervals));
  ArbiterCore arbiter(kSubintervals, 0.1);
  int recoveries = 0;
  double now = 0.0;
  for (int s = 0; s < context_.step_lengths(); ++s) {
    for (int ih = 0; ih < kSubintervals; ++ih) {
      // The experiment's rule.
      bool feasible = false;
      int index = -1;
      double k_p = 0, margin = 0;
      for (int ip = 0; ip < kSubintervals && !feasible; ++ip) {
        const planner::PlanResult e = Reference(
            Request(s, ih), reach::UniformSubinterval(ip, kSubintervals), planner::Cost::Zero());
        if (e.feasible()) {
          feasible = true;
          index = ip;
          k_p = e.k_p;
          margin = e.margin;
        }
      }
      // The distributed rule, results offered in reverse order to show order does not matter.
      PlanRequestData request = Request(s, ih);
      request.request_id = arbiter.Begin(static_cast<std::uint32_t>(s * 10 + ih), now);
      for (int ip = kSubintervals - 1; ip >= 0; --ip) {
        ASSERT_TRUE(arbiter.Offer(workers[ip].Handle(request), now + 0.001).accepted());
      }
      ASSERT_TRUE(arbiter.Complete());
      const Decision d = arbiter.Decide(now + 0.002);
      EXPECT_EQ(d.recovery(), feasible) << "s" << s << " ih" << ih;
      if (feasible && d.recovery()) {
        ++recoveries;
        EXPECT_EQ(d.kp_index, index);
        EXPECT_TRUE(SameBits(d.kp_star, k_p));
        EXPECT_TRUE(SameBits(d.margin, margin));
      } else {
        EXPECT_EQ(d.reason, "no feasible subproblem");
      }
      now += 1.0;
    }
  }
  testing::ReportMeasured("K_h with a recovery (of 100)", recoveries);
  EXPECT_EQ(arbiter.stats().decisions, 100u);
  EXPECT_EQ(arbiter.stats().accepted, 1000u);
}

}  // namespace
}  // namespace triprtd::online
