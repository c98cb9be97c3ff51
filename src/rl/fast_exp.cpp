#include "rl/fast_exp.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace sslrl::rl {

void sigmoid_f32(float* p, std::ptrdiff_t n, float c) {
  for (std::ptrdiff_t i = 0; i < n; ++i) p[i] = 1.0f / (1.0f + fast_expf(-c * p[i]));
}

namespace {

#if defined(__SSE2__)
// fast_exp() on two lanes, step for step. The scalar code's integer work on k, in 64-bit lanes:
// j = k & 63 is the low six bits of `shifted`; (e << 52) keeps e's low 12 bits, which are bits
// 6..17 of k and of `shifted`, so it is (bits >> 6) << 52 with logical shifts.
__m128d fast_exp_2(__m128d x) {
  using fast_exp_detail::kTable;
  // max(lo, x) and min(hi, x) return x itself when x is NaN, as std::clamp does.
  x = _mm_min_pd(_mm_set1_pd(708.0), _mm_max_pd(_mm_set1_pd(-708.0), x));
  const __m128d shifter = _mm_set1_pd(0x1.8p52);
  const __m128d shifted = _mm_add_pd(_mm_mul_pd(x, _mm_set1_pd(92.332482616893656877)), shifter);
  const __m128d kd = _mm_sub_pd(shifted, shifter);
  const __m128i bits = _mm_castpd_si128(shifted);
  const __m128d r = _mm_sub_pd(_mm_sub_pd(x, _mm_mul_pd(kd, _mm_set1_pd(0x1.62e42fefp-7))),
                               _mm_mul_pd(kd, _mm_set1_pd(0x1.473de6af278edp-40)));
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
#endif

}  // namespace

void sigmoid_f64(double* p, std::ptrdiff_t n, double c) {
  std::ptrdiff_t i = 0;
#if defined(__SSE2__)
  const __m128d minus_c = _mm_set1_pd(-c);
  const __m128d one = _mm_set1_pd(1.0);
  for (; i + 2 <= n; i += 2) {
    const __m128d e = fast_exp_2(_mm_mul_pd(minus_c, _mm_loadu_pd(p + i)));
    _mm_storeu_pd(p + i, _mm_div_pd(one, _mm_add_pd(one, e)));
  }
#endif
  for (; i < n; ++i) p[i] = 1.0 / (1.0 + fast_exp(-c * p[i]));
}

}  // namespace sslrl::rl
