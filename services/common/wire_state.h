#pragma once
/// SensorState ↔ biped::BipedState at the edge (SI units both sides; the order of q is
/// DESIGN.md §2's, as idl/common.idl documents).

#include <cmath>

#include "triprtd/biped/phase.h"
#include "triprtd/biped/state.h"
#include "triprtd/idl/state.h"

namespace triprtd::services {

inline biped::BipedState ToBipedState(const SensorState& s) {
  biped::BipedState x;
  for (int i = 0; i < 5; ++i) {
    x.q[i] = s.q_rad()[i];
    x.qd[i] = s.qd_rad_s()[i];
  }
  x.prosthesis_in_stance = s.prosthesis_in_stance();
  return x;
}

inline SensorState ToSensorState(const biped::BipedState& x, unsigned trial_id,
                                 unsigned long long tick, double t, unsigned long long request_id) {
  SensorState s;
  s.trial_id(trial_id);
  s.tick(tick);
  s.t_s(t);
  std::array<double, 5> q{}, qd{};
  for (int i = 0; i < 5; ++i) {
    q[i] = x.q[i];
    qd[i] = x.qd[i];
  }
  s.q_rad(q);
  s.qd_rad_s(qd);
  s.theta_rad(biped::Phase(x.q));
  s.prosthesis_in_stance(x.prosthesis_in_stance);
  s.request_id(request_id);
  return s;
}

/// The StumbleEvent that starts a planning round at state x (q0, q̇0), with the simulation's
/// ground truth (the trial's K̄h = [kh_lo, kh_hi] and its k_h) for the predictors.
inline StumbleEvent ToStumbleEvent(const biped::BipedState& x, unsigned trial_id,
                                   unsigned long long request_id, int step_length_index,
                                   double onset_time, double kh_lo, double kh_hi, double k_h) {
  StumbleEvent e;
  e.trial_id(trial_id);
  e.request_id(request_id);
  std::array<double, 5> q{}, qd{};
  for (int i = 0; i < 5; ++i) {
    q[i] = x.q[i];
    qd[i] = x.qd[i];
  }
  e.q0_rad(q);
  e.qd0_rad_s(qd);
  e.step_length_index(step_length_index);
  e.onset_time_s(onset_time);
  e.truth_kh_lo(kh_lo);
  e.truth_kh_hi(kh_hi);
  e.truth_kh(k_h);
  return e;
}

}  // namespace triprtd::services
