#include "rl/td_value_iteration.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <vector>

#include "alloc_counter.hpp"
#include "counting_chain.hpp"
#include "rl/chain_env.hpp"

namespace sslrl::rl {
namespace {

// V(cell) = values[cell] exactly: an affine network without hidden layer on one-hot inputs.
Mlp table_network(const std::vector<double>& values) {
  Mlp m = Mlp::zeros({.inputs = static_cast<int>(values.size()), .hidden = {}, .outputs = 1});
  for (std::size_t i = 0; i < values.size(); ++i)
    m.weights(0)(0, static_cast<Eigen::Index>(i)) = values[i];
  return m;
}

std::vector<double> chain_values(const Mlp& m, int length) {
  std::vector<double> v;
  MlpWorkspace ws;
  std::vector<double> x(static_cast<std::size_t>(length));
  const ChainEnv env(length, 2);
  for (int c = 0; c < length - 1; ++c) {
    env.features(ChainEnv::State{c, 0}, x);
    v.push_back(m.value(x, ws));
  }
  return v;
}

// The setting of the convergence and determinism tests: the 6-cell chain, gamma 0.9.
LearnerConfig td_chain_config() {
  LearnerConfig c;
  c.gamma = 0.9;
  c.epsilon = {.start = 0.5, .end = 0.1, .decay_episodes = 200};
  c.eta = {.eta0 = 0.5, .tau = 0};
  c.backprop = {.mode = BackpropMode::kBatch, .epochs = 30, .momentum = 0.9};
  c.episodes_per_round = 10;
  c.replay_window = 400;
  c.max_episodes = 400;
  c.max_steps_per_episode = 50;
  c.test_episodes = 20;
  c.eval_every_episodes = 0;
  return c;
}

Mlp chain_network(std::uint64_t seed = 1) {
  return Mlp({.inputs = 6, .hidden = {10}, .outputs = 1, .c = 1.0}, seed);
}

TEST(TdValueIteration, DecideTargetIsMaxOverActionsOfRewardPlusDiscountedValue) {
  const ChainEnv env(6, 2);
  const Mlp v = table_network({0.1, 0.2, 0.3, 0.4, 0.5, 0.6});
  Lookahead<ChainEnv> look(env);
  Rng rng(1);
  // From cell 2: left -> 0.9 * V(1) = 0.18, right -> 0.9 * V(3) = 0.36.
  auto d = look.decide(env, v, ChainEnv::State{2, 0}, 0.9, 0.0, rng);
  EXPECT_NEAR(look.backup(0), 0.18, 1e-15);
  EXPECT_NEAR(look.backup(1), 0.36, 1e-15);
  EXPECT_EQ(d.greedy_action, 1);
  EXPECT_EQ(d.action, 1);
  EXPECT_NEAR(d.target, 0.36, 1e-15);
  // A network that prefers the left: V(1) = 0.9 beats V(3) = 0.4.
  const Mlp left = table_network({0.1, 0.9, 0.3, 0.4, 0.5, 0.6});
  d = look.decide(env, left, ChainEnv::State{2, 0}, 0.9, 0.0, rng);
  EXPECT_EQ(d.greedy_action, 0);
  EXPECT_NEAR(d.target, 0.81, 1e-15);
}

TEST(TdValueIteration, DecideCountsOnlyTheRewardOfTerminalNextStates) {
  const ChainEnv env(6, 2);
  // V(goal) = 100 must not enter the backup: the episode ends there.
  const Mlp v = table_network({0, 0, 0, 0.5, 0.5, 100});
  Lookahead<ChainEnv> look(env);
  Rng rng(1);
  const auto d = look.decide(env, v, ChainEnv::State{4, 0}, 0.9, 0.0, rng);
  EXPECT_DOUBLE_EQ(look.backup(1), 1.0);
  EXPECT_DOUBLE_EQ(look.backup(0), 0.45);
  EXPECT_DOUBLE_EQ(d.target, 1.0);
  EXPECT_TRUE(look.transition(1).terminal);
}

TEST(TdValueIteration, DecideBreaksTiesTowardTheLowestAction) {
  const ChainEnv env(6, 4);
  const Mlp v = table_network({0.5, 0.5, 0.5, 0.5, 0.5, 0.5});
  Lookahead<ChainEnv> look(env);
  Rng rng(1);
  EXPECT_EQ(look.decide(env, v, ChainEnv::State{2, 0}, 0.9, 0.0, rng).greedy_action, 0);
}

TEST(TdValueIteration, DecidePredictsEveryActionOnCopiesOfThePlan) {
  const ChainEnv env(6, 2);
  const Mlp v = table_network({0.1, 0.2, 0.3, 0.4, 0.5, 0.6});
  Lookahead<ChainEnv> look(env);
  Rng rng(1);
  const ChainEnv::State s{3, 7};
  look.decide(env, v, s, 0.9, 0.0, rng);
  EXPECT_EQ(s.cell, 3);  // decide works on copies
  for (int a = 0; a < 2; ++a) {
    ChainEnv::State copy = s;
    const Transition t = env.step(copy, a);
    EXPECT_EQ(look.next_plan(a).cell, copy.cell);
    EXPECT_EQ(look.next_plan(a).steps, 8);
    EXPECT_EQ(look.transition(a).reward, t.reward);
    std::vector<double> f(6);
    env.features(copy, f);
    EXPECT_TRUE(std::equal(f.begin(), f.end(), look.next_features(a).begin()));
  }
}

TEST(TdValueIteration, DecideExploresWithProbabilityEpsilonAndKeepsTheMaxTarget) {
  const ChainEnv env(6, 2);
  const Mlp v = table_network({0.1, 0.2, 0.3, 0.4, 0.5, 0.6});
  Lookahead<ChainEnv> look(env);
  Rng rng(5);
  int explored = 0, left = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const auto d = look.decide(env, v, ChainEnv::State{2, 0}, 0.9, 0.3, rng);
    explored += d.explored ? 1 : 0;
    left += d.action == 0 ? 1 : 0;
    ASSERT_NEAR(d.target, 0.36, 1e-15);
    ASSERT_EQ(d.greedy_action, 1);
  }
  // Explored in 30%; a random action is the non-greedy one half of the time: 15% left.
  // Binomial standard deviations are 0.0032 and 0.0025; 5 sigma.
  EXPECT_NEAR(explored / static_cast<double>(n), 0.3, 0.016);
  EXPECT_NEAR(left / static_cast<double>(n), 0.15, 0.013);
}

TEST(TdValueIteration, DecideStepsTheEnvironmentOncePerActionAndDoesNotAllocate) {
  const ChainEnv env(8, 100);
  const Mlp v({.inputs = 8, .hidden = {20}, .outputs = 1}, 2);
  Lookahead<ChainEnv> look(env);
  Rng rng(1);
  double sum = look.decide(env, v, ChainEnv::State{3, 0}, 0.9, 0.1, rng).target;
  const std::uint64_t before = testing::allocations();
  for (int i = 0; i < 50; ++i)
    sum += look.decide(env, v, ChainEnv::State{i % 7, 0}, 0.9, 0.1, rng).target;
  if (testing::malloc_counted()) {
    EXPECT_EQ(testing::allocations(), before);
  }
  EXPECT_TRUE(std::isfinite(sum));
  for (int a = 0; a < 100; ++a) EXPECT_EQ(look.next_plan(a).steps, 1);
}

TEST(TdValueIteration, ConvergesOnChainToGammaPowerDistanceMinusOne) {
  const ChainEnv env(6, 2);
  TdValueIteration<ChainEnv> learner(env, td_chain_config(), chain_network());
  const TrainReport r = learner.train();
  const std::vector<double> v = chain_values(learner.mlp(), 6);
  for (int c = 0; c < 5; ++c) {
    EXPECT_NEAR(v[static_cast<std::size_t>(c)], std::pow(0.9, 4 - c), 0.03) << "cell " << c;
  }
  ASSERT_TRUE(r.progress.last_evaluation.has_value());
  const EpisodeStats& e = *r.progress.last_evaluation;
  EXPECT_EQ(e.successes(), 20);
  // Greedy: the shortest path, 5 - start steps.
  std::int64_t shortest = 0;
  for (const auto seed : learner.test_seeds()) shortest += 5 - env.reset(seed).cell;
  EXPECT_EQ(e.sum_steps, shortest);
}

TEST(TdValueIteration, RunIsBitIdenticalForOneTwoAndThreeThreads) {
  const ChainEnv env(6, 2);
  LearnerConfig cfg = td_chain_config();
  cfg.max_episodes = 120;
  cfg.backprop.epochs = 5;
  std::vector<std::vector<double>> params;
  std::vector<std::int64_t> samples;
  for (const int threads : {1, 2, 3}) {
    cfg.threads = threads;
    TdValueIteration<ChainEnv> learner(env, cfg, chain_network());
    const TrainReport r = learner.train();
    params.push_back(learner.mlp().parameters());
    samples.push_back(r.progress.samples);
  }
  EXPECT_EQ(params[0], params[1]);
  EXPECT_EQ(params[0], params[2]);
  EXPECT_EQ(samples[0], samples[2]);
  // And the seed matters, so the equality above is not vacuous.
  cfg.threads = 2;
  cfg.seed = 2;
  TdValueIteration<ChainEnv> other(env, cfg, chain_network());
  other.train();
  EXPECT_NE(other.mlp().parameters(), params[0]);
}

TEST(TdValueIteration, NanRewardStopsTrainingWithAClearError) {
  const ChainEnv env(6, 2, 0, std::nan(""));
  const Mlp initial = chain_network();
  TdValueIteration<ChainEnv> learner(env, td_chain_config(), initial);
  try {
    learner.train();
    FAIL() << "no DivergenceError";
  } catch (const DivergenceError& e) {
    EXPECT_NE(std::string(e.what()).find("td_value_iteration diverged"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("TD target 0 is nan"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(learner.mlp() == initial);
}

TEST(TdValueIteration, PredictsEveryActionAndStepsTheWorldOncePerDecision) {
  std::atomic<long> steps{0}, predictions{0};
  testing::CountingChain env(6, 4);
  env.steps = &steps;
  env.predictions = &predictions;
  LearnerConfig cfg = td_chain_config();
  cfg.max_episodes = 30;
  cfg.test_episodes = 0;
  TdValueIteration<testing::CountingChain> learner(
      env, cfg, Mlp({.inputs = 6, .hidden = {4}, .outputs = 1}, 1));
  learner.train();
  // |A| predictions of the agent's model per decision, then the world plays the choice once.
  EXPECT_EQ(predictions.load(), 4 * learner.samples_collected());
  EXPECT_EQ(steps.load(), learner.samples_collected());
}

TEST(TdValueIteration, GreedyPolicyIsDecideWithoutExploration) {
  const ChainEnv env(6, 2);
  const Mlp v = table_network({0.1, 0.9, 0.3, 0.4, 0.5, 0.6});
  ValueGreedyPolicy<ChainEnv> policy(env, v, 0.9);
  EXPECT_EQ(policy(ChainEnv::State{2, 0}), 0);  // toward V(1) = 0.9
  EXPECT_EQ(policy(ChainEnv::State{4, 0}), 1);  // the goal
}

}  // namespace
}  // namespace sslrl::rl
