#include "planner_worker_service.h"

#include <cmath>
#include <exception>
#include <sstream>
#include <string>

#include <spdlog/spdlog.h>

#include "readiness.h"
#include "wire.h"

namespace triprtd::services {
namespace {

using Clock = std::chrono::steady_clock;

constexpr std::size_t kAnsweredKept = 1024;

Clock::time_point SteadyTimePoint(double steady_s) {
  return Clock::time_point(
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(steady_s)));
}

online::PlanResultData Unplanned(const online::WorkerCore& core, std::uint64_t request_id,
                                 planner::PlanStatus status, std::string detail) {
  online::PlanResultData r;
  r.request_id = request_id;
  r.worker_id = core.worker_id();
  r.kp_lo = core.kp().lo;
  r.kp_hi = core.kp().hi;
  r.status = status;
  r.detail = std::move(detail);
  return r;
}

}  // namespace

Result<std::unique_ptr<PlannerWorkerService>> PlannerWorkerService::Create(
    const online::PlanningContext& context, const transport::Participant& participant,
    transport::HealthPublisher* health, const Settings& settings) {
  if (Result<online::KpOwnership> ok = online::KpOwnership::Explicit(
          settings.ownership.indices, settings.ownership.subintervals);
      !ok) {
    return std::unexpected(ok.error());
  }
  if (settings.threads < 1 || settings.threads > 64) {
    return Fail("--threads: must be in [1, 64], got " + std::to_string(settings.threads));
  }
  if (!std::isfinite(settings.round.deadline_s) || !(settings.round.deadline_s > 0.0)) {
    return Fail("--deadline-ms: must be finite and > 0, got " +
                std::to_string(1e3 * settings.round.deadline_s));
  }
  auto events = transport::Reader<StumbleEvent>::Create(participant, settings.events);
  if (!events) return std::unexpected(events.error());
  auto predictions = transport::Reader<HumanPrediction>::Create(participant, settings.predictions);
  if (!predictions) return std::unexpected(predictions.error());
  auto requests = transport::Reader<PlanRequest>::Create(participant, settings.requests);
  if (!requests) return std::unexpected(requests.error());
  auto results = transport::Writer<PlanResult>::Create(participant, settings.results);
  if (!results) return std::unexpected(results.error());
  return std::unique_ptr<PlannerWorkerService>(
      new PlannerWorkerService(context, std::move(*events), std::move(*predictions),
                               std::move(*requests), std::move(*results), health, settings));
}

PlannerWorkerService::PlannerWorkerService(const online::PlanningContext& context,
                                           transport::Reader<StumbleEvent> events,
                                           transport::Reader<HumanPrediction> predictions,
                                           transport::Reader<PlanRequest> requests,
                                           transport::Writer<PlanResult> results,
                                           transport::HealthPublisher* health,
                                           const Settings& settings)
    : group_(context, settings.ownership, settings.threads),
      events_(std::move(events)),
      predictions_(std::move(predictions)),
      requests_(std::move(requests)),
      results_(std::move(results)),
      inputs_(events_, predictions_, requests_),
      health_(health),
      settings_(settings),
      joiner_({settings.pending_timeout_s, settings.max_pending, kAnsweredKept}) {}

void PlannerWorkerService::Warn(const std::string& message) {
  if (warn_limit_.Allow()) {
    const std::uint64_t more = warn_limit_.TakeSuppressed();
    if (more > 0) {
      spdlog::warn("planner_worker: {} ({} more suppressed)", message, more);
    } else {
      spdlog::warn("planner_worker: {}", message);
    }
  }
  if (health_ != nullptr) health_->ReportError(message);
}

void PlannerWorkerService::Write(const online::PlanResultData& result, const PlanRequest& request) {
  ++stats_.results;
  if (result.feasible()) ++stats_.feasible;
  if (result.status == planner::PlanStatus::kBadInput) {
    ++stats_.bad_input;
    Warn("worker " + std::to_string(result.worker_id) + ": request " +
         std::to_string(request.request_id()) + " (trial " + std::to_string(request.trial_id()) +
         ") is bad input: " + result.detail);
  }
  const PlanResult wire = planner_worker::ToWire(result, planner_worker::FromWire(request).solver);
  if (Result<void> ok = results_.Write(wire); !ok) {
    ++stats_.write_failures;
    spdlog::error("planner_worker: worker {}: {}", result.worker_id, ok.error().message);
    if (health_ != nullptr) health_->ReportError(ok.error().message);
    return;
  }
  spdlog::debug("planner_worker: worker {} request {} trial {}: {} k_p* {} margin {} m, {:.0f} us",
                result.worker_id, request.request_id(), request.trial_id(),
                planner::ToString(result.status), result.kp_star, result.margin, result.total_us);
}

