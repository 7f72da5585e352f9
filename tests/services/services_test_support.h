#pragma once
/// Helpers for the in-process service tests: a thread that polls a service, typed waits for
/// samples, statistics of measured times, and the fixtures' planning requests.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "libs/online/online_fixtures.h"
#include "support/dds_fixtures.h"
#include "triprtd/idl/planning.h"
#include "triprtd/idl/state.h"
#include "triprtd/reach/heel_strike_set.h"
#include "triprtd/transport/endpoint.h"
#include "triprtd/transport/health_publisher.h"

namespace triprtd::testing::services {

inline transport::HealthOptions HealthFor(const std::string& service, const std::string& instance) {
  transport::HealthOptions options;
  options.service = service;
  options.instance = instance;
  return options;
}

/// Base of the fixtures that run one service in process: the service's participant, the test's
/// own (the driver), and the service's Health publisher. As a base these outlive the derived
/// fixture's service, endpoints and poll thread, which are destroyed first.
class OneServiceTest : public ::testing::Test {
 protected:
  /// Creates health_ on the service's participant (call with ASSERT_NO_FATAL_FAILURE).
  void StartHealth(const std::string& service, const std::string& instance) {
    auto health = transport::HealthPublisher::Create(service_side_, HealthFor(service, instance));
    ASSERT_TRUE(health) << health.error().message;
    health_ = std::move(*health);
  }

  transport::ParticipantFactory factory_ = dds::LoadProfiles();
  transport::Participant service_side_ = dds::MakeParticipant(factory_);
  transport::Participant driver_ = dds::MakeParticipant(factory_);
  std::unique_ptr<transport::HealthPublisher> health_;
};

/// Calls `poll` in a loop on its own thread until destroyed (declare it after what it uses).
class PollThread {
 public:
  explicit PollThread(std::function<void()> poll)
      : thread_([this, poll = std::move(poll)] {
          while (!stop_.load()) poll();
        }) {}
  ~PollThread() {
    stop_.store(true);
    thread_.join();
  }
  PollThread(const PollThread&) = delete;
  PollThread& operator=(const PollThread&) = delete;

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// The first sample that satisfies `match` within `timeout` (others are taken and dropped).
template <typename T>
std::optional<T> TakeMatching(transport::Reader<T>& reader,
                              const std::function<bool(const T&)>& match,
                              std::chrono::nanoseconds timeout = dds::kTimeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    for (const T& sample : reader.Take()) {
      if (match(sample)) return sample;
    }
    const auto now = std::chrono::steady_clock::now();
    if (now >= until) return std::nullopt;
    reader.WaitFor(until - now);
  }
}

/// The first `n` samples that satisfy `match`, in arrival order, within `timeout` (fewer if
/// they do not come; others are taken and dropped).
template <typename T>
std::vector<T> TakeMatchingN(transport::Reader<T>& reader, std::size_t n,
                             const std::function<bool(const T&)>& match,
                             std::chrono::nanoseconds timeout = dds::kTimeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  std::vector<T> out;
  for (;;) {
    for (const T& sample : reader.Take()) {
      if (out.size() < n && match(sample)) out.push_back(sample);
    }
    const auto now = std::chrono::steady_clock::now();
    if (out.size() >= n || now >= until) return out;
    reader.WaitFor(until - now);
  }
}

/// The `q`-quantile (nearest rank) of `values`.
inline double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())));
  return values[std::min(values.size() - 1, rank == 0 ? 0 : rank - 1)];
}

/// A StumbleEvent at the onset state of step length `step` of the fixtures, whose truth is
/// K̄h subinterval `ih` of 10 with k_h at its middle.
inline StumbleEvent FixtureEvent(std::uint64_t request_id, std::uint32_t trial_id, int step,
                                 int ih) {
  const online::PlanningContext& context = FixtureContext();
  StumbleEvent e;
  e.request_id(request_id);
  e.trial_id(trial_id);
  const biped::Vec5& q = context.fits().at(static_cast<std::size_t>(step)).onset_state.q;
  const biped::Vec5& qd = context.fits().at(static_cast<std::size_t>(step)).onset_state.qd;
  for (int j = 0; j < biped::kNq; ++j) {
    e.q0_rad()[static_cast<std::size_t>(j)] = q[j];
    e.qd0_rad_s()[static_cast<std::size_t>(j)] = qd[j];
  }
  e.step_length_index(step);
  e.onset_time_s(1.0);
  const reach::Subinterval kh = reach::UniformSubinterval(ih, 10);
  e.truth_kh_lo(kh.lo);
  e.truth_kh_hi(kh.hi);
  e.truth_kh(kh.mid());
  return e;
}

/// The oracle's prediction for FixtureEvent(request_id, trial_id, ·, ih).
inline HumanPrediction FixturePrediction(std::uint64_t request_id, std::uint32_t trial_id, int ih) {
  const reach::Subinterval kh = reach::UniformSubinterval(ih, 10);
  HumanPrediction p;
  p.request_id(request_id);
  p.trial_id(trial_id);
  p.kh_lo(kh.lo);
  p.kh_hi(kh.hi);
  p.predictor("oracle");
  return p;
}

/// A zero-cost exact PlanRequest for FixtureEvent(request_id, trial_id, step, ih).
inline PlanRequest FixtureRequest(std::uint64_t request_id, std::uint32_t trial_id, int step,
                                  int ih) {
  const StumbleEvent e = FixtureEvent(request_id, trial_id, step, ih);
  PlanRequest r;
  r.request_id(request_id);
  r.trial_id(trial_id);
  r.q0_rad(e.q0_rad());
  r.step_length_index(step);
  r.kh_lo(e.truth_kh_lo());
  r.kh_hi(e.truth_kh_hi());
  r.cost(COST_ZERO);
  r.preferred_kp(0.5);
  r.deadline_s(0.075);
  r.solver(SOLVER_EXACT);
  return r;
}

}  // namespace triprtd::testing::services
