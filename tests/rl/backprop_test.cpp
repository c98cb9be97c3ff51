#include "rl/backprop.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "rl/rng.hpp"
#include "rl/thread_pool.hpp"

namespace sslrl::rl {
namespace {

RowMatrix random_matrix(int rows, int cols, double lo, double hi, Rng& r) {
  RowMatrix m(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) m(i, j) = r.uniform(lo, hi);
  }
  return m;
}

RowMatrix random_mask(int rows, int cols, Rng& r) {
  RowMatrix m(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) m(i, j) = r.uniform() < 0.5 ? 0.0 : 1.0;
  }
  return m;
}

double loss_of(Backprop& bp, const Mlp& m, const RowMatrix& x, const RowMatrix& t,
               const RowMatrix& mask) {
  return bp.compute_gradients(m, x, t, mask);
}

struct FdCase {
  std::vector<int> hidden;
  OutputActivation output;
  bool masked;
};

class BackpropFd : public ::testing::TestWithParam<FdCase> {};

TEST_P(BackpropFd, BackpropMatchesFiniteDifferences) {
  const FdCase& fc = GetParam();
  Rng r(static_cast<std::uint64_t>(fc.hidden.size() * 10 + (fc.masked ? 1 : 0)) +
        (fc.output == OutputActivation::kLinear ? 100u : 0u));
  const MlpShape shape{.inputs = 4,
                       .hidden = fc.hidden,
                       .outputs = 3,
                       .c = r.uniform(0.5, 2.0),
                       .output = fc.output};
  Mlp m(shape, r.next());
  // Scale up the weights so the sigmoids are not all near-linear around 0.
  for (int l = 0; l < m.num_layers(); ++l) m.weights(l) *= 2.0;
  m.set_scaling(FeatureScaling::from_ranges(std::vector<double>{-1, 0, -3, 2},
                                            std::vector<double>{1, 5, 3, 2.5}));
  const RowMatrix x = random_matrix(7, 4, -2.0, 4.0, r);
  const RowMatrix t = random_matrix(7, 3, 0.0, 1.0, r);
  const RowMatrix mask = fc.masked ? random_mask(7, 3, r) : RowMatrix();

  Backprop bp(shape);
  loss_of(bp, m, x, t, mask);
  const std::vector<double> analytic = bp.gradients().flat();
  std::vector<double> p = m.parameters();
  ASSERT_EQ(analytic.size(), p.size());
  std::vector<double> numeric(p.size());
  const double h = 1e-5;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double keep = p[k];
    p[k] = keep + h;
    m.set_parameters(p);
    const double up = loss_of(bp, m, x, t, mask);
    p[k] = keep - h;
    m.set_parameters(p);
    const double down = loss_of(bp, m, x, t, mask);
    p[k] = keep;
    numeric[k] = (up - down) / (2.0 * h);
  }
  double diff = 0.0, norm_a = 0.0, norm_n = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    diff += (analytic[k] - numeric[k]) * (analytic[k] - numeric[k]);
    norm_a += analytic[k] * analytic[k];
    norm_n += numeric[k] * numeric[k];
  }
  ASSERT_GT(norm_a, 1e-6) << "degenerate case: no gradient to compare";
  EXPECT_LT(std::sqrt(diff) / std::max(std::sqrt(norm_a), std::sqrt(norm_n)), 1e-6);
  for (std::size_t k = 0; k < p.size(); ++k) EXPECT_NEAR(analytic[k], numeric[k], 1e-8) << k;
}

INSTANTIATE_TEST_SUITE_P(Networks, BackpropFd,
                         ::testing::Values(FdCase{{5}, OutputActivation::kLinear, false},
                                           FdCase{{5}, OutputActivation::kSigmoid, false},
                                           FdCase{{6, 4}, OutputActivation::kLinear, true},
                                           FdCase{{6, 4}, OutputActivation::kSigmoid, false},
                                           FdCase{{5, 4, 3}, OutputActivation::kLinear, false},
                                           FdCase{{5, 4, 3}, OutputActivation::kSigmoid, true}),
                         [](const ::testing::TestParamInfo<FdCase>& p) {
                           return fmt::format("hidden_{}_{}{}", fmt::join(p.param.hidden, "_"),
                                              to_string(p.param.output),
                                              p.param.masked ? "_masked" : "");
                         });

