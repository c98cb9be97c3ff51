#pragma once
// The shooting and passing task of the thesis' experiments: an agent robot must kick a ball
// into the +x goal (Experiments 1-7), past a goalkeeper if there is one (3-7), or to a
// team-mate who receives it (8, 9); the ball may be moving at the start (2, 6, 7, 9).
//
// World and agent are kept apart (DESIGN.md, "World and agent"):
//  - The world side is a ShootEpisode: the world's model (drawn per episode when training
//    randomises worlds), its sim::State, the real opponent, and the cameras. Every control step
//    the world steps, its cameras take frames (sim/vision.hpp), and the frames travel to each
//    robot's software (perception/): the agent's tracker gets them after the vision latency,
//    the keeper's after the latency and its reaction delay. The world judges the outcome.
//  - The agent side never sees the episode. At a decision it has an AgentView: its tracker's
//    Belief, extrapolated to now. From it, plan() builds a ShootPlan: a State of the agent's
//    own model (its nominal physics), in which opponents move as the config says the agent
//    assumes (OpponentModel), never by the opponent's own code or generator. predict() steps
//    such a plan for one decision: what the learner's one-step look-ahead (thesis Algorithm
//    5/8) uses. The features the MLP reads are computed from plans.
//
// One decision is one task step: the chosen action (moving direction theta in the robot
// frame, speed v, angular velocity omega) is held for `decision_steps` control steps, with the
// kicker on auto-kick. Once the agent kicks, the shot is played out in the same step (the
// agent stands still) until it is decided. Hand-coded agents instead recompute their command
// every control step (60 Hz) from the belief (HandcodedAgent).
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

#include "perception/belief.hpp"
#include "perception/self_tracker.hpp"
#include "perception/tracker.hpp"
#include "perception/vision_link.hpp"
#include "rl/environment.hpp"
#include "sim/commands.hpp"
#include "sim/model.hpp"
#include "sim/param_table.hpp"
#include "sim/state.hpp"
#include "skills/aim.hpp"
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

// What the agent aims at (chosen by the agent, from its belief).
enum class TargetMode {
  center,        // the goal centre, moved by target_y
  open_segment,  // the centre of the larger gap between the (static) keeper and a post
  far_corner,    // the corner farther from the keeper, corner_margin inside the post
  best_gap,      // the aim the keeper cannot reach in the ball's flight time (skills/aim.hpp)
  receiver,      // the team-mate who receives the pass
};
std::string_view to_string(TargetMode mode);
std::optional<TargetMode> parse_target_mode(std::string_view name);
inline constexpr std::string_view kTargetModeNames = "center, open_segment, far_corner, best_gap, receiver";

// How the agent's own model moves the other robot in its look-ahead: the agent's assumption
// about its opponent (or team-mate), declared in the config.
enum class OpponentModel {
  still,              // stands (brakes to rest)
  constant_velocity,  // keeps its believed velocity
  ball_goal_line,     // keeps to its line on the ball-goal-centre line, at a robot's limits
  intercept,          // as ball_goal_line; once the ball moves toward the goal, runs to where
                      // it crosses the line, `opponent_reaction` seconds after the kick
};
std::string_view to_string(OpponentModel m);
std::optional<OpponentModel> parse_opponent_model(std::string_view name);
inline constexpr std::string_view kOpponentModelNames = "still, constant_velocity, ball_goal_line, intercept";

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

// Model parameters drawn per training episode, each uniformly from its range (domain
// randomisation). The field and timing are never drawn.
struct WorldRandomization {
  struct Entry {
    const sim::ModelParam* param = nullptr;  // from sim::model_params()
    Range range;
  };
  std::vector<Entry> entries;
  bool empty() const { return entries.empty(); }
};

