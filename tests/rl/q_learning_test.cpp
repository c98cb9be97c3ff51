#include "rl/q_learning.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <vector>

#include "counting_chain.hpp"
#include "rl/chain_env.hpp"

namespace sslrl::rl {
namespace {

// Q(cell, a) = q[a][cell]: one affine layer on one-hot inputs.
Mlp q_table(const std::vector<std::vector<double>>& q) {
  const int cells = static_cast<int>(q[0].size());
  Mlp m = Mlp::zeros({.inputs = cells, .hidden = {}, .outputs = static_cast<int>(q.size())});
  for (std::size_t a = 0; a < q.size(); ++a) {
    for (int c = 0; c < cells; ++c) {
      m.weights(0)(static_cast<Eigen::Index>(a), c) = q[a][static_cast<std::size_t>(c)];
    }
  }
  return m;
}

LearnerConfig q_chain_config() {
  LearnerConfig c;
  c.gamma = 0.9;
  c.epsilon = {.start = 0.5, .end = 0.2, .decay_episodes = 300};
  c.eta = {.eta0 = 0.5, .tau = 0};
  c.backprop = {.mode = BackpropMode::kBatch, .epochs = 30, .momentum = 0.9};
  c.episodes_per_round = 10;
  c.replay_window = 600;
  c.max_episodes = 600;
  c.max_steps_per_episode = 50;
  c.test_episodes = 20;
  c.eval_every_episodes = 0;
  return c;
}

TEST(QLearning, StepTrainsOnlyTheTakenActionTowardRewardPlusDiscountedMaxQ) {
  const ChainEnv env(6, 2);
  // Q(., left) and Q(., right) per cell.
  const Mlp q = q_table({{0.1, 0.2, 0.3, 0.4, 0.5, 0.6}, {0.7, 0.6, 0.5, 0.4, 0.3, 0.2}});
  const QLearningAlgorithm<ChainEnv> algo;
  auto w = algo.make_worker(env);
  algo.begin_episode(w);
  SampleSink sink;
  sink.reset(6, 2, true);
  Rng rng(1);
  const StepContext ctx{0.9, 0.0, &rng};
  ChainEnv::State s{2, 0};
  // At cell 2, Q(right) = 0.5 > Q(left) = 0.3: go right to cell 3, where max Q = 0.4.
  const Transition t = algo.step(env, q, w, s, ctx, sink);
  EXPECT_EQ(s.cell, 3);
  EXPECT_FALSE(t.terminal);
  ASSERT_EQ(sink.size(), 1);
  EXPECT_EQ(sink.input(0)[2], 1.0);
  EXPECT_EQ(sink.mask(0)[0], 0.0);
  EXPECT_EQ(sink.mask(0)[1], 1.0);
  EXPECT_NEAR(sink.target(0)[1], 0.9 * 0.4, 1e-15);
  // Next step reuses Q(s') as Q(s): from cell 3 the tie 0.4 = 0.4 goes to action 0 (left).
  algo.step(env, q, w, s, ctx, sink);
  EXPECT_EQ(s.cell, 2);
  EXPECT_EQ(sink.input(1)[3], 1.0);
  EXPECT_EQ(sink.mask(1)[0], 1.0);
  EXPECT_NEAR(sink.target(1)[0], 0.9 * 0.5, 1e-15);
}

TEST(QLearning, TerminalStepTargetIsTheRewardAlone) {
  const ChainEnv env(6, 2);
  const Mlp q = q_table({{0, 0, 0, 0, 0, 50}, {0, 0, 0, 0, 1, 50}});
  const QLearningAlgorithm<ChainEnv> algo;
  auto w = algo.make_worker(env);
  algo.begin_episode(w);
  SampleSink sink;
  sink.reset(6, 2, true);
  Rng rng(1);
  ChainEnv::State s{4, 0};
  const Transition t = algo.step(env, q, w, s, StepContext{0.9, 0.0, &rng}, sink);
  EXPECT_TRUE(t.terminal);
  EXPECT_DOUBLE_EQ(sink.target(0)[1], 1.0);
}

TEST(QLearning, ConvergesOnChainToTheOptimalActionValues) {
  const ChainEnv env(6, 2);
  QLearning<ChainEnv> learner(env, q_chain_config(),
                              Mlp({.inputs = 6, .hidden = {10}, .outputs = 2}, 1));
  const TrainReport r = learner.train();
  MlpWorkspace ws;
  std::vector<double> x(6);
  for (int c = 0; c < 5; ++c) {
    env.features(ChainEnv::State{c, 0}, x);
    const Eigen::MatrixXd q = learner.mlp().forward_one(x, ws);
    const double v_right = std::pow(0.9, 4 - c);                        // Q*(c, right) = V*(c)
    const double q_left = 0.9 * std::pow(0.9, 4 - std::max(c - 1, 0));  // via V*(c - 1)
    EXPECT_NEAR(q(0, 1), v_right, 0.05) << "cell " << c;
    EXPECT_NEAR(q(0, 0), q_left, 0.05) << "cell " << c;
  }
  ASSERT_TRUE(r.progress.last_evaluation.has_value());
  EXPECT_EQ(r.progress.last_evaluation->successes(), 20);
}

TEST(QLearning, RunIsBitIdenticalAcrossThreadCounts) {
  const ChainEnv env(6, 2);
  LearnerConfig cfg = q_chain_config();
  cfg.max_episodes = 80;
  cfg.backprop.epochs = 3;
  std::vector<std::vector<double>> params;
  for (const int threads : {1, 3}) {
    cfg.threads = threads;
    QLearning<ChainEnv> learner(env, cfg, Mlp({.inputs = 6, .hidden = {10}, .outputs = 2}, 1));
    learner.train();
    params.push_back(learner.mlp().parameters());
  }
  EXPECT_EQ(params[0], params[1]);
}

TEST(QLearning, StepsTheEnvironmentOncePerControlStep) {
  // The cost side of the thesis' V-versus-Q argument, measured in environment steps.
  std::atomic<long> steps{0};
  testing::CountingChain env(6, 4);
  env.steps = &steps;
  LearnerConfig cfg = q_chain_config();
  cfg.max_episodes = 30;
  cfg.test_episodes = 0;
  QLearning<testing::CountingChain> learner(env, cfg,
                                            Mlp({.inputs = 6, .hidden = {4}, .outputs = 4}, 1));
  learner.train();
  EXPECT_EQ(steps.load(), learner.samples_collected());
}

}  // namespace
}  // namespace sslrl::rl
