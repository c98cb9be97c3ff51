#pragma once
// Runs a scene: builds the model and the starting state, applies each robot's scripted
// commands at every control step, and keeps the events with the step and time they happened.
// Tracks who last touched the ball so a goal can be credited.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "app/scene.hpp"
#include "sim/commands.hpp"
#include "sim/model.hpp"
#include "sim/state.hpp"

namespace sslrl::app {

// Window bounds are compared with this slack so that a window [0, 1) s covers exactly the 60
// control steps starting at t = 0, 1/60, ..., 59/60 s despite rounding in k * dt.
inline constexpr double kWindowSlack = 1e-9;  // s

// The commands of every robot (by scene robot index) for the control step starting at `t`
// seconds: the active window's command, or stop (zero velocity, kicker off) outside all.
sim::Commands commands_at(const Scene& scene, double t);

struct TimedEvent {
  std::uint64_t step = 0;  // control steps done when it was reported (1 for the first step)
  double time = 0.0;       // s, step * dt: the end of the control step it happened in
  sim::Event event;
  int last_touch = -1;  // robot index that last kicked or touched the ball, at this event
};

struct Goal {
  std::uint64_t step = 0;
  double time = 0.0;      // s
  int side = 0;           // +1: the +x goal (blue attacks it), -1: the -x goal
  int scorer = -1;        // robot index that last touched the ball, -1 if none did
  bool own_goal = false;  // the scorer's team defends that goal
};

class SceneRunner {
 public:
  explicit SceneRunner(const Scene& scene);

  const sim::Model& model() const { return model_; }
  const sim::State& state() const { return state_; }
  std::uint64_t steps_done() const { return state_.step; }
  bool done() const { return state_.step >= static_cast<std::uint64_t>(scene_.steps); }
  double time() const { return static_cast<double>(state_.step) * model_.timing.dt; }

  // Runs one control step; returns the events it produced (valid until the next call).
  std::span<const TimedEvent> advance();

  const std::vector<TimedEvent>& events() const { return events_; }
  const std::optional<Goal>& first_goal() const { return goal_; }
  // Events a step could not hold (sim::StepEvents capacity), summed over the run.
  std::int64_t dropped_events() const { return dropped_; }

 private:
  Scene scene_;  // a copy: a runner may outlive the scene it was built from
  sim::Model model_;
  sim::State state_;
  std::vector<TimedEvent> events_;
  std::optional<Goal> goal_;
  std::int64_t dropped_ = 0;
  int last_touch_ = -1;
};

// "blue 0", for robot index `index` of the state.
std::string robot_name(const sim::State& state, int index);
// One line on an event: "blue 0 at (2.98, 0.00) m, 5.00 m/s".
std::string describe_event(const sim::State& state, const TimedEvent& e);
// "goal by blue 0 at t=0.817 s (step 49, +x goal)", "own goal by ...", or "no goal".
std::string describe_result(const sim::State& state, const std::optional<Goal>& goal);

}  // namespace sslrl::app
