#include "triprtd/common/rng.h"

#include <set>

#include "triprtd/common/check.h"

#include <gtest/gtest.h>

namespace triprtd {
namespace {

TEST(RngTest, SameSeedSameStreamIsReproducible) {
  Rng a = MakeRng(42, 7);
  Rng b = MakeRng(42, 7);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a(), b());
}

TEST(RngTest, StreamsAndSeedsAreDistinct) {
  std::set<std::uint64_t> seeds;
  for (std::uint64_t master = 0; master < 10; ++master) {
    for (std::uint64_t stream = 0; stream < 100; ++stream) {
      seeds.insert(DeriveSeed(master, stream));
    }
  }
  EXPECT_EQ(seeds.size(), 1000u);
}

TEST(RngTest, UniformSamplesStayInTheBox) {
  Rng rng = MakeRng(1);
  const Eigen::Vector3d lo(-1, 0, 5), hi(1, 0, 6);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d v = UniformVector<3>(&rng, lo, hi);
    EXPECT_TRUE((v.array() >= lo.array()).all() && (v.array() <= hi.array()).all());
  }
  EXPECT_THROW(UniformScalar(&rng, 1.0, 0.0), ContractViolation);
}

}  // namespace
}  // namespace triprtd
