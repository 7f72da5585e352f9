#include "real_time_study.h"

#include <algorithm>

#include "triprtd/common/rng.h"

namespace triprtd::services {

int RealTimeRow::Count(experiment::TrialCause cause) const {
  const auto it = causes.find(cause);
  return it == causes.end() ? 0 : it->second;
}

RealTimeStudy RunRealTimeStudy(
    DdsExperimentLink& link, const biped::BipedModel& model,
    const std::vector<experiment::StepLengthInputs>& steps,
    const experiment::ExperimentSettings& settings, const std::vector<int>& latencies_ms,
    const std::function<void(const RealTimeRow&, int stumbles)>& progress) {
  struct Stumble {
    int s, ih;
    double k_h;
  };
  Rng rng = MakeRng(settings.seed, 7);
  std::vector<Stumble> stumbles;  // the same stumbles at every latency
  for (int s = 0; s < static_cast<int>(steps.size()); ++s) {
    if (!settings.only_steps.empty() &&
        std::find(settings.only_steps.begin(), settings.only_steps.end(), s) ==
            settings.only_steps.end()) {
      continue;
    }
    for (int ih = 0; ih < settings.subintervals; ++ih) {
      const reach::Subinterval kh = reach::UniformSubinterval(ih, settings.subintervals);
      stumbles.push_back({s, ih, UniformScalar(&rng, kh.lo, kh.hi)});
    }
  }
  RealTimeStudy study;
  study.stumbles = static_cast<int>(stumbles.size());
  for (const Stumble& x : stumbles) {
    study.nominal_recovered +=
        stumble::SimulateStumble(model, *steps[x.s].gait, steps[x.s].toe_catch,
                                 stumble::StumbleSpec::Nominal(x.k_h), settings.trial)
            .recovered;
  }
  for (int latency : latencies_ms) {
    RealTimeRow row;
    row.added_latency_ms = latency;
    std::vector<double> applied;
    for (const Stumble& x : stumbles) {
      const DdsExperimentLink::RealTimeOutcome o = link.RealTimeTrial(
          steps[x.s], x.s, reach::UniformSubinterval(x.ih, settings.subintervals), x.k_h,
          std::chrono::milliseconds(latency));
      row.recovered += o.recovered;
      row.recovery_plans += o.recovery_command;
      row.without_command += !o.command_received;
      if (!o.command_received) row.requests_without_command.push_back(o.request_id);
      row.ticks_plan_not_applied += o.ticks_plan_not_applied;
      ++row.causes[o.cause];
      if (o.plan_applied_after_ms >= 0) applied.push_back(o.plan_applied_after_ms);
    }
    std::sort(applied.begin(), applied.end());
    row.plan_applied_median_ms = applied.empty() ? 0 : applied[applied.size() / 2];
    row.plan_applied_max_ms = applied.empty() ? 0 : applied.back();
    study.rows.push_back(row);
    if (progress) progress(study.rows.back(), study.stumbles);
  }
  return study;
}

}  // namespace triprtd::services
