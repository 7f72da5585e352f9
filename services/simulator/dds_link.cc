#include "dds_link.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <thread>

#include <spdlog/spdlog.h>

#include "triprtd/biped/phase.h"
#include "wire_state.h"
#include "wire_status.h"

namespace triprtd::services {
namespace {

using Clock = std::chrono::steady_clock;

double MicrosSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

// Thrown from inside the integrator (the knee's tick callback) and caught by Trial: a tracker
// that does not answer ends the trial, it must not hang the experiment.
struct TrackerSilent : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace

Result<std::unique_ptr<DdsExperimentLink>> DdsExperimentLink::Create(const transport::Participant& p,
                                                                     const biped::BipedModel& model,
                                                                     Settings settings) {
  auto events = transport::Writer<StumbleEvent>::Create(p);
  if (!events) return std::unexpected(events.error());
  auto states = transport::Writer<SensorState>::Create(p);
  if (!states) return std::unexpected(states.error());
  auto outcomes = transport::Writer<TrialOutcome>::Create(p);
  if (!outcomes) return std::unexpected(outcomes.error());
  // Transient local: after an arbiter restart, its first commands may precede this reader's
  // match of the new writer; the writer's history brings them (profiles.xml).
  auto commands = transport::Reader<KneeCommand>::Create(p, {"", std::string(transport::kReliableTransientLocal)});
  if (!commands) return std::unexpected(commands.error());
  auto results = transport::Reader<PlanResult>::Create(p);
  if (!results) return std::unexpected(results.error());
  auto torques = transport::Reader<KneeTorque>::Create(p);
  if (!torques) return std::unexpected(torques.error());
  return std::unique_ptr<DdsExperimentLink>(new DdsExperimentLink(
      model, settings, std::move(*events), std::move(*states), std::move(*outcomes), std::move(*commands),
      std::move(*results), std::move(*torques)));
}

DdsExperimentLink::DdsExperimentLink(const biped::BipedModel& model, Settings settings,
                                     transport::Writer<StumbleEvent> events, transport::Writer<SensorState> states,
                                     transport::Writer<TrialOutcome> outcomes, transport::Reader<KneeCommand> commands,
                                     transport::Reader<PlanResult> results, transport::Reader<KneeTorque> torques)
    : model_(model), settings_(settings), events_(std::move(events)), states_(std::move(states)),
      outcomes_(std::move(outcomes)), commands_(std::move(commands)), results_(std::move(results)),
      torques_(std::move(torques)) {
  // Request ids keep increasing across runs (an arbiter that outlives one simulator must not
  // take a new round for a stale one): seconds since the epoch in the high bits.
  next_request_id_ = static_cast<std::uint64_t>(std::time(nullptr)) << 20;
}

Result<void> DdsExperimentLink::WaitForSystem() {
  const auto t = settings_.discovery_timeout;
  struct Need {
    const char* what;
    bool ok;
  };
  const int r = settings_.recorders;
  const Need needs[] = {
      {"StumbleEvent readers (arbiter, human_prediction, recorders)", events_.WaitForMatched(2 + r, t)},
      {"SensorState reader (knee_tracker, recorders)", states_.WaitForMatched(1 + r, t)},
      {"TrialOutcome readers (recorders)", outcomes_.WaitForMatched(r, t)},
      {"KneeCommand writer (arbiter)", commands_.WaitForMatched(1, t)},
      {"KneeTorque writer (knee_tracker)", torques_.WaitForMatched(1, t)},
      {"PlanResult writers (planner workers)", results_.WaitForMatched(settings_.workers, t)},
  };
  for (const Need& n : needs) {
    if (!n.ok) {
      return Fail(std::string("deployment incomplete after ") + std::to_string(t.count()) + " ms: no " + n.what +
                  " matched (is the stack running on this domain and profile?)");
    }
  }
  return {};
}

void DdsExperimentLink::Plan(const experiment::StepLengthInputs& in, const biped::Vec5& q0, experiment::KhResult* r) {
  Round& round = rounds_[{r->step, r->k_h_index}];
  round = Round{};
  round.request_id = next_request_id_++;
  round.results.resize(settings_.workers);
  current_ = &round;
  biped::BipedState onset = in.fit->onset_state;
  onset.q = q0;
  const StumbleEvent e = ToStumbleEvent(onset, next_trial_id_, round.request_id, r->step, 0.0, r->k_h.lo, r->k_h.hi,
                                        r->k_h.mid());
  const auto t0 = Clock::now();
  if (Result<void> ok = events_.Write(e); !ok) spdlog::error("simulator: {}", ok.error().message);

  const auto take_results = [&] {
    for (const PlanResult& pr : results_.Take()) {
      if (pr.request_id() != round.request_id) continue;  // an earlier round's, late
      const int index = static_cast<int>(std::lround(pr.kp_lo() * settings_.workers));
      if (index >= 0 && index < settings_.workers) round.results[index] = pr;
    }
  };
  const auto deadline = t0 + settings_.plan_timeout;
  while (!round.command && Clock::now() < deadline) {
    commands_.WaitFor(std::chrono::milliseconds(2));
    for (const KneeCommand& c : commands_.Take()) {
      if (c.request_id() == round.request_id) round.command = c;
    }
    take_results();
  }
  round.event_to_command_us = MicrosSince(t0);
  const auto grace = Clock::now() + settings_.results_grace;
  const auto all_in = [&] {
    for (const auto& x : round.results) if (!x) return false;
    return true;
  };
  while (!all_in() && Clock::now() < grace) {
    results_.WaitFor(std::chrono::milliseconds(2));
    take_results();
  }

  r->exact_total_us = round.event_to_command_us;
  for (int i = 0; i < settings_.workers; ++i) {
    const std::optional<PlanResult>& pr = round.results[i];
    r->exact_status.push_back(pr ? PlanStatusFromWire(pr->status()) : planner::PlanStatus::kDeadline);
    r->exact_us.push_back(pr ? pr->reach_us() + pr->constraint_us() + pr->solve_us() : 0.0);
  }
  if (!round.command) {
    spdlog::error("simulator: no KneeCommand for request {} within {} ms", round.request_id,
                  settings_.plan_timeout.count());
    return;
  }
  if (round.command->mode() == KNEE_RECOVERY) {
    r->feasible = true;
    r->k_p = round.command->kp_star();
    r->k_p_index = round.command->kp_subinterval();
    r->margin = round.command->margin_m();
  }
}

double DdsExperimentLink::TorqueAt(std::uint32_t trial_id, std::uint64_t tick, double t, const biped::BipedState& x) {
  const auto t0 = Clock::now();
  if (Result<void> ok = states_.Write(ToSensorState(x, trial_id, tick, t, current_->request_id)); !ok) {
    throw TrackerSilent("SensorState not written: " + ok.error().message);
  }
  const auto deadline = t0 + settings_.tick_timeout;
  while (Clock::now() < deadline) {
    if (!torques_.WaitFor(std::chrono::milliseconds(50))) continue;
    for (const KneeTorque& k : torques_.Take()) {
      if (k.trial_id() == trial_id && k.tick() == tick) {
        tick_us_.push_back(MicrosSince(t0));
        ++ticks_;
        // The tracker clamps to its envelope, so a non-finite torque is a broken tracker (or
        // writer); integrating it would only turn the trial into NaNs.
        if (!std::isfinite(k.torque_nm())) {
          throw TrackerSilent("KneeTorque for trial " + std::to_string(trial_id) + " tick " + std::to_string(tick) +
                              ": torque_nm is not finite");
        }
        return k.torque_nm();
      }
    }
  }
  throw TrackerSilent("no KneeTorque for trial " + std::to_string(trial_id) + " tick " + std::to_string(tick) +
                      " within " + std::to_string(settings_.tick_timeout.count()) + " ms");
}

// k_h_model is the experiment's (the middle of K̄h); the tracker follows the command's, which
// equals it with the oracle predictor and is the prediction's middle otherwise.
bool DdsExperimentLink::Trial(const experiment::StepLengthInputs& in, double k_h, double k_p, double /*k_h_model*/,
                              std::string* failure) {
  if (!current_ || !current_->command || current_->command->mode() != KNEE_RECOVERY ||
      current_->command->kp_star() != k_p) {
    if (failure) *failure = "the trial's plan is not the deployment's current command";
    return false;
  }
  const std::uint32_t trial_id = next_trial_id_++;
  std::uint64_t tick = 0;
  const stumble::StumbleSpec spec = stumble::StumbleSpec::Sampled(
      k_h, [&](double t, const biped::BipedState& x) { return TorqueAt(trial_id, tick++, t, x); }, in.knee.tick);
  bool recovered = false;
  std::string why;
  try {
    const stumble::StumbleOutcome o = stumble::SimulateStumble(model_, *in.gait, in.toe_catch, spec, settings_.trial);
    recovered = o.recovered;
    why = o.failure;
  } catch (const TrackerSilent& e) {
    why = std::string("knee tracker: ") + e.what();
    spdlog::error("simulator: trial {}: {}", trial_id, why);
  }
  TrialOutcome out;
  out.trial_id(trial_id);
  out.success(recovered);
  out.reason(why.substr(0, 255));
  out.steps(static_cast<int>(settings_.trial.steps_after));
  if (Result<void> ok = outcomes_.Write(out); !ok) spdlog::warn("simulator: {}", ok.error().message);
  if (failure) *failure = why;
  return recovered;
}

DdsExperimentLink::RealTimeOutcome DdsExperimentLink::RealTimeTrial(const experiment::StepLengthInputs& in, int step,
                                                                    const reach::Subinterval& k_h_interval, double k_h,
                                                                    std::chrono::milliseconds added_latency) {
  RealTimeOutcome out;
  const std::uint32_t trial_id = next_trial_id_++;
  const std::uint64_t request_id = next_request_id_++;
  Round round;  // the tracker follows request_id once the plan applies; 0 = nominal knee
  round.request_id = 0;
  current_ = &round;
  std::uint64_t tick = 0;
  double t_onset = 0;
  Clock::time_point wall_onset, applies_at = Clock::time_point::max();
  const auto torque = [&](double t, const biped::BipedState& x) {
    if (tick == 0) {  // the catch: plan now, from the state the simulation is in
      t_onset = t;
      wall_onset = Clock::now();
      const StumbleEvent e =
          ToStumbleEvent(x, trial_id, request_id, step, t, k_h_interval.lo, k_h_interval.hi, k_h);
      (void)events_.Write(e);
    } else {
      std::this_thread::sleep_until(wall_onset + std::chrono::duration_cast<Clock::duration>(
                                                     std::chrono::duration<double>(t - t_onset)));
    }
    if (!out.command_received) {
      for (const KneeCommand& c : commands_.Take()) {
        if (c.request_id() != request_id) continue;
        out.command_received = true;
        out.recovery_command = c.mode() == KNEE_RECOVERY;
        applies_at = Clock::now() + added_latency;
      }
    }
    if (round.request_id == 0 && out.command_received && Clock::now() >= applies_at) {
      round.request_id = request_id;
      out.plan_applied_after_ms = std::chrono::duration<double, std::milli>(Clock::now() - wall_onset).count();
    }
    return TorqueAt(trial_id, tick++, t, x);
  };
  try {
    const stumble::StumbleOutcome o = stumble::SimulateStumble(
        model_, *in.gait, in.toe_catch, stumble::StumbleSpec::Sampled(k_h, torque, in.knee.tick), settings_.trial);
    out.recovered = o.recovered;
    out.failure = o.failure;
  } catch (const TrackerSilent& e) {
    out.failure = std::string("knee tracker: ") + e.what();
  }
  current_ = nullptr;
  results_.Take();  // this round's PlanResults: not reported in real-time mode
  return out;
}

experiment::ExperimentBackends DdsExperimentLink::Backends() {
  experiment::ExperimentBackends b;
  b.plan = [this](const experiment::StepLengthInputs& in, const biped::Vec5& q0, experiment::KhResult* r) {
    Plan(in, q0, r);
  };
  b.trial = [this](const experiment::StepLengthInputs& in, int, double k_h, double k_p, double k_h_model,
                   std::string* failure) { return Trial(in, k_h, k_p, k_h_model, failure); };
  b.where = "DDS deployment, " + std::to_string(settings_.workers) + " planner workers";
  return b;
}

}  // namespace triprtd::services

namespace triprtd::services {

std::map<std::string, std::uint64_t> DdsExperimentLink::written() const {
  return {{events_.topic(), events_.written()}, {states_.topic(), states_.written()},
          {outcomes_.topic(), outcomes_.written()}};
}

std::vector<std::string> DdsExperimentLink::WaitForAcknowledgments(std::chrono::nanoseconds timeout) const {
  // One deadline for the three writers, not `timeout` each.
  const auto until = std::chrono::steady_clock::now() + timeout;
  auto left = [&] {
    return std::max(std::chrono::nanoseconds(0), std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                     until - std::chrono::steady_clock::now()));
  };
  std::vector<std::string> unacknowledged;
  if (!events_.WaitForAcknowledgments(left())) unacknowledged.push_back(events_.topic());
  if (!states_.WaitForAcknowledgments(left())) unacknowledged.push_back(states_.topic());
  if (!outcomes_.WaitForAcknowledgments(left())) unacknowledged.push_back(outcomes_.topic());
  return unacknowledged;
}

std::map<std::string, std::uint64_t> DdsExperimentLink::taken() const {
  return {{commands_.topic(), commands_.taken()}, {results_.topic(), results_.taken()},
          {torques_.topic(), torques_.taken()}};
}

}  // namespace triprtd::services
