#include "rl/fast_exp.hpp"

#include <algorithm>
#include <atomic>

#include "common/cpu.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace sslrl::rl {

void sigmoid_f32(float* p, std::ptrdiff_t n, float c) {
  for (std::ptrdiff_t i = 0; i < n; ++i) p[i] = 1.0f / (1.0f + fast_expf(-c * p[i]));
}

namespace {

#if defined(__x86_64__)
using namespace fast_exp_detail;  // kTable and fast_exp's constants

// fast_exp() on two lanes, step for step. The scalar code's integer work on k, in 64-bit lanes:
// j = k & 63 is the low six bits of `shifted`; (e << 52) keeps e's low 12 bits, which are bits
// 6..17 of k and of `shifted`, so it is (bits >> 6) << 52 with logical shifts.
__m128d fast_exp_2(__m128d x) {
  // max(lo, x) and min(hi, x) return x itself when x is NaN, as std::clamp does.
  x = _mm_min_pd(_mm_set1_pd(kClamp), _mm_max_pd(_mm_set1_pd(-kClamp), x));
  const __m128d shifter = _mm_set1_pd(kShifter);
  const __m128d shifted = _mm_add_pd(_mm_mul_pd(x, _mm_set1_pd(kInvLn2x64)), shifter);
  const __m128d kd = _mm_sub_pd(shifted, shifter);
  const __m128i bits = _mm_castpd_si128(shifted);
  const __m128d r = _mm_sub_pd(_mm_sub_pd(x, _mm_mul_pd(kd, _mm_set1_pd(kLn2HiBy64))),
                               _mm_mul_pd(kd, _mm_set1_pd(kLn2LoBy64)));
  __m128d q = _mm_add_pd(_mm_set1_pd(1.0 / 24.0), _mm_mul_pd(r, _mm_set1_pd(1.0 / 120.0)));
  q = _mm_add_pd(_mm_set1_pd(1.0 / 6.0), _mm_mul_pd(r, q));
  q = _mm_add_pd(_mm_set1_pd(0.5), _mm_mul_pd(r, q));
  q = _mm_add_pd(_mm_set1_pd(1.0), _mm_mul_pd(r, q));
  const __m128d poly = _mm_mul_pd(r, q);
  const int j0 = _mm_cvtsi128_si32(bits) & 63;
  const int j1 = _mm_cvtsi128_si32(_mm_shuffle_epi32(bits, 0xEE)) & 63;
  const __m128d t = _mm_loadh_pd(_mm_load_sd(&kTable[static_cast<std::size_t>(j0)]),
                                 &kTable[static_cast<std::size_t>(j1)]);
  const __m128i exponent = _mm_slli_epi64(_mm_srli_epi64(bits, 6), 52);
  const __m128d scaled = _mm_castsi128_pd(_mm_add_epi64(_mm_castpd_si128(t), exponent));
  return _mm_add_pd(scaled, _mm_mul_pd(scaled, poly));
}

// The same four lanes at a time with AVX2 (its gather reads the table). Only the width
// differs: no fused multiply-add (not enabled here, and -ffp-contract=off), the same IEEE
// operations in the same order, so the same bits.
__attribute__((target("avx2"))) __m256d fast_exp_4(__m256d x) {
  x = _mm256_min_pd(_mm256_set1_pd(kClamp), _mm256_max_pd(_mm256_set1_pd(-kClamp), x));
  const __m256d shifter = _mm256_set1_pd(kShifter);
  const __m256d shifted = _mm256_add_pd(_mm256_mul_pd(x, _mm256_set1_pd(kInvLn2x64)), shifter);
  const __m256d kd = _mm256_sub_pd(shifted, shifter);
  const __m256i bits = _mm256_castpd_si256(shifted);
  const __m256d r = _mm256_sub_pd(_mm256_sub_pd(x, _mm256_mul_pd(kd, _mm256_set1_pd(kLn2HiBy64))),
                                  _mm256_mul_pd(kd, _mm256_set1_pd(kLn2LoBy64)));
  __m256d q = _mm256_add_pd(_mm256_set1_pd(1.0 / 24.0), _mm256_mul_pd(r, _mm256_set1_pd(1.0 / 120.0)));
  q = _mm256_add_pd(_mm256_set1_pd(1.0 / 6.0), _mm256_mul_pd(r, q));
  q = _mm256_add_pd(_mm256_set1_pd(0.5), _mm256_mul_pd(r, q));
  q = _mm256_add_pd(_mm256_set1_pd(1.0), _mm256_mul_pd(r, q));
  const __m256d poly = _mm256_mul_pd(r, q);
  const __m256i j = _mm256_and_si256(bits, _mm256_set1_epi64x(63));
  const __m256d t = _mm256_i64gather_pd(kTable.data(), j, 8);
  const __m256i exponent = _mm256_slli_epi64(_mm256_srli_epi64(bits, 6), 52);
  const __m256d scaled = _mm256_castsi256_pd(_mm256_add_epi64(_mm256_castpd_si256(t), exponent));
  return _mm256_add_pd(scaled, _mm256_mul_pd(scaled, poly));
}

// GCC 12 takes the undefined pass-through operand inside its AVX-512 intrinsics for an
// uninitialised read (a false -Wmaybe-uninitialized).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
// And eight lanes with AVX-512F: the same operations again.
__attribute__((target("avx512f"))) __m512d fast_exp_8(__m512d x) {
  x = _mm512_min_pd(_mm512_set1_pd(kClamp), _mm512_max_pd(_mm512_set1_pd(-kClamp), x));
  const __m512d shifter = _mm512_set1_pd(kShifter);
  const __m512d shifted = _mm512_add_pd(_mm512_mul_pd(x, _mm512_set1_pd(kInvLn2x64)), shifter);
  const __m512d kd = _mm512_sub_pd(shifted, shifter);
  const __m512i bits = _mm512_castpd_si512(shifted);
  const __m512d r = _mm512_sub_pd(_mm512_sub_pd(x, _mm512_mul_pd(kd, _mm512_set1_pd(kLn2HiBy64))),
                                  _mm512_mul_pd(kd, _mm512_set1_pd(kLn2LoBy64)));
  __m512d q = _mm512_add_pd(_mm512_set1_pd(1.0 / 24.0), _mm512_mul_pd(r, _mm512_set1_pd(1.0 / 120.0)));
  q = _mm512_add_pd(_mm512_set1_pd(1.0 / 6.0), _mm512_mul_pd(r, q));
  q = _mm512_add_pd(_mm512_set1_pd(0.5), _mm512_mul_pd(r, q));
  q = _mm512_add_pd(_mm512_set1_pd(1.0), _mm512_mul_pd(r, q));
  const __m512d poly = _mm512_mul_pd(r, q);
  const __m512i j = _mm512_and_si512(bits, _mm512_set1_epi64(63));
  const __m512d t = _mm512_i64gather_pd(j, kTable.data(), 8);
  const __m512i exponent = _mm512_slli_epi64(_mm512_srli_epi64(bits, 6), 52);
  const __m512d scaled = _mm512_castsi512_pd(_mm512_add_epi64(_mm512_castpd_si512(t), exponent));
  return _mm512_add_pd(scaled, _mm512_mul_pd(scaled, poly));
}
#endif

void sigmoid_f64_scalar(double* p, std::ptrdiff_t from, std::ptrdiff_t n, double c) {
  for (std::ptrdiff_t i = from; i < n; ++i) p[i] = 1.0 / (1.0 + fast_exp(-c * p[i]));
}

}  // namespace