TEST(Backprop, LossIsHalfMeanSquaredErrorOverMaskedOutputs) {
  const MlpShape shape{.inputs = 2, .hidden = {3}, .outputs = 2};
  const Mlp m(shape, 5);
  RowMatrix x(3, 2), t(3, 2), mask(3, 2);
  x << 0.1, 0.2, -0.5, 1.0, 2.0, -1.0;
  t << 1.0, 0.0, 0.5, 0.5, -1.0, 2.0;
  mask << 1, 0, 0, 1, 1, 1;
  const Eigen::MatrixXd y = m.forward(x);
  double expected = 0.0;
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 2; ++k) expected += mask(i, k) * std::pow(t(i, k) - y(i, k), 2);
  }
  expected /= 2.0 * 3.0;
  Backprop bp(shape);
  EXPECT_NEAR(bp.compute_gradients(m, x, t, mask), expected, 1e-15);
  EXPECT_NEAR(bp.compute_gradients(m, x, t, no_mask()),
              0.5 * (t - RowMatrix(y)).squaredNorm() / 3.0, 1e-15);
}

TEST(Backprop, SequentialAndBatchGiveSameUpdateOnOneSample) {
  const MlpShape shape{
      .inputs = 3, .hidden = {4, 4}, .outputs = 1, .output = OutputActivation::kSigmoid};
  const Mlp start(shape, 8);
  RowMatrix x(1, 3), t(1, 1);
  x << 0.3, -0.7, 1.1;
  t << 0.9;
  Mlp seq = start, batch = start;
  Backprop bp_seq(shape), bp_batch(shape);
  const double l1 = bp_seq.sequential_epoch(seq, x, t, no_mask(), 0.3);
  const double l2 = bp_batch.batch_update(batch, x, t, no_mask(), 0.3);
  EXPECT_EQ(l1, l2);
  EXPECT_TRUE(seq == batch);
  EXPECT_FALSE(seq == start);
  // The thesis' rule (eq. 2.35): z <- z + eta (t - y) dy/dz. Check it on the output bias,
  // for which dy/db = c y (1 - y).
  const double y = start.forward(x)(0, 0);
  EXPECT_NEAR(seq.biases(2)[0] - start.biases(2)[0], 0.3 * (0.9 - y) * y * (1 - y), 1e-15);
}

TEST(Backprop, BatchUpdateUsesTheMeanOfPerSampleGradients) {
  const MlpShape shape{.inputs = 2, .hidden = {3}, .outputs = 1};
  const Mlp start(shape, 2);
  RowMatrix x(2, 2), t(2, 1);
  x << 0.5, -0.5, -1.0, 2.0;
  t << 1.0, -1.0;
  Backprop bp(shape);
  bp.compute_gradients(start, x.topRows(1), t.topRows(1), no_mask());
  const std::vector<double> g0 = bp.gradients().flat();
  bp.compute_gradients(start, x.bottomRows(1), t.bottomRows(1), no_mask());
  const std::vector<double> g1 = bp.gradients().flat();
  Mlp batch = start;
  bp.batch_update(batch, x, t, no_mask(), 0.2);
  const std::vector<double> p0 = start.parameters(), p1 = batch.parameters();
  for (std::size_t k = 0; k < p0.size(); ++k) {
    EXPECT_NEAR(p1[k], p0[k] - 0.2 * 0.5 * (g0[k] + g1[k]), 1e-15);
  }
}

TEST(Backprop, SequentialEpochUpdatesAfterEverySampleInTheGivenOrder) {
  const MlpShape shape{.inputs = 2, .hidden = {3}, .outputs = 1};
  const Mlp start(shape, 4);
  RowMatrix x(3, 2), t(3, 1);
  x << 0.5, -0.5, -1.0, 2.0, 0.0, 1.0;
  t << 1.0, -1.0, 0.3;
  Mlp seq = start, manual = start;
  Backprop bp(shape), bp2(shape);
  const std::vector<int> order = {2, 0, 1};
  bp.sequential_epoch(seq, x, t, no_mask(), 0.1, order);
  for (const int i : order)
    bp2.batch_update(manual, x.middleRows(i, 1), t.middleRows(i, 1), no_mask(), 0.1);
  EXPECT_TRUE(seq == manual);
  // Another order gives another network: the updates do not commute.
  Mlp other = start;
  bp.sequential_epoch(other, x, t, no_mask(), 0.1);
  EXPECT_FALSE(other == seq);
}

