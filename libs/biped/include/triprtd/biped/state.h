#pragma once
/// Coordinates and state of the planar 5-link biped (DESIGN.md §2).
///
/// q = (q_h1, q_h2, q_h3, q_h4, q_p1):
///   q_h1  torso absolute angle, from the upward vertical, counter-clockwise positive;
///   q_h2  stance hip, q_h3 swing hip: femur relative to torso, 0 when the femur points
///         straight down from an upright torso;
///   q_h4  swing knee, q_p1 stance knee: tibia relative to femur, 0 when straight
///         (flexion is negative when walking toward +x).
/// Legs are labelled stance/swing; which physical leg is the prosthesis is a flag.

#include <array>

#include <Eigen/Core>

namespace triprtd::biped {

inline constexpr int kNq = 5;   ///< generalized coordinates
inline constexpr int kNx = 10;  ///< state dimension
inline constexpr int kNu = 4;   ///< actuated joints (all but the torso)

using Vec2 = Eigen::Vector2d;
using Vec4 = Eigen::Matrix<double, 4, 1>;
using Vec5 = Eigen::Matrix<double, 5, 1>;
using Vec10 = Eigen::Matrix<double, 10, 1>;
using Mat5 = Eigen::Matrix<double, 5, 5>;
using Mat2x5 = Eigen::Matrix<double, 2, 5>;

/// Index of each generalized coordinate in q.
enum Coordinate : int {
  kTorso = 0,       ///< q_h1
  kStanceHip = 1,   ///< q_h2
  kSwingHip = 2,    ///< q_h3
  kSwingKnee = 3,   ///< q_h4
  kStanceKnee = 4,  ///< q_p1 (the prosthesis when prosthesis_in_stance)
};

/// Joint torques u, in the order of the actuated coordinates (stance hip, swing hip,
/// swing knee, stance knee) [N·m]. u_j is the generalized force on q_{j+1}.
using Torques = Vec4;

/// Short names of the coordinates, for messages and CSV headers.
inline constexpr std::array<const char*, kNq> kCoordinateNames = {
    "q_h1_torso", "q_h2_stance_hip", "q_h3_swing_hip", "q_h4_swing_knee", "q_p1_stance_knee"};

/// Full hybrid state: configuration, velocity and which leg is the prosthesis.
struct BipedState {
  Vec5 q = Vec5::Zero();   ///< [rad]
  Vec5 qd = Vec5::Zero();  ///< [rad/s]
  bool prosthesis_in_stance = true;

  Vec10 x() const {
    Vec10 out;
    out << q, qd;
    return out;
  }
};

/// Converts the configuration of Westervelt, Grizzle et al., "Feedback Control of Dynamic
/// Bipedal Robot Locomotion" (RABBIT: stance hip, swing hip, stance knee, swing knee, torso;
/// hips measured from the torso axis so ~180° when standing) [rad] into our q.
Vec5 FromTextbookConfiguration(const Vec5& book);

}  // namespace triprtd::biped
