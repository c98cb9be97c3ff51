#pragma once
// The shooting and passing task of the thesis' experiments: an agent robot must kick a ball
// into the +x goal (Experiments 1-7), past a goalkeeper if there is one (3-7), or to a
// team-mate who receives it (8, 9); the ball may be moving at the start (2, 6, 7, 9).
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
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rl/environment.hpp"
#include "sim/commands.hpp"
#include "sim/model.hpp"
#include "sim/state.hpp"
#include "skills/goalkeeper.hpp"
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
  kSaved = 6,      // the goalkeeper touched the shot and it did not score
  kTooFast = 7,    // a pass reached the receiver faster than it can receive
  kNumOutcomes = 8,
};
// Names of the outcome codes; for a pass the success is "received", not "goal".
std::string_view outcome_name(int outcome);
std::string_view outcome_name(int outcome, bool pass);

// What the agent aims at.
enum class TargetMode {
  center,        // the goal centre, moved by target_y
  open_segment,  // the centre of the larger gap between the (static) keeper and a post
  far_corner,    // the corner farther from the keeper, corner_margin inside the post
  receiver,      // the team-mate who receives the pass
};
std::string_view to_string(TargetMode mode);
std::optional<TargetMode> parse_target_mode(std::string_view name);
inline constexpr std::string_view kTargetModeNames = "center, open_segment, far_corner, receiver";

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
  // Ball motion at the start (moving-ball experiments): speed rho * U[ball_speed], rolling,
  // in a direction drawn from ball_direction_deg (vs the ball-target line), mirrored to
  // either side with equal chance. rho is the thesis' parameter; what it scales is our
  // choice (docs/experiments.md). A direction whose rolling path would reach the goal line
  // is drawn again.
  Range ball_speed{0.0, 0.0};          // m/s
  double rho = 1.0;
  Range ball_direction_deg{30.0, 150.0};
  // Target: the centre of the +x goal, moved along the goal line by this much.
  double target_y = 0.0;               // m
  TargetMode target_mode = TargetMode::center;
  double corner_margin = 0.08;         // m, far_corner: aim this far inside the post
  // A moving ball keeps its sideways motion through a kick, so the aim point is moved
  // against it by (sideways speed) x (distance / kick speed); the shift is a state variable.
  bool lead_target = false;
  // Goalkeeper (robot 1, yellow), seeing the ball keeper_delay_ms late.
  skills::KeeperParams keeper{.kind = skills::KeeperKind::none};
  int keeper_delay_ms = 0;             // ms, a whole number of control steps, <= 116
  Range keeper_spot_y{-0.26, 0.26};    // m, static keeper's spot (clamped to the goal mouth)
  // Pass receiver (robot 1, blue), standing still; target_mode must be receiver.
  Range receiver_distance{1.0, 2.5};   // m from the ball
  Range receiver_bearing_deg{-60.0, 60.0};  // direction from the ball vs the field x axis
  double receive_radius = 0.15;        // m, ball centre to receiver centre
  double receive_max_speed = 3.0;      // m/s, faster is too fast to receive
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
  std::int32_t goal_step = -1;  // control step of the goal (or reception), -1 none
  sim::Vec2 target;             // m, field frame: the aim point of this decision
  sim::Vec2 base_target;        // m, the target before the moving-ball lead
  double keeper_spot_y = 0.0;   // m, the static keeper's spot
};

// Called after every control step (60 Hz) the task simulates, the played-out shot included:
// for recordings, trajectories and the live viewer.
using FrameObserver = std::function<void(const sim::State&, const sim::StepEvents&)>;

class ShootTask {
 public:
  using State = ShootState;
  static constexpr int kAgent = 0;        // robot index of the agent in the world
  static constexpr int kOther = 1;        // the keeper or the receiver, if there is one
  static constexpr int kNumBaseFeatures = 12;

  explicit ShootTask(ShootTaskConfig config);

  const ShootTaskConfig& config() const { return config_; }
  const sim::Model& model() const { return model_; }
  const std::vector<Action>& actions() const { return actions_; }
  int num_actions() const { return static_cast<int>(actions_.size()); }
  int num_features() const { return static_cast<int>(feature_names_.size()); }
  const std::vector<std::string>& feature_names() const { return feature_names_; }
  bool has_keeper() const { return config_.keeper.kind != skills::KeeperKind::none; }
  bool is_pass() const { return config_.target_mode == TargetMode::receiver; }
  bool moving_ball() const { return config_.rho * config_.ball_speed.hi > 0.0; }
  std::string_view outcome_name(int outcome) const { return tasks::outcome_name(outcome, is_pass()); }
  // The hand-coded shooter (or passer) with this task's kick speed.
  const skills::ShootParams& handcoded_params() const { return handcoded_; }

  State reset(std::uint64_t seed) const;
  rl::Transition step(State& s, int action) const;
  // The hand-coded shooter in place of a learned action: the same decision period, but the
  // skill recomputes its command at every control step (60 Hz), as a team's AI would.
  rl::Transition step_handcoded(State& s) const { return step_handcoded(s, handcoded_); }
  rl::Transition step_handcoded(State& s, const skills::ShootParams& params) const;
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
  void update_target(State& s) const;
  void command_others(State& s, sim::Commands& commands) const;

 public:
  // The shaping potential Phi(s) (0 when shaping is off).
  double potential(const State& s) const;

 private:

  ShootTaskConfig config_;
  sim::Model model_;
  std::vector<Action> actions_;
  std::vector<std::string> feature_names_;
  skills::ShootParams handcoded_;
};

static_assert(rl::Environment<ShootTask>);

}  // namespace sslrl::tasks
