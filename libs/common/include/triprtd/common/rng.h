#pragma once
/// Seeded randomness. Every random draw in the project comes from an explicit seed passed in
/// by the caller; nothing reads a clock or a global generator.

#include <cstdint>
#include <random>

#include <Eigen/Core>

namespace triprtd {

using Rng = std::mt19937_64;

/// SplitMix64 finaliser: derives well-mixed, independent seeds for sub-streams
/// (per trial, per worker) from one master seed.
std::uint64_t DeriveSeed(std::uint64_t master_seed, std::uint64_t stream_id);

/// A generator for sub-stream `stream_id` of `master_seed`.
Rng MakeRng(std::uint64_t master_seed, std::uint64_t stream_id = 0);

/// Uniform sample in [lo, hi].
double UniformScalar(Rng* rng, double lo, double hi);

/// Component-wise uniform sample in the box [lo, hi].
template <int N>
Eigen::Matrix<double, N, 1> UniformVector(Rng* rng, const Eigen::Matrix<double, N, 1>& lo,
                                          const Eigen::Matrix<double, N, 1>& hi) {
  Eigen::Matrix<double, N, 1> out(lo.size());
  for (int i = 0; i < lo.size(); ++i) out[i] = UniformScalar(rng, lo[i], hi[i]);
  return out;
}

}  // namespace triprtd
