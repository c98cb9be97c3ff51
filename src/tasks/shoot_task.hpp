#pragma once
// The shooting task of the thesis' Experiment 1 (and, through its options, the later
// shooting experiments): an agent robot must kick a ball into the +x goal.
//
// One task step is one decision: the chosen action (moving direction theta in the robot
// frame, speed v, angular velocity omega) is held for `decision_steps` control steps of the
// simulator, with the kicker on auto-kick. Once the agent kicks, the rest of the shot is
// played out in the same step (the agent stands still) until it is decided: goal, or
// missed. The state variables (seed nomenclature) are D, alpha, beta and the agent's
// velocity; see features().
//
// Every number is a field of ShootTaskConfig with its unit and default; the experiment
// configs (experiments/*.toml) override them and docs/experiments.md explains each.

#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rl/environment.hpp"
#include "sim/commands.hpp"
#include "sim/model.hpp"
#include "sim/state.hpp"
#include "skills/shoot.hpp"

namespace sslrl::tasks {

// Outcome codes (rl::kOutcomeSuccess = 1 is a goal).
enum Outcome : int {
  kNone = rl::kOutcomeNone,
  kGoal = rl::kOutcomeSuccess,
  kMissed = 2,     // kicked, but the shot did not score (wide, post and out, stopped short)
  kBallLost = 3,   // D > D_max: the agent lost the ball
  kPushed = 4,     // the agent touched the ball without kicking it
  kTimeout = 5,    // n_max decisions without a kick
  kNumOutcomes = 6,
};
std::string_view outcome_name(int outcome);

struct Range {
  double lo = 0.0;
  double hi = 0.0;
};

// The thesis' world: its 6.05 m x 4.05 m field with walls, every other parameter default.
inline sim::ModelParams thesis_model_params() {
  sim::ModelParams p;
  p.field = sim::field_preset(sim::FieldPreset::thesis);
  return p;
}

struct ShootTaskConfig {
  sim::ModelParams model = thesis_model_params();
  // Decisions.
  int decision_steps = 6;              // control steps an action is held (6 = 0.1 s): ours
  int max_decisions = 60;              // n_max: 6 s
  double d_max = 2.0;                  // m, D_max: ball lost beyond this distance
  double shot_timeout = 3.0;           // s, a kicked ball still undecided after this: missed
  double stopped_speed = 0.05;         // m/s, a kicked ball slower than this has stopped
  // Actions: all combinations of theta x v x omega, plus omega alone with v = 0.
  std::vector<double> directions_deg{0, 45, 90, 135, 180, 225, 270, 315};  // robot frame
  std::vector<double> speeds{0.5, 1.0, 2.0};       // m/s
  std::vector<double> omegas{-3.0, 0.0, 3.0};      // rad/s
  bool include_turn_in_place = true;
  double kick_speed = 5.0;             // m/s, auto-kick speed
  bool plate_touch_fails = false;      // a kicker-plate touch without a kick counts as a push
  // Start distribution (field frame, m, rad).
  Range ball_x{0.5, 2.0};
  Range ball_y{-1.2, 1.2};
  Range agent_distance{0.3, 1.2};      // from the ball
  Range agent_bearing_deg{-180, 180};  // position around the ball, vs the ball-target line
  Range agent_heading_deg{-180, 180};  // vs the field x axis
  // Target: the centre of the +x goal, moved along the goal line by this much.
  double target_y = 0.0;               // m
  // Rewards.
  double reward_goal = 1.0;
  double reward_failure = 0.0;
  double reward_step = 0.0;            // per decision (0: gamma alone rewards speed)
  // Potential-based shaping (Ng, Harada and Russell 1999): every decision also earns
  // gamma * Phi(s') - Phi(s), with Phi(terminal) = 0, which leaves the optimal policy
  // unchanged. Phi(s) = shaping_weight * closeness * facing, where closeness = 1 - d/D_max for
  // the agent's distance d to the staging point behind the ball on the ball-target line, and
  // facing = (1 + cos alpha) / 2. 0 turns shaping off. Our addition: the thesis text
  // available to us does not say how its rewards were shaped.
  double shaping_weight = 0.0;
  double shaping_gamma = 0.95;         // the learner's gamma, for the shaping term
  double staging_distance = 0.1;       // m, staging point behind the ball's surface

  // Empty if usable, else one line naming the field and the allowed range.
  std::string validate() const;
};

// The action table: one entry per action index.
struct Action {
  double direction = 0.0;  // rad, robot frame
  double speed = 0.0;      // m/s
  double omega = 0.0;      // rad/s
};

struct ShootState {
  sim::State world;
  std::int32_t decisions = 0;   // decisions taken
  std::int32_t outcome = kNone;
  std::int32_t goal_step = -1;  // control step of the goal, -1 none
  sim::Vec2 target;             // m, field frame
};

// Called after every control step (60 Hz) the task simulates, the played-out shot included:
// for recordings, trajectories and the live viewer.
using FrameObserver = std::function<void(const sim::State&, const sim::StepEvents&)>;

class ShootTask {
 public:
  using State = ShootState;
  static constexpr int kAgent = 0;        // robot index of the agent in the world
  static constexpr int kNumFeatures = 12;

  explicit ShootTask(ShootTaskConfig config);

  const ShootTaskConfig& config() const { return config_; }
  const sim::Model& model() const { return model_; }
  const std::vector<Action>& actions() const { return actions_; }
  int num_actions() const { return static_cast<int>(actions_.size()); }
  int num_features() const { return kNumFeatures; }
  static std::vector<std::string> feature_names();

  State reset(std::uint64_t seed) const;
  rl::Transition step(State& s, int action) const;
  // The hand-coded shooter in place of a learned action: the same decision period, but the
  // skill recomputes its command at every control step (60 Hz), as a team's AI would.
  rl::Transition step_handcoded(State& s, const skills::ShootParams& params = {}) const;
  // The same, reporting every control step to `on_frame`.
  rl::Transition step(State& s, int action, const FrameObserver& on_frame) const;
  rl::Transition step_handcoded(State& s, const skills::ShootParams& params,
                                const FrameObserver& on_frame) const;
  void features(const State& s, std::span<double> out) const;

  // Command of an action for the agent at heading `heading`.
  sim::RobotCommand command(int action) const;

 private:
  template <class CommandFn>
  rl::Transition advance(State& s, CommandFn&& command_at, const FrameObserver* on_frame) const;
  int play_out_shot(State& s, const FrameObserver* on_frame) const;

 public:
  // The shaping potential Phi(s) (0 when shaping is off).
  double potential(const State& s) const;

 private:

  ShootTaskConfig config_;
  sim::Model model_;
  std::vector<Action> actions_;
};

static_assert(rl::Environment<ShootTask>);

}  // namespace sslrl::tasks
