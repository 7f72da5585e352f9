#pragma once
/// Held-out humans (DESIGN.md §7, "beyond the paper"): variants of the stumble library's
/// simulated human that were never used to build the library, fit the trajectories or label
/// the target sets — only the experiment's robustness trials use them. Nothing offline
/// includes this header (tests/lint/held_out_test.sh checks it).
///
/// A variant changes how the human recovers, not the obstacle or the prosthesis:
///   gains  the swing hip/knee PD gains (swing_kp, swing_kd) scaled by this factor;
///   delay  the human reacts this long after s reaches release_phase [s];
///   noise  the final configuration's swing hip and knee are each offset by a draw uniform
///          in ±noise [rad], per trial (the human misplaces the foot).

#include <string>
#include <string_view>
#include <vector>

#include "triprtd/common/result.h"
#include "triprtd/common/rng.h"
#include "triprtd/stumble/toe_catch.h"

namespace triprtd::stumble {

struct HumanVariant {
  std::string name;             ///< as written, e.g. "gains=0.8" or "delay=0.04,noise=0.026"
  double swing_gain_scale = 1;  ///< [-], > 0
  double reaction_delay = 0;    ///< [s], [0, 1)
  double final_noise = 0;       ///< half-range of the final-configuration offsets [rad], >= 0
};

/// "key=value[,key=value]" with keys gains, delay, noise; fails naming the bad part.
Result<HumanVariant> ParseHumanVariant(std::string_view text);

/// The variants the experiment runs unless told otherwise: swing gains ±20 %, reaction delays
/// of 20 and 40 ms, and final-configuration noise of ±1.5°.
std::vector<HumanVariant> DefaultHeldOutHumans();

/// The library human's config with the variant applied (noise drawn from `rng`).
ToeCatchConfig WithHuman(ToeCatchConfig library_human, const HumanVariant& variant, Rng* rng);

}  // namespace triprtd::stumble
