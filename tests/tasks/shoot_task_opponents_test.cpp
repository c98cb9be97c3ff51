// The shooting task with a goalkeeper, a rolling ball or a pass receiver (Experiments 2-9).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>

#include "sim/step.hpp"
#include "task_test_util.hpp"
#include "tasks/shoot_task.hpp"

namespace sslrl::tasks {
namespace {

using testing::episode_with;
using testing::find_action;

constexpr double kPi = 3.14159265358979323846;

ShootTaskConfig base_config() {
  ShootTaskConfig c;
  c.decision_steps = 15;
  c.max_decisions = 32;
  c.speeds = {0.25, 0.75, 1.5};
  c.omegas = {-2.0, -0.6, 0.0, 0.6, 2.0};
  return c;
}

// Puts the ball still at `ball` and the agent 0.3 m behind it on the line to `aim`, facing it.
void line_up(sim::State& w, sim::Vec2 ball, sim::Vec2 aim) {
  const sim::Vec2 u = (aim - ball) / sim::norm(aim - ball);
  w.ball.pos = ball;
  w.ball.vel = {};
  w.ball.roll_speed = 0.0;
  w.robots[ShootTask::kAgent].pos = ball - u * 0.3;
  w.robots[ShootTask::kAgent].heading = std::atan2(u.y, u.x);
  w.robots[ShootTask::kAgent].vel = {};
}

rl::Transition drive_forward(const ShootTask& task, ShootEpisode& e) {
  const int a = find_action(task, 0.0, 1.5, 0.0);
  EXPECT_GE(a, 0);
  rl::Transition t;
  for (int k = 0; k < 12 && !t.terminal; ++k) t = task.step(e, a);
  return t;
}

TEST(ShootTaskOpponents, AKeeperInTheShotsPathSavesIt) {
  ShootTaskConfig c = base_config();
  c.keeper.kind = skills::KeeperKind::static_spot;
  c.keeper_spot_y = {0.0, 0.0};
  const ShootTask task(c);
  ShootEpisode s = task.reset(1);
  ASSERT_EQ(s.world().num_robots, 2);
  EXPECT_EQ(s.world().robots[ShootTask::kOther].team, sim::Team::yellow);
  EXPECT_NEAR(s.world().robots[ShootTask::kOther].pos.y, 0.0, 1e-12);
  ShootEpisode saved = episode_with(task, 1, [](sim::State& w) { line_up(w, {2.0, 0.0}, {3.025, 0.0}); });
  EXPECT_EQ(drive_forward(task, saved).outcome, kSaved);
  // The same shot at the open gap scores.
  ShootEpisode g = episode_with(task, 1, [](sim::State& w) { line_up(w, {2.0, 0.0}, {3.025, 0.24}); });
  EXPECT_EQ(drive_forward(task, g).outcome, kGoal);
}

TEST(ShootTaskOpponents, OpenSegmentTargetIsTheCentreOfTheLargerGapTheAgentSees) {
  ShootTaskConfig c = base_config();
  c.keeper.kind = skills::KeeperKind::static_spot;
  c.keeper_spot_y = {0.2, 0.2};
  c.target_mode = TargetMode::open_segment;
  const ShootTask task(c);
  const ShootPlan p = task.plan(task.view(task.reset(4)));
  // Gaps: [-0.35, 0.2 - 0.09] (0.46 m) and [0.29, 0.35]: the aim is the first's centre.
  EXPECT_NEAR(p.target.y, 0.5 * (-0.35 + 0.11), 1e-6);
  EXPECT_NEAR(p.target.x, 3.025, 1e-12);
}

TEST(ShootTaskOpponents, FarCornerIsOnTheSideAwayFromTheKeeper) {
  ShootTaskConfig c = base_config();
  c.keeper.kind = skills::KeeperKind::dynamic;
  c.target_mode = TargetMode::far_corner;
  c.ball_y = {0.4, 1.2};  // the ball left of centre: the dynamic keeper leans left
  const ShootTask task(c);
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const ShootEpisode e = task.reset(seed);
    ASSERT_GT(e.world().robots[ShootTask::kOther].pos.y, 0.0);
    EXPECT_NEAR(task.plan(task.view(e)).target.y, -(0.35 - c.corner_margin), 1e-12);
  }
}

TEST(ShootTaskOpponents, BestGapTargetIsWhereTheKeeperCannotReach) {
  ShootTaskConfig c = base_config();
  c.keeper.kind = skills::KeeperKind::dynamic;
  c.target_mode = TargetMode::best_gap;
  c.ball_y = {0.4, 1.2};
  const ShootTask task(c);
  const skills::AimParams aim;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const ShootPlan p = task.plan(task.view(task.reset(seed)));
    perception::RobotBelief k;
    k.valid = true;
    k.pos = p.world.robots[ShootTask::kOther].pos;
    k.vel = p.world.robots[ShootTask::kOther].vel;
    const sim::Model& m = task.agent_model();
    const double chosen = skills::keeper_margin(m, p.world.ball.pos, c.kick_speed, p.target, k, aim.reaction_time);
    // No aim inside the posts passes farther outside the keeper's reach (up to "enough").
    for (double y = -0.31; y <= 0.31; y += 0.01) {
      const double other = skills::keeper_margin(m, p.world.ball.pos, c.kick_speed, {3.025, y}, k, aim.reaction_time);
      EXPECT_GE(std::min(chosen, aim.enough_margin) + 0.005, std::min(other, aim.enough_margin)) << "seed " << seed << " y " << y;
    }
  }
}

