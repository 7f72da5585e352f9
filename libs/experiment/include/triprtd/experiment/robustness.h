#pragma once
/// Soundness beyond the paper (DESIGN.md §7): the guarantee tried where it can break, through
/// the same backends as the experiment (in process, or the DDS deployment).
///
///   perturbed onsets  each step length's stumble started `onsets_per_step` times from a
///                     perturbed fixed point walked a few steps, the catch's phase shifted
///                     (onset.h); at every K̄h a k_h
///                     is drawn, the nominal knee simulated (it also measures the onset
///                     state: nothing before the catch depends on the knee), the planner given
///                     the measured onset — it refuses outside the onset region — and, with a
///                     plan, the TRIP-RTD trial run; without one the system keeps the nominal
///                     knee, so TRIP-RTD's outcome is the nominal knee's;
///   held-out humans   every feasible K̄h of the experiment re-planned from the nominal onset
///                     and `held_out_k_h` k_h (ends included) simulated with each variant's
///                     human (stumble/human_variant.h), TRIP-RTD and the nominal knee;
///   adversarial audit every feasible K̄h: a grid of k_h over K̄h, then a finer grid around the
///                     worst (the largest signed distance to X_T, a fall the worst of all),
///                     each a TRIP-RTD trial; then, at the worst k_h, the onset moved along a
///                     grid of catch phases (each planned from its measured q0); the worst
///                     found is reported with its cost.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "triprtd/experiment/experiment.h"
#include "triprtd/experiment/onset.h"
#include "triprtd/stumble/human_variant.h"

namespace triprtd::experiment {

struct RobustnessSettings {
  int onsets_per_step = 10;  ///< perturbed onsets per step length (each tried at every K̄h)
  OnsetPerturbation perturbation;
  std::vector<stumble::HumanVariant> held_out = stumble::DefaultHeldOutHumans();
  int held_out_k_h = 5;        ///< per feasible K̄h and variant, ends included, >= 2
  int adversarial_grid = 21;   ///< first grid over K̄h, ends included, >= 2 (0: no audit)
  int adversarial_refine = 8;  ///< points between the worst's neighbours, >= 0
  /// Then, at the worst k_h, the catch's phase on this many points over ±perturbation.phase
  /// (q0 searched along the direction the onset moves most), >= 0.
  int adversarial_onsets = 9;
  std::uint64_t seed = 2;
  /// Throws ContractViolation naming the bad field.
  void Validate() const;
};

/// One trial of the study.
struct RobustTrial {
  int step = 0, k_h_index = 0;
  double k_h = 0;
  bool planned = false;  ///< the planner returned a plan (TRIP-RTD ran with it)
  bool refused = false;  ///< the planner refused the onset (outside the onset region)
  /// Of TRIP-RTD: with a plan the trial's cause; without one the nominal knee's outcome.
  TrialCause cause = TrialCause::kFellNominal;
  bool nominal_recovered = false;
  std::string failure;      ///< TRIP-RTD's, unless recovered
  double onset_phase = 0;   ///< s at the catch [-] (perturbed onsets: shifted)
  double onset_offset = 0;  ///< max over the angles of |q0 − the fit's onset| [rad]
  /// max over the velocities of |q̇0 − the fit's| [rad/s]: the reachable sets do not take q̇0
  /// (the fits assume the nominal onset's)
  double onset_velocity_offset = 0;
  std::optional<Landing> landing;  ///< with a plan and a heel strike
  bool trip_rtd_recovered() const { return cause == TrialCause::kRecovered; }
  bool unsound() const { return cause == TrialCause::kFellPlanned; }
};

struct PerturbedOnsets {
  int starts = 0;               ///< perturbed starts drawn
  int walks_fell = 0;           ///< of them, the walk before the stumble fell (drawn again)
  int no_catch = 0;             ///< trials whose stumble step fell before the catch (counted
                                ///< among the trials, as falls of both knees)
  double max_onset_offset = 0;  ///< over the trials [rad]
  double max_onset_velocity_offset = 0;  ///< over the trials [rad/s] (RobustTrial)
  std::vector<RobustTrial> trials;
};

struct HeldOutRun {
  stumble::HumanVariant variant;
  std::vector<RobustTrial> trials;
};

struct AdversarialCase {
  int step = 0, k_h_index = 0;
  double k_p = 0;
  double worst_k_h = 0;
  /// At the worst k_h: the signed distance of its heel strike to X_T (< 0 inside), +inf when it
  /// fell before a heel strike; and how the trial ended.
  double worst_distance = 0;
  TrialCause worst_cause = TrialCause::kRecovered;
  int simulations = 0;
  double seconds = 0;  ///< wall time of the search
  /// Of every trial of the k_h search: fell with the planned knee.
  int unsound = 0;
  /// The onset search at worst_k_h: onsets refused, planned, planned and fell; the worst of
  /// the planned (its catch phase, distance to X_T, cause) as above.
  int onsets_refused = 0, onsets_planned = 0, onsets_unsound = 0;
  double worst_onset_phase = 0, worst_onset_distance = 0;
  double worst_onset_badness = 0;  ///< the search's score (robustness.cc)
  TrialCause worst_onset_cause = TrialCause::kRecovered;
};

struct RobustnessResult {
  PerturbedOnsets perturbed;
  std::vector<HeldOutRun> held_out;
  std::vector<AdversarialCase> adversarial;
  double wall_time = 0;              ///< [s]
  std::string where = "in process";  ///< the backends' (ExperimentBackends::where)
};

/// Runs the study; `experiment` is the nominal run whose feasible K̄h the held-out humans and
/// the audit use. `progress(done, total)` after every unit (a perturbed start, a K̄h).
RobustnessResult RunRobustness(const biped::BipedModel& model,
                               const std::vector<StepLengthInputs>& steps,
                               const ExperimentSettings& settings,
                               const RobustnessSettings& robustness,
                               const ExperimentResult& experiment,
                               const std::function<void(int, int)>& progress = {},
                               const ExperimentBackends& backends = {});

/// Counts of a set of trials, as the reports print them.
struct RobustCounts {
  int trials = 0, trip_rtd = 0, nominal = 0;
  int planned = 0, refused = 0, unsound = 0;
  int unsound_in_target = 0, unsound_outside_target = 0;  ///< of the unsound, by landing
  int landings = 0, in_reach = 0, in_target = 0;
  double max_outside_reach = 0, max_outside_target = 0;
};
RobustCounts CountTrials(const std::vector<RobustTrial>& trials);

}  // namespace triprtd::experiment
