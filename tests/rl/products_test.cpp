#include "rl/products.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <vector>

#include "rl/fast_exp.hpp"
#include "rl/rng.hpp"

namespace sslrl::rl {
namespace {

Eigen::MatrixXd random_matrix(Eigen::Index rows, Eigen::Index cols, Rng& rng) {
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = rng.uniform(-2.0, 2.0);
  return m;
}

// Bit for bit, not within a tolerance: the products must not change a trained model.
::testing::AssertionResult same_bits(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) {
  if (x.rows() != y.rows() || x.cols() != y.cols()) return ::testing::AssertionFailure() << "shape";
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (std::bit_cast<std::uint64_t>(x.data()[i]) != std::bit_cast<std::uint64_t>(y.data()[i])) {
      return ::testing::AssertionFailure() << "element " << i << ": " << x.data()[i] << " vs " << y.data()[i];
    }
  }
  return ::testing::AssertionSuccess();
}

// Rows: every count from 1 to 20 (each remainder of GEBP's 4-row panels and of the kernel's
// 8- and 4-row blocks) and around the network's 40 neurons, 64-row chunks and 125-row
// decisions. Columns: the remainders of the kernel's 4-column blocks and the network's widths.
// Depth: both sides of 8 (GEBP's unrolling), the network's 12 and 64, and 128 / 129, the
// kernel's limit. Shapes above 100,000 multiply-adds are left out, to keep the test short
// under the sanitizers (the test's own Eigen products there are not optimised).
const std::vector<Eigen::Index> kRows = {1,  2,  3,  4,  5,  6,  7,  8,  9,  10, 11, 12, 13, 14, 15, 16,
                                         17, 18, 19, 20, 40, 41, 42, 43, 63, 64, 65, 66, 67, 125, 126, 127};
const std::vector<Eigen::Index> kCols = {1, 2, 3, 4, 5, 7, 8, 12, 13, 40, 41};
const std::vector<Eigen::Index> kDepths = {1, 2, 3, 4, 5, 6, 7, 8, 9, 12, 16, 19, 20, 40, 63, 64, 65, 128, 129};

// The three products equal Eigen's own expressions bit for bit, whether a kernel (each this
// CPU can run: AVX2, AVX-512) or Eigen computed them.
TEST(Products, GiveTheBitsOfEigensProductForEveryShape) {
  // The cap is put back however the test ends.
  const struct Restore {
    VectorIsa cap = fast_exp_detail::limit_vector_isa(VectorIsa::avx512);
    ~Restore() { fast_exp_detail::limit_vector_isa(cap); }
  } restore;
  for (const VectorIsa isa : {VectorIsa::avx2, VectorIsa::avx512}) {
    if (isa > cpu_vector_isa()) continue;
    fast_exp_detail::limit_vector_isa(isa);
    SCOPED_TRACE(isa == VectorIsa::avx2 ? "AVX2 kernel" : "AVX-512 kernel");
    Rng rng(11);
    std::vector<double> scratch;
    int kernel_shapes = 0;
    for (const Eigen::Index n : kRows) {
      for (const Eigen::Index m : kCols) {
        for (const Eigen::Index k : kDepths) {
          if (n * m * k > 100000) continue;
          kernel_shapes += products_detail::kernel_shape(n, m, k) ? 1 : 0;
          const Eigen::MatrixXd a = random_matrix(n, k, rng), b = random_matrix(m, k, rng);
          Eigen::MatrixXd ours, eigen;
          product_abt(a, b, ours);
          eigen.noalias() = a * b.transpose();
          ASSERT_TRUE(same_bits(ours, eigen)) << "a b^T, n " << n << " m " << m << " k " << k;
          const Eigen::MatrixXd bn = random_matrix(k, m, rng);
          product_ab(a, bn, ours);
          eigen.noalias() = a * bn;
          ASSERT_TRUE(same_bits(ours, eigen)) << "a b, n " << n << " m " << m << " k " << k;
          const Eigen::MatrixXd at = random_matrix(k, n, rng), bt = random_matrix(k, m, rng);
          product_atb(at, bt, ours, scratch);
          eigen.noalias() = at.transpose() * bt;
          ASSERT_TRUE(same_bits(ours, eigen)) << "a^T b, n " << n << " m " << m << " k " << k;
        }
      }
    }
    EXPECT_GT(kernel_shapes, 2000);
  }
  if (!cpu_has_avx2()) GTEST_SKIP() << "no AVX2 here: every product was Eigen's";
}

// The shapes that carry the work of Experiment 1's training and decisions go to the kernel.
TEST(Products, TheNetworksShapesGoToTheKernel) {
  EXPECT_TRUE(products_detail::kernel_shape(64, 40, 12));   // forward, a 64-row chunk
  EXPECT_TRUE(products_detail::kernel_shape(40, 12, 64));   // weight gradient of that chunk
  EXPECT_TRUE(products_detail::kernel_shape(64, 40, 1));    // the hidden delta: deltas x W_out
  EXPECT_TRUE(products_detail::kernel_shape(125, 40, 12));  // a decision's 125 rows
  EXPECT_FALSE(products_detail::kernel_shape(1, 40, 12));   // one row: Eigen's gemv
  EXPECT_FALSE(products_detail::kernel_shape(66, 40, 12));  // 2 rows past the panels: GEBP's other order
  EXPECT_FALSE(products_detail::kernel_shape(64, 40, 129)); // deeper than shown
}

}  // namespace
}  // namespace sslrl::rl
