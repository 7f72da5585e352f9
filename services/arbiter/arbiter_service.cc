#include "arbiter_service.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <spdlog/spdlog.h>

#include "readiness.h"
#include "triprtd/common/check.h"

namespace triprtd::services {
namespace {

constexpr std::size_t kSeenKept = 1024;
constexpr int kMaxWorkers = 32;  // the QoS profiles' max_instances for keyed PlanResult
constexpr std::size_t kEarlyKept =
    std::size_t{64} * kMaxWorkers;  // results held for rounds not open yet

std::string Millis(double seconds) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << 1e3 * seconds << " ms";
  return s.str();
}

}  // namespace

Result<std::unique_ptr<ArbiterService>> ArbiterService::Create(
    const transport::Participant& participant, transport::HealthPublisher* health, Settings s) {
  if (s.workers < 1 || s.workers > kMaxWorkers) {
    return Fail("--workers: " + std::to_string(s.workers) + " is not in [1, " +
                std::to_string(kMaxWorkers) + "]");
  }
  if (s.worker_processes < 0 || s.worker_processes > s.workers) {
    return Fail("--worker-processes: " + std::to_string(s.worker_processes) + " is not in [0, " +
                std::to_string(s.workers) + "] (--workers; 0: one per worker)");
  }
  if (!std::isfinite(s.round.deadline_s) || !(s.round.deadline_s > 0.0)) {
    return Fail("--deadline-ms: must be finite and > 0, got " +
                std::to_string(1e3 * s.round.deadline_s));
  }
  if (!std::isfinite(s.pending_timeout_s) || !(s.pending_timeout_s > 0.0)) {
    return Fail("pending timeout must be finite and > 0 s, got " +
                std::to_string(s.pending_timeout_s));
  }
  if (s.max_pending < 1) return Fail("max_pending must be >= 1");
  auto events = transport::Reader<StumbleEvent>::Create(participant, s.events);
  if (!events) return std::unexpected(events.error());
  auto predictions = transport::Reader<HumanPrediction>::Create(participant, s.predictions);
  if (!predictions) return std::unexpected(predictions.error());
  auto results = transport::Reader<PlanResult>::Create(participant, s.results);
  if (!results) return std::unexpected(results.error());
  auto commands = transport::Writer<KneeCommand>::Create(participant, s.commands);
  if (!commands) return std::unexpected(commands.error());
  return std::unique_ptr<ArbiterService>(
      new ArbiterService(std::move(*events), std::move(*predictions), std::move(*results),
                         std::move(*commands), health, std::move(s)));
}

ArbiterService::ArbiterService(transport::Reader<StumbleEvent> events,
                               transport::Reader<HumanPrediction> predictions,
                               transport::Reader<PlanResult> results,
                               transport::Writer<KneeCommand> commands,
                               transport::HealthPublisher* health, Settings settings)
    : core_(settings.workers, settings.round.deadline_s),
      events_(std::move(events)),
      predictions_(std::move(predictions)),
      results_(std::move(results)),
      commands_(std::move(commands)),
      health_(health),
      settings_(std::move(settings)),
      joiner_({settings_.pending_timeout_s, settings_.max_pending, kSeenKept,
               settings_.round.deadline_s}),
      worker_processes_(settings_.worker_processes > 0 ? settings_.worker_processes
                                                       : settings_.workers) {}

// ---- bookkeeping ----

void ArbiterService::BadInput(const std::string& message) {
  ++stats_.bad_input;
  if (warn_limit_.Allow()) {
    const std::uint64_t more = warn_limit_.TakeSuppressed();
    if (more > 0) {
      spdlog::warn("arbiter: {} ({} more suppressed)", message, more);
    } else {
      spdlog::warn("arbiter: {}", message);
    }
  }
  if (health_ != nullptr) health_->ReportError(message);
}

void ArbiterService::WriteCommand(const KneeCommand& command) {
  if (command.mode() == KNEE_RECOVERY) {
    ++stats_.recoveries;
  } else {
    ++stats_.fallbacks;
  }
  if (Result<void> ok = commands_.Write(command); !ok) {
    ++stats_.write_failures;
    spdlog::error("arbiter: request {}: {}", command.request_id(), ok.error().message);
    if (health_ != nullptr) health_->ReportError(ok.error().message);
  }
}

