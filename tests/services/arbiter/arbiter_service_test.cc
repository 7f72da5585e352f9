// ArbiterService in process over DDS (loopback UDP, a test-unique domain): with ten
// PlannerWorkerService objects it decides what online::ArbiterCore decides from ten
// WorkerCores on all 100 (step length, K̄h) rounds of the fixtures, whichever of event and
// prediction comes first; with workers missing, late or answering an old round it falls back
// explicitly and says why; malformed inputs and a prediction that never comes end in a
// KNEE_FALLBACK command instead of a round or a simulator waiting forever. The workers (and the
// stand-ins) join each round from the same StumbleEvent and HumanPrediction themselves.
#include "arbiter_service.h"

#include <bit>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <thread>

#include <gtest/gtest.h>

#include "planner_worker/wire.h"
#include "planner_worker_service.h"
#include "services_test_support.h"
#include "triprtd/transport/health_publisher.h"

namespace triprtd::services {
namespace {

namespace dds = testing::dds;
using testing::services::FixtureEvent;
using testing::services::FixturePrediction;
using testing::services::PollThread;
using testing::services::TakeMatching;

constexpr int kN = 10;

bool SameBits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

/// A stand-in worker: joins each round's StumbleEvent and HumanPrediction and answers with
/// WorkerCore's results for the subintervals in `kp`, after `delay`, for request id +
/// `id_offset` (−1: as if for the previous round).
class Responder {
 public:
  Responder(const transport::Participant& p, std::set<int> kp, std::chrono::milliseconds delay = {},
            std::int64_t id_offset = 0)
      : events_(*transport::Reader<StumbleEvent>::Create(p)),
        predictions_(*transport::Reader<HumanPrediction>::Create(p)),
        results_(*transport::Writer<PlanResult>::Create(p)),
        delay_(delay),
        id_offset_(id_offset) {
    for (int i : kp)
      cores_.emplace_back(testing::FixtureContext(), i, reach::UniformSubinterval(i, kN));
    poll_ = std::make_unique<PollThread>([this] { Poll(); });
  }
  ~Responder() { poll_.reset(); }
  const transport::Reader<StumbleEvent>& events() const { return events_; }
  const transport::Reader<HumanPrediction>& predictions() const { return predictions_; }
  const transport::Writer<PlanResult>& results() const { return results_; }

 private:
  void Poll() {
    events_.WaitFor(std::chrono::milliseconds(5));
    for (const StumbleEvent& e : events_.Take()) events_held_[e.request_id()] = e;
    for (const HumanPrediction& p : predictions_.Take()) predictions_held_[p.request_id()] = p;
    std::vector<PlanRequest> joined;
    for (auto it = events_held_.begin(); it != events_held_.end();) {
      const auto p = predictions_held_.find(it->first);
      if (p == predictions_held_.end()) {
        ++it;
        continue;
      }
      joined.push_back(MakePlanRequest(it->second, p->second, RoundSettings{}));
      predictions_held_.erase(p);
      it = events_held_.erase(it);
    }
    for (const PlanRequest& w : joined) {
      std::this_thread::sleep_for(delay_);
      online::PlanRequestData r = planner_worker::FromWire(w);
      for (const online::WorkerCore& core : cores_) {
        online::PlanResultData result = core.Handle(r);
        result.request_id =
            static_cast<std::uint64_t>(static_cast<std::int64_t>(w.request_id()) + id_offset_);
        EXPECT_TRUE(results_.Write(planner_worker::ToWire(result, r.solver)));
      }
    }
  }

