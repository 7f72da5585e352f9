#include "triprtd/biped/phase.h"

#include "triprtd/common/check.h"

namespace triprtd::biped {

Vec5 PhaseGradient() {
  Vec5 g;
  g << -1.0, -1.0, 0.0, 0.0, -0.5;
  return g;
}

double Phase(const Vec5& q) { return -q[kTorso] - q[kStanceHip] - 0.5 * q[kStanceKnee]; }

double PhaseRate(const Vec5& qd) { return -qd[kTorso] - qd[kStanceHip] - 0.5 * qd[kStanceKnee]; }

double NormalizedPhase(double theta, double theta_start, double theta_end) {
  TRIPRTD_THROW_UNLESS(theta_end != theta_start,
                       "NormalizedPhase: theta_end equals theta_start (" << theta_start << ")");
  return (theta - theta_start) / (theta_end - theta_start);
}

double SwingFootHeight(const BipedModel& model, const Vec5& q, bool prosthesis_in_stance) {
  return model.Position(Point::kSwingFoot, q, prosthesis_in_stance).y();
}

double SwingFootVerticalVelocity(const BipedModel& model, const Vec5& q, const Vec5& qd,
                                 bool prosthesis_in_stance) {
  return model.Velocity(Point::kSwingFoot, q, qd, prosthesis_in_stance).y();
}

}  // namespace triprtd::biped
