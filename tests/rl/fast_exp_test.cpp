#include "rl/fast_exp.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace sslrl::rl {
namespace {

double ulps(double a, double b) {
  return std::abs(a - b) / (std::nextafter(b, std::numeric_limits<double>::infinity()) - b);
}

// Over the whole range where e^x is a normal double, on a grid finer than the table's step
// (ln2 / 64) and off its nodes: within 2 ulp of libm's exp (we measured 1).
TEST(FastExp, IsWithinTwoUlpOfLibmWhereverExpIsANormalDouble) {
  double worst = 0.0;
  for (double x = -708.0; x <= 708.0; x += 0.000731) worst = std::max(worst, ulps(fast_exp(x), std::exp(x)));
  EXPECT_LE(worst, 2.0);
}

// One at zero, and never decreasing (across the table's nodes too), so a sigmoid of it never
// decreases either.
TEST(FastExp, IsOneAtZeroAndNeverDecreases) {
  EXPECT_EQ(fast_exp(0.0), 1.0);
  double last = 0.0;
  for (double x = -20.0; x <= 20.0; x += 1.0 / 4096) {
    const double y = fast_exp(x);
    ASSERT_GE(y, last) << x;
    last = y;
  }
}

// Beyond +-708 the input is clamped: e^x stays finite and positive, so a sigmoid of it is 0
// or 1 and never NaN, for infinite inputs too.
TEST(FastExp, ClampsBeyondTheNormalRangeAndNeverGivesNaN) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(fast_exp(1e6), fast_exp(708.0));
  EXPECT_EQ(fast_exp(inf), fast_exp(708.0));
  EXPECT_EQ(fast_exp(-inf), fast_exp(-708.0));
  EXPECT_GT(fast_exp(-inf), 0.0);
  EXPECT_TRUE(std::isfinite(fast_exp(inf)));
  EXPECT_EQ(1.0 / (1.0 + fast_exp(inf)), 0.0 + 1.0 / (1.0 + fast_exp(708.0)));
}

float ulps_f(float a, double exact) {
  const auto rounded = static_cast<float>(exact);
  return static_cast<float>(std::abs(static_cast<double>(a) - static_cast<double>(rounded)) /
                            (static_cast<double>(std::nextafter(rounded, std::numeric_limits<float>::infinity())) -
                             static_cast<double>(rounded)));
}

// Over the whole range where e^x is a normal float, on a fine grid: within 2 ulp of the float
// nearest to e^x (double-precision libm, rounded once).
TEST(FastExpf, IsWithinTwoUlpOfTheNearestFloatWhereverExpIsANormalFloat) {
  float worst = 0.0f;
  for (double x = -87.0; x <= 87.0; x += 0.000377) {
    const auto xf = static_cast<float>(x);
    worst = std::max(worst, ulps_f(fast_expf(xf), std::exp(static_cast<double>(xf))));
  }
  EXPECT_LE(worst, 2.0f);
}

// One at zero, never decreasing, and clamped beyond +-87 (finite, positive, never NaN).
TEST(FastExpf, IsOneAtZeroNeverDecreasesAndClampsBeyondTheNormalRange) {
  EXPECT_EQ(fast_expf(0.0f), 1.0f);
  float last = 0.0f;
  for (float x = -20.0f; x <= 20.0f; x += 1.0f / 1024) {
    const float y = fast_expf(x);
    ASSERT_GE(y, last) << x;
    last = y;
  }
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(fast_expf(1e6f), fast_expf(87.0f));
  EXPECT_EQ(fast_expf(inf), fast_expf(87.0f));
  EXPECT_EQ(fast_expf(-inf), fast_expf(-87.0f));
  EXPECT_GT(fast_expf(-inf), 0.0f);
  EXPECT_TRUE(std::isfinite(fast_expf(inf)));
}

// The vectorised sigmoid loop gives, element by element, the plain expression's values.
TEST(FastExpf, VectorisedSigmoidEqualsTheElementwiseExpression) {
  std::vector<float> p;
  for (float x = -100.0f; x <= 100.0f; x += 0.37f) p.push_back(x);
  std::vector<float> q = p;
  sigmoid_f32(q.data(), static_cast<std::ptrdiff_t>(q.size()), 1.5f);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const float expected = 1.0f / (1.0f + fast_expf(-1.5f * p[i]));
    ASSERT_EQ(q[i], expected) << p[i];
  }
}