struct ShootTaskConfig {
  // The world: its model (the field comes from the experiment, the rest from the world
  // preset) and, for training, what is drawn per episode.
  sim::ModelParams model = thesis_model_params();
  WorldRandomization randomize;
  // The agent's software: the model it plans with (its field is always the world's), its
  // tracker, and what it assumes of the other robot.
  sim::ModelParams agent_model = thesis_model_params();
  perception::TrackerParams tracker{};
  // How the agent's model moves bodies that nothing is near (sim/step.hpp): closed_form, one
  // closed-form move per control step (ours: cheaper look-aheads, within 0.01 mm of sub-steps
  // over a decision; docs/performance.md), or substeps, the world's own way.
  sim::FreeMotion free_motion = sim::FreeMotion::closed_form;
  OpponentModel opponent_model = OpponentModel::still;
  double opponent_reaction = 0.05;     // s, intercept: the assumed keeper reaction to a kick
  // How sure the agent is of its own kick, for the look-ahead's prediction of a shot: the ball
  // leaves off its predicted direction by an angle with this deviation (its heading as its
  // tracker knows it), plus its turn rate times the timing deviation (when the ball meets the
  // kicker), plus its velocity deviation over the kick speed. A predicted shot then earns the
  // probability that it scores (or is received), not 1: aims near a post are worth less. 0 for
  // all three: the deterministic prediction (ours; docs/experiments.md).
  double shot_angle_sigma = 0.03;      // rad
  double shot_timing_sigma = 1.0 / 60; // s
  double shot_velocity_sigma = 0.1;    // m/s
  // With a keeper, the shot must also pass it: the look-ahead's shot is worth
  // Phi(m / shot_keeper_sigma), m the least distance of the predicted ball's path from the
  // assumed keeper (moving as `opponent_model` says) less a robot and a ball radius (ours).
  double shot_keeper_sigma = 0.05;     // m
  // A ball the agent believes slower than this is planned as lying still: a tracker's velocity
  // of a ball at rest is noise (3 mm detections give a few cm/s), and a plan that lets the
  // ball drift meets it where it is not (ours).
  double still_ball_speed = 0.1;       // m/s
  // A predicted kick is also worth the chance that the ball really meets the kicker: its
  // sideways offset from the kicker's centre line is uncertain by this much (the belief's
  // error of the ball relative to the robot), and beyond kickable_half_width it is not a kick
  // but a touch of the body (ours).
  double shot_contact_sigma = 0.01;    // m
  // Decisions.
  int decision_steps = 6;              // control steps an action lasts in the look-ahead (6 = 0.1 s): ours
  // Control steps the world plays an action before the agent decides again from fresh vision
  // (receding horizon: each decision still looks one decision_steps action ahead); 0: as many
  // as decision_steps. Hand-coded agents decide every control step whatever this is.
  int replan_steps = 0;
  // The same while training (0: decision_steps): training episodes may replan less often than
  // the skill does when it plays, since every world decision costs a whole look-ahead.
  int train_replan_steps = 0;
  int max_decisions = 60;              // n_max: the episode times out after n_max x decision_steps control steps
  // The MLP also reads the share of the episode's time left (1 at the start, 0 at n_max), so
  // that its values can fall as the timeout nears: without it a value function cannot tell a
  // state with time to wait from the same state at the last decision (ours).
  bool time_input = false;
  double d_max = 2.0;                  // m, D_max: ball lost beyond this distance
  double shot_timeout = 3.0;           // s, a kicked ball still undecided after this: missed
  double stopped_speed = 0.05;         // m/s, a kicked ball slower than this has stopped
  // Actions: all combinations of theta x v x omega, plus omega alone with v = 0.
  std::vector<double> directions_deg{0, 45, 90, 135, 180, 225, 270, 315};  // robot frame
  std::vector<double> speeds{0.5, 1.0, 2.0};       // m/s
  std::vector<double> omegas{-3.0, 0.0, 3.0};      // rad/s
  bool include_turn_in_place = true;
  double kick_speed = 5.0;             // m/s, auto-kick speed of the learned skill's actions
  // A pass: kick so that the ball reaches the receiver at this speed (m/s) by the agent's ball
  // model, instead of at kick_speed; 0: kick_speed. Learned and hand-coded passers both do.
  double pass_arrival_speed = 0.0;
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
  skills::AimParams aim{};             // best_gap (and the hand-coded shooter's aim)
  // A moving ball keeps its sideways motion through a kick, so the aim point is moved
  // against it by (sideways speed) x (distance / kick speed); the shift is a state variable.
  bool lead_target = false;
  // Goalkeeper (yellow 0), whose frames reach its software keeper_delay_ms after the
  // agent's (a reaction delay).
  skills::KeeperParams keeper{.kind = skills::KeeperKind::none};
  int keeper_delay_ms = 0;             // ms, 0..200
  Range keeper_spot_y{-0.26, 0.26};    // m, static keeper's spot (clamped to the goal mouth)
  // Pass receiver (blue 1), standing still; target_mode must be receiver.
  Range receiver_distance{1.0, 2.5};   // m from the ball
  Range receiver_bearing_deg{-60.0, 60.0};  // direction from the ball vs the field x axis
  double receive_radius = 0.15;        // m, ball centre to receiver centre
  double receive_max_speed = 3.0;      // m/s, faster is too fast to receive
  // The hand-coded baseline (skills/shoot.hpp); its aim is best_gap with a keeper, the target
  // otherwise, and its pass speed pass_arrival_speed.
  skills::ShootParams handcoded{};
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

// A continuous action (the Python module's velocity-command environments): a robot-frame
// velocity command held like a discrete action, on auto-kick at the decision's kick speed.
struct VelocityAction {
  double vx = 0.0;     // m/s, forward (toward the kicker)
  double vy = 0.0;     // m/s, to the robot's left
  double omega = 0.0;  // rad/s, counter-clockwise
};

// What the agent has at a decision: its belief, and how long the episode has run (its own
// clock, for the timeout). No world state.
struct AgentView {
  perception::Belief belief;
  std::int32_t elapsed_steps = 0;  // control steps since the episode started
};

// A state of the agent's own model: built from an AgentView by ShootTask::plan() and stepped
// by ShootTask::predict(). Trivially copyable (the look-ahead clones it once per action).
struct ShootPlan {
  sim::State world;             // the agent's model of the world: ball, agent, other robot
  std::int32_t elapsed_steps = 0;  // control steps since the episode started (predicted on)
  std::int32_t outcome = kNone; // predicted
  std::int32_t goal_step = -1;
  sim::Vec2 target;             // m, field frame: the aim point of this decision
  sim::Vec2 base_target;        // m, the target before the moving-ball lead
  double kick_speed = 0.0;      // m/s, the auto-kick speed of this decision
  // The shaping potential as last computed for this plan, with what it was computed from: the
  // |A| clones of one plan in a look-ahead start from it instead of computing it again. Used
  // only while those inputs are exactly the plan's (ShootTask::potential_of); the same bits as
  // computing it afresh.
  struct PotentialMemo {
    sim::Vec2 agent, ball, target;
    double heading = 0.0;
    sim::Vec2 head;  // unit vector of `heading` (features() reuses it too)
    double value = 0.0;
    bool known = false;
  };
  PotentialMemo potential_memo;
};

// Called after every control step (60 Hz) the world simulates, the played-out shot included:
// for recordings, trajectories and the live viewer (which show the world, not a policy).
using FrameObserver = std::function<void(const sim::State&, const sim::StepEvents&)>;

class ShootTask;

// The world side of an episode. Policies never get one: they get AgentViews. Its accessors
// are for the judge, observers and recordings.
class ShootEpisode {
 public:
  const sim::State& world() const { return world_; }
  const sim::Model& world_model() const { return model_; }
  int decisions() const { return decisions_; }    // world steps (decisions) taken
  int elapsed_steps() const { return elapsed_steps_; }
  int outcome() const { return outcome_; }
  int goal_step() const { return goal_step_; }   // control step of the goal, -1 none
  double time() const { return static_cast<double>(world_.step) * model_.timing.dt; }
  double keeper_spot_y() const { return keeper_spot_y_; }
  // The seed the episode was made from (its name among the test episodes, not world state).
  std::uint64_t seed() const { return seed_; }
  // What the keeper's software believes now (for the viewer).
  perception::Belief keeper_belief() const { return keeper_.belief(time()); }

