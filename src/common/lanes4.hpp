#pragma once
// Four lanes of doubles for the AVX2 paths (x86-64 only): GCC's vector extensions, whose
// operators work lane by lane with the scalar operator's IEEE semantics, and `m ? a : b`
// picks per lane, so a lane computes what the scalar code computes. Each function is compiled
// for AVX2 and only ever called from code the CPU check (common/cpu.hpp) let through.

#if defined(__x86_64__)
#include <immintrin.h>

namespace sslrl::lanes4 {

using V4 = double __attribute__((vector_size(32)));
using M4 = long long __attribute__((vector_size(32)));

__attribute__((target("avx2"))) inline V4 splat4(double x) { return V4{x, x, x, x}; }
__attribute__((target("avx2"))) inline V4 sqrt4(V4 x) { return _mm256_sqrt_pd(x); }
// Bit k set where lane k of the mask is.
__attribute__((target("avx2"))) inline unsigned bits(M4 m) {
  return static_cast<unsigned>(_mm256_movemask_pd(reinterpret_cast<__m256d>(m)));
}
// True if the mask is set in any lane.
__attribute__((target("avx2"))) inline bool any(M4 m) { return bits(m) != 0; }

}  // namespace sslrl::lanes4
#endif