// The float64 sigmoid of the network gives the scalar expression's bits for every input that
// is not NaN: both sides of the clamps, zeros, subnormals, infinities, the table's nodes and
// random bit patterns; a length of 8k + 3 runs the scalar tail and the masked lanes too, and
// every length up to 17 leaves what lies past it alone. A NaN stays a NaN. Each vector path is
// checked that this machine can run (SSE2 always on x86-64, AVX2 and AVX-512 where the CPU has
// them), besides sigmoid_f64 itself, so the same bits hold whichever one a machine picks.
using SigmoidFn = void (*)(double*, std::ptrdiff_t, double);
std::vector<std::pair<const char*, SigmoidFn>> sigmoid_paths() {
  std::vector<std::pair<const char*, SigmoidFn>> paths = {{"sigmoid_f64", &sigmoid_f64}};
#if defined(__x86_64__)
  paths.emplace_back("sse2", &fast_exp_detail::sigmoid_f64_sse2);
  if (cpu_vector_isa() >= VectorIsa::avx2) paths.emplace_back("avx2", &fast_exp_detail::sigmoid_f64_avx2);
  if (cpu_vector_isa() >= VectorIsa::avx512) paths.emplace_back("avx512", &fast_exp_detail::sigmoid_f64_avx512);
#endif
  return paths;
}

TEST(FastExp, SigmoidF64GivesTheScalarExpressionsBitsForEveryInput) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> p = {0.0, -0.0, inf, -inf, 708.0, -708.0, 708.0000001, -708.0000001,
                           std::numeric_limits<double>::denorm_min(), -std::numeric_limits<double>::denorm_min(),
                           std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest(),
                           std::numeric_limits<double>::min(), 1e-300, -1e-300};
  for (int k = -4000; k <= 4000; ++k) p.push_back(k * (0.6931471805599453 / 64));  // table nodes
  for (double x = -750.0; x <= 750.0; x += 0.0137) p.push_back(x);
  std::uint64_t state = 0x9e3779b97f4a7c15ULL;
  for (int i = 0; i < 100000; ++i) {  // random bit patterns (splitmix64), NaNs skipped
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    const double x = std::bit_cast<double>(z ^ (z >> 31));
    if (!std::isnan(x)) p.push_back(x);
  }
  while (p.size() % 8 != 3) p.push_back(0.25);
  for (const auto& [name, sigmoid] : sigmoid_paths()) {
    for (std::ptrdiff_t n = 0; n <= 17; ++n) {
      std::vector<double> q(p.begin() + 4000, p.begin() + 4020);
      sigmoid(q.data(), n, 1.0);
      for (std::ptrdiff_t i = 0; i < 20; ++i) {
        const double x = p[static_cast<std::size_t>(4000 + i)];
        const double expected = i < n ? 1.0 / (1.0 + fast_exp(-x)) : x;
        ASSERT_EQ(std::bit_cast<std::uint64_t>(q[static_cast<std::size_t>(i)]), std::bit_cast<std::uint64_t>(expected))
            << name << ": length " << n << ", index " << i;
      }
    }
    for (const double c : {1.0, 0.37, 2.5}) {
      std::vector<double> q = p;
      sigmoid(q.data(), static_cast<std::ptrdiff_t>(q.size()), c);
      for (std::size_t i = 0; i < p.size(); ++i) {
        const double expected = 1.0 / (1.0 + fast_exp(-c * p[i]));
        ASSERT_EQ(std::bit_cast<std::uint64_t>(q[i]), std::bit_cast<std::uint64_t>(expected))
            << name << ": x = " << p[i] << ", c = " << c << ", index " << i;
      }
    }
    std::vector<double> nan(7, std::numeric_limits<double>::quiet_NaN());
    nan[2] = 0.5;
    sigmoid(nan.data(), 7, 1.0);
    for (std::size_t i = 0; i < nan.size(); ++i) EXPECT_EQ(std::isnan(nan[i]), i != 2) << name << " " << i;
  }
}

}  // namespace
}  // namespace sslrl::rl
