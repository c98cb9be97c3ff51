#include "rl/td_evaluation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rl/chain_env.hpp"

namespace sslrl::rl {
namespace {

// Right everywhere except at cell 1, where it goes left: cells 0 and 1 loop forever (value
// 0), cells 2, 3, 4 walk to the goal (values 0.81, 0.9, 1 with gamma 0.9).
int loop_policy(const ChainEnv::State& s) {
  return s.cell == 1 ? 0 : 1;
}

LearnerConfig evaluation_chain_config() {
  LearnerConfig c;
  c.gamma = 0.9;
  c.eta = {.eta0 = 0.5, .tau = 0};
  c.backprop = {.mode = BackpropMode::kBatch, .epochs = 30, .momentum = 0.9};
  c.episodes_per_round = 10;
  c.replay_window = 600;
  c.max_episodes = 300;
  c.max_steps_per_episode = 12;  // looping episodes are cut here (not terminal)
  c.test_episodes = 20;
  c.eval_every_episodes = 0;
  return c;
}

TEST(TdPolicyEvaluation, TargetIsRewardPlusDiscountedValueOfTheNextState) {
  const ChainEnv env(6, 2);
  Mlp v = Mlp::zeros({.inputs = 6, .hidden = {}, .outputs = 1});
  v.weights(0) << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6;
  const auto make = [] { return &loop_policy; };
  const TdZeroAlgorithm<ChainEnv, decltype(make)> algo(make);
  auto w = algo.make_worker(env);
  algo.begin_episode(w);
  SampleSink sink;
  sink.reset(6, 1, false);
  Rng rng(1);
  const StepContext ctx{0.9, 0.0, &rng};
  ChainEnv::State s{1, 0};
  algo.step(env, v, w, s, ctx, sink);  // policy: left, to cell 0
  EXPECT_EQ(s.cell, 0);
  EXPECT_NEAR(sink.target(0)[0], 0.9 * 0.1, 1e-15);
  EXPECT_EQ(sink.input(0)[1], 1.0);
  s = ChainEnv::State{4, 0};
  algo.begin_episode(w);
  const Transition t = algo.step(env, v, w, s, ctx, sink);  // right into the goal
  EXPECT_TRUE(t.terminal);
  EXPECT_DOUBLE_EQ(sink.target(1)[0], 1.0);
}

TEST(TdPolicyEvaluation, TdZeroConvergesToTheValuesOfAFixedPolicyOnChain) {
  const ChainEnv env(6, 2);
  auto learner = make_td_policy_evaluation(env, evaluation_chain_config(),
                                           Mlp({.inputs = 6, .hidden = {10}, .outputs = 1}, 1),
                                           [] { return &loop_policy; });
  const TrainReport r = learner.train();
  const std::vector<double> expected = {0.0, 0.0, 0.81, 0.9, 1.0};
  MlpWorkspace ws;
  std::vector<double> x(6);
  for (int c = 0; c < 5; ++c) {
    env.features(ChainEnv::State{c, 0}, x);
    EXPECT_NEAR(learner.mlp().value(x, ws), expected[static_cast<std::size_t>(c)], 0.03)
        << "cell " << c;
  }
  // The evaluation runs the policy itself: starts in cells 0 and 1 never arrive.
  ASSERT_TRUE(r.progress.last_evaluation.has_value());
  int looping = 0;
  for (const auto seed : learner.test_seeds()) looping += env.reset(seed).cell <= 1 ? 1 : 0;
  EXPECT_EQ(r.progress.last_evaluation->count(kOutcomeTruncated), looping);
}

TEST(TdPolicyEvaluation, StochasticPolicyConvergesToItsDynamicProgrammingValues) {
  // Right with probability 0.75: V(c) = 0.9 (0.75 V'(c + 1) + 0.25 V(max(c - 1, 0))), where
  // V'(goal) = 1 is the reward. Solved here by iterating the Bellman equation to a fixed point.
  const ChainEnv env(6, 2);
  std::vector<double> dp(6, 0.0);
  for (int it = 0; it < 2000; ++it) {
    for (int c = 0; c < 5; ++c) {
      const double right = c + 1 == 5 ? 1.0 : 0.9 * dp[static_cast<std::size_t>(c + 1)];
      const double left = 0.9 * dp[static_cast<std::size_t>(std::max(c - 1, 0))];
      dp[static_cast<std::size_t>(c)] = 0.75 * right + 0.25 * left;
    }
  }
  // Stochastic targets: a larger window averages their noise, a decaying eta settles the fit.
  LearnerConfig cfg = evaluation_chain_config();
  cfg.max_steps_per_episode = 200;
  cfg.max_episodes = 2000;
  cfg.replay_window = 600;
  cfg.eta.tau = 500;
  auto learner = make_td_policy_evaluation(
      env, cfg, Mlp({.inputs = 6, .hidden = {10}, .outputs = 1}, 1),
      [] { return [](const ChainEnv::State&, Rng& rng) { return rng.uniform() < 0.75 ? 1 : 0; }; });
  learner.train();
  MlpWorkspace ws;
  std::vector<double> x(6);
  for (int c = 0; c < 5; ++c) {
    env.features(ChainEnv::State{c, 0}, x);
    // Looser than for deterministic policies: the window's targets are a finite sample of
    // random returns (about 100 per cell, spread ~0.3), whose mean is what the MLP fits.
    EXPECT_NEAR(learner.mlp().value(x, ws), dp[static_cast<std::size_t>(c)], 0.04) << "cell " << c;
  }
}

}  // namespace
}  // namespace sslrl::rl
