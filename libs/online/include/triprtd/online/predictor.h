#pragma once
/// Human prediction: the K̄h the planner is asked to certify, given what the trial's human
/// will actually do (known to the experiment, not to a real prosthesis).
///
/// - OraclePredictor returns the trial's own K̄h subinterval, the one its k_h was drawn from
///   (the paper's setting: the planner is told the right subinterval).
/// - NoisyPredictor returns an interval of a fixed width that contains the true k_h with
///   probability 1 − miss_rate and misses it otherwise. Its draws for a request are a pure
///   function of (seed, request id, truth): the stream is MakeRng(seed, request_id), so the
///   prediction does not depend on the order in which requests arrive.
///
/// NoisyPredictor's distribution, exactly (w = width, g = kMissGap, [lo, lo + w] the answer):
///   u ~ U[0, 1). If u ≥ miss_rate (a hit): lo ~ U[max(0, k_h − w), min(k_h, 1 − w)], i.e. the
///     centre is k_h plus uniform noise on [−w/2, w/2], conditioned on the interval lying in
///     [0, 1]. The interval contains k_h.
///   Otherwise (a miss): lo ~ uniform on the admissible placements that lie in [0, 1] and
///     keep k_h at least g outside: lo ∈ [0, k_h − g − w] ∪ [k_h + g, 1 − w], uniform over the
///     union's length (so each side is chosen in proportion to its room).
///   A miss needs room on one side of k_h: max(k_h, 1 − k_h) ≥ 1/2 ≥ w + g, so miss_rate > 0
///   requires w ≤ 1/2 − g; then a miss always exists and the miss rate is exactly miss_rate.

#include <cstdint>
#include <string>

#include "triprtd/common/result.h"
#include "triprtd/reach/heel_strike_set.h"

namespace triprtd::online {

/// HumanPrediction as the library sees it.
struct HumanPredictionData {
  std::uint64_t request_id = 0;
  std::uint32_t trial_id = 0;
  double kh_lo = 0, kh_hi = 1;  ///< predicted K̄h ⊆ [0, 1]
  std::string predictor;        ///< "oracle" or "noisy"
  bool Contains(double k_h) const { return kh_lo <= k_h && k_h <= kh_hi; }
};

/// What the trial's human does: its k_h and the K̄h subinterval it was drawn from.
struct TrialTruth {
  double k_h = 0.5;
  reach::Subinterval k_h_subinterval;
};

class HumanPredictor {
 public:
  virtual ~HumanPredictor() = default;
  virtual const char* name() const = 0;
  /// Fails (naming the field) for a non-finite k_h, k_h outside [0, 1], or an invalid truth.
  virtual Result<HumanPredictionData> Predict(std::uint64_t request_id, std::uint32_t trial_id,
                                              const TrialTruth& truth) const = 0;
};

class OraclePredictor final : public HumanPredictor {
 public:
  const char* name() const override { return "oracle"; }
  /// The truth's subinterval; fails also if it does not contain the truth's k_h.
  Result<HumanPredictionData> Predict(std::uint64_t request_id, std::uint32_t trial_id,
                                      const TrialTruth& truth) const override;
};

class NoisyPredictor final : public HumanPredictor {
 public:
  /// Distance a miss keeps from k_h, so rounding cannot turn it into a hit.
  static constexpr double kMissGap = 1e-6;

  /// Throws ContractViolation unless width ∈ (0, 1], miss_rate ∈ [0, 1], and (if
  /// miss_rate > 0) width ≤ 1/2 − kMissGap.
  NoisyPredictor(double width, double miss_rate, std::uint64_t seed);
  const char* name() const override { return "noisy"; }
  double width() const { return width_; }
  double miss_rate() const { return miss_rate_; }
  /// Uses only the truth's k_h (the subinterval is not needed).
  Result<HumanPredictionData> Predict(std::uint64_t request_id, std::uint32_t trial_id,
                                      const TrialTruth& truth) const override;

 private:
  double width_, miss_rate_;
  std::uint64_t seed_;
};

}  // namespace triprtd::online
