#include "skills/shoot.hpp"

#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <thread>
#include <vector>
#include <optional>

#include "eyes.hpp"
#include "sim/step.hpp"
#include "skills/aim.hpp"

namespace sslrl::skills {
namespace {

constexpr perception::RobotId kMe{sim::Team::blue, 0};

// Plays the shooter at 60 Hz from what its cameras show until a kick or `steps`; returns the
// kick event if any.
std::optional<sim::Event> play(const sim::Model& m, sim::State& s, sim::Vec2 target, int steps,
                               bool* touched_without_kick, ShootParams params = {}) {
  Shooter shooter(params);
  testing::Eyes eyes;
  for (int i = 0; i < steps; ++i) {
    const perception::Belief b = eyes.look(m, s);
    sim::Commands c;
    c.robot[0] = shooter.command(m, b, kMe, target);
    const sim::StepEvents ev = sim::step(m, s, c);
    for (const sim::Event& e : ev) {
      if (e.type == sim::EventType::kick) return e;
      if (e.collision == sim::CollisionKind::ball_robot) *touched_without_kick = true;
    }
  }
  return std::nullopt;
}

// A belief with the ball and the shooter exactly where given.
perception::Belief belief(sim::Vec2 ball, sim::Vec2 me, double heading) {
  perception::Belief b;
  b.ball.valid = true;
  b.ball.pos = ball;
  perception::RobotBelief& r = b.robots[static_cast<std::size_t>(perception::Belief::slot(kMe.team, kMe.id))];
  r.valid = true;
  r.pos = me;
  r.heading = heading;
  return b;
}

TEST(Shoot, GoesAroundTheBallAndKicksTowardTheTargetAtTheLegalMaximum) {
  const sim::Model m = sim::make_model(sim::FieldPreset::thesis);
  // The robot starts in front of the ball (between ball and goal), facing away.
  sim::State s = sim::make_state(1);
  sim::add_robot(s, sim::Team::blue, 0, {1.8, 0.1}, 3.0);
  sim::place_ball(m, s, {1.0, 0.0});
  const sim::Vec2 target{3.025, 0.0};
  bool touched = false;
  const auto kick = play(m, s, target, 600, &touched);
  ASSERT_TRUE(kick.has_value());
  EXPECT_FALSE(touched);
  const sim::Vec2 dir = s.ball.vel / sim::norm(s.ball.vel);
  const sim::Vec2 want = (target - kick->where) / sim::norm(target - kick->where);
  EXPECT_GT(sim::dot(dir, want), std::cos(0.05));
  EXPECT_NEAR(kick->speed, 6.5, 0.05);
}

TEST(Shoot, ReportsItsPhase) {
  const sim::Model m = sim::make_model(sim::FieldPreset::thesis);
  Shooter shooter;
  shooter.command(m, belief({1.0, 0.0}, {0.5, 0.0}, 0.0), kMe, {3.025, 0.0});
  EXPECT_EQ(shooter.phase(), Shooter::kStrike);  // behind, aligned, on the line
  shooter.reset();
  shooter.command(m, belief({1.0, 0.0}, {0.5, 0.0}, 1.0), kMe, {3.025, 0.0});
  EXPECT_EQ(shooter.phase(), Shooter::kStage);  // behind but not facing the target
  shooter.command(m, belief({1.0, 0.0}, {1.5, 0.0}, 1.0), kMe, {3.025, 0.0});
  EXPECT_EQ(shooter.phase(), Shooter::kGoAround);  // in front of the ball
}

TEST(Shoot, HysteresisRidesOutOneBadFrame) {
  // Striking, then one frame as jittery as grSim's (2.4 cm, 0.045 rad off): the shooter with
  // hysteresis keeps striking; without it, it drops back to staging.
  const sim::Model m = sim::make_model(sim::FieldPreset::thesis);
  const sim::Vec2 ball{1.0, 0.0}, target{3.025, 0.0};
  for (const bool hysteresis : {true, false}) {
    ShootParams p;
    p.hysteresis = hysteresis;
    Shooter shooter(p);
    shooter.command(m, belief(ball, {0.85, 0.0}, 0.0), kMe, target);
    ASSERT_EQ(shooter.phase(), Shooter::kStrike);
    const sim::RobotCommand c = shooter.command(m, belief(ball, {0.85, 0.024}, 0.045), kMe, target);
    if (hysteresis) {
      EXPECT_EQ(shooter.phase(), Shooter::kStrike);
      EXPECT_EQ(c.kick, sim::KickMode::auto_kick);
    } else {
      EXPECT_EQ(shooter.phase(), Shooter::kStage);
    }
    // A robot clearly off the line leaves the strike either way.
    shooter.command(m, belief(ball, {0.85, 0.08}, 0.0), kMe, target);
    EXPECT_NE(shooter.phase(), Shooter::kStrike);
  }
}

TEST(Shoot, WithoutTheBallInItsBeliefItStandsStill) {
  const sim::Model m = sim::make_model(sim::FieldPreset::thesis);
  perception::Belief b = belief({1.0, 0.0}, {0.5, 0.0}, 0.0);
  b.ball.valid = false;
  Shooter shooter;
  const sim::RobotCommand c = shooter.command(m, b, kMe, {3.0, 0.0});
  EXPECT_EQ(sim::norm(c.velocity), 0.0);
}

TEST(Aim, ReachMatchesConstantAccelerationUpToTopSpeed) {
  // From rest at 4 m/s^2, top speed 3.5 m/s: 0.5 a t^2 until 0.875 s, then 3.5 m/s.
  EXPECT_NEAR(reach(0.0, 0.5, 4.0, 3.5, +1), 0.5, 1e-12);
  EXPECT_NEAR(reach(0.0, 0.5, 4.0, 3.5, -1), -0.5, 1e-12);
  EXPECT_NEAR(reach(0.0, 1.875, 4.0, 3.5, +1), 0.5 * 4.0 * 0.875 * 0.875 + 3.5, 1e-12);
  // Moving at 1 m/s toward -: reaching + first has to brake.
  EXPECT_NEAR(reach(-1.0, 0.5, 4.0, 3.5, +1), -0.5 + 0.5, 1e-12);
}

TEST(Aim, BestGapIsAwayFromTheKeeperAndTheCentreWithoutOne) {
  const sim::Model m = sim::make_model(sim::FieldPreset::thesis);
  const double goal_x = 0.5 * m.field.length;
  const sim::Vec2 ball{1.5, 0.0};
  EXPECT_EQ(best_gap_target(m, ball, 6.5, nullptr), (sim::Vec2{goal_x, 0.0}));
  perception::RobotBelief k;
  k.valid = true;
  k.pos = {goal_x - 0.12, 0.15};
  const sim::Vec2 t = best_gap_target(m, ball, 6.5, &k);
  EXPECT_LT(t.y, -0.1);  // the far side
  EXPECT_GE(t.y, -(0.5 * m.field.goal_width - AimParams{}.post_margin) - 1e-12);
  // The margin it reports is positive there and negative at the keeper.
  EXPECT_GT(keeper_margin(m, ball, 6.5, t, k, 0.0), keeper_margin(m, ball, 6.5, {goal_x, 0.15}, k, 0.0));
  EXPECT_LT(keeper_margin(m, ball, 6.5, {goal_x, 0.15}, k, 0.0), 0.0);
  // A keeper running toward -y makes the +y side the gap.
  k.pos.y = 0.0;
  k.vel = {0.0, -0.5};
  EXPECT_GT(best_gap_target(m, ball, 6.5, &k).y, 0.1);
}

TEST(Aim, KeeperMarginsGiveKeeperMarginsBitsForEveryAim) {
  sim::Model m = sim::make_model(sim::FieldPreset::thesis);
  const double goal_x = 0.5 * m.field.length;
  std::mt19937_64 rng(7);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  int finite = 0, infinite = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    // A ball without a sliding phase, and one that never stops rolling (the scalar path).
    m.ball.sliding_deceleration = trial % 13 == 0 ? 0.0 : 3.43;
    m.ball.rolling_deceleration = trial % 29 == 0 ? 0.0 : 0.49;
    const sim::Vec2 ball{uniform(-4.0, goal_x + 0.1), uniform(-2.5, 2.5)};
    perception::RobotBelief k;
    k.valid = true;
    k.pos = {trial % 7 == 0 ? uniform(-4.0, goal_x) : goal_x - uniform(0.0, 0.5), uniform(-0.8, 0.8)};
    k.vel = {uniform(-1.0, 1.0), uniform(-4.5, 4.5)};  // faster than the robot's top speed too
    const double kick = trial % 9 == 0 ? 0.0 : uniform(0.2, 8.0);
    const double reaction = trial % 3 == 0 ? 0.0 : uniform(0.0, 1.5);
    const int n = 1 + trial % 37;
    std::vector<double> ys(static_cast<std::size_t>(n)), got(static_cast<std::size_t>(n));
    for (double& y : ys) y = uniform(-0.6, 0.6);
    aim_detail::keeper_margins(m, ball, kick, goal_x, ys.data(), n, k, reaction, got.data());
    for (int i = 0; i < n; ++i) {
      const double want = keeper_margin(m, ball, kick, {goal_x, ys[static_cast<std::size_t>(i)]}, k, reaction);
      ASSERT_EQ(std::bit_cast<std::uint64_t>(got[static_cast<std::size_t>(i)]), std::bit_cast<std::uint64_t>(want))
          << "trial " << trial << " aim " << i << ": " << got[static_cast<std::size_t>(i)] << " vs " << want;
      (std::isfinite(want) ? finite : infinite) += 1;
    }
  }
  // Shots the keeper meets and shots that stop short of it or have no keeper in the way.
  EXPECT_GT(finite, 20000);
  EXPECT_GT(infinite, 5000);
}

// best_gap_target as first written: every candidate's margin, the first best score kept.
sim::Vec2 plain_scan_target(const sim::Model& model, sim::Vec2 ball, double kick_speed,
                            const perception::RobotBelief& keeper, const AimParams& p) {
  const double goal_x = 0.5 * model.field.length;
  const double half = std::max(0.0, 0.5 * model.field.goal_width - p.post_margin);
  sim::Vec2 best{goal_x, 0.0};
  double best_score = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < p.candidates; ++i) {
    const double y = -half + 2.0 * half * i / (p.candidates - 1);
    const double m = keeper_margin(model, ball, kick_speed, {goal_x, y}, keeper, p.reaction_time);
    const double score = std::min(m, p.enough_margin) - 1e-3 * std::abs(y);
    if (score > best_score) {
      best_score = score;
      best = {goal_x, y};
    }
  }
  return best;
}

