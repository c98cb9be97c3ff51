// Benchmarks of the learning layer: the MLP forward pass and back-propagation at the sizes
// the soccer tasks use (8 features, 20 hidden neurons), and the per-control-step cost of the
// learners on the toy chain, where the environment is nearly free so the numbers are the
// learner's own overhead. No main: bench/CMakeLists.txt links benchmark_main.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "rl/backprop.hpp"
#include "rl/chain_env.hpp"
#include "rl/fast_exp.hpp"
#include "rl/mlp.hpp"
#include "rl/q_learning.hpp"
#include "rl/rng.hpp"
#include "rl/thread_pool.hpp"
#include "rl/td_value_iteration.hpp"

namespace {

using sslrl::rl::Mlp;
using sslrl::rl::MlpShape;
using sslrl::rl::RowMatrix;

// A throughput counter: `sslrl bench` shows counter NAME as "NAME/s" (docs/cli.md).
benchmark::Counter rate(benchmark::IterationCount n) {
  return benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
}

RowMatrix random_rows(int rows, int cols, std::uint64_t seed) {
  sslrl::rl::Rng r(seed);
  RowMatrix x(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) x(i, j) = r.uniform(-1.0, 1.0);
  }
  return x;
}

// range(0) = number of hidden layers of 20 neurons.
MlpShape shape_8_20(int hidden_layers) {
  return {.inputs = 8,
          .hidden = std::vector<int>(static_cast<std::size_t>(hidden_layers), 20),
          .outputs = 1};
}

void BM_MlpForwardBatch100(benchmark::State& state) {
  const Mlp m(shape_8_20(static_cast<int>(state.range(0))), 1);
  const RowMatrix x = random_rows(100, 8, 2);
  sslrl::rl::MlpWorkspace ws;
  for (auto _ : state) benchmark::DoNotOptimize(m.forward(x, ws).data());
  state.SetItemsProcessed(state.iterations() * 100);  // rows
  state.counters["rows"] = rate(state.iterations() * 100);
}
BENCHMARK(BM_MlpForwardBatch100)->Arg(1)->Arg(2);

void BM_MlpForwardSingle(benchmark::State& state) {
  const Mlp m(shape_8_20(static_cast<int>(state.range(0))), 1);
  const RowMatrix x = random_rows(1, 8, 2);
  sslrl::rl::MlpWorkspace ws;
  const std::span<const double> row(x.data(), 8);
  for (auto _ : state) benchmark::DoNotOptimize(m.value(row, ws));
  state.SetItemsProcessed(state.iterations());
  state.counters["rows"] = rate(state.iterations());
}
BENCHMARK(BM_MlpForwardSingle)->Arg(1)->Arg(2);

// One full-batch update (thesis Algorithm 7) over 1000 samples: forward, backward, update.
void BM_MlpBackpropBatchEpoch1000(benchmark::State& state) {
  const MlpShape shape = shape_8_20(static_cast<int>(state.range(0)));
  Mlp m(shape, 1);
  const RowMatrix x = random_rows(1000, 8, 3), t = random_rows(1000, 1, 4);
  sslrl::rl::Backprop bp(shape);
  for (auto _ : state) {
    benchmark::DoNotOptimize(bp.batch_update(m, x, t, sslrl::rl::no_mask(), 1e-3));
  }
  state.SetItemsProcessed(state.iterations() * 1000);  // samples
  state.counters["samples"] = rate(state.iterations() * 1000);
}
BENCHMARK(BM_MlpBackpropBatchEpoch1000)->Arg(1)->Arg(2);