TEST(ShootTaskOpponents, TheFairBaselineKeepsItsAimWhileTheKeepersBeliefWobblesAcrossTheCentre) {
  // A shot from 1.5 m out, the keeper in the middle of the goal, its believed y a few mm either
  // side of the centre from frame to frame. The best gap alone would flip from post to post;
  // the baseline keeps its side until the other is switch_margin better.
  ShootTaskConfig c = base_config();
  c.keeper.kind = skills::KeeperKind::competitive;
  c.target_mode = TargetMode::best_gap;
  c.kick_speed = 6.5;
  c.handcoded.kick_speed = 6.5;
  const ShootTask task(c);
  const ShootEpisode e = episode_with(task, 1, [](sim::State& w) {
    line_up(w, {1.5, 0.0}, {3.025, 0.0});
    w.robots[ShootTask::kOther].pos = {2.905, 0.0};
  });
  AgentView v = task.view(e);
  perception::RobotBelief* k = nullptr;
  for (perception::RobotBelief& r : v.belief.robots) {
    if (r.valid && r.team == sim::Team::yellow) k = &r;
  }
  ASSERT_NE(k, nullptr);
  HandcodedAgent agent(task);
  int flips = 0, unkept_flips = 0;
  double side = 0.0, best_side = 0.0;
  for (int frame = 0; frame < 20; ++frame) {
    k->pos.y = frame % 2 == 0 ? 0.004 : -0.004;
    k->vel = {};
    agent(v);
    const double s = agent.aim().y > 0.0 ? 1.0 : -1.0;
    if (side != 0.0 && s != side) ++flips;
    side = s;
    const double b = skills::best_gap_target(task.agent_model(), v.belief.ball.pos, 6.5, k, c.aim).y > 0.0 ? 1.0 : -1.0;
    if (best_side != 0.0 && b != best_side) ++unkept_flips;
    best_side = b;
  }
  EXPECT_EQ(flips, 0);
  EXPECT_GT(unkept_flips, 10) << "the best gap alone does not flip: the test shows nothing";
}

// The plan's reward for driving straight on at the ball until the episode ends, with the
// dynamic keeper at `keeper_y` on its line.
rl::Transition predicted_shot(const ShootTask& task, sim::Vec2 ball, sim::Vec2 aim, double keeper_y) {
  const ShootEpisode e = episode_with(task, 1, [&](sim::State& w) {
    line_up(w, ball, aim);
    w.robots[ShootTask::kOther].pos.y = keeper_y;
  });
  ShootPlan p = task.plan(task.view(e));
  const int a = find_action(task, 0.0, 1.5, 0.0);
  rl::Transition t;
  for (int k = 0; k < 12 && !t.terminal; ++k) t = task.predict(p, a);
  return t;
}

