#pragma once
/// Periodic-gait optimisation with Ipopt over HZD virtual constraints.
///
/// Why HZD Bézier constraints rather than direct collocation: the decision vector is 18
/// numbers (θ⁻, four Bézier columns, ζ⁻), periodicity through impact is built in (impact
/// invariance fixes the first two columns), and the result is already parameterised by θ,
/// which is what the phase-based controller tracks. Derivatives are exact: the whole
/// transcription is evaluated with Eigen's forward-mode AutoDiff. Ipopt 3.11.9 with MUMPS is
/// not thread-safe, so call OptimizeGait from one thread per process at a time.

#include <optional>
#include <string>

#include "triprtd/biped/model.h"
#include "triprtd/common/result.h"
#include "triprtd/gait/gait.h"
#include "triprtd/gait/gait_design.h"

namespace triprtd::gait {

/// What Ipopt reported for one solve.
struct SolveReport {
  std::string status;  ///< Ipopt's ApplicationReturnStatus / SolverReturn, as text
  bool converged = false;
  int iterations = 0;
  double max_constraint_violation = 0;  ///< max over rows, in constraint units
  double cpu_time = 0;                  ///< [s]
  double wall_time = 0;                 ///< [s]
};

struct GaitSolution {
  Gait gait;
  SolveReport report;
};

/// The 18 decision numbers that seed a solve (a previous gait, or a fit of a simulated step).
struct GaitGuess {
  double theta_minus = 0.3;
  Alpha alpha = Alpha::Zero();  ///< columns 2..5 are used
  double zeta_minus = 0.5;
};
GaitGuess GuessFromGait(const Gait& gait);

/// Solves for the gait of `design.step_length` from `guess`. A failed solve (no gait found) is
/// an error value whose message names the step length and Ipopt's status; a returned gait
/// satisfies every constraint to the reported violation.
Result<GaitSolution> OptimizeGait(const biped::BipedModel& model, const GaitDesign& design,
                                  const GaitGuess& guess);

/// Evaluates the transcription at `guess` without solving (cost, max violation) — for tests
/// and diagnostics.
SolveReport EvaluateGuess(const biped::BipedModel& model, const GaitDesign& design,
                          const GaitGuess& guess, double* cost);

}  // namespace triprtd::gait
