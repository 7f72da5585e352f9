#pragma once
// Fixtures of the knee tracker's tests: a Bundle from tests/fixtures and a RECOVERY command.
#include <cstdint>
#include <limits>

#include <gtest/gtest.h>

#include "libs/online/online_fixtures.h"
#include "service_support.h"
#include "triprtd/gait/gait_io.h"

namespace triprtd::services {

inline constexpr int kStep = 5;  // 0.439 m, the step length of the fixture gait

// The fixtures hold one gait (0.439 m); every fit's gait index points at it, which is right
// for step length 5 and only used by it here.
inline Bundle FixtureBundle() {
  Bundle b;
  Result<config::OfflineConfig> config =
      config::LoadOfflineConfig(testing::SourceDir() / "deploy/config/offline.yaml");
  EXPECT_TRUE(config) << config.error().message;
  b.config = *config;
  b.planning = std::make_unique<online::PlanningContext>(online::PlanningContext::FromParts(
      biped::RabbitParams(), testing::FixtureFits(), testing::FixtureTargetSets()));
  Result<std::vector<gait::Gait>> gaits =
      gait::LoadGaitLibrary(testing::FixtureDir() / "gait_0439.json");
  EXPECT_TRUE(gaits);
  for (int i = 0; i < 10; ++i) b.gaits.push_back((*gaits)[0]);
  return b;
}

inline KneeCommand Recovery(std::uint64_t id, double kp, double kh) {
  KneeCommand c;
  c.request_id(id);
  c.trial_id(1);
  c.mode(KNEE_RECOVERY);
  c.kp_star(kp);
  c.kh_model(kh);
  c.step_length_index(kStep);
  c.valid_from_tick(0);
  c.valid_until_tick(std::numeric_limits<unsigned long long>::max());
  return c;
}

}  // namespace triprtd::services
