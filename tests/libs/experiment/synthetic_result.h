#pragma once
// A synthetic experiment result for the summary's and the reports' tests: a feasible K̄h with a
// fall with the planned knee (unsound), a feasible one whose sampled trial lost its plan on the
// way (transport, not unsound) and a nominal fall, and an infeasible one without trials.
#include <string>

#include "triprtd/experiment/experiment.h"

namespace triprtd::experiment::testing {

inline Trial Of(TrialCause cause, bool audit) {
  Trial t;
  t.audit = audit;
  t.cause = cause;
  t.trip_rtd_recovered = cause == TrialCause::kRecovered;
  if (!t.trip_rtd_recovered) t.failure = std::string(ToString(cause)) + " for the test";
  return t;
}

inline ExperimentResult Synthetic() {
  ExperimentResult r;
  KhResult planned_fall;  // feasible, one audit fell with the plan applied: unsound
  planned_fall.feasible = true;
  planned_fall.trials = {Of(TrialCause::kRecovered, false), Of(TrialCause::kFellPlanned, true)};
  planned_fall.unsound = true;
  KhResult transport;  // feasible, a sampled trial lost its plan on the way: not unsound
  transport.feasible = true;
  transport.k_h_index = 1;
  transport.trials = {Of(TrialCause::kTransport, false), Of(TrialCause::kRecovered, true),
                      Of(TrialCause::kFellNominal, true)};
  KhResult infeasible;  // no plan, no trials
  infeasible.k_h_index = 2;
  r.k_h = {planned_fall, transport, infeasible};
  return r;
}

}  // namespace triprtd::experiment::testing
