#include "triprtd/online/planning_context.h"

#include <cmath>
#include <string>
#include <utility>

#include "triprtd/bundle/manifest.h"
#include "triprtd/common/check.h"
#include "triprtd/reach/reach_io.h"
#include "triprtd/stumble/stumble_io.h"
#include "triprtd/targetset/target_set_io.h"

namespace triprtd::online {
namespace {

// Step lengths are stored with full precision in both files; a real disagreement is mm, not ulps.
constexpr double kStepLengthTolerance = 1e-9;  // [m]

// Empty when the fits and target sets describe the same step lengths, else what differs.
std::string Mismatch(const std::vector<stumble::StepLengthFit>& fits,
                     const std::vector<targetset::TargetSet>& targets) {
  if (fits.size() != targets.size()) {
    return std::to_string(fits.size()) + " step lengths in the fits but " +
           std::to_string(targets.size()) + " target sets";
  }
  for (size_t s = 0; s < fits.size(); ++s) {
    if (!(std::abs(fits[s].step_length - targets[s].step_length) <= kStepLengthTolerance)) {
      return "step " + std::to_string(s) + " is " + std::to_string(fits[s].step_length) +
             " m in the fits but " + std::to_string(targets[s].step_length) +
             " m in the target sets";
    }
  }
  return {};
}

}  // namespace

PlanningContext::PlanningContext(const biped::BipedParams& params,
                                 std::vector<stumble::StepLengthFit> fits,
                                 std::vector<targetset::TargetSet> target_sets,
                                 std::optional<reach::ReachTable> table, int subintervals)
    : model_(std::make_unique<const biped::BipedModel>(params)),
      fits_(std::move(fits)),
      target_sets_(std::move(target_sets)),
      reach_from_bundle_(table.has_value()) {
  const std::string mismatch = Mismatch(fits_, target_sets_);
  TRIPRTD_THROW_UNLESS(mismatch.empty(), "PlanningContext: " << mismatch);
  reach_ = table ? std::make_unique<const reach::HeelStrikeReach>(*model_, fits_, std::move(*table))
                 : std::make_unique<const reach::HeelStrikeReach>(*model_, fits_, subintervals);
  safety_ = std::make_unique<const planner::StepSafety>(*model_, fits_, tracking::KneeEnvelope{},
                                                        std::vector<planner::ObstacleGeometry>{});
}

Result<void> PlanningContext::ConfigureSafety(const tracking::KneeEnvelope& limits,
                                              std::vector<planner::ObstacleGeometry> obstacles,
                                              const planner::StepSafetySettings& settings) {
  try {
    safety_ = std::make_unique<const planner::StepSafety>(*model_, fits_, limits,
                                                          std::move(obstacles), settings);
  } catch (const ContractViolation& error) {
    return Fail(std::string("step safety: ") + error.what());
  }
  return {};
}

PlanningContext PlanningContext::FromParts(const biped::BipedParams& params,
                                           std::vector<stumble::StepLengthFit> fits,
                                           std::vector<targetset::TargetSet> target_sets,
                                           int subintervals) {
  TRIPRTD_THROW_UNLESS(subintervals >= 1,
                       "PlanningContext: subintervals must be >= 1, got " << subintervals);
  return PlanningContext(params, std::move(fits), std::move(target_sets), std::nullopt,
                         subintervals);
}

Result<PlanningContext> PlanningContext::Load(const std::filesystem::path& bundle_dir,
                                              const biped::BipedParams& params, int subintervals) {
  if (subintervals < 1)
    return Fail("PlanningContext: subintervals must be >= 1, got " + std::to_string(subintervals));
  if (Result<void> ok = params.Validate(); !ok) return Fail("biped params: " + ok.error().message);
  Result<bundle::Manifest> manifest = bundle::ReadManifest(bundle_dir);
  if (!manifest) return std::unexpected(manifest.error());
  for (const auto& [name, version] :
       {std::pair{stumble::kFitFileName, stumble::kFitFileFormatVersion},
        std::pair{targetset::kTargetSetFileName, targetset::kTargetSetFileFormatVersion}}) {
    if (Result<void> ok = bundle::VerifyFile(bundle_dir, *manifest, name, version); !ok) {
      return std::unexpected(ok.error());
    }
  }
  const std::filesystem::path fits_file = bundle_dir / stumble::kFitFileName;
  const std::filesystem::path targets_file = bundle_dir / targetset::kTargetSetFileName;
  Result<std::vector<stumble::StepLengthFit>> fits = stumble::LoadFits(fits_file);
  if (!fits) return std::unexpected(fits.error());
  Result<std::vector<targetset::TargetSet>> targets = targetset::LoadTargetSets(targets_file);
  if (!targets) return std::unexpected(targets.error());
  if (const std::string mismatch = Mismatch(*fits, *targets); !mismatch.empty()) {
    return Fail(fits_file.string() + " and " + targets_file.string() + ": " + mismatch);
  }

  // reach.json is optional (the sets can be rebuilt from the fits in milliseconds), but a
  // listed or present one must verify: a stale table would give unsound sets silently.
  std::optional<reach::ReachTable> table;
  const std::filesystem::path reach_file = bundle_dir / reach::kReachFileName;
  std::error_code ec;
  const bool has_reach =
      manifest->files.contains(reach::kReachFileName) || std::filesystem::exists(reach_file, ec);
  if (has_reach) {
    if (Result<void> ok = bundle::VerifyFile(bundle_dir, *manifest, reach::kReachFileName,
                                             reach::kReachFileFormatVersion);
        !ok) {
      return std::unexpected(ok.error());
    }
    Result<reach::ReachTable> loaded = reach::LoadReachTable(reach_file);
    if (!loaded) return std::unexpected(loaded.error());
    if (loaded->sets.size() != fits->size()) {
      return Fail(reach_file.string() + ": " + std::to_string(loaded->sets.size()) +
                  " step lengths, " + fits_file.string() + " has " + std::to_string(fits->size()));
    }
    table = std::move(*loaded);
  }
  try {
    return PlanningContext(params, std::move(*fits), std::move(*targets), std::move(table),
                           subintervals);
  } catch (const ContractViolation& error) {
    // HeelStrikeReach refuses a table whose step lengths differ from the fits'.
    return Fail((has_reach ? reach_file : bundle_dir).string() + ": " + error.what());
  }
}

}  // namespace triprtd::online
