#include "reach_stage.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "stage_support.h"
#include "triprtd/common/rng.h"
#include "triprtd/reach/reach_io.h"
#include "triprtd/stumble/stumble_io.h"
#include "triprtd/targetset/target_set.h"

namespace triprtd::offline {

namespace {

constexpr int kSubintervals = 10;
constexpr double kQ0Perturbation = 2.0 * 3.14159265358979323846 / 180.0;  // ±2° [rad]

}  // namespace

int RunReachStage(const OfflineConfig& config, const StageOptions& options) {
  Inputs inputs;
  if (std::optional<int> rc =
          BeginStage("reach", config, options, {"model"},
                     {{stumble::kFitFileName, stumble::kFitFileFormatVersion}},
                     reach::kReachFileName, reach::kReachFileFormatVersion, &inputs)) {
    return *rc;
  }
  Result<std::vector<stumble::StepLengthFit>> fits =
      stumble::LoadFits(options.bundle_dir / stumble::kFitFileName);
  if (!fits) {
    std::fprintf(stderr, "triprtd_offline: reach: %s\n", fits.error().message.c_str());
    return 2;
  }
  const auto start = Clock::now();
  const reach::ReachTable table = reach::BuildReachTable(*fits, kSubintervals);
  const std::filesystem::path file = options.bundle_dir / reach::kReachFileName;
  if (Result<void> saved = reach::SaveReachTable(file, inputs.hash, table); !saved) {
    std::fprintf(stderr, "triprtd_offline: %s\n", saved.error().message.c_str());
    return 1;
  }
  if (int rc = Record(options, reach::kReachFileName, reach::kReachFileFormatVersion)) return rc;
  const double build_time = Since(start);

  // Check what was written: read it back, compose X_R for every (K̄h, K̄p) from q0 within ±2°
  // of the onset, and test sampled exact heel strikes against it.
  Result<reach::ReachTable> loaded = reach::LoadReachTable(file);
  if (!loaded) {
    std::fprintf(stderr, "triprtd_offline: reach: %s\n", loaded.error().message.c_str());
    return 1;
  }
  const reach::HeelStrikeReach online(*inputs.model, *fits, *loaded);
  Rng rng = MakeRng(17);
  std::ostringstream md;
  md << "# Heel-strike reachable sets\n\nPer step length: X_R composed for every (K̄h, K̄p) of "
     << kSubintervals << "×" << kSubintervals << " subintervals from q0 within ±2° of the stumble "
     << "onset; exact kinematic heel strikes sampled at the corners and inside each box.\n\n"
     << "| step length [m] | samples | outside X_R | outside X_R,poly ⊕ buffer | width/extent "
        "median | "
        "width/extent max |\n|---|---|---|---|---|---|\n";
  long total = 0, outside = 0;
  for (int s = 0; s < online.step_lengths(); ++s) {
    long samples = 0, out_xr = 0, out_split = 0;
    std::vector<double> ratios;
    for (int ih = 0; ih < kSubintervals; ++ih) {
      for (int ip = 0; ip < kSubintervals; ++ip) {
        const reach::Subinterval kh = reach::UniformSubinterval(ih, kSubintervals);
        const reach::Subinterval kp = reach::UniformSubinterval(ip, kSubintervals);
        const biped::Vec5 q0 = online.fit(s).onset_state.q +
                               UniformVector<5>(&rng, biped::Vec5::Constant(-kQ0Perturbation),
                                                biped::Vec5::Constant(kQ0Perturbation));
        Result<reach::HeelStrikeSet> set = online.Compose(s, q0, kh, kp);
        if (!set) {
          std::fprintf(stderr, "triprtd_offline: reach: %s\n", set.error().message.c_str());
          return 1;
        }
        Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e9), hi = -lo;
        for (int a = 0; a <= 4; ++a) {
          for (int b = 0; b <= 4; ++b) {
            const double k_h = kh.lo + a * (kh.hi - kh.lo) / 4,
                         k_p = kp.lo + b * (kp.hi - kp.lo) / 4;
            const Eigen::Vector2d p = targetset::TargetCoordinates(
                *inputs.model, q0 + online.fit(s).Offset(1.0, k_h, k_p),
                online.fit(s).VelocityPerTau(1.0, k_h, k_p), true);
            const reach::ContainmentCheck c = reach::CheckContainment(*set, k_h, k_p, p);
            out_xr += !c.in_xr;
            out_split += !c.in_split;
            ++samples;
            lo = lo.cwiseMin(p);
            hi = hi.cwiseMax(p);
          }
        }
        Eigen::VectorXd xlo, xhi;
        reach::IntervalHull(set->xr, &xlo, &xhi);
        for (int d = 0; d < 2; ++d) ratios.push_back((xhi[d] - xlo[d]) / (hi[d] - lo[d]));
      }
    }
    std::sort(ratios.begin(), ratios.end());
    total += samples;
    outside += out_xr + out_split;
    md << "| " << Fixed(online.fit(s).step_length, 4) << " | " << samples << " | " << out_xr
       << " | " << out_split << " | " << Fixed(ratios[ratios.size() / 2], 4) << " | "
       << Fixed(ratios.back(), 4) << " |\n";
  }
  const double wall = Since(start);
  md << "\nBuilt in " << Fixed(build_time, 3) << " s; checked in " << Fixed(wall - build_time, 2)
     << " s.\n";
  if (int rc = WriteReportFile(options.bundle_dir / "reach.md", md.str())) return rc;
  std::printf(
      "reach: %d step lengths x %dx%d subintervals x 5 joints; %ld sampled heel strikes, %ld "
      "outside; %.2f s; wrote %s, %s\n",
      online.step_lengths(), kSubintervals, kSubintervals, total, outside, wall, file.c_str(),
      (options.bundle_dir / "reach.md").c_str());
  return outside == 0 ? 0 : 3;
}

}  // namespace triprtd::offline
