#pragma once
/// Swing-leg inverse kinematics: the swing hip and knee angles (q_h3, q_h4) that put the swing
/// foot at a world point, given the rest of the body as it is. This is how the simulated
/// human holds the caught foot in place and steers it to the recovery foothold.

#include <Eigen/Core>

#include "triprtd/biped/model.h"

namespace triprtd::stumble {

struct SwingLegReference {
  Eigen::Vector2d q = Eigen::Vector2d::Zero();   ///< (q_h3, q_h4) [rad]
  Eigen::Vector2d qd = Eigen::Vector2d::Zero();  ///< their rates [rad/s]
  /// False if the target was beyond reach (the reference then points the leg at it, with the
  /// knee at `min_knee_flexion`).
  bool reachable = true;
};

/// Newton iterations on the swing-foot position from the current (q_h3, q_h4), so the knee
/// stays on its branch; the knee is kept flexed by at least `min_knee_flexion` [rad] (q_h4 ≤
/// −min_knee_flexion), away from the straight-leg singularity. The rates solve
/// J_sw,(h3,h4) q̇_(h3,h4) = ṗ_target − J_sw,rest q̇_rest at the solution.
SwingLegReference SwingLegInverseKinematics(const biped::BipedModel& model,
                                            const biped::BipedState& x,
                                            const Eigen::Vector2d& foot_target,
                                            const Eigen::Vector2d& foot_target_velocity,
                                            double min_knee_flexion = 0.05);

}  // namespace triprtd::stumble