void ArbiterService::Handle(std::vector<online::JoinNotice>& notices) {
  for (const online::JoinNotice& n : notices) {
    if (n.kind == online::JoinNotice::kFallback) {
      // The simulator waits for this round's command: answer it.
      spdlog::info("arbiter: request {} trial {}: FALLBACK ({})", n.request_id, n.trial_id,
                   n.reason);
      WriteCommand(arbiter::FallbackCommand(n.request_id, n.trial_id, n.step_length_index,
                                            n.kh_model, n.reason));
    } else {
      spdlog::warn("arbiter: {}", n.reason);
      if (health_ != nullptr)
        health_->ReportError("HumanPrediction for request " + std::to_string(n.request_id) +
                             " unjoined");
    }
  }
  notices.clear();
  stats_.expired = joiner_.stats().expired;
  stats_.ignored = joiner_.stats().repeats;
}

void ArbiterService::Handle(const online::JoinOffer& offer, const std::string& what,
                            std::uint64_t id, std::uint32_t trial) {
  if (offer.taken == online::JoinOffer::kRepeat) {
    spdlog::debug("arbiter: {} for request {} again: ignored", what, id);
  } else if (offer.taken == online::JoinOffer::kMalformed) {
    BadInput(what + " request " + std::to_string(id) + " (trial " + std::to_string(trial) +
             ") is malformed: " + offer.malformation);
  }
}

// ---- inputs ----

void ArbiterService::TakeInputs(double now_s) {
  std::vector<online::JoinNotice> notices;
  for (const StumbleEvent& e : events_.Take()) {
    const online::JoinOffer offer = joiner_.OfferEvent(e, Malformation(e), now_s, &notices);
    if (offer.taken == online::JoinOffer::kHeld) {
      spdlog::debug("arbiter: StumbleEvent request {} trial {} step {}", e.request_id(),
                    e.trial_id(), e.step_length_index());
    }
    Handle(offer, "StumbleEvent", e.request_id(), e.trial_id());
    Handle(notices);
  }
  for (const HumanPrediction& p : predictions_.Take()) {
    const online::JoinOffer offer = joiner_.OfferPrediction(p, Malformation(p), now_s, &notices);
    if (offer.taken == online::JoinOffer::kHeld) {
      spdlog::debug("arbiter: HumanPrediction request {} K_h [{}, {}] ({})", p.request_id(),
                    p.kh_lo(), p.kh_hi(), p.predictor().to_string());
    }
    Handle(offer, "HumanPrediction", p.request_id(), p.trial_id());
    Handle(notices);
  }
}

void ArbiterService::OfferResult(const PlanResult& w) {
  if (w.solver() != settings_.round.solver) {
    // A worker started with another --solver than this deployment's rounds: its answers are
    // not the plan this round asked for.
    BadInput("PlanResult request " + std::to_string(w.request_id()) + " worker " +
             std::to_string(w.worker_id()) + " comes from solver " +
             std::to_string(static_cast<int>(w.solver())) + ", the rounds use " +
             SolverName(settings_.round.solver) + " (--solver)");
    return;
  }
  const online::PlanResultData r = arbiter::FromWire(w);
  const online::AcceptResult a = core_.Offer(r, SteadySeconds());
  if (a.accepted()) {
    spdlog::debug("arbiter: request {} worker {} K_p {}: {}", r.request_id, r.worker_id, a.kp_index,
                  planner::ToString(r.status));
    if (round_ && r.status == planner::PlanStatus::kBadInput && round_->bad_result.empty()) {
      round_->bad_result = "worker " + std::to_string(r.worker_id) + ": " + r.detail;
    }
  } else if (a.outcome == online::OfferOutcome::kMalformed) {
    BadInput("PlanResult request " + std::to_string(r.request_id) + " worker " +
             std::to_string(w.worker_id()) + " is malformed: " + a.reason);
  } else {
    // ArbiterCore calls a result for a decided round stale; for the summary, one for the
    // round just decided is a late one.
    if (a.outcome == online::OfferOutcome::kStale && r.request_id == core_.current_request_id()) {
      ++stats_.after_decision;
    }
    spdlog::debug("arbiter: PlanResult request {} worker {}: {} ({})", r.request_id, w.worker_id(),
                  online::ToString(a.outcome), a.reason);
  }
}

