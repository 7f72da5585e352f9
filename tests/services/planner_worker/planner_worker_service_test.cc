// PlannerWorkerService in process over DDS (loopback UDP, a test-unique domain): a process
// owning several K̄p plans each round it joins from StumbleEvent + HumanPrediction (either
// order) and answers every owned K̄p with WorkerCore's decision, bit for bit, in index order;
// a round whose deadline has passed is answered PLAN_DEADLINE unplanned; re-plan PlanRequests
// are answered the same way; malformed requests come back PLAN_BAD_INPUT naming the field,
// counted on Health, and the worker keeps serving.
#include "planner_worker_service.h"
#include "wire_status.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <thread>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "planner_worker/wire.h"
#include "services_test_support.h"
#include "triprtd/bundle/manifest.h"
#include "triprtd/gait/gait_io.h"
#include "triprtd/stumble/stumble_io.h"
#include "triprtd/targetset/target_set_io.h"
#include "triprtd/transport/health_publisher.h"

namespace triprtd::services {
namespace {

namespace dds = testing::dds;
using testing::services::FixtureRequest;
using testing::services::PollThread;
using testing::services::TakeMatching;

constexpr int kWorker = 4;
constexpr int kN = 10;

PlannerWorkerService::Settings WorkerSettings(std::vector<int> kp, bool messaging_only = false,
                                              double deadline_s = 0.075) {
  PlannerWorkerService::Settings s;
  auto ownership = online::KpOwnership::Explicit(std::move(kp), kN);
  EXPECT_TRUE(ownership) << ownership.error().message;
  if (ownership) s.ownership = *ownership;
  s.round.deadline_s = deadline_s;
  s.messaging_only = messaging_only;
  return s;
}

bool SameBits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

class PlannerWorkerServiceTest : public testing::services::OneServiceTest {
 protected:
  void SetUp() override {
    ASSERT_NO_FATAL_FAILURE(StartHealth("planner_worker", "worker_4"));
    auto service =
        PlannerWorkerService::Create(testing::FixtureContext(), service_side_, health_.get(),
                                     WorkerSettings({kWorker}, messaging_only_));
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
    ASSERT_TRUE(service_->results().WaitForMatched(1, dds::kTimeout));
    poll_ = std::make_unique<PollThread>([this] { service_->Poll(std::chrono::milliseconds(10)); });
  }
  void TearDown() override { poll_.reset(); }

  // Writes `request` and waits for its result.
  std::optional<PlanResult> RoundTrip(const PlanRequest& request) {
    EXPECT_TRUE(requests_->Write(request));
    return TakeMatching<PlanResult>(
        *results_, [&](const PlanResult& r) { return r.request_id() == request.request_id(); });
  }