TEST(Aim, BestGapGivesThePlainScansAimBitForBit) {
  const sim::Model m = sim::make_model(sim::FieldPreset::thesis);
  const double goal_x = 0.5 * m.field.length;
  std::mt19937_64 rng(13);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  int safe = 0, unsafe = 0, symmetric = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    AimParams p;
    p.candidates = 2 + trial % 40;
    p.post_margin = trial % 3 == 0 ? 0.02 : 0.04;
    p.enough_margin = std::array{0.1, 0.0, 0.3, 1e-3}[static_cast<std::size_t>(trial / 7 % 4)];
    p.reaction_time = trial % 5 == 0 ? 0.1 : 0.0;
    const sim::Vec2 ball{uniform(-3.0, goal_x), trial % 11 == 0 ? 0.0 : uniform(-2.0, 2.0)};
    perception::RobotBelief k;
    k.valid = true;
    k.pos = {goal_x - uniform(0.0, trial % 4 == 0 ? 6.0 : 0.6), trial % 11 == 0 ? 0.0 : uniform(-0.7, 0.7)};
    k.vel = trial % 11 == 0 ? sim::Vec2{} : sim::Vec2{uniform(-1.0, 1.0), uniform(-2.5, 2.5)};
    const double kick = trial % 17 == 0 ? 0.0 : uniform(0.5, 8.0);
    const sim::Vec2 want = plain_scan_target(m, ball, kick, k, p);
    const sim::Vec2 got = best_gap_target(m, ball, kick, &k, p);
    ASSERT_EQ(std::bit_cast<std::uint64_t>(got.x), std::bit_cast<std::uint64_t>(want.x)) << "trial " << trial;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(got.y), std::bit_cast<std::uint64_t>(want.y)) << "trial " << trial;
    const double margin = keeper_margin(m, ball, kick, want, k, p.reaction_time);
    (margin >= p.enough_margin ? safe : unsafe) += 1;
    if (ball.y == 0.0 && k.pos.y == 0.0 && k.vel.y == 0.0) symmetric += 1;
  }
  // Both kinds of situation, and mirror-image ones (equal scores on both sides, where the
  // first candidate must win), were tried.
  EXPECT_GT(safe, 2000);
  EXPECT_GT(unsafe, 2000);
  EXPECT_GT(symmetric, 1000);
}

