#pragma once
/// The planning context of the test fixtures (fits_rabbit.json, targetsets_rabbit.json, RABBIT),
/// built once per test binary.

#include <filesystem>
#include <vector>

#include <gtest/gtest.h>

#include "support/biped_fixtures.h"
#include "triprtd/online/planning_context.h"
#include "triprtd/stumble/stumble_io.h"
#include "triprtd/targetset/target_set_io.h"

namespace triprtd::testing {

inline std::filesystem::path FixtureDir() { return SourceDir() / "tests" / "fixtures"; }

inline std::vector<stumble::StepLengthFit> FixtureFits() {
  Result<std::vector<stumble::StepLengthFit>> fits =
      stumble::LoadFits(FixtureDir() / "fits_rabbit.json");
  if (!fits) throw std::runtime_error(fits.error().message);
  return *fits;
}

inline std::vector<targetset::TargetSet> FixtureTargetSets() {
  Result<std::vector<targetset::TargetSet>> sets =
      targetset::LoadTargetSets(FixtureDir() / "targetsets_rabbit.json");
  if (!sets) throw std::runtime_error(sets.error().message);
  return *sets;
}

/// Shared, never destroyed (tests hold references into it).
inline const online::PlanningContext& FixtureContext() {
  static const online::PlanningContext* context =
      new online::PlanningContext(online::PlanningContext::FromParts(
          biped::RabbitParams(), FixtureFits(), FixtureTargetSets()));
  return *context;
}

}  // namespace triprtd::testing
