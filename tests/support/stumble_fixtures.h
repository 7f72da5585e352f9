#pragma once
/// The toe catch of deploy/config/offline.yaml at 0.439 m (the fixture gait
/// tests/fixtures/gait_0439.json): hold and retraction interpolated between the ends, as
/// tools/offline's ToeCatchFor does for step length 5 of 10.

#include "triprtd/stumble/toe_catch.h"

namespace triprtd::testing {

inline stumble::ToeCatchConfig ToeCatchAt0439() {
  stumble::ToeCatchConfig c;
  c.base_of_support_range = 0.05;
  c.recovery_time_fraction = 0.15;
  c.hold_torque_limit = 10.0 + (2.0 - 10.0) * 5.0 / 9.0;
  c.retraction_rate = 1.0 - 5.0 / 9.0;
  c.torso_kp = c.torso_kd = 0.0;
  return c;
}

}  // namespace triprtd::testing
