#pragma once
/// Phase variable and guard (DESIGN.md §2).

#include "triprtd/biped/model.h"

namespace triprtd::biped {

/// Stance-leg angle θ = −q_h1 − q_h2 − q_p1/2 [rad]: the angle of the hip→stance-foot
/// line from the downward vertical, negated, so it increases as the body vaults forward.
/// Exact only because femur and tibia lengths are equal (enforced by BipedParams).
double Phase(const Vec5& q);
/// ∂θ/∂q (constant).
Vec5 PhaseGradient();
/// θ̇ = ∂θ/∂q · q̇ [rad/s].
double PhaseRate(const Vec5& qd);
/// s = (θ − θ0)/(θf − θ0); throws if θf == θ0.
double NormalizedPhase(double theta, double theta_start, double theta_end);

/// Swing-foot height above the ground (the guard function) [m].
double SwingFootHeight(const BipedModel& model, const Vec5& q, bool prosthesis_in_stance);
/// Swing-foot vertical velocity [m/s].
double SwingFootVerticalVelocity(const BipedModel& model, const Vec5& q, const Vec5& qd,
                                 bool prosthesis_in_stance);

}  // namespace triprtd::biped
