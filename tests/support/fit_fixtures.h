#pragma once
/// tests/fixtures/fits_rabbit.json — the fits.json of the 10-step-length RABBIT bundle — loaded
/// once per test suite, for the tests that need real fits (reachable sets, landings).

#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "support/biped_fixtures.h"
#include "triprtd/stumble/stumble_io.h"

namespace triprtd::testing {

class RabbitFitsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Result<std::vector<stumble::StepLengthFit>> fits =
        stumble::LoadFits(SourceDir() / "tests" / "fixtures" / "fits_rabbit.json");
    ASSERT_TRUE(fits) << fits.error().message;
    fits_ = new std::vector<stumble::StepLengthFit>(std::move(*fits));
  }
  static void TearDownTestSuite() {
    delete fits_;
    fits_ = nullptr;
  }
  inline static std::vector<stumble::StepLengthFit>* fits_ = nullptr;
  const biped::BipedModel model_{biped::RabbitParams()};
};

}  // namespace triprtd::testing