  bool messaging_only_ = false;  // set by a derived fixture before SetUp
  std::unique_ptr<PlannerWorkerService> service_;
  std::optional<transport::Writer<PlanRequest>> requests_;
  std::optional<transport::Reader<PlanResult>> results_;
  std::unique_ptr<PollThread> poll_;  // last: stops before the rest goes
};

TEST_F(PlannerWorkerServiceTest, AnswersEveryFixtureRequestWithWorkerCoresDecision) {
  EXPECT_EQ(health_->last().state(), HEALTH_OK);
  const online::WorkerCore reference(testing::FixtureContext(), kWorker,
                                     reach::UniformSubinterval(kWorker, kN));
  std::vector<double> round_trip_us;
  int feasible = 0, compared = 0;
  for (int s = 0; s < testing::FixtureContext().step_lengths(); ++s) {
    for (int ih = 0; ih < kN; ++ih) {
      const PlanRequest request =
          FixtureRequest(1000 + static_cast<std::uint64_t>(10 * s + ih), 7, s, ih);
      const auto t0 = std::chrono::steady_clock::now();
      const std::optional<PlanResult> got = RoundTrip(request);
      round_trip_us.push_back(
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
      ASSERT_TRUE(got) << "no result for s" << s << " ih" << ih;
      const online::PlanResultData want = reference.Handle(planner_worker::FromWire(request));
      const std::string where = "s" + std::to_string(s) + " ih" + std::to_string(ih);
      EXPECT_EQ(got->worker_id(), static_cast<std::uint32_t>(kWorker)) << where;
      EXPECT_EQ(got->kp_lo(), want.kp_lo) << where;
      EXPECT_EQ(got->kp_hi(), want.kp_hi) << where;
      EXPECT_EQ(got->status(), PlanStatusToWire(want.status)) << where;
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
      EXPECT_GE(got->total_us(), got->reach_us() + got->constraint_us() + got->solve_us() - 1e-6)
          << where;
      feasible += got->status() == PLAN_FEASIBLE;
      ++compared;
    }
  }
  poll_.reset();  // the service's thread counts after it writes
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
      {"kh_lo > kh_hi",
       [](PlanRequest& r) {
         r.kh_lo(0.6);
         r.kh_hi(0.4);
       }},
      {"step_length_index", [](PlanRequest& r) { r.step_length_index(10); }},
      {"step_length_index", [](PlanRequest& r) { r.step_length_index(-1); }},
      {"deadline_s", [](PlanRequest& r) { r.deadline_s(0.0); }},
      {"preferred_kp",
       [&](PlanRequest& r) {
         r.cost(COST_PREFERRED);
         r.preferred_kp(nan);
       }},
      // Outside the onset region the reachable sets hold for: refused, not planned.
      {"q0 outside the onset region", [](PlanRequest& r) { r.q0_rad()[2] += 0.04; }},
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
    EXPECT_TRUE(got->detail().to_string().starts_with(c.field))
        << c.field << ": " << got->detail().to_string();
    EXPECT_EQ(got->worker_id(), static_cast<std::uint32_t>(kWorker));
  }
  // Each one counted on Health, with the field in the message; the state stays OK.
  EXPECT_EQ(health_->last().errors(), cases.size());
  EXPECT_NE(health_->last().message().to_string().find("solver"), std::string::npos)
      << health_->last().message().to_string();
  EXPECT_EQ(health_->last().state(), HEALTH_OK);
  // And the worker still serves.
  const std::optional<PlanResult> good = RoundTrip(FixtureRequest(++id, 3, 2, 5));
  ASSERT_TRUE(good);
  EXPECT_NE(good->status(), PLAN_BAD_INPUT) << good->detail().to_string();
  poll_.reset();
  EXPECT_EQ(service_->stats().bad_input, cases.size());
  EXPECT_EQ(service_->stats().requests, cases.size() + 1);
}

// The latency floor benchmark's mode: every request answered at once, PLAN_DEADLINE, nothing
// planned, even where the worker's own decision is feasible; it says so in the detail.
class PlannerWorkerMessagingOnlyTest : public PlannerWorkerServiceTest {
 protected:
  PlannerWorkerMessagingOnlyTest() { messaging_only_ = true; }
};

TEST_F(PlannerWorkerMessagingOnlyTest, AnswersEveryRequestDeadlineWithoutPlanning) {
  const online::WorkerCore reference(testing::FixtureContext(), kWorker,
                                     reach::UniformSubinterval(kWorker, kN));
  int would_be_feasible = 0;
  for (int ih = 0; ih < kN; ++ih) {
    const PlanRequest request = FixtureRequest(2000 + static_cast<std::uint64_t>(ih), 9, 3, ih);
    would_be_feasible += reference.Handle(planner_worker::FromWire(request)).feasible();
    const std::optional<PlanResult> got = RoundTrip(request);
    ASSERT_TRUE(got) << "ih " << ih;
    EXPECT_EQ(got->status(), PLAN_DEADLINE) << "ih " << ih;
    EXPECT_EQ(got->worker_id(), static_cast<std::uint32_t>(kWorker));
    EXPECT_TRUE(got->feasible().empty());
    EXPECT_EQ(got->reach_us(), 0.0);
    EXPECT_NE(got->detail().to_string().find("--messaging-only"), std::string::npos)
        << got->detail().to_string();
  }
  poll_.reset();
  EXPECT_GT(would_be_feasible, 0) << "pick fixture requests of which some are feasible";
  EXPECT_EQ(service_->stats().requests, static_cast<std::uint64_t>(kN));
  EXPECT_EQ(service_->stats().feasible, 0u);
}

TEST(PlannerWorkerServiceCreateTest, RefusesAKpOutsideTheSubintervalsAndABadDeadline) {
  const transport::ParticipantFactory factory = dds::LoadProfiles();
  const transport::Participant p = dds::MakeParticipant(factory);
  for (const auto& [id, n] : {std::pair{10, 10}, std::pair{-1, 10}, std::pair{0, 0}}) {
    PlannerWorkerService::Settings s;
    s.ownership = {n, {id}};  // not from the factories: Create checks it again
    auto service = PlannerWorkerService::Create(testing::FixtureContext(), p, nullptr, s);
    ASSERT_FALSE(service) << id << "/" << n;
    EXPECT_NE(service.error().message.find(n < 1 ? "--subintervals" : "--kp-indices"),
              std::string::npos)
        << service.error().message;
  }
  auto service = PlannerWorkerService::Create(testing::FixtureContext(), p, nullptr,
                                              WorkerSettings({1}, false, 0.0));
  ASSERT_FALSE(service);
  EXPECT_TRUE(service.error().message.starts_with("--deadline-ms")) << service.error().message;
}

// A process owning K̄p 1, 4 and 7 joins each round from the StumbleEvent and the
// HumanPrediction, in either order, and writes one result per owned K̄p, in index order, each
// WorkerCore's decision bit for bit.
class PlannerWorkerRoundTest : public testing::services::OneServiceTest {
 protected:
  void Start(double deadline_s) {
    ASSERT_NO_FATAL_FAILURE(StartHealth("planner_worker", "workers_1_4_7"));
    auto service =
        PlannerWorkerService::Create(testing::FixtureContext(), service_side_, health_.get(),
                                     WorkerSettings(kOwned, false, deadline_s));
    ASSERT_TRUE(service) << service.error().message;
    service_ = std::move(*service);
    auto events = transport::Writer<StumbleEvent>::Create(driver_);
    auto predictions = transport::Writer<HumanPrediction>::Create(driver_);
    auto results = transport::Reader<PlanResult>::Create(driver_);
    ASSERT_TRUE(events && predictions && results);
    events_.emplace(std::move(*events));
    predictions_.emplace(std::move(*predictions));
    results_.emplace(std::move(*results));
    ASSERT_TRUE(service_->events().WaitForMatched(1, dds::kTimeout));
    ASSERT_TRUE(service_->predictions().WaitForMatched(1, dds::kTimeout));
    ASSERT_TRUE(results_->WaitForMatched(1, dds::kTimeout));
    ASSERT_TRUE(events_->WaitForMatched(1, dds::kTimeout));
    ASSERT_TRUE(predictions_->WaitForMatched(1, dds::kTimeout));
    poll_ = std::make_unique<PollThread>([this] { service_->Poll(std::chrono::milliseconds(10)); });
  }
  void TearDown() override { poll_.reset(); }

