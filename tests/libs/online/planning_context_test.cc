// PlanningContext: loads a bundle built in a temporary folder from the fixtures (with and
// without reach.json, the table round-tripping bit for bit), and refuses a missing manifest,
// a changed or unlisted file and disagreeing parts, naming the file.
#include "triprtd/online/planning_context.h"

#include <bit>
#include <fstream>

#include <gtest/gtest.h>

#include "online_fixtures.h"
#include "triprtd/bundle/manifest.h"
#include "triprtd/common/check.h"
#include "triprtd/online/worker_core.h"
#include "triprtd/reach/reach_io.h"

namespace triprtd::online {
namespace {

namespace fs = std::filesystem;

// A bundle with fits.json and targetsets.json from the fixtures, listed in its manifest.
fs::path FreshBundle(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("triprtd_online_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(testing::FixtureDir() / "fits_rabbit.json", dir / stumble::kFitFileName);
  fs::copy_file(testing::FixtureDir() / "targetsets_rabbit.json",
                dir / targetset::kTargetSetFileName);
  bundle::Manifest m;
  m.config_hash = bundle::Sha256Hex("online test");
  EXPECT_TRUE(bundle::AddFile(dir, stumble::kFitFileName, stumble::kFitFileFormatVersion, &m));
  EXPECT_TRUE(bundle::AddFile(dir, targetset::kTargetSetFileName,
                              targetset::kTargetSetFileFormatVersion, &m));
  EXPECT_TRUE(bundle::WriteManifest(dir, m));
  return dir;
}

void AddReachTable(const fs::path& dir, const std::vector<stumble::StepLengthFit>& fits,
                   bool list_it) {
  ASSERT_TRUE(reach::SaveReachTable(dir / reach::kReachFileName, "online test",
                                    reach::BuildReachTable(fits)));
  if (!list_it) return;
  Result<bundle::Manifest> m = bundle::ReadManifest(dir);
  ASSERT_TRUE(m);
  ASSERT_TRUE(bundle::AddFile(dir, reach::kReachFileName, reach::kReachFileFormatVersion, &*m));
  ASSERT_TRUE(bundle::WriteManifest(dir, *m));
}

std::string ErrorOf(const Result<PlanningContext>& r) {
  return r ? std::string("(loaded)") : r.error().message;
}

TEST(OnlinePlanningContextTest, LoadsABundleWithoutReachJson) {
  Result<PlanningContext> context =
      PlanningContext::Load(FreshBundle("plain"), biped::RabbitParams());
  ASSERT_TRUE(context) << context.error().message;
  EXPECT_EQ(context->step_lengths(), 10);
  EXPECT_EQ(context->reach().step_lengths(), 10);
  EXPECT_EQ(static_cast<int>(context->target_sets().size()), 10);
  EXPECT_FALSE(context->reach_from_bundle());
  EXPECT_GE(context->target(0).vertices.size(), 3u);
  // Moving the context keeps the reach's reference to the model valid.
  PlanningContext moved = std::move(*context);
  EXPECT_TRUE(moved.reach().Compose(0, moved.fits()[0].onset_state.q, {0.4, 0.5}, {0.4, 0.5}));
}

TEST(OnlinePlanningContextTest, ReachJsonIsUsedAndGivesTheSameDecisions) {
  const fs::path dir = FreshBundle("reach");
  AddReachTable(dir, testing::FixtureFits(), true);
  Result<PlanningContext> context = PlanningContext::Load(dir, biped::RabbitParams());
  ASSERT_TRUE(context) << context.error().message;
  EXPECT_TRUE(context->reach_from_bundle());
  const PlanningContext& built = testing::FixtureContext();
  int compared = 0;
  for (int s : {0, 4, 9}) {
    for (int ip = 0; ip < 10; ++ip) {
      const reach::Subinterval kp = reach::UniformSubinterval(ip, 10);
      PlanRequestData request;
      request.q0 = built.fits()[s].onset_state.q;
      request.step_length_index = s;
      request.kh_lo = 0.3;
      request.kh_hi = 0.4;
      const PlanResultData a = WorkerCore(*context, ip, kp).Handle(request);
      const PlanResultData b = WorkerCore(built, ip, kp).Handle(request);
      EXPECT_EQ(a.status, b.status);
      EXPECT_EQ(std::bit_cast<std::uint64_t>(a.kp_star), std::bit_cast<std::uint64_t>(b.kp_star));
      EXPECT_EQ(std::bit_cast<std::uint64_t>(a.margin), std::bit_cast<std::uint64_t>(b.margin));
      ++compared;
    }
  }
  EXPECT_EQ(compared, 30);
}

TEST(OnlinePlanningContextTest, RefusalsNameTheFile) {
  const biped::BipedParams rabbit = biped::RabbitParams();
  // No manifest.
  const fs::path empty = fs::temp_directory_path() / "triprtd_online_test_empty";
  fs::remove_all(empty);
  fs::create_directories(empty);
  EXPECT_NE(ErrorOf(PlanningContext::Load(empty, rabbit)).find("manifest.json"), std::string::npos);
  // A file changed after the bundle was built.
  fs::path dir = FreshBundle("changed");
  std::ofstream(dir / stumble::kFitFileName, std::ios::app) << " ";
  std::string error = ErrorOf(PlanningContext::Load(dir, rabbit));
  EXPECT_NE(error.find("fits.json"), std::string::npos) << error;
  EXPECT_NE(error.find("checksum"), std::string::npos) << error;
  // A missing target-set file.
  dir = FreshBundle("missing");
  fs::remove(dir / targetset::kTargetSetFileName);
  error = ErrorOf(PlanningContext::Load(dir, rabbit));
  EXPECT_NE(error.find("targetsets.json"), std::string::npos) << error;
  // reach.json present but not in the manifest.
  dir = FreshBundle("unlisted");
  AddReachTable(dir, testing::FixtureFits(), false);
  error = ErrorOf(PlanningContext::Load(dir, rabbit));
  EXPECT_NE(error.find("reach.json"), std::string::npos) << error;
  // Invalid parameters.
  biped::BipedParams negative = rabbit;
  negative.femur.mass = -1.0;
  error = ErrorOf(PlanningContext::Load(FreshBundle("params"), negative));
  EXPECT_NE(error.find("femur.mass"), std::string::npos) << error;
}

TEST(OnlinePlanningContextTest, FromPartsChecksThatThePartsAgree) {
  std::vector<stumble::StepLengthFit> fits = testing::FixtureFits();
  std::vector<targetset::TargetSet> targets = testing::FixtureTargetSets();
  std::vector<targetset::TargetSet> fewer(targets.begin(), targets.end() - 1);
  EXPECT_THROW(PlanningContext::FromParts(biped::RabbitParams(), fits, fewer), ContractViolation);
  std::vector<targetset::TargetSet> shifted = targets;
  shifted[3].step_length += 0.01;
  EXPECT_THROW(PlanningContext::FromParts(biped::RabbitParams(), fits, shifted), ContractViolation);
  EXPECT_THROW(PlanningContext::FromParts(biped::RabbitParams(), fits, targets, 0),
               ContractViolation);
  EXPECT_NO_THROW(PlanningContext::FromParts(biped::RabbitParams(), fits, targets));
}

}  // namespace
}  // namespace triprtd::online