void PlannerWorkerService::PlanRound(const PlanRequest& request, double started_s) {
  const Clock::time_point taken = SteadyTimePoint(started_s);
  const online::PlanRequestData data = planner_worker::FromWire(request);
  auto emit = [&](online::PlanResultData&& result) {
    // total_us: the round's start here (the StumbleEvent's or PlanRequest's arrival) → handed
    // to the writer; WorkerCore timed only its own part.
    result.total_us = std::chrono::duration<double, std::micro>(Clock::now() - taken).count();
    Write(result, request);
  };
  if (settings_.messaging_only) {
    for (const online::WorkerCore& core : group_.cores()) {
      emit(Unplanned(core, data.request_id, planner::PlanStatus::kDeadline,
                     "not planned: --messaging-only (the latency floor benchmark)"));
    }
    return;
  }
  try {
    stats_.unplanned += static_cast<std::uint64_t>(
        group_.Plan(data, SteadyTimePoint(started_s + data.deadline_s), emit));
  } catch (const std::exception& error) {
    // WorkerCore never throws for wire input; anything else must not end the process.
    for (const online::WorkerCore& core : group_.cores()) {
      emit(Unplanned(core, data.request_id, planner::PlanStatus::kBadInput,
                     std::string("worker error: ") + error.what()));
    }
  }
}

void PlannerWorkerService::TakeInputs(double now_s) {
  std::vector<online::JoinNotice> notices;
  for (const StumbleEvent& e : events_.Take()) {
    const online::JoinOffer offer = joiner_.OfferEvent(e, Malformation(e), now_s, &notices);
    if (offer.taken == online::JoinOffer::kMalformed) {
      ++stats_.bad_input;
      Warn("StumbleEvent request " + std::to_string(e.request_id()) +
           " is malformed: " + offer.malformation + " (no round; the arbiter falls back)");
    }
  }
  for (const HumanPrediction& p : predictions_.Take()) {
    const online::JoinOffer offer = joiner_.OfferPrediction(p, Malformation(p), now_s, &notices);
    if (offer.taken == online::JoinOffer::kMalformed) {
      ++stats_.bad_input;
      Warn("HumanPrediction request " + std::to_string(p.request_id()) +
           " is malformed: " + offer.malformation + " (no round; the arbiter falls back)");
    }
  }
  joiner_.Expire(now_s, &notices);
  // The arbiter answers every round that does not open; here they only end.
  for (const online::JoinNotice& n : notices) {
    spdlog::debug("planner_worker: request {}: no round ({})", n.request_id, n.reason);
  }
}

bool PlannerWorkerService::Poll(std::chrono::nanoseconds timeout) {
  if (!inputs_.Wait(timeout)) return false;
  TakeInputs(SteadySeconds());
  bool any = false;
  for (;;) {
    std::optional<Joiner::Joined> joined = joiner_.NextRound();
    if (!joined) break;
    any = true;
    ++stats_.rounds;
    PlanRound(MakePlanRequest(joined->event, joined->prediction, settings_.round),
              joined->event_seen_s);
  }
  // Re-plans, one at a time so each one's deadline starts when it is taken.
  for (;;) {
    std::vector<PlanRequest> one = requests_.Take(1);
    if (one.empty()) break;
    any = true;
    ++stats_.requests;
    PlanRound(one.front(), SteadySeconds());
  }
  return any;
}

std::string PlannerWorkerService::ServingMessage() const {
  std::ostringstream s;
  s << "serving " << group_.ownership().Describe() << " (" << SolverName(settings_.round.solver)
    << (group_.threads() > 1 ? ", " + std::to_string(group_.threads()) + " threads" : "")
    << ", deadline " << 1e3 * settings_.round.deadline_s << " ms from the StumbleEvent)";
  return s.str();
}

void PlannerWorkerService::SetReady() {
  const std::string message = ServingMessage();
  AnnounceReady(health_, message);
  spdlog::info("planner_worker: {}", message);
}

void PlannerWorkerService::Run(transport::StopSignal& stop) {
  // A volatile reader drops what was written before it matched (readiness.h): Health says OK
  // once both round inputs have a writer.
  InputGate gate("planner_worker",
                 {{"StumbleEvent", [this] { return events_.matched(); }},
                  {"HumanPrediction", [this] { return predictions_.matched(); }}},
                 kInputWait, ServingMessage());
  while (!stop.stop_requested()) {
    if (gate.Opens()) SetReady();
    Poll(std::chrono::milliseconds(50));
  }
  spdlog::info(
      "planner_worker: {} stopping: {} rounds, {} re-plans; {} results ({} feasible, {} not "
      "started by the deadline, {} bad input), {} write failures",
      group_.ownership().Describe(), stats_.rounds, stats_.requests, stats_.results,
      stats_.feasible, stats_.unplanned, stats_.bad_input, stats_.write_failures);
}

}  // namespace triprtd::services