// The hidden layer's sigmoid of one Experiment 1 decision, 125 rows x 40 neurons, on
// pre-activations like the network's (|h| < 4). range(0) = 0: the element-wise expression
// 1 / (1 + fast_exp(-c h)) as the network computed it before, a loop of fast_exp and a loop
// of divisions (which the compiler vectorises), the baseline; 2 and 4: rl::sigmoid_f64's SSE2
// and AVX2 paths, which give the same bits two and four lanes at a time (4 is skipped on a
// CPU without AVX2). Compare them in the same run.
void BM_Sigmoid_Exp1Hidden(benchmark::State& state) {
  namespace detail = sslrl::rl::fast_exp_detail;
  constexpr int kN = 125 * 40;
  const RowMatrix h = random_rows(1, kN, 6) * 4.0;
  std::vector<double> p(h.data(), h.data() + kN);
  const auto lanes = state.range(0);
  if ((lanes == 4 && !sslrl::cpu_has_avx2()) || (lanes == 8 && sslrl::cpu_vector_isa() < sslrl::VectorIsa::avx512)) {
    state.SkipWithError(lanes == 4 ? "this CPU has no AVX2" : "this CPU has no AVX-512F");
    return;
  }
  for (auto _ : state) {
    std::copy(h.data(), h.data() + kN, p.begin());
    if (lanes == 2) {
      detail::sigmoid_f64_sse2(p.data(), kN, 1.0);
    } else if (lanes == 4) {
      detail::sigmoid_f64_avx2(p.data(), kN, 1.0);
    } else if (lanes == 8) {
      detail::sigmoid_f64_avx512(p.data(), kN, 1.0);
    } else {
      for (double& v : p) v = sslrl::rl::fast_exp(-1.0 * v);
      for (double& v : p) v = 1.0 / (1.0 + v);
    }
    benchmark::DoNotOptimize(p.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kN);
  state.counters["values"] = rate(state.iterations() * kN);
}
BENCHMARK(BM_Sigmoid_Exp1Hidden)->ArgName("lanes")->Arg(0)->Arg(2)->Arg(4)->Arg(8);

// Experiment 1's training as `sslrl train` does it: an epoch of mini-batches of 256 over 4096
// samples with the 12-40-1 sigmoid network, the gradients spread over range(0) threads
// (rl::Backprop's fixed chunks: the same bits on any count). Wall time, since the work is on
// several threads. range(1): 0 float64 (the default), 1 float32 (BackpropConfig::precision).
void BM_Backprop_Exp1MinibatchEpoch(benchmark::State& state) {
  const MlpShape shape{.inputs = 12, .hidden = {40}, .outputs = 1, .output = sslrl::rl::OutputActivation::kSigmoid};
  Mlp m(shape, 1);
  const RowMatrix x = random_rows(4096, 12, 3), t = random_rows(4096, 1, 4);
  const int threads = static_cast<int>(state.range(0));
  sslrl::rl::ThreadPool pool(threads);
  sslrl::rl::Backprop bp(shape);
  bp.set_thread_pool(&pool);
  sslrl::rl::Rng rng(5);
  const sslrl::rl::BackpropConfig config{
      .mode = sslrl::rl::BackpropMode::kBatch,
      .minibatch = 256,
      .epochs = 1,
      .precision = state.range(1) != 0 ? sslrl::rl::Precision::kFloat32 : sslrl::rl::Precision::kFloat64};
  for (auto _ : state) benchmark::DoNotOptimize(bp.train(m, x, t, sslrl::rl::no_mask(), config, 1e-3, rng));
  state.SetItemsProcessed(state.iterations() * 4096);
  state.counters["samples"] = rate(state.iterations() * 4096);
}
BENCHMARK(BM_Backprop_Exp1MinibatchEpoch)
    ->ArgNames({"threads", "float32"})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Args({2, 0})
    ->Args({2, 1})
    ->UseRealTime();

// The float64 epoch above with rl's kernels (the sigmoid, rl/products.hpp) capped at
// range(1): 0 Eigen's products and the SSE2 sigmoid, 1 AVX2, 2 AVX-512 (the same bits in each).
void BM_Backprop_Exp1VectorIsa(benchmark::State& state) {
  const auto isa = static_cast<sslrl::VectorIsa>(state.range(1));
  if (isa > sslrl::cpu_vector_isa()) {
    state.SkipWithError("this CPU cannot run that vector path");
    return;
  }
  const MlpShape shape{.inputs = 12, .hidden = {40}, .outputs = 1, .output = sslrl::rl::OutputActivation::kSigmoid};
  Mlp m(shape, 1);
  const RowMatrix x = random_rows(4096, 12, 3), t = random_rows(4096, 1, 4);
  sslrl::rl::ThreadPool pool(static_cast<int>(state.range(0)));
  sslrl::rl::Backprop bp(shape);
  bp.set_thread_pool(&pool);
  sslrl::rl::Rng rng(5);
  const sslrl::rl::BackpropConfig config{.mode = sslrl::rl::BackpropMode::kBatch, .minibatch = 256, .epochs = 1};
  const sslrl::VectorIsa before = sslrl::rl::fast_exp_detail::limit_vector_isa(isa);
  for (auto _ : state) benchmark::DoNotOptimize(bp.train(m, x, t, sslrl::rl::no_mask(), config, 1e-3, rng));
  sslrl::rl::fast_exp_detail::limit_vector_isa(before);
  state.SetItemsProcessed(state.iterations() * 4096);
  state.counters["samples"] = rate(state.iterations() * 4096);
}
BENCHMARK(BM_Backprop_Exp1VectorIsa)
    ->ArgNames({"threads", "isa"})
    ->ArgsProduct({{1, 2}, {0, 1, 2}})
    ->UseRealTime();

// The same epoch for Q-learning's network, 12-40-125 (one output per action of the shoot
// task), on replay samples as rl::QLearningAlgorithm stores them: the target and a mask of 1
// on the action taken, 0 and 0 elsewhere. range(0) threads; range(1) = 0 for those one-hot
// masks (rl::Backprop's one-hot path: only the taken output's row), 1 for the same masks with
// a second 1 per row (not one-hot: the dense path over all 125 outputs, the cost of every
// mask before the one-hot path existed).
void BM_Backprop_QMinibatchEpoch(benchmark::State& state) {
  constexpr int kRows = 4096, kActions = 125;
  const MlpShape shape{.inputs = 12, .hidden = {40}, .outputs = kActions, .output = sslrl::rl::OutputActivation::kSigmoid};
  Mlp m(shape, 1);
  const RowMatrix x = random_rows(kRows, 12, 3);
  RowMatrix t = RowMatrix::Zero(kRows, kActions), mask = RowMatrix::Zero(kRows, kActions);
  sslrl::rl::Rng r(4);
  const bool dense = state.range(1) != 0;
  for (int i = 0; i < kRows; ++i) {
    const int a = r.below(kActions);
    t(i, a) = r.uniform();
    mask(i, a) = 1.0;
    if (dense) mask(i, (a + 1) % kActions) = 1.0;
  }
  const int threads = static_cast<int>(state.range(0));
  sslrl::rl::ThreadPool pool(threads);
  sslrl::rl::Backprop bp(shape);
  bp.set_thread_pool(&pool);
  sslrl::rl::Rng rng(5);
  const sslrl::rl::BackpropConfig config{.mode = sslrl::rl::BackpropMode::kBatch, .minibatch = 256, .epochs = 1};
  for (auto _ : state) benchmark::DoNotOptimize(bp.train(m, x, t, mask, config, 1e-3, rng));
  state.SetItemsProcessed(state.iterations() * kRows);
  state.counters["samples"] = rate(state.iterations() * kRows);
}
BENCHMARK(BM_Backprop_QMinibatchEpoch)
    ->ArgNames({"threads", "dense"})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Args({2, 0})
    ->Args({2, 1})
    ->UseRealTime();

// One sequential epoch (thesis Algorithm 6) over the same 1000 samples: 1000 updates.
void BM_MlpBackpropSequentialEpoch1000(benchmark::State& state) {
  const MlpShape shape = shape_8_20(static_cast<int>(state.range(0)));
  Mlp m(shape, 1);
  const RowMatrix x = random_rows(1000, 8, 3), t = random_rows(1000, 1, 4);
  sslrl::rl::Backprop bp(shape);
  for (auto _ : state) {
    benchmark::DoNotOptimize(bp.sequential_epoch(m, x, t, sslrl::rl::no_mask(), 1e-3));
  }
  state.SetItemsProcessed(state.iterations() * 1000);
  state.counters["samples"] = rate(state.iterations() * 1000);
}
BENCHMARK(BM_MlpBackpropSequentialEpoch1000)->Arg(1);

// TD value iteration's decide() with 100 actions: 100 clones and steps of the toy chain and
// one 100-row forward pass of an 8-20-1 network.
void BM_MlpTdDecideChain100Actions(benchmark::State& state) {
  const sslrl::rl::ChainEnv env(8, 100);
  const Mlp m(shape_8_20(1), 1);
  sslrl::rl::Lookahead<sslrl::rl::ChainEnv> look(env);
  sslrl::rl::Rng rng(1);
  int cell = 0;
  for (auto _ : state) {
    const auto d = look.decide(env, m, sslrl::rl::ChainEnv::State{cell, 0}, 0.9, 0.1, rng);
    benchmark::DoNotOptimize(d.target);
    cell = cell == 6 ? 0 : cell + 1;
  }
  state.SetItemsProcessed(state.iterations());  // control steps
  state.counters["decisions"] = rate(state.iterations());
}
BENCHMARK(BM_MlpTdDecideChain100Actions);

// A Q-learning control step with 100 actions: one environment step, one forward pass of an
// 8-20-100 network, the sample written. The per-step side of the thesis' V-versus-Q claim.
void BM_MlpQStepChain100Actions(benchmark::State& state) {
  const sslrl::rl::ChainEnv env(8, 100);
  const Mlp m({.inputs = 8, .hidden = {20}, .outputs = 100}, 1);
  const sslrl::rl::QLearningAlgorithm<sslrl::rl::ChainEnv> algo;
  auto worker = algo.make_worker(env);
  sslrl::rl::SampleSink sink;
  sslrl::rl::Rng rng(1);
  const sslrl::rl::StepContext ctx{0.9, 0.1, &rng};
  sslrl::rl::ChainEnv::State s{3, 0};
  algo.begin_episode(worker);
  sink.reset(8, 100, true);
  for (auto _ : state) {
    const auto t = algo.step(env, m, worker, s, ctx, sink);
    if (t.terminal || sink.size() >= 4096) {
      s = sslrl::rl::ChainEnv::State{3, 0};
      algo.begin_episode(worker);
      sink.reset(8, 100, true);
    }
    benchmark::DoNotOptimize(t.reward);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["decisions"] = rate(state.iterations());
}
BENCHMARK(BM_MlpQStepChain100Actions);

}  // namespace
