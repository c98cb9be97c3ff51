#include "sim/step.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <ostream>

#include "sim/rng.hpp"

#include "sim_test_util.hpp"

namespace sslrl::sim {
namespace {

TEST(Step, AdvancesTheClockByOneControlStep) {
  const Model m = make_model(FieldPreset::div_b);
  State s = make_state(1);
  place_ball(m, s, {0, 0}, {1.0, 0.0});
  step(m, s, Commands{});
  EXPECT_EQ(s.step, 1u);
  EXPECT_GT(s.ball.pos.x, 0.0);
}

TEST(Step, EventsRepeatingWithinAStepAreRecordedOnce) {
  const Model m = make_model(FieldPreset::div_b);
  State s = make_state(1);
  add_robot(s, Team::blue, 0, {0.0, 0.0}, 0.0);
  // Ball squeezed between the robot's flank and nothing: the robot pushes it for a while.
  place_ball(m, s, {0.0, 0.0 + m.robot.radius + m.ball.radius + 0.001}, {});
  Commands c;
  c.robot[0].velocity = {0.0, 3.0};
  for (int i = 0; i < 30; ++i) {
    const StepEvents ev = step(m, s, c);
    int touches = 0;
    for (const Event& e : ev) touches += e.collision == CollisionKind::ball_robot;
    EXPECT_LE(touches, 1);
  }
}

TEST(Step, BallAtRestNearNothingStaysPut) {
  const Model m = make_model(FieldPreset::div_b);
  State s = make_state(1);
  place_ball(m, s, {1.0, -1.0}, {});
  for (int i = 0; i < 100; ++i) EXPECT_EQ(step(m, s, Commands{}).size(), 0);
  EXPECT_EQ(s.ball.pos, (Vec2{1.0, -1.0}));
}


// ---------------------------------------------------------------------------------------
// Pinned histories. The values were recorded by running these scenes on the simulator as it
// was before the step got its broad phase and its shortcuts (commit d958513): a changed bit
// anywhere in a trajectory or an event changes the digest. The scenes are made to exercise
// what the shortcuts skip: crowds where robots push each other around (the robot-robot broad
// phase and its fallback when a pile-up pushes robots far), a ball at rest and a ball at the
// goal posts and walls (the sleeping ball, the goal segments of the near goal only) and
// robots driving at full speed (the square-root-free limits).

// FNV-1a over 64-bit words, like state_hash.
struct Digest {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  void word(std::uint64_t w) {
    for (int i = 0; i < 8; ++i) {
      h ^= (w >> (8 * i)) & 0xFFu;
      h *= 0x100000001b3ULL;
    }
  }
  void f64(double v) { word(std::bit_cast<std::uint64_t>(v)); }
  void events(const StepEvents& ev) {
    word(static_cast<std::uint64_t>(ev.size()));
    for (const Event& e : ev) {
      word(static_cast<std::uint64_t>(e.type) | (std::uint64_t{static_cast<std::uint8_t>(e.collision)} << 8) |
           (std::uint64_t{static_cast<std::uint8_t>(e.robot)} << 16) |
           (std::uint64_t{static_cast<std::uint8_t>(e.other)} << 24) |
           (std::uint64_t{static_cast<std::uint8_t>(e.side)} << 32) | (std::uint64_t{e.front} << 40));
      f64(e.where.x);
      f64(e.where.y);
      f64(e.speed);
      f64(e.offset);
    }
  }
};

struct History {
  std::uint64_t digest = 0;     // every step's state hash and events
  int robot_contacts = 0;       // robot-robot collision events
  int ball_robot = 0;           // collision events by kind
  int ball_wall = 0;
  int ball_goal = 0;
  int kicks = 0;
};

void tally(History& h, const StepEvents& ev) {
  for (const Event& e : ev) {
    if (e.type == EventType::kick) ++h.kicks;
    if (e.collision == CollisionKind::robot_robot) ++h.robot_contacts;
    if (e.collision == CollisionKind::ball_robot) ++h.ball_robot;
    if (e.collision == CollisionKind::ball_wall) ++h.ball_wall;
    if (e.collision == CollisionKind::ball_goal) ++h.ball_goal;
  }
}

// One step of a pinned scene: its state hash and events into the digest, its events counted.
void record_step(const Model& m, State& s, const Commands& c, Digest& d, History& h) {
  const StepEvents ev = step(m, s, c);
  d.word(state_hash(s));
  d.events(ev);
  tally(h, ev);
}

// `per_team` robots a side packed 0.25 m apart around the centre, all driving at the
// ball (or the centre when `pile_up`) at up to full speed, turning, with auto-kick, new
// commands every 20 steps; the ball is put back at a random spot every 300 steps.
History crowd_history(FieldPreset field, int per_team, int steps, bool pile_up, std::uint64_t seed,
                      int substeps = 4) {
  ModelParams params;
  params.field = field_preset(field);
  params.timing.substeps = substeps;
  const Model m = make_model(params);
  State s = make_state(seed);
  for (int i = 0; i < per_team; ++i) {
    add_robot(s, Team::blue, i, {-0.2 - 0.25 * (i % 4), -0.6 + 0.25 * (i / 4)}, 0.0);
    add_robot(s, Team::yellow, i, {0.2 + 0.25 * (i % 4), -0.6 + 0.25 * (i / 4)}, 3.0);
  }
  place_ball(m, s, {0.0, 0.1}, {});
  Rng cmd_rng = Rng::from_seed(seed ^ 0xBADC0FFEULL);
  Commands c;
  Digest d;
  History h;
  for (int k = 0; k < steps; ++k) {
    if (k % 20 == 0) {
      for (int i = 0; i < s.num_robots; ++i) {
        const Vec2 goal = pile_up ? Vec2{} : s.ball.pos;
        Vec2 to = goal - s.robots[i].pos;
        const double len = norm(to);
        if (len > 0.0) to = to / len;
        const double speed = cmd_rng.uniform(0.5, 4.5);  // above the limit now and then
        c.robot[i].velocity = to * speed + Vec2{cmd_rng.uniform(-0.5, 0.5), cmd_rng.uniform(-0.5, 0.5)};
        c.robot[i].omega = cmd_rng.uniform(-12, 12);
        c.robot[i].frame = cmd_rng.uniform() < 0.2 ? VelocityFrame::robot : VelocityFrame::field;
        c.robot[i].kick = cmd_rng.uniform() < 0.6 ? KickMode::auto_kick : KickMode::none;
        c.robot[i].kick_speed = cmd_rng.uniform(1, 6.5);
      }
    }
    if (k % 300 == 299) place_ball(m, s, {cmd_rng.uniform(-2, 2), cmd_rng.uniform(-1.5, 1.5)}, {});
    record_step(m, s, c, d, h);
  }
  h.digest = d.h;
  return h;
}

// One robot (and a second when `keeper`) chasing a ball placed near one goal or the other,
// half of the time at rest, half of the time rolling at the posts, the goal walls or the
// corner walls; the robot kicks it now and then.
History goal_mouth_history(bool keeper, int steps, std::uint64_t seed) {
  const Model m = make_model(FieldPreset::div_b);
  State s = make_state(seed);
  add_robot(s, Team::blue, 0, {3.5, 0.5}, 0.0);
  if (keeper) add_robot(s, Team::yellow, 0, {4.3, 0.0}, 3.0);
  Rng cmd_rng = Rng::from_seed(seed ^ 0x5EEDULL);
  Commands c;
  Digest d;
  History h;
  for (int k = 0; k < steps; ++k) {
    if (k % 120 == 0) {
      const double side = cmd_rng.uniform() < 0.5 ? -1.0 : 1.0;
      const double y_range = cmd_rng.uniform() < 0.7 ? 1.0 : 3.2;  // mostly at the goal mouth
      const Vec2 at{side * cmd_rng.uniform(3.8, 4.8), cmd_rng.uniform(-y_range, y_range)};
      const bool rolling = cmd_rng.uniform() < 0.5;
      const Vec2 vel = rolling ? Vec2{side * cmd_rng.uniform(0.5, 5.0), cmd_rng.uniform(-2, 2)} : Vec2{};
      place_ball(m, s, at, vel, cmd_rng.uniform() < 0.5);
    }
    if (k % 15 == 0) {
      for (int i = 0; i < s.num_robots; ++i) {
        Vec2 to = s.ball.pos - s.robots[i].pos;
        const double len = norm(to);
        if (len > 0.0) to = to / len;
        c.robot[i].velocity = to * cmd_rng.uniform(0.0, 4.0);
        c.robot[i].omega = cmd_rng.uniform(-6, 6);
        c.robot[i].kick = cmd_rng.uniform() < 0.3 ? KickMode::auto_kick
                          : cmd_rng.uniform() < 0.3 ? KickMode::kick_now
                                                    : KickMode::none;
        c.robot[i].kick_speed = cmd_rng.uniform(0.5, 6.5);
      }
    }
    record_step(m, s, c, d, h);
  }
  h.digest = d.h;
  return h;
}

// `robots` robots thrown into a 1 m square every 50 steps, most of them overlapping, some
// deeply (a teleport, as a test or a task reset may do): a single pass pushes robots farther
// than the broad phase's margin, and it must fall back to all pairs.
History scramble_history(int robots, int steps, std::uint64_t seed) {
  const Model m = make_model(FieldPreset::div_a);
  State s = make_state(seed);
  for (int i = 0; i < robots; ++i) add_robot(s, i % 2 == 0 ? Team::blue : Team::yellow, i / 2, {}, 0.0);
  place_ball(m, s, {0.0, 0.0}, {});
  Rng rng = Rng::from_seed(seed ^ 0x5C7A3B1EULL);
  Commands c;
  Digest d;
  History h;
  for (int k = 0; k < steps; ++k) {
    if (k % 50 == 0) {
      const Vec2 corner{rng.uniform(-5, 4), rng.uniform(-4, 3)};
      for (int i = 0; i < s.num_robots; ++i) {
        s.robots[i].pos = corner + Vec2{rng.uniform(0, 1), rng.uniform(0, 1)};
        s.robots[i].vel = {rng.uniform(-2, 2), rng.uniform(-2, 2)};
        c.robot[i].velocity = {rng.uniform(-3, 3), rng.uniform(-3, 3)};
        c.robot[i].omega = rng.uniform(-5, 5);
      }
      place_ball(m, s, corner + Vec2{0.5, 0.5}, {});
    }
    record_step(m, s, c, d, h);
  }
  h.digest = d.h;
  return h;
}

// `robots` robots spread over the open field, driving at the ball or in a random direction
// (now and then in the robot frame) at up to 3.5 m/s and turning, some with auto-kick or kick-now, new commands
// every 30 steps; every 200 steps the ball is put at a random spot, rolling or sliding at up
// to 5 m/s. Most steps are free of contacts (the free-step shortcut of the sub-stepped step)
// and the rest come to a wall, a goal, another robot or the ball from it.
History open_field_history(FieldPreset field, int robots, int steps, std::uint64_t seed) {
  const Model m = make_model(field);
  State s = make_state(seed);
  Rng rng = Rng::from_seed(seed ^ 0x0FE11DULL);
  const double hx = 0.5 * m.field.length - 0.3;
  const double hy = 0.5 * m.field.width - 0.3;
  // Each draw in a statement of its own: the order in which a call's arguments are worked out
  // differs between compilers (a braced list's is fixed).
  for (int i = 0; i < robots; ++i) {
    const Vec2 at{rng.uniform(-hx, hx), rng.uniform(-hy, hy)};
    const double heading = rng.uniform(-3, 3);
    add_robot(s, i % 2 == 0 ? Team::blue : Team::yellow, i / 2, at, heading);
  }
  Commands c;
  Digest d;
  History h;
  for (int k = 0; k < steps; ++k) {
    if (k % 200 == 0) {
      const Vec2 at{rng.uniform(-hx, hx), rng.uniform(-hy, hy)};
      const Vec2 vel{rng.uniform(-3.5, 3.5), rng.uniform(-3.5, 3.5)};
      const bool sliding = rng.uniform() < 0.5;
      place_ball(m, s, at, vel, sliding);
    }
    if (k % 30 == 0) {
      for (int i = 0; i < s.num_robots; ++i) {
        Vec2 to = s.ball.pos - s.robots[i].pos;
        const double len = norm(to);
        if (len > 0.0) to = to / len;
        c.robot[i].velocity = rng.uniform() < 0.5 ? to * rng.uniform(0.5, 3.5)
                                                  : Vec2{rng.uniform(-2.5, 2.5), rng.uniform(-2.5, 2.5)};
        c.robot[i].omega = rng.uniform(-8, 8);
        c.robot[i].frame = rng.uniform() < 0.3 ? VelocityFrame::robot : VelocityFrame::field;
        const double kick = rng.uniform();
        c.robot[i].kick = kick < 0.4 ? KickMode::auto_kick : kick < 0.6 ? KickMode::kick_now : KickMode::none;
        c.robot[i].kick_speed = rng.uniform(1, 6.5);
      }
    }
    record_step(m, s, c, d, h);
  }
  h.digest = d.h;
  return h;
}

bool operator==(const History& a, const History& b) {
  return a.digest == b.digest && a.robot_contacts == b.robot_contacts &&
         a.ball_robot == b.ball_robot && a.ball_wall == b.ball_wall && a.ball_goal == b.ball_goal &&
         a.kicks == b.kicks;
}

void PrintTo(const History& h, std::ostream* os) {
  *os << std::hex << "{0x" << h.digest << std::dec << ", robot-robot " << h.robot_contacts
      << ", ball-robot " << h.ball_robot << ", ball-wall " << h.ball_wall << ", ball-goal "
      << h.ball_goal << ", kicks " << h.kicks << "}";
}

// {digest, robot-robot, ball-robot, ball-wall, ball-goal collision events, kicks}, recorded
// from commit d958513.
TEST(StepHistory, CrowdOf11v11IsBitIdenticalToTheAllPairsStep) {
  EXPECT_EQ(crowd_history(FieldPreset::div_a, 11, 2000, false, 1),
            (History{0x485ab19b79849088ULL, 4978, 65, 17, 0, 3}));
}

TEST(StepHistory, CrowdOf6v6IsBitIdenticalToTheAllPairsStep) {
  EXPECT_EQ(crowd_history(FieldPreset::div_b, 6, 2000, false, 2),
            (History{0x7fe9e7ae9d1224b1ULL, 1604, 15, 11, 0, 5}));
}

// All 32 robots pushing into one pile: robots are pushed farther than the broad phase's
// margin within one pass, so the pass falls back to all pairs.
TEST(StepHistory, PileUpOf16v16IsBitIdenticalToTheAllPairsStep) {
  EXPECT_EQ(crowd_history(FieldPreset::div_a, 16, 1000, true, 3),
            (History{0xf5639b7b9b12087dULL, 15771, 6, 0, 0, 1}));
}

TEST(StepHistory, PileUpOf4v4IsBitIdenticalToTheAllPairsStep) {
  EXPECT_EQ(crowd_history(FieldPreset::div_b, 4, 1000, true, 4),
            (History{0x587eff35b0200d2aULL, 882, 2, 1, 0, 0}));
}

TEST(StepHistory, RobotsThrownOntoEachOtherAreBitIdenticalToTheAllPairsStep) {
  EXPECT_EQ(scramble_history(22, 1000, 7), (History{0xadb155d9c09a66b1ULL, 4030, 174, 0, 0, 0}));
  EXPECT_EQ(scramble_history(32, 1000, 8), (History{0x6e4f9197f590745dULL, 7623, 324, 0, 0, 0}));
  EXPECT_EQ(scramble_history(8, 1000, 9), (History{0xb3a9aa76fd939222ULL, 405, 53, 0, 0, 0}));
}

TEST(StepHistory, BallAtTheGoalMouthIsBitIdenticalToTheFullPath) {
  EXPECT_EQ(goal_mouth_history(false, 6000, 5), (History{0x1229543b340ba69aULL, 0, 22, 22, 35, 0}));
  EXPECT_EQ(goal_mouth_history(true, 6000, 6), (History{0x93c2812535d13923ULL, 106, 20, 33, 24, 1}));
}

// One sub-step per control step (turns of up to 0.17 rad a sub-step, beyond the small-angle
// series), 16 (the most turns a step records for headings not yet known) and 17 (every heading
// known from the start): recorded from commit 5bf02bb, before robots moved four at a time.
TEST(StepHistory, CrowdsWithOneOrSixteenSubStepsAreBitIdenticalToTheScalarStep) {
  EXPECT_EQ(crowd_history(FieldPreset::div_b, 6, 1500, false, 21, 1),
            (History{0x79574389922f59d6ULL, 1655, 54, 27, 2, 2}));
  EXPECT_EQ(crowd_history(FieldPreset::div_a, 11, 500, false, 22, 16),
            (History{0x71e2d641487fa866ULL, 1376, 47, 2, 0, 0}));
  EXPECT_EQ(crowd_history(FieldPreset::div_a, 11, 500, false, 23, 17),
            (History{0x143788ca817c107cULL, 846, 18, 1, 0, 1}));
}

// Recorded from commit 5bf02bb, before the sub-stepped step skipped the contact stages of
// free control steps.
TEST(StepHistory, RobotsRoamingTheOpenFieldAreBitIdenticalToTheFullPath) {
  EXPECT_EQ(open_field_history(FieldPreset::div_b, 1, 6000, 11),
            (History{0x7d51502dfc0a3d07ULL, 0, 0, 24, 2, 0}));
  EXPECT_EQ(open_field_history(FieldPreset::div_b, 4, 6000, 12),
            (History{0x592bcd736eeff160ULL, 121, 16, 25, 8, 1}));
  EXPECT_EQ(open_field_history(FieldPreset::div_a, 12, 4000, 13),
            (History{0xe7622848ccbb0414ULL, 277, 9, 9, 0, 1}));
}

}  // namespace
}  // namespace sslrl::sim
