#pragma once
// e^x for the MLP's sigmoid, about three times cheaper than a libm call in the network's
// loops (docs/performance.md) and as deterministic: plain IEEE double arithmetic in a fixed
// order (the build has -ffp-contract=off) and a table of constants: the same bits on every
// machine, whatever its libm.
//
// Method (Tang's table-driven exp): x = (64 k + j) ln2 / 64 + r with |r| <= ln2 / 128, so
// e^x = 2^k * 2^(j/64) * e^r, e^r by its Taylor polynomial to r^5 (truncation below 5e-17),
// the power of two put into the exponent bits. Measured against std::exp: within 2 ulp
// (tests/rl/fast_exp_test.cpp). Inputs are clamped to [-708, 708]: beyond, e^x under- or
// overflows, and a sigmoid of it is 0 or 1 to far more digits than a double holds either way.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "common/cpu.hpp"

namespace sslrl::rl {

namespace fast_exp_detail {

// 2^(j/64) for j = 0..63, correctly rounded (computed to 50 digits, then rounded once).
inline constexpr std::array<double, 64> kTable = {
    0x1.0000000000000p+0, 0x1.02c9a3e778061p+0, 0x1.059b0d3158574p+0,
    0x1.0874518759bc8p+0, 0x1.0b5586cf9890fp+0, 0x1.0e3ec32d3d1a2p+0,
    0x1.11301d0125b51p+0, 0x1.1429aaea92de0p+0, 0x1.172b83c7d517bp+0,
    0x1.1a35beb6fcb75p+0, 0x1.1d4873168b9aap+0, 0x1.2063b88628cd6p+0,
    0x1.2387a6e756238p+0, 0x1.26b4565e27cddp+0, 0x1.29e9df51fdee1p+0,
    0x1.2d285a6e4030bp+0, 0x1.306fe0a31b715p+0, 0x1.33c08b26416ffp+0,
    0x1.371a7373aa9cbp+0, 0x1.3a7db34e59ff7p+0, 0x1.3dea64c123422p+0,
    0x1.4160a21f72e2ap+0, 0x1.44e086061892dp+0, 0x1.486a2b5c13cd0p+0,
    0x1.4bfdad5362a27p+0, 0x1.4f9b2769d2ca7p+0, 0x1.5342b569d4f82p+0,
    0x1.56f4736b527dap+0, 0x1.5ab07dd485429p+0, 0x1.5e76f15ad2148p+0,
    0x1.6247eb03a5585p+0, 0x1.6623882552225p+0, 0x1.6a09e667f3bcdp+0,
    0x1.6dfb23c651a2fp+0, 0x1.71f75e8ec5f74p+0, 0x1.75feb564267c9p+0,
    0x1.7a11473eb0187p+0, 0x1.7e2f336cf4e62p+0, 0x1.82589994cce13p+0,
    0x1.868d99b4492edp+0, 0x1.8ace5422aa0dbp+0, 0x1.8f1ae99157736p+0,
    0x1.93737b0cdc5e5p+0, 0x1.97d829fde4e50p+0, 0x1.9c49182a3f090p+0,
    0x1.a0c667b5de565p+0, 0x1.a5503b23e255dp+0, 0x1.a9e6b5579fdbfp+0,
    0x1.ae89f995ad3adp+0, 0x1.b33a2b84f15fbp+0, 0x1.b7f76f2fb5e47p+0,
    0x1.bcc1e904bc1d2p+0, 0x1.c199bdd85529cp+0, 0x1.c67f12e57d14bp+0,
    0x1.cb720dcef9069p+0, 0x1.d072d4a07897cp+0, 0x1.d5818dcfba487p+0,
    0x1.da9e603db3285p+0, 0x1.dfc97337b9b5fp+0, 0x1.e502ee78b3ff6p+0,
    0x1.ea4afa2a490dap+0, 0x1.efa1bee615a27p+0, 0x1.f50765b6e4540p+0,
    0x1.fa7c1819e90d8p+0
};

// fast_exp's constants; rl::sigmoid_f64's vector paths use the same ones.
inline constexpr double kClamp = 708.0;                   // |x| beyond: e^x leaves the normal range
inline constexpr double kInvLn2x64 = 92.332482616893656877;  // 64 / ln 2
// ln2 / 64 in two parts: the high part has 33 significant bits, so k * kLn2Hi is exact for
// every |k| < 2^20 (|x| <= 708 gives |k| <= 65,400).
inline constexpr double kLn2HiBy64 = 0x1.62e42fefp-7;
inline constexpr double kLn2LoBy64 = 0x1.473de6af278edp-40;
inline constexpr double kShifter = 0x1.8p52;  // adding it rounds to an integer in the low bits

}  // namespace fast_exp_detail

inline double fast_exp(double x) {
  using namespace fast_exp_detail;  // the constants, shared with the vector paths
  x = std::clamp(x, -kClamp, kClamp);
  const double shifted = x * kInvLn2x64 + kShifter;
  const double kd = shifted - kShifter;  // round(x * 64 / ln2)
  // The integer sits in the low mantissa bits of `shifted`, as two's complement for k < 0.
  const std::int64_t k = static_cast<std::int32_t>(static_cast<std::uint32_t>(std::bit_cast<std::uint64_t>(shifted)));
  const double r = (x - kd * kLn2HiBy64) - kd * kLn2LoBy64;
  // e^r - 1 = r + r^2/2 + r^3/6 + r^4/24 + r^5/120 (Horner).
  const double p = r * (1.0 + r * (0.5 + r * (1.0 / 6.0 + r * (1.0 / 24.0 + r * (1.0 / 120.0)))));
  const std::int64_t j = k & 63;
  const std::int64_t e = (k - j) / 64;  // exact: k - j is a multiple of 64
  const double t = fast_exp_detail::kTable[static_cast<std::size_t>(j)];
  // 2^e * t by adding e to t's exponent (t in [1, 2), e in [-1022, 1022]: no overflow).
  const double scaled =
      std::bit_cast<double>(std::bit_cast<std::uint64_t>(t) + (static_cast<std::uint64_t>(e) << 52));
  return scaled + scaled * p;
}

}  // namespace sslrl::rl

