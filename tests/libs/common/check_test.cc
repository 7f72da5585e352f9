#include "triprtd/common/check.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <Eigen/Core>

namespace triprtd {
namespace {

TEST(CheckTest, ThrowUnlessCarriesMessageAndCondition) {
  try {
    const int size = 3;
    TRIPRTD_THROW_UNLESS(size == 5, "expected 5 entries, got " << size);
    FAIL() << "no throw";
  } catch (const ContractViolation& e) {
    EXPECT_NE(std::string(e.what()).find("expected 5 entries, got 3"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("size == 5"), std::string::npos);
  }
}

TEST(CheckTest, ThrowUnlessFiniteNamesTheEntry) {
  Eigen::Vector3d v(1.0, std::numeric_limits<double>::quiet_NaN(), 2.0);
  const char* names[] = {"a", "b", "c"};
  try {
    ThrowUnlessFinite(v, "state", names);
    FAIL() << "no throw";
  } catch (const ContractViolation& e) {
    EXPECT_NE(std::string(e.what()).find("state[1] (b)"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(ThrowUnlessFinite(Eigen::Vector3d(1, 2, 3), "state"));
}

}  // namespace
}  // namespace triprtd
