#include "rl/rng.hpp"

#include <gtest/gtest.h>

#include <set>
#include <vector>

namespace sslrl::rl {
namespace {

TEST(Rng, SplitMix64MatchesReferenceSequence) {
  // Reference outputs of splitmix64 from state 0 (Vigna's splitmix64.c).
  std::uint64_t x = 0;
  EXPECT_EQ(splitmix64(x), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(splitmix64(x), 0x6E789E6AA1B965F4ULL);
  EXPECT_EQ(splitmix64(x), 0x06C45D188009454FULL);
}

TEST(Rng, Xoshiro256StarStarMatchesReferenceSequence) {
  // Reference outputs of xoshiro256** (xoshiro256starstar.c) from state {1, 2, 3, 4}.
  Rng r = Rng::from_state(1, 2, 3, 4);
  EXPECT_EQ(r.next(), 11520ULL);
  EXPECT_EQ(r.next(), 0ULL);
  EXPECT_EQ(r.next(), 1509978240ULL);
  EXPECT_EQ(r.next(), 1215971899390074240ULL);
}

TEST(Rng, SameSeedGivesSameSequenceAndOtherSeedsDiffer) {
  Rng a(42), b(42), c(43);
  bool any_diff = false;
  for (int i = 0; i < 100; ++i) {
    const auto va = a.next();
    EXPECT_EQ(va, b.next());
    any_diff = any_diff || va != c.next();
  }
  EXPECT_TRUE(any_diff);
}

TEST(Rng, UniformIsInHalfOpenUnitIntervalWithMeanOneHalf) {
  Rng r(7);
  double sum = 0.0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  // Standard error of the mean is sqrt(1/12 / n) = 0.0009; 5 sigma.
  EXPECT_NEAR(sum / n, 0.5, 0.0046);
}

TEST(Rng, BelowStaysInRangeAndHitsEveryValueEvenly) {
  Rng r(9);
  std::vector<int> counts(7, 0);
  const int n = 70000;
  for (int i = 0; i < n; ++i) {
    const int v = r.below(7);
    ASSERT_GE(v, 0);
    ASSERT_LT(v, 7);
    ++counts[static_cast<std::size_t>(v)];
  }
  // Chi-square with 6 degrees of freedom; 22.5 is the 0.999 quantile.
  double chi2 = 0.0;
  for (const int c : counts) chi2 += (c - n / 7.0) * (c - n / 7.0) / (n / 7.0);
  EXPECT_LT(chi2, 22.5);
}

TEST(Rng, DeriveSeedSeparatesStreamsIndicesAndRunSeeds) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    for (std::uint64_t stream = 0; stream < 4; ++stream) {
      for (std::uint64_t i = 0; i < 64; ++i) seen.insert(derive_seed(seed, stream, i));
    }
  }
  EXPECT_EQ(seen.size(), 4u * 4u * 64u);
  // Run 1 episode 1 must not be run 2 episode 0 (it would be with seed + index).
  EXPECT_NE(derive_seed(1, 1, 1), derive_seed(2, 1, 0));
  static_assert(derive_seed(5, 1, 3) == derive_seed(5, 1, 3), "constexpr and pure");
}

}  // namespace
}  // namespace sslrl::rl
