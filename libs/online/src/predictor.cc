#include "triprtd/online/predictor.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "triprtd/common/check.h"
#include "triprtd/common/rng.h"

namespace triprtd::online {
namespace {

Result<void> CheckKh(double k_h) {
  if (!std::isfinite(k_h) || k_h < 0.0 || k_h > 1.0) {
    std::ostringstream s;
    s << "truth.k_h: must be finite and in [0, 1], got " << k_h;
    return Fail(s.str());
  }
  return {};
}

HumanPredictionData Prediction(std::uint64_t request_id, std::uint32_t trial_id, double lo,
                               double hi, const char* name) {
  HumanPredictionData out;
  out.request_id = request_id;
  out.trial_id = trial_id;
  out.kh_lo = lo;
  out.kh_hi = hi;
  out.predictor = name;
  return out;
}

}  // namespace

Result<HumanPredictionData> OraclePredictor::Predict(std::uint64_t request_id,
                                                     std::uint32_t trial_id,
                                                     const TrialTruth& truth) const {
  if (Result<void> ok = CheckKh(truth.k_h); !ok) return std::unexpected(ok.error());
  if (Result<void> ok = truth.k_h_subinterval.Check("truth.k_h_subinterval"); !ok)
    return std::unexpected(ok.error());
  const reach::Subinterval& k = truth.k_h_subinterval;
  if (truth.k_h < k.lo || truth.k_h > k.hi) {
    std::ostringstream s;
    s << "truth.k_h " << truth.k_h << " is outside its subinterval [" << k.lo << ", " << k.hi
      << "]";
    return Fail(s.str());
  }
  return Prediction(request_id, trial_id, k.lo, k.hi, name());
}

NoisyPredictor::NoisyPredictor(double width, double miss_rate, std::uint64_t seed)
    : width_(width), miss_rate_(miss_rate), seed_(seed) {
  TRIPRTD_THROW_UNLESS(std::isfinite(width) && width > 0.0 && width <= 1.0,
                       "NoisyPredictor: width must be in (0, 1], got " << width);
  TRIPRTD_THROW_UNLESS(std::isfinite(miss_rate) && miss_rate >= 0.0 && miss_rate <= 1.0,
                       "NoisyPredictor: miss_rate must be in [0, 1], got " << miss_rate);
  TRIPRTD_THROW_UNLESS(miss_rate == 0.0 || width <= 0.5 - kMissGap,
                       "NoisyPredictor: a miss_rate > 0 needs width <= "
                           << 0.5 - kMissGap << " (room beside every k_h), got " << width);
}

Result<HumanPredictionData> NoisyPredictor::Predict(std::uint64_t request_id,
                                                    std::uint32_t trial_id,
                                                    const TrialTruth& truth) const {
  if (Result<void> ok = CheckKh(truth.k_h); !ok) return std::unexpected(ok.error());
  const double k = truth.k_h, w = width_, g = kMissGap;
  Rng rng = MakeRng(seed_, request_id);
  const bool miss = UniformScalar(&rng, 0.0, 1.0) < miss_rate_;
  double lo, hi;
  if (!miss) {
    lo = UniformScalar(&rng, std::max(0.0, k - w), std::min(k, 1.0 - w));
    // Rounding may leave k_h an ulp outside; a hit must contain it.
    hi = std::max(std::min(lo + w, 1.0), k);
    lo = std::min(lo, k);
  } else {
    // lo ∈ [0, below] ∪ [k + g, 1 − w]; the constructor guarantees one side is not empty.
    const double below = k - g - w, above = (1.0 - w) - (k + g);
    const double room_below = below >= 0.0 ? below : 0.0, room_above = above >= 0.0 ? above : 0.0;
    const double v = UniformScalar(&rng, 0.0, room_below + room_above);
    const bool take_below = below >= 0.0 && (above < 0.0 || v <= room_below);
    lo = take_below ? v : k + g + (below >= 0.0 ? v - room_below : v);
    lo = take_below ? std::min(lo, below) : std::min(lo, 1.0 - w);
    hi = std::min(lo + w, 1.0);
  }
  return Prediction(request_id, trial_id, lo, hi, name());
}

}  // namespace triprtd::online
