#pragma once
/// The toe catches of deploy/config/offline.yaml at 0.439 m (the fixture gait
/// tests/fixtures/gait_0439.json), each scenario's ends interpolated as tools/offline's
/// ToeCatchFor does for step length 5 of 10.

#include "support/biped_fixtures.h"
#include "triprtd/gait/gait_io.h"
#include "triprtd/stumble/toe_catch.h"

namespace triprtd::testing {

/// The fixture gait itself (one gait), or the loader's error.
inline Result<gait::Gait> Gait0439() {
  Result<std::vector<gait::Gait>> gaits =
      gait::LoadGaitLibrary(SourceDir() / "tests" / "fixtures" / "gait_0439.json");
  if (!gaits) return std::unexpected(gaits.error());
  if (gaits->size() != 1) return std::unexpected(Error{"gait_0439.json: expected one gait"});
  return gaits->front();
}

/// stumbles.scenarios.weak_hold: no obstacle, a torque-limited hold that slows the foot.
inline stumble::ToeCatchConfig ToeCatchAt0439() {
  stumble::ToeCatchConfig c;
  c.catch_model = stumble::CatchModel::kTorqueHold;
  c.base_of_support_range = 0.05;
  c.recovery_time_fraction = 0.15;
  c.hold_torque_limit = 10.0 + (2.0 - 10.0) * 5.0 / 9.0;
  c.retraction_rate = 1.0 - 5.0 / 9.0;
  c.torso_kp = c.torso_kd = 0.0;
  return c;
}

/// stumbles.scenarios.obstacle: the face at the toe, the human's strength 20 N·m.
inline stumble::ToeCatchConfig ObstacleCatchAt0439() {
  const double w = 5.0 / 9.0;
  auto mix = [w](double shortest, double longest) { return shortest + w * (longest - shortest); };
  stumble::ToeCatchConfig c;
  c.catch_model = stumble::CatchModel::kObstacle;
  c.release_phase = 0.65;
  c.base_of_support_range = mix(0.055, 0.02);
  c.recovery_time_fraction = mix(0.215, 0.208);
  c.hold_torque_limit = 20.0;
  c.retraction_rate = mix(1.22, 0.65);
  c.torso_kp = mix(121, 100);
  c.torso_kd = mix(15.2, 10.9);
  c.knee_ramp_time = 0.03;
  c.obstacle_height_above_toe = 0.03;
  c.lift_clearance = mix(0.018, 0.023);
  c.lift_time_fraction = mix(0.093, 0.07);
  return c;
}

}  // namespace triprtd::testing
