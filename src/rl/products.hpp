#pragma once
// The network's three matrix products in double, with the bits of Eigen's (3.4) and, where
// the CPU has AVX2, about twice as fast, and faster again with AVX-512F (docs/performance.md):
//   dst = a * b^T   (a layer's pre-activations: rows x inputs times the weights transposed)
//   dst = a^T * b   (a layer's weight gradient: deltas transposed times the activations)
//   dst = a * b     (the delta of the layer below: deltas times the weights)
// Eigen computes these shapes with its blocked kernel (GEBP), which on baseline x86-64 adds
// each output's products in order, k = 0, 1, ..., from 0 (tests/rl/products_test.cpp checks
// this shape by shape). Our kernels add them in the same order, four (AVX2) or eight
// (AVX-512) outputs at a time, without fused multiply-adds, so they give the same bits; the
// widest that rl::fast_exp_detail::vector_isa() allows is taken. They are used only for the
// shapes where that order is shown (see products.cpp); every other shape, and every CPU
// without AVX2, goes to Eigen's expression itself.

#include <Eigen/Core>
#include <vector>

namespace sslrl::rl {

// dst = a * b.transpose().
void product_abt(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, Eigen::MatrixXd& dst);

// dst = a * b.
void product_ab(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, Eigen::MatrixXd& dst);

// dst = a.transpose() * b; `scratch` holds a transposed copy of a for the AVX2 kernel.
void product_atb(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, Eigen::MatrixXd& dst,
                 std::vector<double>& scratch);

namespace products_detail {
// True if the AVX2 kernel computes an n x m result of depth k (see products.cpp).
bool kernel_shape(Eigen::Index n, Eigen::Index m, Eigen::Index k);
}  // namespace products_detail

}  // namespace sslrl::rl