  // The round's results, in the order they came.
  std::vector<PlanResult> Round(std::uint64_t id, int step, int ih, bool prediction_first) {
    const StumbleEvent e = testing::services::FixtureEvent(id, 5, step, ih);
    const HumanPrediction p = testing::services::FixturePrediction(id, 5, ih);
    if (prediction_first) {
      EXPECT_TRUE(predictions_->Write(p));
      EXPECT_TRUE(events_->Write(e));
    } else {
      EXPECT_TRUE(events_->Write(e));
      EXPECT_TRUE(predictions_->Write(p));
    }
    return testing::services::TakeMatchingN<PlanResult>(
        *results_, kOwned.size(), [&](const PlanResult& x) { return x.request_id() == id; });
  }

  const std::vector<int> kOwned{1, 4, 7};
  std::unique_ptr<PlannerWorkerService> service_;
  std::optional<transport::Writer<StumbleEvent>> events_;
  std::optional<transport::Writer<HumanPrediction>> predictions_;
  std::optional<transport::Reader<PlanResult>> results_;
  std::unique_ptr<PollThread> poll_;
};

TEST_F(PlannerWorkerRoundTest, PlansEveryOwnedKpOfAJoinedRoundAsWorkerCoreDoes) {
  ASSERT_NO_FATAL_FAILURE(Start(0.075));
  int feasible = 0, rounds = 0;
  std::uint64_t id = 3000;
  for (int s = 0; s < testing::FixtureContext().step_lengths(); s += 3) {
    for (int ih = 0; ih < kN; ih += 2) {
      ++id;
      const std::vector<PlanResult> got = Round(id, s, ih, /*prediction_first=*/ih % 4 == 0);
      ASSERT_EQ(got.size(), kOwned.size()) << "s" << s << " ih" << ih;
      const online::PlanRequestData request = planner_worker::FromWire(
          MakePlanRequest(testing::services::FixtureEvent(id, 5, s, ih),
                          testing::services::FixturePrediction(id, 5, ih), RoundSettings{}));
      for (std::size_t k = 0; k < kOwned.size(); ++k) {
        const std::string where = "s" + std::to_string(s) + " ih" + std::to_string(ih) + " K_p " +
                                  std::to_string(kOwned[k]);
        EXPECT_EQ(got[k].worker_id(), static_cast<std::uint32_t>(kOwned[k])) << where;
        const online::PlanResultData want =
            online::WorkerCore(testing::FixtureContext(), kOwned[k],
                               reach::UniformSubinterval(kOwned[k], kN))
                .Handle(request);
        EXPECT_EQ(got[k].status(), PlanStatusToWire(want.status)) << where;
        EXPECT_TRUE(SameBits(got[k].kp_star(), want.kp_star)) << where;
        EXPECT_TRUE(SameBits(got[k].margin_m(), want.margin)) << where;
        ASSERT_EQ(got[k].feasible().size(), want.feasible_set.size()) << where;
        feasible += want.feasible();
      }
      ++rounds;
    }
  }
  poll_.reset();
  EXPECT_GT(feasible, 0) << "no feasible subproblem among K_p 1, 4, 7 of the fixtures' rounds";
  EXPECT_EQ(service_->stats().rounds, static_cast<std::uint64_t>(rounds));
  EXPECT_EQ(service_->stats().results, static_cast<std::uint64_t>(rounds) * kOwned.size());
  EXPECT_EQ(service_->stats().unplanned, 0u);
  EXPECT_EQ(health_->last().errors(), 0u);
  dds::ReportMeasured("rounds", rounds);
}

// A deadline shorter than the join: by the time the round opens its deadline has passed, so
// every owned K̄p is answered PLAN_DEADLINE without planning, and says so.
TEST_F(PlannerWorkerRoundTest, AnswersKpsWhoseTurnComesAfterTheDeadlineUnplanned) {
  ASSERT_NO_FATAL_FAILURE(Start(1e-9));
  const std::vector<PlanResult> got = Round(4001, 2, 5, /*prediction_first=*/false);
  ASSERT_EQ(got.size(), kOwned.size());
  for (const PlanResult& r : got) {
    EXPECT_EQ(r.status(), PLAN_DEADLINE);
    EXPECT_EQ(r.reach_us(), 0.0);
    EXPECT_NE(r.detail().to_string().find("deadline had passed"), std::string::npos)
        << r.detail().to_string();
  }
  poll_.reset();
  EXPECT_EQ(service_->stats().unplanned, kOwned.size());
}

// A malformed StumbleEvent opens no round here (the arbiter answers it with a fallback); it is
// counted and reported, and the next round is planned.
TEST_F(PlannerWorkerRoundTest, AMalformedStumbleEventOpensNoRound) {
  ASSERT_NO_FATAL_FAILURE(Start(0.075));
  StumbleEvent bad = testing::services::FixtureEvent(5001, 5, 2, 5);
  bad.q0_rad()[1] = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(events_->Write(bad));
  ASSERT_TRUE(predictions_->Write(testing::services::FixturePrediction(5001, 5, 5)));
  EXPECT_FALSE(TakeMatching<PlanResult>(
      *results_, [](const PlanResult& r) { return r.request_id() == 5001; },
      std::chrono::milliseconds(300)));
  EXPECT_EQ(Round(5002, 2, 5, false).size(), kOwned.size());
  poll_.reset();
  EXPECT_EQ(service_->stats().bad_input, 1u);
  EXPECT_NE(health_->last().message().to_string().find("q0_rad[1]"), std::string::npos)
      << health_->last().message().to_string();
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

// A bundle from the fixtures: fits_rabbit.json, targetsets_rabbit.json and, for gaits.json,
// the one gait of gait_0439.json standing in for all ten step lengths (LoadBundle only needs
// every fit's gait index to exist; the worker does not use the gaits).
std::filesystem::path FixtureBundle() {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("triprtd_worker_bundle_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path fixtures = testing::FixtureDir();
  fs::copy_file(fixtures / "fits_rabbit.json", dir / stumble::kFitFileName);
  fs::copy_file(fixtures / "targetsets_rabbit.json", dir / targetset::kTargetSetFileName);
  nlohmann::json gaits = nlohmann::json::parse(std::ifstream(fixtures / "gait_0439.json"));
  const nlohmann::json one = gaits.at("gaits").at(0);
  gaits["gaits"] = nlohmann::json::array();
  for (int i = 0; i < 10; ++i) gaits["gaits"].push_back(one);
  std::ofstream(dir / gait::kGaitFileName) << gaits.dump();
  bundle::Manifest m;
  m.config_hash = bundle::Sha256Hex("planner worker service test");
  EXPECT_TRUE(bundle::AddFile(dir, stumble::kFitFileName, stumble::kFitFileFormatVersion, &m));
  EXPECT_TRUE(bundle::AddFile(dir, targetset::kTargetSetFileName,
                              targetset::kTargetSetFileFormatVersion, &m));
  EXPECT_TRUE(bundle::AddFile(dir, gait::kGaitFileName, gait::kGaitFileFormatVersion, &m));
  EXPECT_TRUE(bundle::WriteManifest(dir, m));
  return dir;
}

// The binary end to end: loads a bundle through services::LoadBundle, answers a request over
// DDS, and leaves its loop on SIGTERM with exit 0 and the summary line.
TEST(PlannerWorkerServiceBinaryTest, LoadsABundleServesAndStopsOnSigterm) {
  const std::filesystem::path bundle_dir = FixtureBundle();
  const std::string config = (testing::SourceDir() / "deploy" / "config" / "offline.yaml").string();
  ServiceOptions options;
  options.bundle = bundle_dir.string();
  options.config = config;
  Result<Bundle> loaded = LoadBundle(options);
  ASSERT_TRUE(loaded) << loaded.error().message;
  EXPECT_EQ(loaded->planning->step_lengths(), 10);

  const std::filesystem::path log = bundle_dir / "worker.log";
  const std::string domain = std::to_string(dds::TestDomainId());
  const std::string profiles = dds::ProfilesFile().string();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    // Only async-signal-safe calls between fork and exec.
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0 || dup2(fd, STDOUT_FILENO) < 0 || dup2(fd, STDERR_FILENO) < 0) _exit(127);
    execl(TRIPRTD_PLANNER_WORKER_BINARY, TRIPRTD_PLANNER_WORKER_BINARY, "--worker-id", "2",
          "--subintervals", "10", "--bundle", bundle_dir.c_str(), "--config", config.c_str(),
          "--domain", domain.c_str(), "--profiles", profiles.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Whatever fails below, the child does not outlive the test.
  bool reaped = false;
  struct Reaper {
    pid_t pid;
    bool* reaped;
    ~Reaper() {
      if (*reaped) return;
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
  } reaper{pid, &reaped};
  constexpr auto kStartTimeout = std::chrono::seconds(20);
  const auto until = std::chrono::steady_clock::now() + kStartTimeout;
  while (dds::Slurp(log).find("serving") == std::string::npos &&
         std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_NE(dds::Slurp(log).find("serving K_p 2 of 10 (exact"), std::string::npos)
      << dds::Slurp(log);
  {
    const transport::ParticipantFactory factory = dds::LoadProfiles();
    const transport::Participant driver = dds::MakeParticipant(factory);
    auto requests = transport::Writer<PlanRequest>::Create(driver);
    auto results = transport::Reader<PlanResult>::Create(driver);
    ASSERT_TRUE(requests && results);
    ASSERT_TRUE(requests->WaitForMatched(1, dds::kTimeout)) << dds::Slurp(log);
    ASSERT_TRUE(results->WaitForMatched(1, dds::kTimeout)) << dds::Slurp(log);
    // The worker's side of the match may lag ours (a sample it drops would be repaired only at
    // the next heartbeat): ask again each second until answered.
    const PlanRequest request = FixtureRequest(77, 1, 4, 5);
    std::optional<PlanResult> got;
    for (int attempt = 0; attempt < 10 && !got; ++attempt) {
      ASSERT_TRUE(requests->Write(request));
      got = TakeMatching<PlanResult>(
          *results, [](const PlanResult& r) { return r.request_id() == 77; },
          std::chrono::seconds(1));
    }
    ASSERT_TRUE(got) << dds::Slurp(log);
    EXPECT_EQ(got->worker_id(), 2u);
    EXPECT_EQ(got->kp_lo(), 0.2);
    const online::WorkerCore reference(*loaded->planning, 2, reach::UniformSubinterval(2, 10));
    EXPECT_EQ(got->status(),
              PlanStatusToWire(reference.Handle(planner_worker::FromWire(request)).status));
  }
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  reaped = true;
  const std::string text = dds::Slurp(log);
  EXPECT_TRUE(WIFEXITED(status)) << text;
  EXPECT_EQ(WEXITSTATUS(status), 0) << text;
  EXPECT_NE(text.find("stopping: "), std::string::npos) << text;
  EXPECT_NE(text.find("0 bad input), 0 write failures"), std::string::npos) << text;
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(bundle_dir);
}

}  // namespace
}  // namespace triprtd::services
