#include "rl/environment.hpp"

#include <gtest/gtest.h>

#include <span>
#include <vector>

namespace sslrl::rl {
namespace {

struct Minimal {
  struct State {
    double x = 0.0;
  };
  int num_actions() const { return 2; }
  int num_features() const { return 1; }
  State reset(std::uint64_t seed) const { return {static_cast<double>(seed)}; }
  Transition step(State& s, int a) const {
    s.x += a;
    return {1.0, s.x > 3.0, s.x > 3.0 ? kOutcomeSuccess : kOutcomeNone};
  }
  void features(const State& s, std::span<double> out) const { out[0] = s.x; }
};

struct NoStep {
  struct State {};
  int num_actions() const { return 1; }
  int num_features() const { return 1; }
  State reset(std::uint64_t) const { return {}; }
  void features(const State&, std::span<double>) const {}
};

struct HeapState : Minimal {
  struct State {
    std::vector<double> x;  // not trivially copyable: a clone would allocate
  };
  State reset(std::uint64_t) const { return {}; }
  Transition step(State&, int) const { return {}; }
  void features(const State&, std::span<double>) const {}
};

struct StepReturnsReward : Minimal {
  double step(State&, int) const { return 0.0; }
};

TEST(Environment, ConceptAcceptsTheDocumentedInterfaceOnly) {
  EXPECT_TRUE(Environment<Minimal>);
  EXPECT_FALSE(Environment<NoStep>);
  EXPECT_FALSE(Environment<HeapState>);
  EXPECT_FALSE(Environment<StepReturnsReward>);
}

TEST(Environment, StepAdvancesTheStateInPlaceAndCopiesAreIndependentClones) {
  const Minimal env;
  Minimal::State s = env.reset(2);
  Minimal::State clone = s;
  const Transition t = env.step(clone, 1);
  EXPECT_EQ(s.x, 2.0);
  EXPECT_EQ(clone.x, 3.0);
  EXPECT_FALSE(t.terminal);
  EXPECT_EQ(t.outcome, kOutcomeNone);
  EXPECT_EQ(env.step(clone, 1).outcome, kOutcomeSuccess);
}

}  // namespace
}  // namespace sslrl::rl