 private:
  friend class ShootTask;
  std::uint64_t seed_ = 0;
  sim::Model model_;
  sim::State world_;
  std::int32_t decisions_ = 0;
  std::int32_t elapsed_steps_ = 0;
  std::int32_t outcome_ = kNone;
  std::int32_t goal_step_ = -1;
  double keeper_spot_y_ = 0.0;
  sim::Rng vision_rng_;
  std::uint32_t frame_number_ = 0;
  perception::VisionLink link_;
  perception::Perceiver agent_;   // each robot's software; each knows its own commands too
  perception::Perceiver keeper_;
};

class ShootTask;

// The hand-coded baseline as an agent: every control step, from the belief, it picks its aim
// (best_gap against a keeper, the receiver for a pass, the configured target otherwise; the
// aim is kept while striking) and its kick speed (the pass speed for a pass), and runs the
// shooter (skills/shoot.hpp).
class HandcodedAgent {
 public:
  // `best_gap`: aim at the gap the keeper cannot reach (the fair baseline); otherwise at the
  // task's target as the agent's plan computes it (the first baseline).
  HandcodedAgent(const ShootTask& task, skills::ShootParams params, bool best_gap = true);
  explicit HandcodedAgent(const ShootTask& task);
  sim::RobotCommand operator()(const AgentView& view);
  void reset();
  const skills::Shooter& shooter() const { return shooter_; }
  // The aim of the last command (m, field frame).
  sim::Vec2 aim() const { return aim_; }

