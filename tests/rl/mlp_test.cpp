#include "rl/mlp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "alloc_counter.hpp"
#include "rl/rng.hpp"

namespace sslrl::rl {
namespace {

double logistic(double c, double h) {
  return 1.0 / (1.0 + std::exp(-c * h));
}

// 2 inputs, 2 sigmoid hidden neurons, 1 output, weights chosen by hand.
Mlp hand_network(OutputActivation out, double c) {
  Mlp m = Mlp::zeros({.inputs = 2, .hidden = {2}, .outputs = 1, .c = c, .output = out});
  m.weights(0) << 0.5, -1.0,  // into hidden neuron 1
      2.0, 0.25;              // into hidden neuron 2
  m.biases(0) << 0.1, -0.3;
  m.weights(1) << 1.5, -0.7;
  m.biases(1) << 0.2;
  return m;
}

RowMatrix random_inputs(int rows, int cols, std::uint64_t seed) {
  Rng r(seed);
  RowMatrix x(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) x(i, j) = r.uniform(-2.0, 2.0);
  }
  return x;
}

TEST(Mlp, ForwardMatchesHandComputedNetwork) {
  for (const auto out : {OutputActivation::kLinear, OutputActivation::kSigmoid}) {
    const double c = 1.7;
    const Mlp m = hand_network(out, c);
    const double x1 = 0.3, x2 = -1.2;
    const double h1 = logistic(c, 0.5 * x1 - 1.0 * x2 + 0.1);
    const double h2 = logistic(c, 2.0 * x1 + 0.25 * x2 - 0.3);
    const double net = 1.5 * h1 - 0.7 * h2 + 0.2;
    const double expected = out == OutputActivation::kLinear ? net : logistic(c, net);
    Eigen::MatrixXd x(1, 2);
    x << x1, x2;
    EXPECT_NEAR(m.forward(x)(0, 0), expected, 1e-15) << to_string(out);
  }
}

TEST(Mlp, ShapeParameterScalesTheNetInput) {
  // phi_c(h) = phi_1(c h): a network with c = 2 equals one with c = 1 and doubled weights
  // into every sigmoid.
  Mlp a = hand_network(OutputActivation::kSigmoid, 2.0);
  Mlp b = hand_network(OutputActivation::kSigmoid, 1.0);
  for (int l = 0; l < b.num_layers(); ++l) {
    b.weights(l) *= 2.0;
    b.biases(l) *= 2.0;
  }
  const RowMatrix x = random_inputs(20, 2, 3);
  EXPECT_LT((a.forward(x) - b.forward(x)).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(Mlp, BatchRowsMatchSingleSampleForward) {
  const Mlp m({.inputs = 8, .hidden = {20, 20}, .outputs = 3, .c = 1.3}, 11);
  const RowMatrix x = random_inputs(100, 8, 5);
  MlpWorkspace batch_ws, one_ws;
  const Eigen::MatrixXd y = m.forward(x, batch_ws);
  ASSERT_EQ(y.rows(), 100);
  ASSERT_EQ(y.cols(), 3);
  for (int i = 0; i < 100; ++i) {
    const Eigen::MatrixXd& yi = m.forward_one(std::span<const double>(x.row(i).data(), 8), one_ws);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(yi(0, k), y(i, k), 1e-13);
  }
  EXPECT_NEAR(m.value(std::span<const double>(x.row(7).data(), 8), one_ws), y(7, 0), 1e-13);
}

TEST(Mlp, FeatureScalingIsAppliedBeforeTheFirstLayer) {
  Mlp scaled = hand_network(OutputActivation::kLinear, 1.0);
  const std::vector<double> lo = {-4.0, 0.0}, hi = {4.0, 2.0};
  scaled.set_scaling(FeatureScaling::from_ranges(lo, hi));
  EXPECT_DOUBLE_EQ(scaled.scaling().offset[1], 1.0);
  EXPECT_DOUBLE_EQ(scaled.scaling().scale[0], 0.25);
  const Mlp plain = hand_network(OutputActivation::kLinear, 1.0);
  Eigen::MatrixXd raw(2, 2), mapped(2, 2);
  raw << -4.0, 0.0, 2.0, 1.5;      // ends and an inner point of the ranges
  mapped << -1.0, -1.0, 0.5, 0.5;  // the same points mapped to [-1, 1]
  const Eigen::MatrixXd a = scaled.forward(raw), b = plain.forward(mapped);
  EXPECT_NEAR(a(0, 0), b(0, 0), 1e-15);
  EXPECT_NEAR(a(1, 0), b(1, 0), 1e-15);
  EXPECT_THROW(scaled.set_scaling(FeatureScaling::identity(3)), std::invalid_argument);
  EXPECT_THROW(FeatureScaling::from_ranges(std::vector<double>{1.0}, std::vector<double>{1.0}),
               std::invalid_argument);
}

TEST(Mlp, SeededInitialisationIsReproducibleAndWithinFanInBound) {
  const MlpShape shape{.inputs = 9, .hidden = {16, 4}, .outputs = 2};
  const Mlp a(shape, 123), b(shape, 123), c(shape, 124);
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(a == c);
  for (int l = 0; l < a.num_layers(); ++l) {
    const double bound = 1.0 / std::sqrt(static_cast<double>(a.weights(l).cols()));
    EXPECT_LE(a.weights(l).cwiseAbs().maxCoeff(), bound);
    EXPECT_LE(a.biases(l).cwiseAbs().maxCoeff(), bound);
    // 150 draws uniform in +-bound: the largest is close to the bound.
    EXPECT_GT(a.weights(l).cwiseAbs().maxCoeff(), 0.5 * bound);
  }
  // The first weight is the first uniform draw of Rng(123), mapped to [-1/3, 1/3].
  Rng r(123);
  EXPECT_EQ(a.weights(0)(0, 0), r.uniform(-1.0 / 3.0, 1.0 / 3.0));
}

TEST(Mlp, ParametersRoundTripInDocumentedOrder) {
  const MlpShape shape{.inputs = 3, .hidden = {2}, .outputs = 2};
  EXPECT_EQ(shape.num_parameters(), 2u * 4u + 2u * 3u);
  Mlp m(shape, 1);
  std::vector<double> p = m.parameters();
  ASSERT_EQ(p.size(), m.num_parameters());
  // W_0 row-major, then b_0, then W_1, b_1.
  EXPECT_EQ(p[1], m.weights(0)(0, 1));
  EXPECT_EQ(p[3], m.weights(0)(1, 0));
  EXPECT_EQ(p[6], m.biases(0)[0]);
  EXPECT_EQ(p[8], m.weights(1)(0, 0));
  EXPECT_EQ(p[13], m.biases(1)[1]);
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = static_cast<double>(i);
  m.set_parameters(p);
  EXPECT_EQ(m.parameters(), p);
  EXPECT_THROW(m.set_parameters(std::vector<double>(3)), std::invalid_argument);
}

TEST(Mlp, SigmoidStaysFiniteForHugeNetInputs) {
  Mlp m = hand_network(OutputActivation::kSigmoid, 50.0);
  Eigen::MatrixXd x(2, 2);
  x << 1e6, -1e6, -1e6, 1e6;
  const Eigen::MatrixXd y = m.forward(x);
  EXPECT_TRUE(y.allFinite());
  EXPECT_GE(y.minCoeff(), 0.0);
  EXPECT_LE(y.maxCoeff(), 1.0);
  EXPECT_TRUE(m.all_finite());
  m.weights(1)(0, 0) = std::nan("");
  EXPECT_FALSE(m.all_finite());
}

TEST(Mlp, ForwardDoesNotAllocateAfterFirstCallAtABatchSize) {
  if (!testing::malloc_counted()) GTEST_SKIP() << "malloc is the sanitizer's here";
  const Mlp m({.inputs = 8, .hidden = {20, 20}, .outputs = 1}, 3);
  const RowMatrix x = random_inputs(100, 8, 1);
  MlpWorkspace ws;
  double sum = m.forward(x, ws).sum();
  const std::uint64_t before = testing::allocations();
  for (int i = 0; i < 10; ++i) sum += m.forward(x, ws).sum();
  EXPECT_EQ(testing::allocations(), before);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(Mlp, RejectsInvalidShapesAndInputWidths) {
  EXPECT_THROW(Mlp(MlpShape{.inputs = 0}, 1), std::invalid_argument);
  EXPECT_THROW(Mlp(MlpShape{.inputs = 2, .hidden = {0}}, 1), std::invalid_argument);
  EXPECT_THROW(Mlp(MlpShape{.inputs = 2, .outputs = 0}, 1), std::invalid_argument);
  EXPECT_THROW(Mlp(MlpShape{.inputs = 2, .c = 0.0}, 1), std::invalid_argument);
  const Mlp m(MlpShape{.inputs = 2}, 1);
  EXPECT_THROW(m.forward(Eigen::MatrixXd::Zero(1, 3)), std::invalid_argument);
  EXPECT_EQ(parse_output_activation("sigmoid"), OutputActivation::kSigmoid);
  EXPECT_THROW(parse_output_activation("relu"), std::invalid_argument);
}

TEST(Mlp, NoHiddenLayerIsAffineOutput) {
  Mlp m = Mlp::zeros({.inputs = 2, .hidden = {}, .outputs = 1});
  m.weights(0) << 2.0, -3.0;
  m.biases(0) << 0.5;
  Eigen::MatrixXd x(1, 2);
  x << 1.0, 1.0;
  EXPECT_DOUBLE_EQ(m.forward(x)(0, 0), -0.5);
  EXPECT_EQ(m.shape().describe(), "2-1, sigmoid c=1, linear output");
}

}  // namespace
}  // namespace sslrl::rl
