#include "sim/state.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <type_traits>

#include "sim_test_util.hpp"

namespace sslrl::sim {
namespace {

TEST(State, IsTriviallyCopyableAndCompact) {
  EXPECT_TRUE(std::is_trivially_copyable_v<State>);
  // The clone cost is a copy of this many bytes; keep an eye on it (docs/performance.md).
  EXPECT_LE(sizeof(State), 4096u);
}

TEST(State, AddRobotRejectsDuplicatesAndFullTeams) {
  State s = make_state(1);
  EXPECT_EQ(add_robot(s, Team::blue, 0, {0, 0}, 0), 0);
  EXPECT_EQ(add_robot(s, Team::blue, 0, {1, 0}, 0), -1);
  EXPECT_EQ(add_robot(s, Team::yellow, 0, {1, 0}, 0), 1);
  EXPECT_EQ(add_robot(s, Team::blue, 16, {1, 0}, 0), -1);
  EXPECT_EQ(add_robot(s, Team::blue, -1, {1, 0}, 0), -1);
  EXPECT_EQ(find_robot(s, Team::yellow, 0), 1);
  EXPECT_EQ(find_robot(s, Team::yellow, 1), -1);
}

TEST(State, CloneThenStepEqualsStep) {
  const Model m = make_model(FieldPreset::div_b);
  State s = make_state(7);
  add_robot(s, Team::blue, 0, {-1.0, 0.0}, 0.0);
  add_robot(s, Team::yellow, 3, {1.0, 0.2}, 3.0);
  place_ball(m, s, {0.0, 0.0}, {1.0, 0.5}, true);
  Commands c;
  c.robot[0].velocity = {2.0, 0.0};
  c.robot[0].kick = KickMode::auto_kick;
  c.robot[1].velocity = {-1.0, 0.0};
  c.robot[1].omega = 2.0;
  for (int i = 0; i < 20; ++i) step(m, s, c);
  State clone = s;  // a look-ahead copy
  for (int i = 0; i < 50; ++i) {
    step(m, s, c);
    step(m, clone, c);
  }
  EXPECT_EQ(state_hash(clone), state_hash(s));
  EXPECT_EQ(std::memcmp(&clone.ball, &s.ball, sizeof(BallState)), 0);
}

TEST(State, HashSeesEveryDynamicField) {
  const Model m = make_model(FieldPreset::div_b);
  State a = make_state(1);
  add_robot(a, Team::blue, 0, {0, 0}, 0);
  const std::uint64_t h = state_hash(a);
  State b = a;
  b.robots[0].kicker_recharge = 0.05;
  EXPECT_NE(state_hash(b), h);
  State c = a;
  c.rng.next();
  EXPECT_NE(state_hash(c), h);
  State d = a;
  place_ball(m, d, {0, 1e-12});
  EXPECT_NE(state_hash(d), h);
}

}  // namespace
}  // namespace sslrl::sim