  transport::Reader<StumbleEvent> events_;
  transport::Reader<HumanPrediction> predictions_;
  transport::Writer<PlanResult> results_;
  std::map<std::uint64_t, StumbleEvent> events_held_;
  std::map<std::uint64_t, HumanPrediction> predictions_held_;
  std::chrono::milliseconds delay_;
  std::int64_t id_offset_;
  std::vector<online::WorkerCore> cores_;
  std::unique_ptr<PollThread> poll_;
};

/// What ArbiterCore decides from the ten WorkerCores' results for (event, prediction).
online::Decision Reference(const StumbleEvent& e, const HumanPrediction& p, double deadline_s,
                           const std::set<int>& kp) {
  online::ArbiterCore core(kN, deadline_s);
  core.Begin(e.request_id(), e.trial_id(), 0.0);
  RoundSettings settings;
  settings.deadline_s = deadline_s;
  const online::PlanRequestData request = planner_worker::FromWire(MakePlanRequest(e, p, settings));
  for (int i = kN - 1; i >= 0; --i) {
    if (!kp.contains(i)) continue;
    const online::WorkerCore worker(testing::FixtureContext(), i, reach::UniformSubinterval(i, kN));
    EXPECT_TRUE(core.Offer(worker.Handle(request), 0.0).accepted());
  }
  return core.Decide(kp.size() == kN ? 0.0 : deadline_s);
}

std::set<int> AllSubintervals() {
  std::set<int> all;
  for (int i = 0; i < kN; ++i) all.insert(i);
  return all;
}

class ArbiterServiceTest : public ::testing::Test {
 protected:
  void StartArbiter(double deadline_s, double pending_timeout_s = 3.0) {
    auto health = transport::HealthPublisher::Create(
        arbiter_side_, testing::services::HealthFor("arbiter", "arbiter"));
    ASSERT_TRUE(health) << health.error().message;
    health_ = std::move(*health);
    ArbiterService::Settings settings;
    settings.workers = kN;
    settings.round.deadline_s = deadline_s;
    settings.pending_timeout_s = pending_timeout_s;
    auto arbiter = ArbiterService::Create(arbiter_side_, health_.get(), settings);
    ASSERT_TRUE(arbiter) << arbiter.error().message;
    arbiter_ = std::move(*arbiter);
    arbiter_->SetReady();
    events_.emplace(*transport::Writer<StumbleEvent>::Create(driver_));
    predictions_.emplace(*transport::Writer<HumanPrediction>::Create(driver_));
    commands_.emplace(*transport::Reader<KneeCommand>::Create(driver_));
    ASSERT_TRUE(events_->WaitForMatched(1, dds::kTimeout));
    ASSERT_TRUE(predictions_->WaitForMatched(1, dds::kTimeout));
    ASSERT_TRUE(commands_->WaitForMatched(1, dds::kTimeout));
    ASSERT_TRUE(arbiter_->events().WaitForMatched(1, dds::kTimeout));
    ASSERT_TRUE(arbiter_->predictions().WaitForMatched(1, dds::kTimeout));
    ASSERT_TRUE(arbiter_->commands().WaitForMatched(1, dds::kTimeout));
    poll_ = std::make_unique<PollThread>([this] { arbiter_->Poll(std::chrono::milliseconds(10)); });
  }
  // Ten PlannerWorkerService objects, each polled on its own thread (exact solver: no Ipopt).
  void StartWorkers() {
    for (int i = 0; i < kN; ++i) {
      PlannerWorkerService::Settings settings;
      settings.ownership = *online::KpOwnership::Explicit({i}, kN);
      auto worker =
          PlannerWorkerService::Create(testing::FixtureContext(), workers_side_, nullptr, settings);
      ASSERT_TRUE(worker) << worker.error().message;
      workers_.push_back(std::move(*worker));
    }
    for (auto& w : workers_) {
      PlannerWorkerService* worker = w.get();
      worker_polls_.push_back(
          std::make_unique<PollThread>([worker] { worker->Poll(std::chrono::milliseconds(10)); }));
    }
  }
  // Waits until the arbiter and the `writers` workers or responders have matched each other,
  // on both sides: a reliable sample sent before the reader has matched its writer is only
  // repaired at the next heartbeat, seconds later.
  void WaitForWorkers(int writers) {
    ASSERT_TRUE(arbiter_->results().WaitForMatched(writers, dds::kTimeout));
    // The driver's inputs reach the arbiter and every worker.
    ASSERT_TRUE(events_->WaitForMatched(1 + writers, dds::kTimeout));
    ASSERT_TRUE(predictions_->WaitForMatched(1 + writers, dds::kTimeout));
    for (const auto& w : workers_) {
      ASSERT_TRUE(w->events().WaitForMatched(1, dds::kTimeout));
      ASSERT_TRUE(w->predictions().WaitForMatched(1, dds::kTimeout));
      ASSERT_TRUE(w->results().WaitForMatched(1, dds::kTimeout));
    }
    for (const auto& r : responders_) {
      ASSERT_TRUE(r->events().WaitForMatched(1, dds::kTimeout));
      ASSERT_TRUE(r->predictions().WaitForMatched(1, dds::kTimeout));
      ASSERT_TRUE(r->results().WaitForMatched(1, dds::kTimeout));
    }
  }
  void TearDown() override {
    poll_.reset();
    worker_polls_.clear();
    responders_.clear();
  }