// pass_kick_speed() remembers its last answer per thread: asked again, or after a change of
// any input (the distance, the speeds, the ball's friction), it gives what a thread that never
// asked before works out.
TEST(Aim, PassSpeedGivesAFreshAnswersBitsWhateverWasAskedBefore) {
  sim::Model m = sim::make_model(sim::FieldPreset::thesis);
  auto fresh = [](const sim::Model& model, double d, double arrive, double top) {
    double v = 0.0;
    std::thread([&] { v = pass_kick_speed(model, d, arrive, top); }).join();
    return v;
  };
  struct Ask {
    double distance, arrive, top, sliding, rolling, ratio;
  };
  const std::vector<Ask> asks = {{2.0, 1.0, 6.5, 3.43, 0.49, 5.0 / 7.0}, {2.0, 1.0, 6.5, 3.43, 0.49, 5.0 / 7.0},
                                 {2.5, 1.0, 6.5, 3.43, 0.49, 5.0 / 7.0}, {2.5, 1.2, 6.5, 3.43, 0.49, 5.0 / 7.0},
                                 {2.5, 1.2, 5.0, 3.43, 0.49, 5.0 / 7.0}, {2.5, 1.2, 5.0, 2.9, 0.49, 5.0 / 7.0},
                                 {2.5, 1.2, 5.0, 2.9, 0.6, 5.0 / 7.0},  {2.5, 1.2, 5.0, 2.9, 0.6, 0.6},
                                 {2.5, 1.2, 5.0, 2.9, 0.6, 0.6},        {0.0, 1.2, 5.0, 2.9, 0.6, 0.6}};
  auto model_of = [&](const Ask& a) {
    sim::Model x = m;
    x.ball.sliding_deceleration = a.sliding;
    x.ball.rolling_deceleration = a.rolling;
    x.ball.slide_to_roll_ratio = a.ratio;
    return x;
  };
  for (std::size_t i = 0; i < asks.size(); ++i) {
    const Ask& a = asks[i];
    const double want = fresh(model_of(a), a.distance, a.arrive, a.top);
    const double got = pass_kick_speed(model_of(a), a.distance, a.arrive, a.top);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(got), std::bit_cast<std::uint64_t>(want)) << "ask " << i;
    if (i > 0 && std::memcmp(&a, &asks[i - 1], sizeof(Ask)) != 0) {
      // Each change of an input changes the answer here, so a stale answer would show.
      const Ask& b = asks[i - 1];
      EXPECT_NE(want, fresh(model_of(b), b.distance, b.arrive, b.top)) << "ask " << i;
    }
  }
}

TEST(Aim, PassSpeedBringsTheBallToTheReceiverAtTheAskedSpeed) {
  const sim::Model m = sim::make_model(sim::FieldPreset::thesis);
  for (const double d : {0.5, 1.5, 3.0}) {
    const double v0 = pass_kick_speed(m, d, 1.5, 6.5);
    const sim::BallState b{{}, {v0, 0.0}, m.ball.slide_to_roll_ratio * v0};
    EXPECT_NEAR(sim::ball_speed_at_distance(m.ball, b, d), 1.5, 1e-6) << d;
  }
  // Too far to arrive that fast: the maximum.
  EXPECT_DOUBLE_EQ(pass_kick_speed(m, 100.0, 1.5, 6.5), 6.5);
}

}  // namespace
}  // namespace sslrl::skills