void ArbiterService::TakeResults(double now_s) {
  for (const PlanResult& w : results_.Take()) {
    const std::uint64_t id = w.request_id();
    if ((round_ && id == round_->event.request_id()) || id == 0 || joiner_.Answered(id)) {
      OfferResult(w);
      continue;
    }
    // The workers join the round's inputs themselves and may answer before this arbiter has
    // both: a result for a round not open yet waits for it (bounded; what never opens a round
    // is offered, hence counted stale, after one deadline).
    if (early_.size() >= kEarlyKept) {
      OfferResult(early_.front().result);
      early_.pop_front();
    }
    early_.push_back({w, now_s});
  }
  while (!early_.empty() && now_s - early_.front().held_s >= settings_.round.deadline_s) {
    OfferResult(early_.front().result);
    early_.pop_front();
  }
}

// ---- rounds ----

void ArbiterService::StartNextRound() {
  std::optional<Joiner::Joined> joined = joiner_.NextRound();
  if (!joined) return;
  const std::uint64_t id = joined->event.request_id();
  // The deadline runs from the StumbleEvent's arrival: the knee needs its decision by then
  // however long the prediction took, and the workers started when they had both.
  core_.Begin(id, joined->event.trial_id(), joined->event_seen_s);
  ++stats_.rounds;
  round_ = Round{std::move(joined->event), std::move(joined->prediction), joined->event_seen_s, {}};
  for (auto it = early_.begin(); it != early_.end();) {
    if (it->result.request_id() != id) {
      ++it;
      continue;
    }
    OfferResult(it->result);
    it = early_.erase(it);
  }
  spdlog::debug("arbiter: request {} trial {}: round open, {} workers, K_h [{}, {}]", id,
                round_->event.trial_id(), settings_.workers, round_->prediction.kh_lo(),
                round_->prediction.kh_hi());
}

void ArbiterService::FinishRound(double now_s) {
  TRIPRTD_THROW_UNLESS(round_.has_value(), "ArbiterService::FinishRound: no round is open");
  const online::Decision d = core_.Decide(now_s);
  const Round& r = *round_;
  std::string reason;
  if (!d.recovery()) {
    reason = d.reason;
    if (!r.bad_result.empty()) reason += "; bad input, " + r.bad_result;
  }
  WriteCommand(arbiter::CommandFor(d, r.event, r.prediction, reason));
  const double elapsed_s = now_s - r.event_seen_s;
  if (d.recovery()) {
    spdlog::info(
        "arbiter: request {} trial {}: RECOVERY k_p* {:.6g} (K_p {}, margin {:.4g} m, cost "
        "{:.4g}), "
        "{}/{} results, {} feasible, {}",
        d.request_id, d.trial_id, d.kp_star, d.kp_index, d.margin, d.cost, d.received,
        settings_.workers, d.feasible, Millis(elapsed_s));
  } else {
    spdlog::info("arbiter: request {} trial {}: FALLBACK ({}), {}/{} results, {}", d.request_id,
                 d.trial_id, reason, d.received, settings_.workers, Millis(elapsed_s));
  }
  if (health_ != nullptr) {
    if (d.missing > 0) {
      degraded_ = true;
      health_->SetState(HEALTH_DEGRADED, "request " + std::to_string(d.request_id) + ": " +
                                             std::to_string(d.received) + "/" +
                                             std::to_string(settings_.workers) +
                                             " results by the deadline");
    } else if (degraded_) {
      degraded_ = false;
      health_->SetState(HEALTH_OK,
                        "all " + std::to_string(settings_.workers) + " workers answered");
    }
  }
  round_.reset();
}

void ArbiterService::FinishOpenRound() {
  if (round_) FinishRound(SteadySeconds());
}

