#pragma once
/// Physical parameters of the planar 5-link human–prosthesis biped (DESIGN.md §2).

#include <filesystem>
#include <string>
#include <string_view>

#include "triprtd/common/result.h"

namespace triprtd::biped {

/// One rigid link. The COM lies on the link axis at `com` from the proximal joint
/// (hip for torso and femur, knee for tibia).
struct LinkParams {
  double mass = 0.0;     ///< [kg]
  double length = 0.0;   ///< [m]
  double com = 0.0;      ///< distance of the COM from the proximal joint [m]
  double inertia = 0.0;  ///< moment of inertia about the COM [kg·m²]
};

/// The whole model. The prosthetic shank replaces the tibia of one physical leg; it has the
/// tibia's length (the phase formula θ = −q_h1 − q_h2 − q_p1/2 needs femur = tibia length)
/// but its own mass, COM and inertia.
struct BipedParams {
  std::string name = "rabbit";
  double gravity = 9.81;              ///< [m/s²]
  double friction_coefficient = 0.6;  ///< Coulomb μ at the feet [-]
  LinkParams torso{12.0, 0.625, 0.24, 1.33};
  LinkParams femur{6.8, 0.4, 0.11, 0.47};
  LinkParams tibia{3.2, 0.4, 0.24, 0.20};
  LinkParams prosthetic_tibia{3.2, 0.4, 0.24, 0.20};

  /// Checks every field; the error names it (e.g. "femur.mass: must be > 0, got -1").
  Result<void> Validate() const;
};

/// RABBIT (Chevallereau et al. 2003), the paper's model; prosthetic shank = intact tibia.
BipedParams RabbitParams();

/// Relative tolerance on femur = tibia length: the phase formula is exact only when equal.
inline constexpr double kLengthMatchTolerance = 1e-9;
/// Two link lengths equal within kLengthMatchTolerance.
bool LengthsMatch(double a, double b);

}  // namespace triprtd::biped