TEST(Backprop, MaskedOutputsReceiveNoGradient) {
  const MlpShape shape{.inputs = 2, .hidden = {4}, .outputs = 3};
  Mlp m(shape, 6);
  const Mlp start = m;
  RowMatrix x(2, 2), t(2, 3), mask(2, 3);
  x << 0.5, -0.5, -1.0, 2.0;
  t << 5.0, 5.0, 5.0, 5.0, 5.0, 5.0;
  mask << 0, 1, 0, 0, 1, 0;  // only output 2 (index 1) is trained
  Backprop bp(shape);
  bp.batch_update(m, x, t, mask, 0.5);
  const Eigen::MatrixXd dw = m.weights(1) - start.weights(1);
  EXPECT_EQ(dw.row(0).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(dw.row(2).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(dw.row(1).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(m.biases(1)[0], start.biases(1)[0]);
  EXPECT_NE(m.biases(1)[1], start.biases(1)[1]);
}

TEST(Backprop, LearningRateScheduleIsEta0OverOnePlusEpisodesOverTau) {
  const LearningRateSchedule constant{.eta0 = 0.2, .tau = 0.0};
  EXPECT_EQ(constant.at(0), 0.2);
  EXPECT_EQ(constant.at(100000), 0.2);
  const LearningRateSchedule decaying{.eta0 = 0.2, .tau = 500.0};
  EXPECT_DOUBLE_EQ(decaying.at(0), 0.2);
  EXPECT_DOUBLE_EQ(decaying.at(500), 0.1);
  EXPECT_DOUBLE_EQ(decaying.at(1500), 0.05);
}

TEST(Backprop, MomentumAddsTheDecayedPreviousStep) {
  // With a linear network and a fixed sample the gradient changes after an update, so use
  // zero eta on the second step: the whole second change is the momentum term mu * v.
  const MlpShape shape{.inputs = 1, .hidden = {2}, .outputs = 1};
  Mlp m(shape, 9);
  RowMatrix x(1, 1), t(1, 1);
  x << 0.4;
  t << 2.0;
  Backprop bp(shape);
  bp.set_momentum(0.9);
  const std::vector<double> p0 = m.parameters();
  bp.batch_update(m, x, t, no_mask(), 0.1);
  const std::vector<double> p1 = m.parameters();
  bp.batch_update(m, x, t, no_mask(), 0.0);
  const std::vector<double> p2 = m.parameters();
  for (std::size_t k = 0; k < p0.size(); ++k) {
    EXPECT_NEAR(p2[k] - p1[k], 0.9 * (p1[k] - p0[k]), 1e-15);
  }
  bp.reset_momentum();
  bp.batch_update(m, x, t, no_mask(), 0.0);
  EXPECT_EQ(m.parameters(), p2);
}

TEST(Backprop, BatchTrainingFitsXor) {
  const MlpShape shape{
      .inputs = 2, .hidden = {4}, .outputs = 1, .c = 1.0, .output = OutputActivation::kSigmoid};
  Mlp m(shape, 17);
  RowMatrix x(4, 2), t(4, 1);
  x << 0, 0, 0, 1, 1, 0, 1, 1;
  t << 0, 1, 1, 0;
  Backprop bp(shape);
  Rng rng(1);
  const BackpropConfig cfg{.mode = BackpropMode::kBatch, .epochs = 20000, .momentum = 0.9};
  const double loss = bp.train(m, x, t, no_mask(), cfg, 0.5, rng);
  EXPECT_LT(loss, 1e-3);
  const Eigen::MatrixXd y = m.forward(x);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(y(i, 0), t(i, 0), 0.1) << i;
}

TEST(Backprop, SequentialTrainingIsReproducibleFromTheShuffleSeed) {
  const MlpShape shape{.inputs = 2, .hidden = {4}, .outputs = 1};
  RowMatrix x(4, 2), t(4, 1);
  x << 0, 0, 0, 1, 1, 0, 1, 1;
  t << 0, 1, 1, 0;
  const BackpropConfig cfg{.mode = BackpropMode::kSequential, .epochs = 5};
  Mlp a(shape, 1), b(shape, 1), c(shape, 1);
  Backprop bp(shape);
  Rng ra(3), rb(3), rc(4);
  bp.train(a, x, t, no_mask(), cfg, 0.1, ra);
  bp.train(b, x, t, no_mask(), cfg, 0.1, rb);
  bp.train(c, x, t, no_mask(), cfg, 0.1, rc);
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(a == c);
}

TEST(Backprop, MinibatchesCoverEverySampleOncePerEpoch) {
  // With eta 0 nothing changes, so the reported loss is the exact mean over all samples
  // whatever the batching: a sample visited twice or skipped would shift it.
  const MlpShape shape{.inputs = 2, .hidden = {3}, .outputs = 1};
  Mlp m(shape, 2);
  Rng r(5);
  const RowMatrix x = random_matrix(10, 2, -1, 1, r), t = random_matrix(10, 1, -1, 1, r);
  Backprop bp(shape);
  const double full = bp.compute_gradients(m, x, t, no_mask());
  Rng shuffle(1);
  const BackpropConfig cfg{.mode = BackpropMode::kBatch, .minibatch = 3, .epochs = 1};
  EXPECT_NEAR(bp.train(m, x, t, no_mask(), cfg, 0.0, shuffle), full, 1e-15);
}

// A gradient over 300 rows (four whole chunks and a short one) and a training run of
// mini-batches: the same bits on one thread as on a pool of 2 or 3, and the chunked sum agrees
// with the gradient of the whole batch at once to rounding.
TEST(Backprop, GradientsAndTrainingAreBitIdenticalForAnyThreadCount) {
  const MlpShape shape{.inputs = 5, .hidden = {12}, .outputs = 3, .output = OutputActivation::kSigmoid};
  Rng r(11);
  const RowMatrix x = random_matrix(300, 5, -1.0, 1.0, r);
  const RowMatrix t = random_matrix(300, 3, 0.0, 1.0, r);
  const RowMatrix mask = random_mask(300, 3, r);
  const Mlp start(shape, 5);
  auto run = [&](int threads, std::vector<double>& grad, std::vector<double>& trained) {
    std::optional<ThreadPool> pool;
    Backprop bp(shape);
    if (threads > 1) {
      pool.emplace(threads);
      bp.set_thread_pool(&*pool);
    }
    bp.compute_gradients(start, x, t, mask);
    grad = bp.gradients().flat();
    Mlp m = start;
    Rng shuffle(3);
    bp.train(m, x, t, mask, {.mode = BackpropMode::kBatch, .minibatch = 200, .epochs = 3}, 0.5, shuffle);
    trained = m.parameters();
  };
  std::vector<double> g1, m1, g2, m2, g3, m3;
  run(1, g1, m1);
  run(2, g2, m2);
  run(3, g3, m3);
  EXPECT_EQ(g1, g2);
  EXPECT_EQ(g1, g3);
  EXPECT_EQ(m1, m2);
  EXPECT_EQ(m1, m3);
  EXPECT_NE(m1, start.parameters());
  // Against the mean of per-row gradients: the same sums, added in another order.
  Backprop whole(shape);
  std::vector<double> g_row(g1.size(), 0.0);
  for (int i = 0; i < 300; ++i) {
    whole.compute_gradients(start, x.middleRows(i, 1), t.middleRows(i, 1), mask.middleRows(i, 1));
    const std::vector<double> gi = whole.gradients().flat();
    for (std::size_t k = 0; k < gi.size(); ++k) g_row[k] += gi[k] / 300.0;
  }
  for (std::size_t k = 0; k < g1.size(); ++k) EXPECT_NEAR(g1[k], g_row[k], 1e-12) << k;
}

// --- One-hot masks (Q-learning's samples: each row trains the output of its action) ---

// A mask with one 1 per row, in a uniformly drawn column.
RowMatrix one_hot_mask(int rows, int cols, Rng& r) {
  RowMatrix m = RowMatrix::Zero(rows, cols);
  for (int i = 0; i < rows; ++i) m(i, r.below(cols)) = 1.0;
  return m;
}

// The mean loss and gradient of `mask` by the dense path, also for a one-hot mask: the dense
// path on 4 * mask (never one-hot), divided by 4. Both steps are exact in binary floating
// point (the loss and gradient are linear in the mask; a power of two scales every rounding
// alike), so these are the bits the dense path gives on `mask` itself.
double dense_masked(Backprop& bp, const Mlp& m, const RowMatrix& x, const RowMatrix& t,
                    const RowMatrix& mask, std::vector<double>& grad) {
  const RowMatrix four = 4.0 * mask;
  const double loss = bp.compute_gradients(m, x, t, four) / 4.0;
  grad = bp.gradients().flat();
  for (double& g : grad) g /= 4.0;
  return loss;
}

bool all_finite(const std::vector<double>& v) {
  for (const double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

struct OneHotCase {
  std::vector<int> hidden;
  OutputActivation output;
};

class BackpropOneHot : public ::testing::TestWithParam<OneHotCase> {};

// 150 rows (two whole chunks and a short one) of a 6-...-9 network: the one-hot path's loss
// and gradient are the dense masked path's to rounding, and the loss is 1/(2N) sum over the
// rows of (t - y)^2 at the trained output.
TEST_P(BackpropOneHot, OneHotGradientsEqualTheDenseMaskedPath) {
  const OneHotCase& oc = GetParam();
  Rng r(static_cast<std::uint64_t>(oc.hidden.size()) * 7 +
        (oc.output == OutputActivation::kSigmoid ? 1 : 0));
  const MlpShape shape{.inputs = 6, .hidden = oc.hidden, .outputs = 9, .c = 1.3, .output = oc.output};
  Mlp m(shape, r.next());
  for (int l = 0; l < m.num_layers(); ++l) m.weights(l) *= 2.0;
  const RowMatrix x = random_matrix(150, 6, -1.5, 1.5, r);
  const RowMatrix t = random_matrix(150, 9, -0.5, 1.5, r);  // the untrained entries too
  const RowMatrix mask = one_hot_mask(150, 9, r);

  Backprop bp(shape);
  const double loss = bp.compute_gradients(m, x, t, mask);
  const std::vector<double> g = bp.gradients().flat();
  std::vector<double> g_dense;
  const double loss_dense = dense_masked(bp, m, x, t, mask, g_dense);

  ASSERT_EQ(g.size(), g_dense.size());
  double g_max = 0.0;
  for (const double v : g_dense) g_max = std::max(g_max, std::abs(v));
  ASSERT_GT(g_max, 1e-3);
  for (std::size_t k = 0; k < g.size(); ++k) {
    // Relative, with a floor far below the gradient's scale for entries that nearly cancel.
    EXPECT_NEAR(g[k], g_dense[k], 1e-12 * std::max(std::abs(g_dense[k]), 1e-3 * g_max)) << k;
  }
  EXPECT_NEAR(loss, loss_dense, 1e-12 * loss_dense);
  const Eigen::MatrixXd y = m.forward(x);
  double expected = 0.0;
  for (int i = 0; i < 150; ++i) {
    for (int k = 0; k < 9; ++k) expected += mask(i, k) * std::pow(t(i, k) - y(i, k), 2);
  }
  expected /= 2.0 * 150.0;
  EXPECT_NEAR(loss, expected, 1e-12 * expected);
  // The same through a training step: one full-batch update from each path.
  Mlp a = m, b = m;
  Backprop bp_a(shape), bp_b(shape);
  bp_a.batch_update(a, x, t, mask, 0.5);
  bp_b.batch_update(b, x, t, 4.0 * mask, 0.5 / 4.0);
  const std::vector<double> pa = a.parameters(), pb = b.parameters();
  for (std::size_t k = 0; k < pa.size(); ++k) EXPECT_NEAR(pa[k], pb[k], 1e-12 * (1.0 + std::abs(pb[k]))) << k;
}

// The one-hot path's gradient against central differences of the masked loss it reports.
TEST_P(BackpropOneHot, OneHotGradientsMatchFiniteDifferencesOfTheMaskedLoss) {
  const OneHotCase& oc = GetParam();
  Rng r(100 + static_cast<std::uint64_t>(oc.hidden.size()) * 7 +
        (oc.output == OutputActivation::kSigmoid ? 1 : 0));
  const MlpShape shape{.inputs = 4, .hidden = oc.hidden, .outputs = 5, .c = 0.8, .output = oc.output};
  Mlp m(shape, r.next());
  for (int l = 0; l < m.num_layers(); ++l) m.weights(l) *= 2.0;
  const RowMatrix x = random_matrix(70, 4, -2.0, 2.0, r);
  const RowMatrix t = random_matrix(70, 5, 0.0, 1.0, r);
  const RowMatrix mask = one_hot_mask(70, 5, r);
  Backprop bp(shape);
  bp.compute_gradients(m, x, t, mask);
  const std::vector<double> analytic = bp.gradients().flat();
  std::vector<double> p = m.parameters();
  const double h = 1e-5;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double keep = p[k];
    p[k] = keep + h;
    m.set_parameters(p);
    const double up = bp.compute_gradients(m, x, t, mask);
    p[k] = keep - h;
    m.set_parameters(p);
    const double down = bp.compute_gradients(m, x, t, mask);
    p[k] = keep;
    m.set_parameters(p);
    EXPECT_NEAR(analytic[k], (up - down) / (2.0 * h), 1e-8) << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Networks, BackpropOneHot,
                         ::testing::Values(OneHotCase{{}, OutputActivation::kLinear},
                                           OneHotCase{{}, OutputActivation::kSigmoid},
                                           OneHotCase{{7}, OutputActivation::kLinear},
                                           OneHotCase{{7}, OutputActivation::kSigmoid},
                                           OneHotCase{{6, 4}, OutputActivation::kLinear},
                                           OneHotCase{{6, 4}, OutputActivation::kSigmoid}),
                         [](const ::testing::TestParamInfo<OneHotCase>& p) {
                           return fmt::format("hidden_{}_{}",
                                              p.param.hidden.empty() ? std::string("none")
                                                                     : fmt::format("{}", fmt::join(p.param.hidden, "_")),
                                              to_string(p.param.output));
                         });

// The determinism contract on the one-hot path: a gradient over 300 rows, mini-batch, full
// batch (with momentum) and sequential training, the same bits on 1, 2 and 3 threads. The
// untrained targets are NaN: the one-hot path never reads them, so finite results show that
// every mode took it (the dense path multiplies them by the mask's 0 and gets NaN).
TEST(Backprop, OneHotGradientsAndTrainingAreBitIdenticalForAnyThreadCount) {
  const MlpShape shape{.inputs = 5, .hidden = {12}, .outputs = 7, .output = OutputActivation::kSigmoid};
  Rng r(12);
  const RowMatrix x = random_matrix(300, 5, -1.0, 1.0, r);
  const RowMatrix mask = one_hot_mask(300, 7, r);
  RowMatrix t = random_matrix(300, 7, 0.0, 1.0, r);
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    if (mask.data()[i] == 0.0) t.data()[i] = std::numeric_limits<double>::quiet_NaN();
  }
  const Mlp start(shape, 6);
  struct Result {
    std::vector<double> grad, minibatch, full, sequential;
    double loss = 0.0;
  };
  auto run = [&](int threads) {
    std::optional<ThreadPool> pool;
    Backprop bp(shape);
    if (threads > 1) {
      pool.emplace(threads);
      bp.set_thread_pool(&*pool);
    }
    Result res;
    res.loss = bp.compute_gradients(start, x, t, mask);
    res.grad = bp.gradients().flat();
    Mlp m = start;
    Rng shuffle(3);
    bp.train(m, x, t, mask, {.mode = BackpropMode::kBatch, .minibatch = 200, .epochs = 3}, 0.5, shuffle);
    res.minibatch = m.parameters();
    m = start;
    bp.reset_momentum();
    bp.train(m, x, t, mask, {.mode = BackpropMode::kBatch, .epochs = 3, .momentum = 0.5}, 0.5, shuffle);
    res.full = m.parameters();
    m = start;
    bp.reset_momentum();
    bp.train(m, x, t, mask, {.mode = BackpropMode::kSequential, .epochs = 1}, 0.1, shuffle);
    res.sequential = m.parameters();
    return res;
  };
  const Result r1 = run(1), r2 = run(2), r3 = run(3);
  for (const Result* other : {&r2, &r3}) {
    EXPECT_EQ(r1.loss, other->loss);
    EXPECT_EQ(r1.grad, other->grad);
    EXPECT_EQ(r1.minibatch, other->minibatch);
    EXPECT_EQ(r1.full, other->full);
    EXPECT_EQ(r1.sequential, other->sequential);
  }
  EXPECT_TRUE(std::isfinite(r1.loss));
  EXPECT_TRUE(all_finite(r1.grad));
  EXPECT_TRUE(all_finite(r1.minibatch));
  EXPECT_TRUE(all_finite(r1.full));
  EXPECT_TRUE(all_finite(r1.sequential));
  EXPECT_NE(r1.minibatch, start.parameters());
  EXPECT_NE(r1.full, start.parameters());
  EXPECT_NE(r1.sequential, start.parameters());
}

// A mask that is one-hot but for one row (two 1s, a 0.5, no 1 at all, a 2) goes the dense
// way for the whole call: the NaN targets of the untrained outputs reach the gradient there
// (NaN * 0), while without them the gradient is the dense result, the same bits as the dense
// path's on 4 times the mask, divided by 4. A -0.0 counts as a 0.
// float32: each chunk in single precision, the chunks added in double. Its gradients are
// float64's to single precision (relative to the gradient's size), on the dense path (with and
// without a mask) and the one-hot path, for a sigmoid and a linear output.
TEST(Backprop, Float32GradientsAreFloat64sToSinglePrecision) {
  for (const OutputActivation output : {OutputActivation::kSigmoid, OutputActivation::kLinear}) {
    const MlpShape shape{.inputs = 5, .hidden = {12, 9}, .outputs = 7, .c = 1.3, .output = output};
    Rng r(21);
    const RowMatrix x = random_matrix(200, 5, -1.0, 1.0, r);
    const RowMatrix t = random_matrix(200, 7, 0.0, 1.0, r);
    const RowMatrix dense_mask = random_mask(200, 7, r);
    const RowMatrix hot = one_hot_mask(200, 7, r);
    Mlp m(shape, 8);
    m.set_scaling(FeatureScaling::from_ranges(std::vector<double>{-1, -1, -2, 0, -1},
                                              std::vector<double>{1, 1, 2, 3, 1}));
    for (const RowMatrix* mask : {&no_mask(), &dense_mask, &hot}) {
      Backprop b64(shape), b32(shape);
      b32.set_precision(Precision::kFloat32);
      const double l64 = b64.compute_gradients(m, x, t, *mask);
      const double l32 = b32.compute_gradients(m, x, t, *mask);
      const std::vector<double> g64 = b64.gradients().flat(), g32 = b32.gradients().flat();
      double norm = 0.0, diff = 0.0;
      for (std::size_t k = 0; k < g64.size(); ++k) {
        norm = std::max(norm, std::abs(g64[k]));
        diff = std::max(diff, std::abs(g64[k] - g32[k]));
      }
      EXPECT_GT(norm, 1e-3);
      EXPECT_LT(diff, 1e-5 * norm) << to_string(output) << ", mask rows " << mask->rows();
      EXPECT_NE(g64, g32) << "float32 computed in double?";
      EXPECT_NEAR(l32, l64, 1e-5 * l64);
    }
  }
}

// float32 keeps the determinism rule: the same gradients and trained weights on any number of
// threads, on both paths.
TEST(Backprop, Float32GradientsAndTrainingAreBitIdenticalForAnyThreadCount) {
  const MlpShape shape{.inputs = 5, .hidden = {12}, .outputs = 7, .output = OutputActivation::kSigmoid};
  Rng r(13);
  const RowMatrix x = random_matrix(300, 5, -1.0, 1.0, r);
  const RowMatrix t = random_matrix(300, 7, 0.0, 1.0, r);
  const RowMatrix hot = one_hot_mask(300, 7, r);
  const Mlp start(shape, 9);
  for (const RowMatrix* mask : {&no_mask(), &hot}) {
    auto run = [&](int threads) {
      std::optional<ThreadPool> pool;
      Backprop bp(shape);
      if (threads > 1) {
        pool.emplace(threads);
        bp.set_thread_pool(&*pool);
      }
      Mlp m = start;
      Rng shuffle(4);
      bp.train(m, x, t, *mask,
               {.mode = BackpropMode::kBatch, .minibatch = 200, .epochs = 3, .precision = Precision::kFloat32},
               0.5, shuffle);
      EXPECT_EQ(bp.precision(), Precision::kFloat32);
      std::vector<double> out = bp.gradients().flat();
      const std::vector<double> w = m.parameters();
      out.insert(out.end(), w.begin(), w.end());
      return out;
    };
    const std::vector<double> one = run(1);
    EXPECT_EQ(one, run(2));
    EXPECT_EQ(one, run(3));
    EXPECT_NE(std::vector<double>(one.end() - static_cast<std::ptrdiff_t>(start.num_parameters()), one.end()),
              start.parameters());
  }
}

// float32 training learns what float64 training learns: XOR, from the same start.
TEST(Backprop, Float32BatchTrainingFitsXorLikeFloat64) {
  const MlpShape shape{.inputs = 2, .hidden = {4}, .outputs = 1, .c = 1.0, .output = OutputActivation::kSigmoid};
  RowMatrix x(4, 2), t(4, 1);
  x << 0, 0, 0, 1, 1, 0, 1, 1;
  t << 0, 1, 1, 0;
  for (const Precision p : {Precision::kFloat64, Precision::kFloat32}) {
    Mlp m(shape, 17);
    Backprop bp(shape);
    Rng shuffle(1);
    const double loss = bp.train(
        m, x, t, no_mask(), {.mode = BackpropMode::kBatch, .epochs = 20000, .momentum = 0.9, .precision = p},
        0.5, shuffle);
    EXPECT_LT(loss, 1e-3) << to_string(p);
    const Eigen::MatrixXd y = m.forward(x);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(y(i, 0), t(i, 0), 0.1) << to_string(p) << " row " << i;
  }
}

TEST(Backprop, PrecisionNamesRoundTripAndAnUnknownOneIsRefused) {
  for (const Precision p : {Precision::kFloat64, Precision::kFloat32}) EXPECT_EQ(parse_precision(to_string(p)), p);
  try {
    parse_precision("float16");
    FAIL() << "float16 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("float64, float32"), std::string::npos) << e.what();
  }
}

TEST(Backprop, MaskThatIsNotOneHotTakesTheDensePath) {
  const MlpShape shape{.inputs = 3, .hidden = {5}, .outputs = 4, .output = OutputActivation::kLinear};
  Rng r(21);
  const Mlp m(shape, 2);
  const RowMatrix x = random_matrix(130, 3, -1.0, 1.0, r);
  const RowMatrix t = random_matrix(130, 4, 0.0, 1.0, r);
  const RowMatrix one_hot = one_hot_mask(130, 4, r);
  RowMatrix t_nan = t;
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    if (one_hot.data()[i] == 0.0) t_nan.data()[i] = std::numeric_limits<double>::quiet_NaN();
  }
  Backprop bp(shape);
  bp.compute_gradients(m, x, t_nan, one_hot);
  EXPECT_TRUE(all_finite(bp.gradients().flat())) << "one-hot: the untrained targets are not read";
  RowMatrix negative_zero = one_hot;
  for (Eigen::Index i = 0; i < negative_zero.size(); ++i) {
    if (negative_zero.data()[i] == 0.0) negative_zero.data()[i] = -0.0;
  }
  bp.compute_gradients(m, x, t_nan, negative_zero);
  EXPECT_TRUE(all_finite(bp.gradients().flat())) << "-0.0 is a 0";

  struct Variant {
    const char* name;
    int row;
    std::vector<double> values;
  };
  const std::vector<Variant> variants = {{"two 1s", 100, {1, 0, 1, 0}},
                                         {"a 0.5", 3, {0, 0.5, 0, 0}},
                                         {"no 1", 64, {0, 0, 0, 0}},
                                         {"a 2", 129, {0, 0, 0, 2}}};
  for (const Variant& v : variants) {
    RowMatrix mask = one_hot;
    for (int k = 0; k < 4; ++k) mask(v.row, k) = v.values[static_cast<std::size_t>(k)];
    bp.compute_gradients(m, x, t_nan, mask);
    EXPECT_FALSE(all_finite(bp.gradients().flat())) << v.name << ": not the dense path";
    const double loss = bp.compute_gradients(m, x, t, mask);
    const std::vector<double> g = bp.gradients().flat();
    std::vector<double> g_dense;
    EXPECT_EQ(loss, dense_masked(bp, m, x, t, mask, g_dense)) << v.name;
    EXPECT_EQ(g, g_dense) << v.name;
    // And full-batch training (train() looks at the whole mask once for all epochs; in
    // mini-batches, those without the odd row are one-hot and take the one-hot path).
    Mlp a = m, b = m;
    Rng ra(4), rb(4);
    const BackpropConfig cfg{.mode = BackpropMode::kBatch, .epochs = 3, .momentum = 0.5};
    Backprop bp_a(shape), bp_b(shape);
    bp_a.train(a, x, t, mask, cfg, 0.3, ra);
    bp_b.train(b, x, t, 4.0 * mask, cfg, 0.3 / 4.0, rb);
    EXPECT_TRUE(a == b) << v.name;
  }
}

TEST(Backprop, RejectsMismatchedShapes) {
  const MlpShape shape{.inputs = 2, .hidden = {3}, .outputs = 2};
  const Mlp m(shape, 1);
  Backprop bp(shape);
  EXPECT_THROW(bp.compute_gradients(m, RowMatrix::Zero(2, 3), RowMatrix::Zero(2, 2), no_mask()),
               std::invalid_argument);
  EXPECT_THROW(bp.compute_gradients(m, RowMatrix::Zero(2, 2), RowMatrix::Zero(2, 1), no_mask()),
               std::invalid_argument);
  EXPECT_THROW(
      bp.compute_gradients(m, RowMatrix::Zero(2, 2), RowMatrix::Zero(2, 2), RowMatrix::Zero(1, 2)),
      std::invalid_argument);
  const Mlp other(MlpShape{.inputs = 2, .hidden = {4}, .outputs = 2}, 1);
  EXPECT_THROW(bp.compute_gradients(other, RowMatrix::Zero(2, 2), RowMatrix::Zero(2, 2), no_mask()),
               std::invalid_argument);
  EXPECT_THROW((BackpropConfig{.epochs = 0}.validate()), std::invalid_argument);
  EXPECT_THROW((BackpropConfig{.momentum = 1.0}.validate()), std::invalid_argument);
}

}  // namespace
}  // namespace sslrl::rl
