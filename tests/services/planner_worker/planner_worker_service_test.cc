// PlannerWorkerService in process over DDS (loopback UDP, a test-unique domain): it answers
// every request of the fixtures with WorkerCore's decision, bit for bit; malformed requests
// come back PLAN_BAD_INPUT naming the field, counted on Health, and the worker keeps serving.
#include "planner_worker_service.h"

#include <bit>
#include <cmath>
#include <limits>
#include <memory>

#include <gtest/gtest.h>

#include "planner_worker/wire.h"
#include "services_test_support.h"
#include "triprtd/transport/health_publisher.h"

namespace triprtd::services {
namespace {

namespace dds = testing::dds;
using testing::services::FixtureRequest;
using testing::services::PollThread;
using testing::services::TakeMatching;

constexpr int kWorker = 4;
constexpr int kN = 10;

bool SameBits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

class PlannerWorkerServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto health = transport::HealthPublisher::Create(service_side_, testing::services::HealthFor("planner_worker", "worker_4"));
    ASSERT_TRUE(health) << health.error().message;
    health_ = std::move(*health);
    auto service = PlannerWorkerService::Create(testing::FixtureContext(), service_side_, health_.get(),
                                                {kWorker, kN, {}, {}});
    ASSERT_TRUE(service) << service.error().message;
    service_ = std::move(*service);
    service_->SetReady();
    auto requests = transport::Writer<PlanRequest>::Create(driver_);
    ASSERT_TRUE(requests) << requests.error().message;
    requests_.emplace(std::move(*requests));
    auto results = transport::Reader<PlanResult>::Create(driver_);
    ASSERT_TRUE(results) << results.error().message;
    results_.emplace(std::move(*results));
    ASSERT_TRUE(requests_->WaitForMatched(1, dds::kTimeout));
    ASSERT_TRUE(results_->WaitForMatched(1, dds::kTimeout));
    ASSERT_TRUE(service_->requests().WaitForMatched(1, dds::kTimeout));
    poll_ = std::make_unique<PollThread>([this] { service_->Poll(std::chrono::milliseconds(10)); });
  }
  void TearDown() override { poll_.reset(); }

  // Writes `request` and waits for its result.
  std::optional<PlanResult> RoundTrip(const PlanRequest& request) {
    EXPECT_TRUE(requests_->Write(request));
    return TakeMatching<PlanResult>(*results_, [&](const PlanResult& r) { return r.request_id() == request.request_id(); });
  }

  transport::ParticipantFactory factory_ = dds::LoadProfiles();
  transport::Participant service_side_ = dds::MakeParticipant(factory_);
  transport::Participant driver_ = dds::MakeParticipant(factory_);
  std::unique_ptr<transport::HealthPublisher> health_;
  std::unique_ptr<PlannerWorkerService> service_;
  std::optional<transport::Writer<PlanRequest>> requests_;
  std::optional<transport::Reader<PlanResult>> results_;
  std::unique_ptr<PollThread> poll_;  // last: stops before the rest goes
};