  std::optional<KneeCommand> Command(std::uint64_t id,
                                     std::chrono::nanoseconds timeout = dds::kTimeout) {
    return TakeMatching<KneeCommand>(
        *commands_, [&](const KneeCommand& c) { return c.request_id() == id; }, timeout);
  }
  void Send(const StumbleEvent& e, const HumanPrediction& p, bool prediction_first = false) {
    if (prediction_first) {
      ASSERT_TRUE(predictions_->Write(p));
    }
    ASSERT_TRUE(events_->Write(e));
    if (!prediction_first) {
      ASSERT_TRUE(predictions_->Write(p));
    }
  }

  transport::ParticipantFactory factory_ = dds::LoadProfiles();
  transport::Participant arbiter_side_ = dds::MakeParticipant(factory_);
  transport::Participant workers_side_ = dds::MakeParticipant(factory_);
  transport::Participant driver_ = dds::MakeParticipant(factory_);
  std::unique_ptr<transport::HealthPublisher> health_;
  std::unique_ptr<ArbiterService> arbiter_;
  std::vector<std::unique_ptr<PlannerWorkerService>> workers_;
  std::optional<transport::Writer<StumbleEvent>> events_;
  std::optional<transport::Writer<HumanPrediction>> predictions_;
  std::optional<transport::Reader<KneeCommand>> commands_;
  std::vector<std::unique_ptr<Responder>> responders_;
  std::vector<std::unique_ptr<PollThread>> worker_polls_;
  std::unique_ptr<PollThread> poll_;
};

void ExpectCommandIs(const KneeCommand& c, const online::Decision& want, const StumbleEvent& e,
                     const HumanPrediction& p, const std::string& where) {
  EXPECT_EQ(c.request_id(), e.request_id()) << where;
  EXPECT_EQ(c.trial_id(), e.trial_id()) << where;
  EXPECT_EQ(c.step_length_index(), e.step_length_index()) << where;
  EXPECT_EQ(c.valid_from_tick(), 0u) << where;
  EXPECT_EQ(c.valid_until_tick(), std::numeric_limits<std::uint64_t>::max()) << where;
  if (want.recovery()) {
    EXPECT_EQ(c.mode(), KNEE_RECOVERY) << where << ": " << c.reason().to_string();
    EXPECT_TRUE(SameBits(c.kp_star(), want.kp_star))
        << where << ": " << c.kp_star() << " vs " << want.kp_star;
    EXPECT_EQ(c.kp_subinterval(), want.kp_index) << where;
    EXPECT_TRUE(SameBits(c.margin_m(), want.margin)) << where;
    EXPECT_EQ(c.kh_model(), 0.5 * (p.kh_lo() + p.kh_hi())) << where;
    EXPECT_EQ(c.reason().to_string(), "") << where;
  } else {
    EXPECT_EQ(c.mode(), KNEE_FALLBACK) << where;
    EXPECT_EQ(c.kp_subinterval(), -1) << where;
    EXPECT_EQ(c.reason().to_string(), want.reason) << where;
  }
}

TEST_F(ArbiterServiceTest, TenWorkersDecideWhatArbiterCoreDecidesOnEveryRound) {
  // A generous deadline: a round ends when all ten have answered, so it costs no time, and
  // the VM's rare stalls cannot turn the comparison into a fallback.
  constexpr double kDeadline = 2.0;
  StartArbiter(kDeadline);
  StartWorkers();
  WaitForWorkers(kN);
  int rounds = 0, recoveries = 0;
  std::vector<double> round_ms;
  for (int s = 0; s < testing::FixtureContext().step_lengths(); ++s) {
    for (int ih = 0; ih < kN; ++ih) {
      const std::uint64_t id = 1000 + static_cast<std::uint64_t>(10 * s + ih);
      const auto trial = static_cast<std::uint32_t>(rounds);
      const StumbleEvent e = FixtureEvent(id, trial, s, ih);
      const HumanPrediction p = FixturePrediction(id, trial, ih);
      const auto t0 = std::chrono::steady_clock::now();
      Send(e, p, /*prediction_first=*/rounds % 3 == 1);
      const std::optional<KneeCommand> c = Command(id);
      round_ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      const std::string where = "s" + std::to_string(s) + " ih" + std::to_string(ih);
      ASSERT_TRUE(c) << where;
      const online::Decision want = Reference(e, p, kDeadline, AllSubintervals());
      ExpectCommandIs(*c, want, e, p, where);
      recoveries += want.recovery();
      ++rounds;
    }
  }
  poll_.reset();  // the arbiter's thread counts after it writes
  worker_polls_.clear();
  // Every worker joined every round itself: nothing was relayed to it.
  for (const auto& w : workers_) EXPECT_EQ(w->stats().rounds, 100u);
  EXPECT_EQ(arbiter_->stats().rounds, 100u);
  EXPECT_EQ(arbiter_->stats().recoveries, static_cast<std::uint64_t>(recoveries));
  // A round ends once ArbiterCore is Settled (all ten in, or the zero cost's first feasible
  // K̄p in order with every lower one in); answers after that are stale, none late or bad.
  EXPECT_EQ(arbiter_->core().stats().accepted + arbiter_->core().stats().stale, 1000u);
  EXPECT_EQ(arbiter_->core().stats().late + arbiter_->core().stats().malformed, 0u);
  EXPECT_EQ(health_->last().errors(), 0u);
  EXPECT_GT(recoveries, 0);
  EXPECT_LT(recoveries, 100);
  dds::ReportMeasured("recoveries of 100", recoveries);
  dds::ReportMeasured("round (event -> command) median [ms]",
                      testing::services::Quantile(round_ms, 0.5));
  dds::ReportMeasured("round (event -> command) p99 [ms]",
                      testing::services::Quantile(round_ms, 0.99));
}

TEST_F(ArbiterServiceTest, MissingLateAndStaleResultsFallBackExplicitly) {
  // Long enough for one responder to solve nine subproblems in time on a loaded machine.
  constexpr double kDeadline = 0.4;
  StartArbiter(kDeadline);
  // Nobody answers: "no results" once the deadline has passed.
  {
    const StumbleEvent e = FixtureEvent(10, 1, 3, 4);
    const auto t0 = std::chrono::steady_clock::now();
    Send(e, FixturePrediction(10, 1, 4));
    const std::optional<KneeCommand> c = Command(10);
    ASSERT_TRUE(c);
    EXPECT_GE(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
              kDeadline);
    EXPECT_EQ(c->mode(), KNEE_FALLBACK);
    EXPECT_EQ(c->reason().to_string(), "no results");
  }
  // Find a round with a feasible subinterval, then let only the others answer in time:
  // the decision waits for the deadline and falls back with the count.
  // The feasible subintervals of a round (step length s, K̄h ih), found by ten WorkerCores.
  auto feasible_of = [](int step, int kh) {
    const online::PlanRequestData r = planner_worker::FromWire(
        MakePlanRequest(FixtureEvent(1, 1, step, kh), FixturePrediction(1, 1, kh), {}));
    std::set<int> out;
    for (int i = 0; i < kN; ++i) {
      if (online::WorkerCore(testing::FixtureContext(), i, reach::UniformSubinterval(i, kN))
              .Handle(r)
              .feasible()) {
        out.insert(i);
      }
    }
    return out;
  };
  int s = 0, ih = 0;
  std::set<int> feasible;
  for (int k = 0; k < 10 * kN && feasible.empty(); ++k) {
    s = k / kN;
    ih = k % kN;
    feasible = feasible_of(s, ih);
  }
  ASSERT_FALSE(feasible.empty());
  std::set<int> infeasible;
  for (int i = 0; i < kN; ++i) {
    if (!feasible.contains(i)) infeasible.insert(i);
  }
  responders_.push_back(std::make_unique<Responder>(workers_side_, infeasible));
  // The feasible ones answer too late, and someone answers every request as the previous one.
  responders_.push_back(
      std::make_unique<Responder>(workers_side_, feasible, std::chrono::milliseconds(1200)));
  responders_.push_back(std::make_unique<Responder>(workers_side_, AllSubintervals(),
                                                    std::chrono::milliseconds(0), -1));
  WaitForWorkers(3);
  {
    const StumbleEvent e = FixtureEvent(20, 2, s, ih);
    const HumanPrediction p = FixturePrediction(20, 2, ih);
    Send(e, p);
    const std::optional<KneeCommand> c = Command(20);
    ASSERT_TRUE(c);
    const online::Decision want = Reference(e, p, kDeadline, infeasible);
    ASSERT_FALSE(want.recovery());
    ExpectCommandIs(*c, want, e, p, "partial");
    EXPECT_EQ(c->reason().to_string(),
              "deadline: " + std::to_string(infeasible.size()) + "/10 results");
  }
  // The late answers arrive after the decision; the "previous round" answers were stale.
  // Poll from this thread from now on, so its statistics can be read between polls.
  poll_.reset();
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(4);
  while (arbiter_->stats().after_decision < feasible.size() &&
         std::chrono::steady_clock::now() < until) {
    arbiter_->Poll(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(arbiter_->stats().after_decision, feasible.size());
  EXPECT_GE(arbiter_->core().stats().stale, 10u + feasible.size());
  EXPECT_EQ(arbiter_->core().stats().accepted, infeasible.size());
  EXPECT_EQ(arbiter_->stats().fallbacks, 2u);
  EXPECT_EQ(health_->last().state(), HEALTH_DEGRADED);
  const std::string summary = arbiter_->Summary();
  EXPECT_NE(summary.find("2 fallbacks"), std::string::npos) << summary;
}

TEST_F(ArbiterServiceTest, AFeasibleResultInTimeIsUsedWhenOthersAreMissing) {
  constexpr double kDeadline = 0.3;
  StartArbiter(kDeadline);
  const StumbleEvent e = FixtureEvent(30, 3, 4, 5);
  const HumanPrediction p = FixturePrediction(30, 3, 5);
  const online::Decision full = Reference(e, p, kDeadline, AllSubintervals());
  ASSERT_TRUE(full.recovery()) << "the fixtures' s4 ih5 has no feasible subinterval: pick another";
  responders_.push_back(std::make_unique<Responder>(workers_side_, std::set<int>{full.kp_index}));
  WaitForWorkers(1);
  Send(e, p);
  const std::optional<KneeCommand> c = Command(30);
  ASSERT_TRUE(c);
  ExpectCommandIs(*c, Reference(e, p, kDeadline, {full.kp_index}), e, p, "one worker");
  EXPECT_EQ(c->kp_subinterval(), full.kp_index);
}

TEST_F(ArbiterServiceTest, MalformedInputsAndMissingPredictionsEndInAFallbackCommand) {
  StartArbiter(0.1);  // the pending timeout stays 3 s: a missing prediction must not wait for it
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // A NaN in the event's q0: no PlanRequest, a fallback naming the field.
  StumbleEvent e = FixtureEvent(40, 4, 2, 2);
  e.q0_rad()[2] = nan;
  Send(e, FixturePrediction(40, 4, 2));
  std::optional<KneeCommand> c = Command(40);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->mode(), KNEE_FALLBACK);
  EXPECT_NE(c->reason().to_string().find("q0_rad[2]"), std::string::npos)
      << c->reason().to_string();
  EXPECT_EQ(c->trial_id(), 4u);
  // An inverted K̄h, the prediction first.
  HumanPrediction p = FixturePrediction(41, 5, 2);
  p.kh_lo(0.7);
  p.kh_hi(0.2);
  Send(FixtureEvent(41, 5, 2, 2), p, /*prediction_first=*/true);
  c = Command(41);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->mode(), KNEE_FALLBACK);
  EXPECT_NE(c->reason().to_string().find("kh_lo > kh_hi"), std::string::npos)
      << c->reason().to_string();
  // K̄h outside [0, 1].
  p = FixturePrediction(42, 6, 2);
  p.kh_hi(1.5);
  Send(FixtureEvent(42, 6, 2, 2), p);
  c = Command(42);
  ASSERT_TRUE(c);
  EXPECT_NE(c->reason().to_string().find("kh_hi"), std::string::npos) << c->reason().to_string();
  // A prediction that does not come by the deadline: the fallback at the deadline (0.1 s
  // after the event), long before the 3 s pending timeout; the prediction after it is ignored.
  const auto written = std::chrono::steady_clock::now();
  ASSERT_TRUE(events_->Write(FixtureEvent(43, 7, 2, 2)));
  c = Command(43);
  const double waited_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - written).count();
  ASSERT_TRUE(c);
  EXPECT_EQ(c->mode(), KNEE_FALLBACK);
  EXPECT_NE(c->reason().to_string().find("no HumanPrediction by the planning deadline"),
            std::string::npos)
      << c->reason().to_string();
  EXPECT_GE(waited_s, 0.1) << "answered before its deadline";
  EXPECT_LT(waited_s, 1.5) << "waited for the pending timeout, not the deadline";
  ASSERT_TRUE(predictions_->Write(FixturePrediction(43, 7, 2)));
  EXPECT_FALSE(Command(43, std::chrono::milliseconds(300))) << "a second command for round 43";
  poll_.reset();
  EXPECT_EQ(arbiter_->stats().rounds, 0u);
  EXPECT_EQ(arbiter_->stats().bad_input, 3u);
  EXPECT_EQ(arbiter_->stats().expired, 1u);
  EXPECT_EQ(arbiter_->stats().fallbacks, 4u);
  EXPECT_GE(health_->last().errors(), 3u);
  // The repeated halves of the answered rounds were ignored, not answered twice.
  EXPECT_GE(arbiter_->stats().ignored, 1u);
}

TEST(ArbiterServiceWireTest, ChecksNameTheFieldAndReasonsFitTheIdlBound) {
  StumbleEvent e = FixtureEvent(1, 1, 0, 0);
  EXPECT_EQ(Malformation(e), "");
  e.request_id(0);
  EXPECT_TRUE(Malformation(e).starts_with("request_id"));
  e = FixtureEvent(1, 1, 0, 0);
  e.step_length_index(-2);
  EXPECT_TRUE(Malformation(e).starts_with("step_length_index"));
  e = FixtureEvent(1, 1, 0, 0);
  e.qd0_rad_s()[3] = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(Malformation(e).starts_with("qd0_rad_s[3]"));
  HumanPrediction p = FixturePrediction(1, 1, 0);
  EXPECT_EQ(Malformation(p), "");
  p.kh_lo(-0.1);
  EXPECT_TRUE(Malformation(p).starts_with("kh_lo"));
  const KneeCommand c = arbiter::FallbackCommand(1, 2, 3, std::numeric_limits<double>::quiet_NaN(),
                                                 std::string(300, 'r'));
  EXPECT_EQ(c.reason().size(), arbiter::kMaxReasonBytes);
  EXPECT_EQ(c.kh_model(), 0.0);
  PlanResult w;
  w.worker_id(std::numeric_limits<std::uint32_t>::max());
  EXPECT_EQ(arbiter::FromWire(w).worker_id, -1);
}

TEST(ArbiterServiceCreateTest, RefusesSettingsOutOfRange) {
  const transport::ParticipantFactory factory = dds::LoadProfiles();
  const transport::Participant participant = dds::MakeParticipant(factory);
  ArbiterService::Settings s;
  s.workers = 0;
  EXPECT_FALSE(ArbiterService::Create(participant, nullptr, s));
  s = {};
  s.round.deadline_s = 0.0;
  EXPECT_FALSE(ArbiterService::Create(participant, nullptr, s));
  s = {};
  s.worker_processes = 11;  // more processes than workers
  auto refused = ArbiterService::Create(participant, nullptr, s);
  ASSERT_FALSE(refused);
  EXPECT_TRUE(refused.error().message.starts_with("--worker-processes")) << refused.error().message;
  EXPECT_TRUE(ArbiterService::Create(participant, nullptr, {}));
}

}  // namespace
}  // namespace triprtd::services