TEST(ShootTaskOpponents, AShotTheAssumedKeeperReachesIsWorthLittleAndOnePastItMuch) {
  ShootTaskConfig c = base_config();
  c.keeper.kind = skills::KeeperKind::dynamic;
  c.opponent_model = OpponentModel::ball_goal_line;
  c.shaping_weight = 0.0;
  const ShootTask task(c);
  // Straight at the goal centre, the keeper on the ball-goal line: saved.
  const rl::Transition at = predicted_shot(task, {2.0, 0.0}, {3.025, 0.0}, 0.0);
  EXPECT_EQ(at.outcome, kSaved);
  EXPECT_LT(at.reward, 0.05);
  // From far out to the side at the opposite corner, 6.5 m/s: the keeper cannot get there.
  c.kick_speed = 6.5;
  const ShootTask fast(c);
  const rl::Transition past = predicted_shot(fast, {1.6, 0.9}, {3.025, -0.28}, 0.12);
  EXPECT_EQ(past.outcome, kGoal);
  EXPECT_GT(past.reward, 0.5);
}

// Every look-ahead prediction against a keeper the agent assumes to move (to the ball-goal
// line, or intercepting, with a still and a rolling ball), action by action in order and again
// in reverse, over several decisions of several episodes: outcomes, rewards and the predicted
// states keep the bits recorded before predict() shared the keeper's free path between a
// plan's clones (OtherPath in shoot_task.cpp). A wrong command taken from that path, or one
// taken where the clone's keeper or ball is elsewhere, changes the digest.
TEST(ShootTaskOpponents, KeeperPredictionsKeepTheirRecordedBits) {
  auto digest_of = [](const ShootTask& task) {
    std::uint64_t h = 1469598103934665603ULL;
    auto mix = [&](std::uint64_t v) { h = (h ^ v) * 1099511628211ULL; };
    const int na = task.num_actions();
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      ShootEpisode e = task.reset(seed);
      for (int d = 0; d < 8 && e.outcome() == kNone; ++d) {
        const ShootPlan plan = task.plan(task.view(e));
        for (int pass = 0; pass < 2; ++pass) {
          for (int k = 0; k < na; ++k) {
            ShootPlan clone = plan;
            const rl::Transition t = task.predict(clone, pass == 0 ? k : na - 1 - k);
            mix(std::bit_cast<std::uint64_t>(t.reward));
            mix(static_cast<std::uint64_t>(t.outcome) * 2 + (t.terminal ? 1 : 0));
            mix(sim::state_hash(clone.world));
          }
        }
        task.step(e, (d * 37 + static_cast<int>(seed)) % na);
      }
    }
    return h;
  };
  ShootTaskConfig c = base_config();
  c.keeper.kind = skills::KeeperKind::dynamic;
  c.opponent_model = OpponentModel::ball_goal_line;
  c.target_mode = TargetMode::best_gap;
  EXPECT_EQ(digest_of(ShootTask(c)), 5832619643043586475ULL) << "still ball, ball-goal line";
  c.keeper.kind = skills::KeeperKind::competitive;
  c.opponent_model = OpponentModel::intercept;
  c.ball_speed = {1.0, 2.0};
  c.rho = 0.75;
  c.lead_target = true;
  EXPECT_EQ(digest_of(ShootTask(c)), 15286486076409237491ULL) << "rolling ball, intercepting";
}

