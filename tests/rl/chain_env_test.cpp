#include "rl/chain_env.hpp"

#include <gtest/gtest.h>

#include <set>
#include <vector>

namespace sslrl::rl {
namespace {

TEST(ChainEnv, MovesLeftAndRightAndStopsAtTheLeftWall) {
  const ChainEnv env(6, 2);
  ChainEnv::State s{2, 0};
  EXPECT_FALSE(env.step(s, 1).terminal);
  EXPECT_EQ(s.cell, 3);
  env.step(s, 0);
  env.step(s, 0);
  env.step(s, 0);
  EXPECT_EQ(s.cell, 0);
  const Transition t = env.step(s, 0);
  EXPECT_EQ(s.cell, 0);
  EXPECT_EQ(t.reward, 0.0);
  EXPECT_FALSE(t.terminal);
  EXPECT_EQ(s.steps, 5);
}

TEST(ChainEnv, ReachingTheRightEndIsTerminalSuccessWithReward) {
  const ChainEnv env(6, 2, 0, 1.0);
  ChainEnv::State s{4, 0};
  const Transition t = env.step(s, 1);
  EXPECT_EQ(s.cell, 5);
  EXPECT_TRUE(t.terminal);
  EXPECT_EQ(t.reward, 1.0);
  EXPECT_EQ(t.outcome, kOutcomeSuccess);
}

TEST(ChainEnv, TimeoutEndsTheEpisodeAsFailure) {
  const ChainEnv env(6, 2, 3);
  ChainEnv::State s{0, 0};
  EXPECT_FALSE(env.step(s, 0).terminal);
  EXPECT_FALSE(env.step(s, 0).terminal);
  const Transition t = env.step(s, 0);
  EXPECT_TRUE(t.terminal);
  EXPECT_EQ(t.outcome, kChainTimeout);
  EXPECT_EQ(t.reward, 0.0);
}

TEST(ChainEnv, ExtraActionsAlternateDirection) {
  const ChainEnv env(8, 100);
  EXPECT_EQ(env.num_actions(), 100);
  ChainEnv::State s{3, 0};
  env.step(s, 98);
  EXPECT_EQ(s.cell, 2);
  env.step(s, 99);
  EXPECT_EQ(s.cell, 3);
  EXPECT_THROW(env.step(s, 100), std::out_of_range);
}

TEST(ChainEnv, FeaturesAreOneHotOfTheCell) {
  const ChainEnv env(6, 2);
  std::vector<double> f(6, 7.0);
  env.features(ChainEnv::State{3, 0}, f);
  EXPECT_EQ(f, (std::vector<double>{0, 0, 0, 1, 0, 0}));
}

TEST(ChainEnv, ResetIsAPureFunctionOfTheSeedAndCoversEveryNonGoalCell) {
  const ChainEnv env(6, 2);
  std::set<int> starts;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const ChainEnv::State s = env.reset(seed);
    EXPECT_EQ(s.cell, env.reset(seed).cell);
    EXPECT_EQ(s.steps, 0);
    starts.insert(s.cell);
  }
  EXPECT_EQ(starts, (std::set<int>{0, 1, 2, 3, 4}));
  EXPECT_THROW(ChainEnv(1, 2), std::invalid_argument);
}

}  // namespace
}  // namespace sslrl::rl