namespace sslrl::rl {

// e^x in single precision, for the float32 back-propagation (BackpropConfig::precision):
// x = k ln2 + r with |r| <= ln2 / 2, e^r by its Taylor polynomial to r^7 (truncation below
// 6e-9, under a tenth of a float's half ulp), 2^k put into the exponent bits. No table, no
// branch: a loop of it is vectorised four floats at a time on baseline x86-64 (SSE2), and it is
// plain IEEE float arithmetic in a fixed order, so the same bits on every machine. Inputs are
// clamped to [-87, 87], where e^x stays a normal float; a sigmoid of anything beyond is 0 or 1
// to a float's precision either way. Within 2 ulp of the correctly rounded e^x
// (tests/rl/fast_exp_test.cpp).
inline float fast_expf(float x) {
  constexpr float kInvLn2 = 1.44269504088896341f;
  // ln 2 in two parts: the high part has 16 significant bits, so k * kLn2Hi is exact for
  // |k| <= 126.
  constexpr float kLn2Hi = 0x1.62e4p-1f;
  constexpr float kLn2Lo = 0x1.7f7d1cp-20f;
  constexpr float kShifter = 0x1.8p23f;  // adding it rounds to an integer in the low bits
  x = x < -87.0f ? -87.0f : x;
  x = x > 87.0f ? 87.0f : x;
  const float shifted = x * kInvLn2 + kShifter;
  const float kf = shifted - kShifter;  // round(x / ln2)
  const std::int32_t k = std::bit_cast<std::int32_t>(shifted) - std::bit_cast<std::int32_t>(kShifter);
  const float r = (x - kf * kLn2Hi) - kf * kLn2Lo;
  const float p =
      1.0f + r * (1.0f + r * (0.5f + r * (1.0f / 6.0f + r * (1.0f / 24.0f + r * (1.0f / 120.0f +
      r * (1.0f / 720.0f + r * (1.0f / 5040.0f)))))));
  // 2^k * p by adding k to p's exponent (p in [0.7, 1.42], |k| <= 126: a normal float).
  return std::bit_cast<float>(std::bit_cast<std::int32_t>(p) + k * (1 << 23));
}

// p[i] = 1 / (1 + e^(-c p[i])) with fast_expf, for i < n: the float32 back-propagation's
// sigmoid. Compiled in fast_exp.cpp with -fno-trapping-math, which lets GCC turn fast_expf's
// clamps into selects and so vectorise the loop; the values are those of the plain loop.
void sigmoid_f32(float* p, std::ptrdiff_t n, float c);

// p[i] = 1 / (1 + fast_exp(-c p[i])) for i < n: the float64 sigmoid of Mlp::propagate and the
// back-propagation, with the same bits as that scalar expression for every input that is not
// NaN (a NaN stays a NaN). On x86-64 eight doubles at a time with AVX-512, four with AVX2 or
// two in SSE2, the widest that vector_isa() allows: in each the same IEEE operations in the
// same order, lane by lane (no fused multiply-add), so every machine gets the same bits; only
// the speed differs.
void sigmoid_f64(double* p, std::ptrdiff_t n, double c);

namespace fast_exp_detail {
// sigmoid_f64's vector paths, for tests and benchmarks to run each; call the AVX2 one only
// where the CPU has AVX2, the AVX-512 one only where it has AVX-512F (common/cpu.hpp).
#if defined(__x86_64__)
void sigmoid_f64_sse2(double* p, std::ptrdiff_t n, double c);
void sigmoid_f64_avx2(double* p, std::ptrdiff_t n, double c);
void sigmoid_f64_avx512(double* p, std::ptrdiff_t n, double c);
#endif

// The widest vector path rl's kernels (this sigmoid and rl/products.hpp) take: the CPU's, or
// less where limit_vector_isa() asked for less.
VectorIsa vector_isa();
// Caps vector_isa() at `isa` and returns the cap before, so that tests and benchmarks can run
// each path in one process. Not to be called while other threads compute.
VectorIsa limit_vector_isa(VectorIsa isa);
// vector_isa() >= VectorIsa::avx2.
bool has_avx2();
}  // namespace fast_exp_detail

}  // namespace sslrl::rl
