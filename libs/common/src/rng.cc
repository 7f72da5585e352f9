#include "triprtd/common/rng.h"

#include "triprtd/common/check.h"

namespace triprtd {

std::uint64_t DeriveSeed(std::uint64_t master_seed, std::uint64_t stream_id) {
  // SplitMix64 (Steele, Lea, Flood 2014) applied to seed + golden-ratio-spaced stream offset.
  std::uint64_t z = master_seed + 0x9E3779B97F4A7C15ULL * (stream_id + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

Rng MakeRng(std::uint64_t master_seed, std::uint64_t stream_id) {
  return Rng(DeriveSeed(master_seed, stream_id));
}

double UniformScalar(Rng* rng, double lo, double hi) {
  TRIPRTD_THROW_UNLESS(rng != nullptr, "UniformScalar: rng is null");
  TRIPRTD_THROW_UNLESS(lo <= hi, "UniformScalar: lo " << lo << " > hi " << hi);
  return std::uniform_real_distribution<double>(lo, hi)(*rng);
}

}  // namespace triprtd