namespace fast_exp_detail {

#if defined(__x86_64__)
void sigmoid_f64_sse2(double* p, std::ptrdiff_t n, double c) {
  const __m128d minus_c = _mm_set1_pd(-c);
  const __m128d one = _mm_set1_pd(1.0);
  std::ptrdiff_t i = 0;
  for (; i + 2 <= n; i += 2) {
    const __m128d e = fast_exp_2(_mm_mul_pd(minus_c, _mm_loadu_pd(p + i)));
    _mm_storeu_pd(p + i, _mm_div_pd(one, _mm_add_pd(one, e)));
  }
  sigmoid_f64_scalar(p, i, n, c);
}

__attribute__((target("avx2"))) void sigmoid_f64_avx2(double* p, std::ptrdiff_t n, double c) {
  const __m256d minus_c = _mm256_set1_pd(-c);
  const __m256d one = _mm256_set1_pd(1.0);
  std::ptrdiff_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const __m256d e = fast_exp_4(_mm256_mul_pd(minus_c, _mm256_loadu_pd(p + i)));
    _mm256_storeu_pd(p + i, _mm256_div_pd(one, _mm256_add_pd(one, e)));
  }
  sigmoid_f64_scalar(p, i, n, c);
}

// The last n % 8 values through masked lanes (the others are left alone).
__attribute__((target("avx512f"))) void sigmoid_f64_avx512(double* p, std::ptrdiff_t n, double c) {
  const __m512d minus_c = _mm512_set1_pd(-c);
  const __m512d one = _mm512_set1_pd(1.0);
  for (std::ptrdiff_t i = 0; i < n; i += 8) {
    const std::ptrdiff_t left = n - i;
    const auto lanes = static_cast<__mmask8>(left >= 8 ? 0xFFu : (1u << left) - 1u);
    const __m512d e = fast_exp_8(_mm512_mul_pd(minus_c, _mm512_maskz_loadu_pd(lanes, p + i)));
    _mm512_mask_storeu_pd(p + i, lanes, _mm512_div_pd(one, _mm512_add_pd(one, e)));
  }
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#endif

namespace {
std::atomic<VectorIsa> isa_cap{VectorIsa::avx512};
}  // namespace

VectorIsa vector_isa() { return std::min(cpu_vector_isa(), isa_cap.load(std::memory_order_relaxed)); }

VectorIsa limit_vector_isa(VectorIsa isa) { return isa_cap.exchange(isa); }

bool has_avx2() { return vector_isa() >= VectorIsa::avx2; }

}  // namespace fast_exp_detail

void sigmoid_f64(double* p, std::ptrdiff_t n, double c) {
#if defined(__x86_64__)
  switch (fast_exp_detail::vector_isa()) {
    case VectorIsa::avx512: fast_exp_detail::sigmoid_f64_avx512(p, n, c); break;
    case VectorIsa::avx2: fast_exp_detail::sigmoid_f64_avx2(p, n, c); break;
    case VectorIsa::baseline: fast_exp_detail::sigmoid_f64_sse2(p, n, c); break;
  }
#else
  sigmoid_f64_scalar(p, 0, n, c);
#endif
}

}  // namespace sslrl::rl