TEST(ShootTaskOpponents, TheKeeperReactsItsDelayLaterThanTheAgentSees) {
  // The keeper's frames reach its software keeper_delay_ms after the agent's: a kicked ball
  // moves the keeper that much later.
  ShootTaskConfig c = base_config();
  c.keeper.kind = skills::KeeperKind::competitive;
  c.target_mode = TargetMode::far_corner;
  std::vector<int> reaction;
  for (const int ms : {0, 50, 100}) {
    c.keeper_delay_ms = ms;
    const ShootTask task(c);
    ShootEpisode e = episode_with(task, 2, [](sim::State& w) {
      line_up(w, {1.5, 0.0}, {3.025, 0.25});
      w.robots[ShootTask::kOther].pos = {2.905, 0.0};
      w.robots[ShootTask::kOther].vel = {};
    });
    int first = -1, step = 0;
    const FrameObserver watch = [&](const sim::State& w, const sim::StepEvents&) {
      ++step;
      if (first < 0 && std::abs(w.robots[ShootTask::kOther].vel.y) > 0.2) first = step;
    };
    const int a = find_action(task, 0.0, 1.5, 0.0);
    for (int k = 0; k < 6 && e.outcome() == kNone; ++k) task.step(e, a, watch);
    reaction.push_back(first);
  }
  ASSERT_GT(reaction[0], 0);
  EXPECT_EQ(reaction[1], reaction[0] + 3);  // 50 ms at 60 Hz
  EXPECT_EQ(reaction[2], reaction[0] + 6);
}

TEST(ShootTaskOpponents, MovingBallRollsAcrossTheLineAtRhoTimesTheStartSpeed) {
  ShootTaskConfig c = base_config();
  c.ball_speed = {1.0, 2.0};
  c.rho = 0.75;
  c.ball_direction_deg = {30.0, 150.0};
  const ShootTask task(c);
  int slowed = 0;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const ShootEpisode e = task.reset(seed);
    const sim::BallState b = e.world().ball;
    const double speed = sim::norm(b.vel);
    EXPECT_LE(speed, 1.5 + 1e-12);
    if (speed < 0.75 - 1e-12) ++slowed;  // no direction kept it in play at the drawn speed
    // Left alone, the ball stops inside the field, 0.3 m clear of the lines.
    const sim::Vec2 stop = b.pos + b.vel / speed * sim::ball_stopping_distance(task.model().ball, b);
    EXPECT_LT(std::abs(stop.x), 0.5 * task.model().field.length - 0.3 + 1e-9);
    EXPECT_LT(std::abs(stop.y), 0.5 * task.model().field.width - 0.3 + 1e-9);
    EXPECT_DOUBLE_EQ(b.roll_speed, speed);  // rolling, not sliding
    const sim::Vec2 line = sim::Vec2{3.025, 0.0} - b.pos;
    const double angle = std::abs(sim::wrap_angle(std::atan2(b.vel.y, b.vel.x) - std::atan2(line.y, line.x)));
    EXPECT_GE(angle, 30.0 * kPi / 180.0 - 1e-9);
    EXPECT_LE(angle, 150.0 * kPi / 180.0 + 1e-9);
    // The agent's software has seen it roll: its belief has the ball's velocity.
    const AgentView v = task.view(e);
    EXPECT_NEAR(v.belief.ball.vel.x, b.vel.x, 0.05);
    EXPECT_NEAR(v.belief.ball.vel.y, b.vel.y, 0.05);
  }
  EXPECT_LT(slowed, 5);
}

TEST(ShootTaskOpponents, LeadShiftsTheAimAgainstTheBallsSidewaysMotion) {
  ShootTaskConfig c = base_config();
  c.ball_speed = {1.0, 1.0};
  c.lead_target = true;
  c.kick_speed = 5.0;
  const ShootTask task(c);
  ShootEpisode e = episode_with(task, 3, [](sim::State& w) {
    w.ball.pos = {1.0, 0.0};
    w.ball.vel = {0.0, 1.0};
    w.ball.roll_speed = 1.0;
    w.robots[0].pos = {0.5, -0.5};
  });
  const ShootPlan p = task.plan(task.view(e));
  const sim::Vec2 ball = p.world.ball.pos;
  const sim::Vec2 line = p.base_target - ball;
  const sim::Vec2 n = sim::perp(line / sim::norm(line));
  const double sideways = sim::dot(p.world.ball.vel, n);
  ASSERT_GT(sideways, 0.5);
  const sim::Vec2 want = p.base_target - n * (sideways * sim::norm(line) / 5.0);
  EXPECT_NEAR(p.target.x, want.x, 1e-12);
  EXPECT_NEAR(p.target.y, want.y, 1e-12);
  EXPECT_LT(p.target.y, p.base_target.y - 0.2);  // ball moving left: aim right of the target
}

