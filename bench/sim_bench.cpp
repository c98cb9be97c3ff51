// Simulator benchmarks: control steps per second (60 Hz steps, all physics sub-steps
// included) for the scenes the experiments use, and the cost of cloning a State. Each
// scene keeps moving: robots follow time-varying commands and the ball is put back in play
// by restoring a saved start state every kResetPeriod steps (a struct copy, part of the
// measured time). BM_Baseline_PlainLoop is the reference the figures are quoted against.

#include <benchmark/benchmark.h>

#include <cmath>

#include "sim/commands.hpp"
#include "sim/model.hpp"
#include "sim/state.hpp"
#include "sim/step.hpp"

namespace sslrl::sim {
namespace {

constexpr int kResetPeriod = 600;  // control steps: 10 s of play

// One iteration is one control step: `sslrl bench` shows this counter as "control steps/s".
benchmark::Counter steps_rate(const benchmark::State& bs) {
  return benchmark::Counter(static_cast<double>(bs.iterations()), benchmark::Counter::kIsRate);
}

// Robots circle at varying speeds and kick when they can; the ball starts rolling.
void set_commands(const State& s, Commands& c, std::uint64_t t) {
  for (int i = 0; i < s.num_robots; ++i) {
    const double phase = 0.01 * static_cast<double>(t) + 0.7 * i;
    c.robot[i].velocity = {2.0 * std::cos(phase), 2.0 * std::sin(1.3 * phase)};
    c.robot[i].omega = 3.0 * std::sin(phase);
    c.robot[i].kick = KickMode::auto_kick;
    c.robot[i].kick_speed = 4.0;
  }
}

State scene(const Model& m, int blue, int yellow) {
  State s = make_state(1);
  for (int i = 0; i < blue; ++i) {
    add_robot(s, Team::blue, i, {-0.5 - 0.35 * (i % 4), -1.5 + 0.6 * (i / 4)}, 0.0);
  }
  for (int i = 0; i < yellow; ++i) {
    add_robot(s, Team::yellow, i, {0.5 + 0.35 * (i % 4), -1.5 + 0.6 * (i / 4)}, 3.14);
  }
  place_ball(m, s, {0.1, 0.2}, {2.0, 1.0}, true);
  return s;
}

void run_scene(benchmark::State& bs, FieldPreset field, int blue, int yellow,
               FreeMotion free_motion = FreeMotion::substeps) {
  Model m = make_model(field);
  m.free_motion = free_motion;
  const State start = scene(m, blue, yellow);
  State s = start;
  Commands c;
  std::uint64_t t = 0;
  std::uint64_t events = 0;
  for (auto _ : bs) {
    if (t % kResetPeriod == 0) s = start;
    if (t % 10 == 0) set_commands(s, c, t);
    const StepEvents ev = step(m, s, c);
    events += static_cast<std::uint64_t>(ev.size());
    ++t;
  }
  benchmark::DoNotOptimize(s);
  bs.SetItemsProcessed(bs.iterations());
  bs.counters["control_steps"] = steps_rate(bs);
  bs.counters["events_per_step"] = static_cast<double>(events) / static_cast<double>(t);
  bs.counters["substeps"] = m.timing.substeps;
}

void BM_Step_OneRobotAndBall(benchmark::State& bs) { run_scene(bs, FieldPreset::div_b, 1, 0); }
// The same scene in a planner's model (Model::free_motion = closed_form): a control step with
// nothing within reach is one closed-form move per body. What the world's step would cost if
// it took free steps in closed form too (docs/performance.md: it does not).
void BM_Step_OneRobotAndBall_ClosedForm(benchmark::State& bs) {
  run_scene(bs, FieldPreset::div_b, 1, 0, FreeMotion::closed_form);
}
void BM_Step_ShooterKeeperAndBall(benchmark::State& bs) { run_scene(bs, FieldPreset::div_b, 1, 1); }
void BM_Step_6v6(benchmark::State& bs) { run_scene(bs, FieldPreset::div_b, 6, 6); }
void BM_Step_11v11(benchmark::State& bs) { run_scene(bs, FieldPreset::div_a, 11, 11); }
// The same scene with range(0) robots a team on the div A field: how the cost grows with n.
void BM_Step_TeamsDivA(benchmark::State& bs) {
  const int per_team = static_cast<int>(bs.range(0));
  run_scene(bs, FieldPreset::div_a, per_team, per_team);
  bs.counters["robots"] = 2 * per_team;
}

void BM_CloneState(benchmark::State& bs) {
  const Model m = make_model(FieldPreset::div_b);
  State src = scene(m, 1, 1);
  State dst;
  for (auto _ : bs) {
    benchmark::DoNotOptimize(src);
    dst = src;
    benchmark::DoNotOptimize(dst);
  }
  bs.SetItemsProcessed(bs.iterations());
  bs.counters["clones"] =
      benchmark::Counter(static_cast<double>(bs.iterations()), benchmark::Counter::kIsRate);
  bs.counters["bytes"] = sizeof(State);
}

// The floor a lean design is measured against: one ball and one robot as plain structs,
// ten sub-steps of Euler motion with a circle-circle test and a wall clamp, nothing else.
// Like the scenes, the bodies restart every kResetPeriod steps: left alone, the ball's
// velocity (x 0.9995 per sub-step) decays into subnormal numbers after about 150,000 steps
// and stays there (the product rounds back to itself), and the loop then measures the
// subnormal-arithmetic penalty instead (about 120 ns per step instead of 43 ns here).
void BM_Baseline_PlainLoop(benchmark::State& bs) {
  struct Body { double x, y, vx, vy; };
  const Body ball0{0.1, 0.2, 2.0, 1.0};
  const Body robot0{-0.5, 0.0, 0.0, 0.0};
  Body ball = ball0;
  Body robot = robot0;
  const double h = 1.0 / 600.0;
  std::uint64_t t = 0;
  for (auto _ : bs) {
    if (t % kResetPeriod == 0) {
      ball = ball0;
      robot = robot0;
    }
    const double phase = 0.01 * static_cast<double>(t++);
    robot.vx = 2.0 * std::cos(phase);
    robot.vy = 2.0 * std::sin(1.3 * phase);
    for (int k = 0; k < 10; ++k) {
      robot.x += robot.vx * h;
      robot.y += robot.vy * h;
      ball.x += ball.vx * h;
      ball.y += ball.vy * h;
      ball.vx *= 0.9995;
      ball.vy *= 0.9995;
      const double dx = ball.x - robot.x, dy = ball.y - robot.y;
      const double d2 = dx * dx + dy * dy;
      if (d2 < 0.1115 * 0.1115) {
        const double d = std::sqrt(d2);
        const double vn = (ball.vx * dx + ball.vy * dy) / d;
        if (vn < 0) {
          ball.vx -= 1.6 * vn * dx / d;
          ball.vy -= 1.6 * vn * dy / d;
        }
      }
      if (std::abs(ball.x) > 4.7) ball.vx = -ball.vx;
      if (std::abs(ball.y) > 3.2) ball.vy = -ball.vy;
    }
    benchmark::DoNotOptimize(ball);
  }
  bs.SetItemsProcessed(bs.iterations());
  bs.counters["control_steps"] = steps_rate(bs);
}

BENCHMARK(BM_Baseline_PlainLoop);
BENCHMARK(BM_Step_OneRobotAndBall);
BENCHMARK(BM_Step_OneRobotAndBall_ClosedForm);
BENCHMARK(BM_Step_ShooterKeeperAndBall);
BENCHMARK(BM_Step_6v6);
BENCHMARK(BM_Step_11v11);
BENCHMARK(BM_Step_TeamsDivA)->Arg(1)->Arg(3)->Arg(6)->Arg(11)->Arg(16);
BENCHMARK(BM_CloneState);

}  // namespace
}  // namespace sslrl::sim
