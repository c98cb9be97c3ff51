#include "rl/products.hpp"

#include "rl/fast_exp.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace sslrl::rl {

namespace products_detail {

// The shapes Eigen 3.4 gives to GEBP and whose sums GEBP adds in plain order on SSE2:
// - n >= 2, m >= 2 and n + m + k >= 20 (below, Eigen takes a matrix-vector or a
//   coefficient-wise product, with other orders);
// - k <= 128, well under GEBP's depth block (about 500 with a 32 KB L1), so no output is
//   summed in two blocks;
// - n % 4 of 0 or 1, or k < 8: with 2 or 3 rows left over after the 4-row panels, GEBP takes
//   those two rows with the depth unrolled by 8 into two interleaved sums, another order.
// tests/rl/products_test.cpp compares both products with Eigen's over these shapes and
// around their edges.
bool kernel_shape(Eigen::Index n, Eigen::Index m, Eigen::Index k) {
  return n >= 2 && m >= 2 && n + m + k >= 20 && k >= 1 && k <= 128 && (n % 4 <= 1 || k < 8);
}

}  // namespace products_detail

namespace {

#if defined(__x86_64__)
// C(i, j) = sum over p < k of A[i + p lda] * B[j bj + p bk], for i < n, j < m, into
// C[i + j ldc]: each sum from 0.0, its products added in the order p = 0, 1, ...: a multiply
// and an add per product, four rows i at a time.
__attribute__((target("avx2"))) void kernel_avx2(const double* A, Eigen::Index lda, const double* B,
                                                 Eigen::Index bj, Eigen::Index bk, double* C,
                                                 Eigen::Index ldc, Eigen::Index n, Eigen::Index m,
                                                 Eigen::Index k) {
  Eigen::Index i = 0;
  for (; i + 8 <= n; i += 8) {
    Eigen::Index j = 0;
    for (; j + 4 <= m; j += 4) {
      __m256d c[2][4];
      for (auto& row : c) {
        for (__m256d& v : row) v = _mm256_setzero_pd();
      }
      for (Eigen::Index p = 0; p < k; ++p) {
        const __m256d a0 = _mm256_loadu_pd(A + i + p * lda);
        const __m256d a1 = _mm256_loadu_pd(A + i + 4 + p * lda);
        for (int q = 0; q < 4; ++q) {
          const __m256d b = _mm256_broadcast_sd(B + (j + q) * bj + p * bk);
          c[0][q] = _mm256_add_pd(c[0][q], _mm256_mul_pd(a0, b));
          c[1][q] = _mm256_add_pd(c[1][q], _mm256_mul_pd(a1, b));
        }
      }
      for (int q = 0; q < 4; ++q) {
        _mm256_storeu_pd(C + i + (j + q) * ldc, c[0][q]);
        _mm256_storeu_pd(C + i + 4 + (j + q) * ldc, c[1][q]);
      }
    }
    for (; j < m; ++j) {
      __m256d c0 = _mm256_setzero_pd(), c1 = _mm256_setzero_pd();
      for (Eigen::Index p = 0; p < k; ++p) {
        const __m256d b = _mm256_broadcast_sd(B + j * bj + p * bk);
        c0 = _mm256_add_pd(c0, _mm256_mul_pd(_mm256_loadu_pd(A + i + p * lda), b));
        c1 = _mm256_add_pd(c1, _mm256_mul_pd(_mm256_loadu_pd(A + i + 4 + p * lda), b));
      }
      _mm256_storeu_pd(C + i + j * ldc, c0);
      _mm256_storeu_pd(C + i + 4 + j * ldc, c1);
    }
  }
  for (; i + 4 <= n; i += 4) {
    for (Eigen::Index j = 0; j < m; ++j) {
      __m256d c0 = _mm256_setzero_pd();
      for (Eigen::Index p = 0; p < k; ++p) {
        c0 = _mm256_add_pd(c0, _mm256_mul_pd(_mm256_loadu_pd(A + i + p * lda),
                                             _mm256_broadcast_sd(B + j * bj + p * bk)));
      }
      _mm256_storeu_pd(C + i + j * ldc, c0);
    }
  }
  for (; i < n; ++i) {
    for (Eigen::Index j = 0; j < m; ++j) {
      double s = 0.0;
      for (Eigen::Index p = 0; p < k; ++p) s = s + A[i + p * lda] * B[j * bj + p * bk];
      C[i + j * ldc] = s;
    }
  }
}

// GCC 12 takes the undefined pass-through operand inside its AVX-512 intrinsics for an
// uninitialised read (a false -Wmaybe-uninitialized).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
// The same sums eight rows at a time with AVX-512F: 16 x 4 blocks, then 8-row blocks, the last
// rows through masked lanes (their loads read zeros in the lanes past n, which are not stored).
__attribute__((target("avx512f"))) void kernel_avx512(const double* A, Eigen::Index lda, const double* B,
                                                     Eigen::Index bj, Eigen::Index bk, double* C,
                                                     Eigen::Index ldc, Eigen::Index n, Eigen::Index m,
                                                     Eigen::Index k) {
  Eigen::Index i = 0;
  for (; i + 16 <= n; i += 16) {
    Eigen::Index j = 0;
    for (; j + 4 <= m; j += 4) {
      __m512d c[2][4];
      for (auto& row : c) {
        for (__m512d& v : row) v = _mm512_setzero_pd();
      }
      for (Eigen::Index p = 0; p < k; ++p) {
        const __m512d a0 = _mm512_loadu_pd(A + i + p * lda);
        const __m512d a1 = _mm512_loadu_pd(A + i + 8 + p * lda);
        for (int q = 0; q < 4; ++q) {
          const __m512d b = _mm512_set1_pd(B[(j + q) * bj + p * bk]);
          c[0][q] = _mm512_add_pd(c[0][q], _mm512_mul_pd(a0, b));
          c[1][q] = _mm512_add_pd(c[1][q], _mm512_mul_pd(a1, b));
        }
      }
      for (int q = 0; q < 4; ++q) {
        _mm512_storeu_pd(C + i + (j + q) * ldc, c[0][q]);
        _mm512_storeu_pd(C + i + 8 + (j + q) * ldc, c[1][q]);
      }
    }
    for (; j < m; ++j) {
      __m512d c0 = _mm512_setzero_pd(), c1 = _mm512_setzero_pd();
      for (Eigen::Index p = 0; p < k; ++p) {
        const __m512d b = _mm512_set1_pd(B[j * bj + p * bk]);
        c0 = _mm512_add_pd(c0, _mm512_mul_pd(_mm512_loadu_pd(A + i + p * lda), b));
        c1 = _mm512_add_pd(c1, _mm512_mul_pd(_mm512_loadu_pd(A + i + 8 + p * lda), b));
      }
      _mm512_storeu_pd(C + i + j * ldc, c0);
      _mm512_storeu_pd(C + i + 8 + j * ldc, c1);
    }
  }
  for (; i < n; i += 8) {
    const Eigen::Index left = n - i;
    const auto lanes = static_cast<__mmask8>(left >= 8 ? 0xFFu : (1u << left) - 1u);
    Eigen::Index j = 0;
    for (; j + 4 <= m; j += 4) {
      __m512d c[4];
      for (__m512d& v : c) v = _mm512_setzero_pd();
      for (Eigen::Index p = 0; p < k; ++p) {
        const __m512d a = _mm512_maskz_loadu_pd(lanes, A + i + p * lda);
        for (int q = 0; q < 4; ++q) {
          c[q] = _mm512_add_pd(c[q], _mm512_mul_pd(a, _mm512_set1_pd(B[(j + q) * bj + p * bk])));
        }
      }
      for (int q = 0; q < 4; ++q) _mm512_mask_storeu_pd(C + i + (j + q) * ldc, lanes, c[q]);
    }
    for (; j < m; ++j) {
      __m512d c0 = _mm512_setzero_pd();
      for (Eigen::Index p = 0; p < k; ++p) {
        c0 = _mm512_add_pd(c0, _mm512_mul_pd(_mm512_maskz_loadu_pd(lanes, A + i + p * lda),
                                             _mm512_set1_pd(B[j * bj + p * bk])));
      }
      _mm512_mask_storeu_pd(C + i + j * ldc, lanes, c0);
    }
  }
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

// The widest kernel vector_isa() allows.
void kernel(const double* A, Eigen::Index lda, const double* B, Eigen::Index bj, Eigen::Index bk, double* C,
            Eigen::Index ldc, Eigen::Index n, Eigen::Index m, Eigen::Index k) {
  if (fast_exp_detail::vector_isa() == VectorIsa::avx512) {
    kernel_avx512(A, lda, B, bj, bk, C, ldc, n, m, k);
  } else {
    kernel_avx2(A, lda, B, bj, bk, C, ldc, n, m, k);
  }
}
#endif

bool use_kernel(Eigen::Index n, Eigen::Index m, Eigen::Index k) {
#if defined(__x86_64__)
  return fast_exp_detail::has_avx2() && products_detail::kernel_shape(n, m, k);
#else
  (void)n, (void)m, (void)k;
  return false;
#endif
}

}  // namespace

void product_abt(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, Eigen::MatrixXd& dst) {
  const Eigen::Index n = a.rows(), m = b.rows(), k = a.cols();
  if (b.cols() != k || !use_kernel(n, m, k)) {
    dst.noalias() = a * b.transpose();
    return;
  }
#if defined(__x86_64__)
  dst.resize(n, m);
  // A(i, p) = a(i, p); B(j, p) = b(j, p).
  kernel(a.data(), n, b.data(), 1, m, dst.data(), n, n, m, k);
#endif
}

void product_ab(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, Eigen::MatrixXd& dst) {
  const Eigen::Index n = a.rows(), m = b.cols(), k = a.cols();
  if (b.rows() != k || !use_kernel(n, m, k)) {
    dst.noalias() = a * b;
    return;
  }
#if defined(__x86_64__)
  dst.resize(n, m);
  // A(i, p) = a(i, p); B(j, p) = b(p, j).
  kernel(a.data(), n, b.data(), k, 1, dst.data(), n, n, m, k);
#endif
}

void product_atb(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, Eigen::MatrixXd& dst,
                 std::vector<double>& scratch) {
  const Eigen::Index n = a.cols(), m = b.cols(), k = a.rows();
  if (b.rows() != k || !use_kernel(n, m, k)) {
    dst.noalias() = a.transpose() * b;
    return;
  }
#if defined(__x86_64__)
  // A(i, p) = a(p, i), copied so that i runs along memory; B(j, p) = b(p, j).
  scratch.resize(static_cast<std::size_t>(n * k));
  for (Eigen::Index i = 0; i < n; ++i) {
    const double* col = a.col(i).data();
    for (Eigen::Index p = 0; p < k; ++p) scratch[static_cast<std::size_t>(i + p * n)] = col[p];
  }
  dst.resize(n, m);
  kernel(scratch.data(), n, b.data(), k, 1, dst.data(), n, n, m, k);
#endif
}

}  // namespace sslrl::rl