void ArbiterService::Poll(std::chrono::nanoseconds timeout) {
  if (round_) {
    const double left_s = core_.deadline_at_s() - SteadySeconds();
    const auto left =
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(left_s));
    results_.WaitFor(std::clamp(left, std::chrono::nanoseconds(0), timeout));
  } else {
    // Wait for what the oldest unjoined round lacks; the StumbleEvent usually comes first. A
    // missing prediction is waited for until the event's deadline, when it falls back.
    if (joiner_.NeedsPrediction()) {
      auto wait = timeout;
      if (const std::optional<double> at = joiner_.NextEventDeadline()) {
        wait = std::clamp(std::chrono::duration_cast<std::chrono::nanoseconds>(
                              std::chrono::duration<double>(*at - SteadySeconds())),
                          std::chrono::nanoseconds(0), timeout);
      }
      predictions_.WaitFor(wait);
    } else {
      events_.WaitFor(timeout);
    }
  }
  TakeInputs(SteadySeconds());
  if (!round_) StartNextRound();  // before its results are taken
  TakeResults(SteadySeconds());
  const double now_s = SteadySeconds();
  // Settled: the decision cannot change any more (with the zero cost, as soon as the first
  // feasible K̄p in order is in); results after it are counted as stale.
  if (round_ && (core_.Settled() || now_s >= core_.deadline_at_s())) FinishRound(now_s);
  std::vector<online::JoinNotice> notices;
  joiner_.Expire(now_s, &notices);
  Handle(notices);
  if (!round_) StartNextRound();
}

void ArbiterService::SetReady() {
  std::ostringstream m;
  m << "serving " << settings_.workers << " workers in " << worker_processes_
    << " processes, deadline " << Millis(settings_.round.deadline_s)
    << " from the StumbleEvent, solver " << SolverName(settings_.round.solver);
  AnnounceReady(health_, m.str());
  spdlog::info("arbiter: {}", m.str());
}

std::string ArbiterService::Summary() const {
  const online::ArbiterStats& c = core_.stats();
  std::ostringstream s;
  s << stats_.rounds << " rounds: " << stats_.recoveries << " recoveries, " << stats_.fallbacks
    << " fallbacks; " << stats_.bad_input << " bad inputs, " << stats_.expired << " unjoined, "
    << stats_.ignored << " repeated; results: " << c.accepted << " accepted, " << c.late
    << " late, " << c.stale << " stale (" << stats_.after_decision
    << " of them for a round already decided), " << c.duplicate << " duplicate, " << c.malformed
    << " malformed; " << stats_.write_failures << " write failures";
  return s.str();
}

void ArbiterService::WaitForWorkers(transport::StopSignal& stop) {
  const int n = worker_processes_;
  const auto deadline = std::chrono::steady_clock::now() + settings_.startup_wait;
  while (!stop.stop_requested() && std::chrono::steady_clock::now() < deadline) {
    if (results_.WaitForMatched(n, std::chrono::milliseconds(100))) return;
  }
  if (results_.matched() < n) {
    spdlog::warn("arbiter: after {} ms, {} of {} worker processes write PlanResult; serving anyway",
                 settings_.startup_wait.count(), results_.matched(), n);
  }
}

void ArbiterService::Run(transport::StopSignal& stop) {
  WaitForWorkers(stop);
  InputGate gate("arbiter",
                 {{"StumbleEvent", [this] { return events_.matched(); }},
                  {"HumanPrediction", [this] { return predictions_.matched(); }}},
                 kInputWait);
  while (!stop.stop_requested()) {
    if (gate.Opens()) SetReady();
    Poll(std::chrono::milliseconds(20));
  }
  FinishOpenRound();
  // The last command must reach its readers before the participant goes: a deleted writer
  // resends nothing, and a stopping arbiter's fallback is the one the tracker must get. An
  // arbiter stopped soon after it started may be known to a reader that has not matched it
  // yet; once it does, the transient-local history brings the command, and it acknowledges.
  // 2 s fits inside the launcher's 5 s SIGTERM → SIGKILL grace.
  if (!commands_.WaitForAcknowledgments(std::chrono::seconds(2))) {
    spdlog::warn("arbiter: the last KneeCommand was not acknowledged by every reader within 2 s");
  }
  spdlog::info("arbiter: stopping: {}", Summary());
}

}  // namespace triprtd::services