TEST(ShootTaskOpponents, APassArrivingSlowlyIsReceivedAndAHardOneIsTooFast) {
  ShootTaskConfig c = base_config();
  c.target_mode = TargetMode::receiver;
  for (const double kick : {2.5, 6.5}) {
    c.kick_speed = kick;
    const ShootTask task(c);
    ShootEpisode e = episode_with(task, 7, [](sim::State& w) {
      w.robots[ShootTask::kOther].pos = {1.5, 0.5};
      line_up(w, {0.0, 0.5}, {1.5, 0.5});
    });
    ASSERT_EQ(e.world().num_robots, 2);
    EXPECT_EQ(e.world().robots[ShootTask::kOther].team, sim::Team::blue);
    const rl::Transition t = drive_forward(task, e);
    EXPECT_EQ(t.outcome, kick < 4.0 ? kGoal : kTooFast) << "kick " << kick;
    EXPECT_EQ(task.outcome_name(kGoal), "received");
  }
}

TEST(ShootTaskOpponents, APassSpeedRuleBringsTheBallAtTheArrivalSpeed) {
  ShootTaskConfig c = base_config();
  c.target_mode = TargetMode::receiver;
  c.pass_arrival_speed = 1.5;
  const ShootTask task(c);
  ShootEpisode e = episode_with(task, 7, [](sim::State& w) {
    w.robots[ShootTask::kOther].pos = {2.0, 0.5};
    line_up(w, {0.0, 0.5}, {2.0, 0.5});
  });
  const ShootPlan p = task.plan(task.view(e));
  const sim::BallState b{{}, {p.kick_speed, 0.0}, task.agent_model().ball.slide_to_roll_ratio * p.kick_speed};
  EXPECT_NEAR(sim::ball_speed_at_distance(task.agent_model().ball, b, 2.0 - c.receive_radius), 1.5, 0.01);
  EXPECT_EQ(drive_forward(task, e).outcome, kGoal);
}

TEST(ShootTaskOpponents, StateVariablesFollowTheExperiment) {
  ShootTaskConfig c = base_config();
  EXPECT_EQ(ShootTask(c).num_features(), 12);
  c.ball_speed = {1.0, 2.0};
  EXPECT_EQ(ShootTask(c).num_features(), 14);
  c.lead_target = true;
  EXPECT_EQ(ShootTask(c).num_features(), 15);
  c.keeper.kind = skills::KeeperKind::dynamic;
  c.target_mode = TargetMode::far_corner;
  const ShootTask task(c);
  EXPECT_EQ(task.num_features(), 17);
  EXPECT_EQ(task.feature_names().back(), "keeper_vy/v_max");
}

TEST(ShootTaskOpponents, InconsistentSetUpsAreRefusedWithTheReason) {
  ShootTaskConfig c = base_config();
  c.target_mode = TargetMode::far_corner;
  EXPECT_NE(c.validate().find("needs a goalkeeper"), std::string::npos);
  c.keeper.kind = skills::KeeperKind::dynamic;
  c.target_mode = TargetMode::open_segment;
  EXPECT_NE(c.validate().find("static"), std::string::npos);
  c = base_config();
  c.keeper.kind = skills::KeeperKind::dynamic;
  c.keeper_delay_ms = 250;
  EXPECT_NE(c.validate().find("keeper_delay_ms"), std::string::npos);
  c = base_config();
  c.target_mode = TargetMode::receiver;
  c.keeper.kind = skills::KeeperKind::static_spot;
  EXPECT_NE(c.validate().find("no goalkeeper"), std::string::npos);
  c = base_config();
  c.randomize.entries.push_back({sim::find_model_param("field", "length"), Range{5.0, 6.0}});
  EXPECT_NE(c.validate().find("not drawn"), std::string::npos);
}

}  // namespace
}  // namespace sslrl::tasks