 private:
  const ShootTask* task_;
  skills::Shooter shooter_;
  skills::ShootParams params_;
  bool best_gap_ = true;
  sim::Vec2 aim_;
  bool have_aim_ = false;
};

class ShootTask {
 public:
  using Episode = ShootEpisode;
  using View = AgentView;
  using Plan = ShootPlan;
  static constexpr int kAgent = 0;        // robot index of the agent in world and plan
  static constexpr int kOther = 1;        // the keeper or the receiver, if there is one
  static constexpr perception::RobotId kAgentId{sim::Team::blue, 0};
  static constexpr perception::RobotId kKeeperId{sim::Team::yellow, 0};
  static constexpr perception::RobotId kReceiverId{sim::Team::blue, 1};
  static constexpr int kNumBaseFeatures = 12;

  // `randomize_worlds`: draw the world's parameters per episode from config.randomize
  // (training); otherwise every episode plays in config.model.
  explicit ShootTask(ShootTaskConfig config, bool randomize_worlds = false);

  const ShootTaskConfig& config() const { return config_; }
  // The world's nominal model (an episode's own: ShootEpisode::world_model()).
  const sim::Model& model() const { return model_; }
  // The model the agent plans with.
  const sim::Model& agent_model() const { return agent_model_; }
  bool randomizes_worlds() const { return randomize_; }
  const std::vector<Action>& actions() const { return actions_; }
  int num_actions() const { return static_cast<int>(actions_.size()); }
  int num_features() const { return static_cast<int>(feature_names_.size()); }
  const std::vector<std::string>& feature_names() const { return feature_names_; }
  bool has_keeper() const { return config_.keeper.kind != skills::KeeperKind::none; }
  bool is_pass() const { return config_.target_mode == TargetMode::receiver; }
  bool moving_ball() const { return config_.rho * config_.ball_speed.hi > 0.0; }
  // Control steps the world plays per step(); the most world steps an episode can take.
  int replan_steps() const { return config_.replan_steps > 0 ? config_.replan_steps : config_.decision_steps; }
  int max_world_steps() const;
  std::string_view outcome_name(int outcome) const { return tasks::outcome_name(outcome, is_pass()); }
  // The other robot's id (keeper or receiver), if any.
  std::optional<perception::RobotId> other_id() const;

  // ---- The world ----
  Episode reset(std::uint64_t seed) const;
  // The episode starts afresh from `world` (a scene placed by hand in the viewer: the robots'
  // software sees the new scene as if it had stood so for a while).
  void restart(Episode& e, const sim::State& world) const;
  // One decision of a learned (or random) agent: `action` held for decision_steps control
  // steps. Reward: the outcome's, plus shaping from the agent's beliefs before and after.
  rl::Transition step(Episode& e, int action) const;
  rl::Transition step(Episode& e, int action, const FrameObserver& on_frame) const;
  // One decision of a continuous action: the velocity command (clipped to the agent model's
  // limits, velocity_command()) held for replan_steps() control steps with auto-kick, judged
  // and rewarded as a discrete action is. Throws std::invalid_argument for a NaN or infinite
  // component.
  rl::Transition step(Episode& e, const VelocityAction& action) const;
  // One decision period of a hand-coded agent, which decides every control step.
  rl::Transition step(Episode& e, HandcodedAgent& agent, const FrameObserver* on_frame = nullptr) const;