TEST_F(PlannerWorkerServiceTest, AnswersEveryFixtureRequestWithWorkerCoresDecision) {
  EXPECT_EQ(health_->last().state(), HEALTH_OK);
  const online::WorkerCore reference(testing::FixtureContext(), kWorker, reach::UniformSubinterval(kWorker, kN));
  std::vector<double> round_trip_us;
  int feasible = 0, compared = 0;
  for (int s = 0; s < testing::FixtureContext().step_lengths(); ++s) {
    for (int ih = 0; ih < kN; ++ih) {
      const PlanRequest request = FixtureRequest(1000 + static_cast<std::uint64_t>(10 * s + ih), 7, s, ih);
      const auto t0 = std::chrono::steady_clock::now();
      const std::optional<PlanResult> got = RoundTrip(request);
      round_trip_us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
      ASSERT_TRUE(got) << "no result for s" << s << " ih" << ih;
      const online::PlanResultData want = reference.Handle(planner_worker::FromWire(request));
      const std::string where = "s" + std::to_string(s) + " ih" + std::to_string(ih);
      EXPECT_EQ(got->worker_id(), static_cast<std::uint32_t>(kWorker)) << where;
      EXPECT_EQ(got->kp_lo(), want.kp_lo) << where;
      EXPECT_EQ(got->kp_hi(), want.kp_hi) << where;
      EXPECT_EQ(got->status(), planner_worker::ToWire(want.status)) << where;
      EXPECT_EQ(got->solver(), SOLVER_EXACT) << where;
      EXPECT_TRUE(SameBits(got->kp_star(), want.kp_star)) << where;
      EXPECT_TRUE(SameBits(got->margin_m(), want.margin)) << where;
      EXPECT_TRUE(SameBits(got->cost(), want.cost)) << where;
      EXPECT_EQ(got->detail().to_string(), want.detail) << where;
      ASSERT_EQ(got->feasible().size(), want.feasible_set.size()) << where;
      for (std::size_t i = 0; i < want.feasible_set.size(); ++i) {
        EXPECT_TRUE(SameBits(got->feasible()[i].lo(), want.feasible_set[i].first)) << where;
        EXPECT_TRUE(SameBits(got->feasible()[i].hi(), want.feasible_set[i].second)) << where;
      }
      EXPECT_GE(got->total_us(), got->reach_us() + got->constraint_us() + got->solve_us() - 1e-6) << where;
      feasible += got->status() == PLAN_FEASIBLE;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 100);
  EXPECT_GT(feasible, 0) << "the fixtures give worker " << kWorker << " no feasible subproblem";
  EXPECT_EQ(service_->stats().requests, 100u);
  EXPECT_EQ(service_->stats().bad_input, 0u);
  EXPECT_EQ(health_->last().errors(), 0u);
  dds::ReportMeasured("feasible of 100", feasible);
  dds::ReportMeasured("round trip median [us]", testing::services::Quantile(round_trip_us, 0.5));
  dds::ReportMeasured("round trip p99 [us]", testing::services::Quantile(round_trip_us, 0.99));
}

TEST_F(PlannerWorkerServiceTest, MalformedRequestsAreAnsweredBadInputNamingTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    const char* field;
    std::function<void(PlanRequest&)> mutate;
  };
  const std::vector<Case> cases = {
      {"q0[1]", [&](PlanRequest& r) { r.q0_rad()[1] = nan; }},
      {"q0[4]", [](PlanRequest& r) { r.q0_rad()[4] = std::numeric_limits<double>::infinity(); }},
      {"kh_lo", [&](PlanRequest& r) { r.kh_lo(nan); }},
      {"kh_hi", [](PlanRequest& r) { r.kh_hi(1.5); }},
      {"kh_lo > kh_hi", [](PlanRequest& r) { r.kh_lo(0.6); r.kh_hi(0.4); }},
      {"step_length_index", [](PlanRequest& r) { r.step_length_index(10); }},
      {"step_length_index", [](PlanRequest& r) { r.step_length_index(-1); }},
      {"deadline_s", [](PlanRequest& r) { r.deadline_s(0.0); }},
      {"preferred_kp", [&](PlanRequest& r) { r.cost(COST_PREFERRED); r.preferred_kp(nan); }},
      {"cost_kind", [](PlanRequest& r) { r.cost(static_cast<CostKind>(7)); }},
      {"solver", [](PlanRequest& r) { r.solver(static_cast<SolverKind>(9)); }},
  };
  std::uint64_t id = 500;
  for (const Case& c : cases) {
    PlanRequest request = FixtureRequest(++id, 3, 2, 5);
    c.mutate(request);
    const std::optional<PlanResult> got = RoundTrip(request);
    ASSERT_TRUE(got) << c.field;
    EXPECT_EQ(got->status(), PLAN_BAD_INPUT) << c.field;
    EXPECT_TRUE(got->detail().to_string().starts_with(c.field)) << c.field << ": " << got->detail().to_string();
    EXPECT_EQ(got->worker_id(), static_cast<std::uint32_t>(kWorker));
  }
  EXPECT_EQ(service_->stats().bad_input, cases.size());
  // Each one counted on Health, with the field in the message; the state stays OK.
  EXPECT_EQ(health_->last().errors(), cases.size());
  EXPECT_NE(health_->last().message().to_string().find("solver"), std::string::npos) << health_->last().message().to_string();
  EXPECT_EQ(health_->last().state(), HEALTH_OK);
  // And the worker still serves.
  const std::optional<PlanResult> good = RoundTrip(FixtureRequest(++id, 3, 2, 5));
  ASSERT_TRUE(good);
  EXPECT_NE(good->status(), PLAN_BAD_INPUT) << good->detail().to_string();
}

TEST(PlannerWorkerServiceCreateTest, RefusesAWorkerIdOutsideTheSubintervals) {
  const transport::ParticipantFactory factory = dds::LoadProfiles();
  const transport::Participant p = dds::MakeParticipant(factory);
  for (const auto& [id, n] : {std::pair{10, 10}, std::pair{-1, 10}, std::pair{0, 0}}) {
    auto service = PlannerWorkerService::Create(testing::FixtureContext(), p, nullptr, {id, n, {}, {}});
    ASSERT_FALSE(service) << id << "/" << n;
    EXPECT_NE(service.error().message.find(n < 1 ? "--subintervals" : "--worker-id"), std::string::npos)
        << service.error().message;
  }
}

TEST(PlannerWorkerServiceWireTest, LongFeasibleSetsAndDetailsFitTheIdlBounds) {
  online::PlanResultData r;
  r.worker_id = 2;
  r.status = planner::PlanStatus::kInfeasible;
  for (int i = 0; i < 20; ++i) r.feasible_set.emplace_back(0.01 * i, 0.01 * i + 0.005);
  r.detail = std::string(255, 'x') + "⊖ and more";  // a 3-byte character across the bound
  const PlanResult w = planner_worker::ToWire(r, online::PlanRequestData::kIpopt);
  EXPECT_EQ(w.feasible().size(), planner_worker::kMaxFeasibleIntervals);
  EXPECT_EQ(w.feasible().back().lo(), r.feasible_set[15].first);
  EXPECT_EQ(w.detail().to_string(), std::string(255, 'x'));
  EXPECT_EQ(w.solver(), SOLVER_IPOPT);
  EXPECT_TRUE(transport::BoundsViolation(w).empty());
}

}  // namespace
}  // namespace triprtd::services
