#include "triprtd/config/biped_params.h"

#include <fstream>

#include <gtest/gtest.h>

#include "support/biped_fixtures.h"

namespace triprtd::config {
namespace {

using biped::BipedParams;
using biped::RabbitParams;

// Writes `text` to a temporary YAML file and loads set `set`.
Result<BipedParams> LoadText(const std::string& text, const std::string& set) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() /
      ("triprtd_params_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
       "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".yaml");
  std::ofstream(file) << text;
  Result<BipedParams> out = LoadBipedParams(file, set);
  std::filesystem::remove(file);
  return out;
}

const char* kValidSet = R"(parameter_sets:
  demo:
    torso: {mass: 12.0, length: 0.625, com: 0.24, inertia: 1.33}
    femur: {mass: 6.8, length: 0.4, com: 0.11, inertia: 0.47}
    tibia: {mass: 3.2, length: 0.4, com: 0.24, inertia: 0.20}
)";

TEST(BipedParamsTest, ProjectFileHasRabbitHumanAndProstheticSets) {
  for (const char* set : {"rabbit", "rabbit_light_prosthesis", "human", "human_prosthesis"}) {
    Result<BipedParams> p = LoadBipedParams(testing::BipedParamsFile(), set);
    ASSERT_TRUE(p.has_value()) << set << ": " << p.error().message;
    EXPECT_TRUE(p->Validate().has_value());
  }
  const BipedParams rabbit = *LoadBipedParams(testing::BipedParamsFile(), "rabbit");
  EXPECT_DOUBLE_EQ(rabbit.torso.mass, 12.0);
  EXPECT_DOUBLE_EQ(rabbit.femur.com, 0.11);
  EXPECT_DOUBLE_EQ(rabbit.prosthetic_tibia.mass, rabbit.tibia.mass);  // defaults to the tibia
  const BipedParams light = *LoadBipedParams(testing::BipedParamsFile(), "human_prosthesis");
  EXPECT_LT(light.prosthetic_tibia.mass, light.tibia.mass);
  EXPECT_DOUBLE_EQ(light.prosthetic_tibia.length, light.tibia.length);
}

TEST(BipedParamsTest, UnknownSetListsKnownOnes) {
  Result<BipedParams> p = LoadText(kValidSet, "robot");
  ASSERT_FALSE(p.has_value());
  EXPECT_NE(p.error().message.find("parameter_sets.robot: unknown parameter set"),
            std::string::npos)
      << p.error().message;
  EXPECT_NE(p.error().message.find("known: demo"), std::string::npos);
}

TEST(BipedParamsTest, MissingMassIsNamed) {
  std::string text = kValidSet;
  text.replace(text.find("mass: 6.8, "), 11, "");
  Result<BipedParams> p = LoadText(text, "demo");
  ASSERT_FALSE(p.has_value());
  EXPECT_NE(p.error().message.find("parameter_sets.demo.femur.mass: missing"), std::string::npos)
      << p.error().message;
  EXPECT_NE(p.error().message.find(".yaml:"), std::string::npos) << "names the file";
}

TEST(BipedParamsTest, NegativeMassIsNamed) {
  std::string text = kValidSet;
  text.replace(text.find("mass: 3.2"), 9, "mass: -3.2");
  Result<BipedParams> p = LoadText(text, "demo");
  ASSERT_FALSE(p.has_value());
  EXPECT_NE(p.error().message.find("tibia.mass: must be > 0, got -3.2"), std::string::npos)
      << p.error().message;
}

TEST(BipedParamsTest, FemurTibiaLengthMismatchIsRejected) {
  std::string text = kValidSet;
  text.replace(text.find("length: 0.4, com: 0.24"), 11, "length: 0.5");
  Result<BipedParams> p = LoadText(text, "demo");
  ASSERT_FALSE(p.has_value());
  EXPECT_NE(p.error().message.find("tibia.length: must equal femur.length"), std::string::npos)
      << p.error().message;
  // The struct-level check says the same for programmatic parameters.
  BipedParams bad = RabbitParams();
  bad.tibia.length = 0.45;
  ASSERT_FALSE(bad.Validate().has_value());
  EXPECT_NE(bad.Validate().error().message.find("femur.length"), std::string::npos);
}

TEST(BipedParamsTest, TyposAndComOutsideTheLinkAreRejected) {
  std::string text = kValidSet;
  text.replace(text.find("inertia: 0.47"), 13, "inertai: 0.47");
  Result<BipedParams> typo = LoadText(text, "demo");
  ASSERT_FALSE(typo.has_value());
  EXPECT_NE(typo.error().message.find("femur.inertai: unknown key"), std::string::npos)
      << typo.error().message;

  text = kValidSet;
  text.replace(text.find("com: 0.11"), 9, "com: 0.9");
  Result<BipedParams> com = LoadText(text, "demo");
  ASSERT_FALSE(com.has_value());
  EXPECT_NE(com.error().message.find("femur.com: must be in [0, 0.4]"), std::string::npos)
      << com.error().message;
}

TEST(BipedParamsTest, MissingFileIsNamed) {
  Result<BipedParams> p = LoadBipedParams("/no/such/params.yaml", "rabbit");
  ASSERT_FALSE(p.has_value());
  EXPECT_NE(p.error().message.find("/no/such/params.yaml"), std::string::npos);
}

}  // namespace
}  // namespace triprtd::config
