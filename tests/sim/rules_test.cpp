// Rules and events: goals (posts included), ball out, timeout.
#include <gtest/gtest.h>

#include <cmath>

#include "sim_test_util.hpp"

namespace sslrl::sim {
namespace {

using testing::count;
using testing::run;

TEST(Goal, StraightShotScoresOnce) {
  const Model m = make_model(FieldPreset::div_b);
  State s = make_state(1);
  place_ball(m, s, {3.0, 0.1}, {4.0, 0.0}, true);
  // Until the ball has bounced off the back of the goal and come to rest (out of it or not).
  const std::vector<Event> events = run(m, s, Commands{}, 600);
  ASSERT_EQ(count(events, EventType::goal), 1);
  EXPECT_EQ(count(events, EventType::ball_out), 0);
  for (const Event& e : events) {
    if (e.type == EventType::goal) {
      EXPECT_EQ(e.side, 1);
    }
  }
}

TEST(Goal, ShotGrazingInsideOfPostScores) {
  const Model m = make_model(FieldPreset::div_b);
  State s = make_state(1);
  const double g = 0.5 * m.field.goal_width;
  // The ball's edge overlaps the post's inner face by 3 mm: it touches the post, glances in.
  const double y = g - m.ball.radius + 0.003;
  place_ball(m, s, {3.0, y}, {4.0, 0.0}, true);
  const std::vector<Event> events = run(m, s, Commands{}, 180);
  EXPECT_GE(count(events, EventType::collision, CollisionKind::ball_goal), 1);
  EXPECT_EQ(count(events, EventType::goal), 1);
}

TEST(Goal, ShotHittingOutsideOfPostDoesNotScore) {
  const Model m = make_model(FieldPreset::div_b);
  State s = make_state(1);
  const double outer = 0.5 * m.field.goal_width + m.field.goal_wall_thickness;
  const double y = outer + m.ball.radius - 0.003;
  place_ball(m, s, {3.0, y}, {4.0, 0.0}, true);
  const std::vector<Event> events = run(m, s, Commands{}, 180);
  EXPECT_GE(count(events, EventType::collision, CollisionKind::ball_goal), 1);
  EXPECT_EQ(count(events, EventType::goal), 0);
}

TEST(Goal, OwnGoalSideIsReported) {
  const Model m = make_model(FieldPreset::thesis);
  State s = make_state(1);
  place_ball(m, s, {-2.0, 0.0}, {-4.0, 0.0}, true);
  const std::vector<Event> events = run(m, s, Commands{}, 180);
  ASSERT_EQ(count(events, EventType::goal), 1);
  for (const Event& e : events) {
    if (e.type == EventType::goal) {
      EXPECT_EQ(e.side, -1);
    }
  }
}

TEST(BallOut, OverTouchLineFiresOnceWithSideZero) {
  const Model m = make_model(FieldPreset::div_b);
  State s = make_state(1);
  place_ball(m, s, {0.0, 2.5}, {0.0, 1.5});
  const std::vector<Event> events = run(m, s, Commands{}, 240);
  ASSERT_EQ(count(events, EventType::ball_out), 1);
  for (const Event& e : events) {
    if (e.type == EventType::ball_out) {
      EXPECT_EQ(e.side, 0);
    }
  }
}

TEST(BallOut, OverGoalLineBesideGoalReportsSide) {
  const Model m = make_model(FieldPreset::div_b);
  State s = make_state(1);
  place_ball(m, s, {-3.5, 1.5}, {-3.0, 0.0}, true);
  const std::vector<Event> events = run(m, s, Commands{}, 240);
  ASSERT_GE(count(events, EventType::ball_out), 1);
  EXPECT_EQ(count(events, EventType::goal), 0);
  for (const Event& e : events) {
    if (e.type == EventType::ball_out) {
      EXPECT_EQ(e.side, -1);
      break;
    }
  }
}

TEST(Timeout, FiresOnceAtMaxSteps) {
  ModelParams p;
  p.timing.max_steps = 30;
  const Model m = make_model(p);
  State s = make_state(1);
  int fired_at = -1;
  int fired = 0;
  for (int i = 1; i <= 60; ++i) {
    if (step(m, s, Commands{}).has(EventType::timeout)) {
      ++fired;
      fired_at = i;
    }
  }
  EXPECT_EQ(fired, 1);
  EXPECT_EQ(fired_at, 30);
}

}  // namespace
}  // namespace sslrl::sim
