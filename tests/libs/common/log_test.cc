#include "triprtd/common/log.h"

#include <gtest/gtest.h>

namespace triprtd {
namespace {

TEST(LogTest, SetsKnownLevelsAndRejectsUnknownOnes) {
  ASSERT_TRUE(SetLogLevel("debug").has_value());
  EXPECT_EQ(Log().level(), spdlog::level::debug);
  ASSERT_TRUE(SetLogLevel("off").has_value());
  EXPECT_EQ(Log().level(), spdlog::level::off);
  Result<void> bad = SetLogLevel("loud");
  ASSERT_FALSE(bad.has_value());
  EXPECT_NE(bad.error().message.find("loud"), std::string::npos);
  EXPECT_EQ(Log().level(), spdlog::level::off);  // unchanged by the failed call
  ASSERT_TRUE(SetLogLevel("info").has_value());
}

}  // namespace
}  // namespace triprtd