  // ---- The agent ----
  // What the agent's software has now.
  View view(const Episode& e) const;
  // The agent's model state for a view.
  Plan plan(const View& v) const;
  // One decision in the agent's model (what the look-ahead simulates).
  rl::Transition predict(Plan& p, int action) const;
  void features(const Plan& p, std::span<double> out) const;
  // The shaping potential Phi(p) (0 when shaping is off).
  double potential(const Plan& p) const;
  // The same, from p.potential_memo when it was computed for p's agent pose, ball and target,
  // and remembered there otherwise.
  double potential_of(Plan& p) const;
  // Command of an action, with the auto-kick speed of the decision.
  sim::RobotCommand command(int action, double kick_speed) const;
  sim::RobotCommand command(int action) const { return command(action, config_.kick_speed); }
  // Command of a continuous action: the speed |(vx, vy)| clipped to the agent model's
  // max_speed (keeping the direction), omega to +-max_angular_speed, auto-kick at `kick_speed`.
  // Throws std::invalid_argument for a NaN or infinite component.
  sim::RobotCommand velocity_command(const VelocityAction& action, double kick_speed) const;
  // The decision's auto-kick speed: kick_speed, or for a pass with pass_arrival_speed the
  // speed that brings the ball to the receiver at that speed.
  double kick_speed_for(const Plan& p) const;

 private:
  // `held`: the agent's and the others' commands stay the same through the decision, so in a
  // model with closed-form free motion the free control steps go through sim::advance_free()
  // (without `after` calls: they have no events).
  template <class AgentFn, class OthersFn, class AfterFn>
  int run_decision(const sim::Model& m, sim::State& w, std::int32_t& goal_step, int steps, AgentFn&& agent,
                   OthersFn&& others, AfterFn&& after, bool held = false) const;
  template <class OthersFn, class AfterFn>
  int play_out(const sim::Model& m, sim::State& w, std::int32_t& goal_step, OthersFn&& others,
               AfterFn&& after) const;
  template <class AgentFn>
  rl::Transition world_decision(Episode& e, AgentFn&& agent, const FrameObserver* on_frame) const;
  void perceive(Episode& e) const;
  void prime_perception(Episode& e) const;
  sim::RobotCommand keeper_command(Episode& e) const;
  sim::RobotCommand predicted_other(const sim::State& w, double since_kick) const;
  // True if predicted_other(w, -1) depends on nothing but the other robot's and the ball's
  // positions (the keeper goes to the ball-goal line; an intercepting keeper waits for a kick).
  bool other_follows_positions() const;
  void update_target(Plan& p) const;
  // potential(p) with the agent heading's unit vector given.
  double potential(const Plan& p, sim::Vec2 head) const;
  // The probability that a shot (or pass) just kicked in plan state `w` succeeds, under the
  // agent's uncertainty about its kick (shot_*_sigma); 0 if it cannot reach its target.
  double shot_probability(const sim::State& w) const;
  // The probability that a ball predicted to be kicked `offset` m off the kicker's centre line
  // really meets the kicker (shot_contact_sigma).
  double contact_probability(double offset) const;
  int judge_end_of_decision(const sim::State& w, int elapsed_steps) const;
  sim::ModelParams draw_world(std::uint64_t seed) const;

  ShootTaskConfig config_;
  // Names this task's config among the tasks of the process (copies share it, and so share
  // what predict() remembers per thread).
  std::uint64_t id_;
  bool randomize_;
  sim::Model model_;
  sim::Model agent_model_;
  std::vector<Action> actions_;
  std::vector<std::string> feature_names_;
};

static_assert(rl::Environment<ShootTask>);

}  // namespace sslrl::tasks
