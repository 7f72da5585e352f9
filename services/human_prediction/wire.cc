#include "wire.h"

#include "service_support.h"

namespace triprtd::services::human_prediction {

online::TrialTruth TruthFromWire(const StumbleEvent& event) {
  online::TrialTruth truth;
  truth.k_h = event.truth_kh();
  truth.k_h_subinterval = reach::Subinterval{event.truth_kh_lo(), event.truth_kh_hi()};
  return truth;
}

HumanPrediction ToWire(const online::HumanPredictionData& p) {
  HumanPrediction w;
  w.request_id(p.request_id);
  w.trial_id(p.trial_id);
  w.kh_lo(p.kh_lo);
  w.kh_hi(p.kh_hi);
  w.predictor(TruncateUtf8(p.predictor, kMaxPredictorBytes));
  return w;
}

}  // namespace triprtd::services::human_prediction
