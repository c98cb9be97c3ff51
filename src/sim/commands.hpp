#pragma once
// What the robots are told to do for one control step, and what happened during it.

#include <array>
#include <cstdint>

#include "sim/state.hpp"
#include "sim/vec2.hpp"

namespace sslrl::sim {

enum class VelocityFrame : std::uint8_t {
  field,  // vx, vy along the field axes
  robot,  // vx forward (toward the kicker), vy to the robot's left
};

enum class KickMode : std::uint8_t {
  none,       // the kicker stays quiet; a ball at the plate is only touched
  auto_kick,  // armed: fires as soon as the ball is in the kickable area (break-beam)
  kick_now,   // fires during this step if the ball is in the kickable area, else nothing
};

struct RobotCommand {
  Vec2 velocity;               // m/s, in `frame`; clipped to the robot's limits
  double omega = 0.0;          // rad/s, clipped to the robot's limits
  VelocityFrame frame = VelocityFrame::field;
  KickMode kick = KickMode::none;
  double kick_speed = 0.0;     // m/s; <= 0 means the kicker's default; capped at the rule limit
};

// One command per robot index of the State (robots[i] follows robot[i]).
struct Commands {
  std::array<RobotCommand, kMaxRobots> robot{};
};

enum class EventType : std::uint8_t { kick, goal, ball_out, collision, timeout };

enum class CollisionKind : std::uint8_t {
  none,
  ball_robot,    // the ball touched a robot without being kicked (a push or a deflection)
  ball_wall,     // boundary wall
  ball_goal,     // goal post or goal wall
  robot_robot,
  robot_wall,    // a robot ran into a wall or goal
};

struct Event {
  EventType type = EventType::kick;
  CollisionKind collision = CollisionKind::none;
  std::int8_t robot = -1;      // robot index involved (kicker, or first robot of a collision)
  std::int8_t other = -1;      // second robot of a robot-robot collision
  std::int8_t side = 0;        // goal / ball_out: +1 the +x goal line side, -1 the -x side, 0 touch line
  std::uint8_t front = 0;      // ball_robot: 1 if the ball met the flat kicker plate
  Vec2 where;                  // m, field frame
  double speed = 0.0;          // m/s: kick speed, or normal impact speed of a collision
};

// The events of one control step. Fixed capacity: a step records at most kMaxEvents;
// `dropped` counts what did not fit (collisions first, since they repeat).
struct StepEvents {
  static constexpr int kMaxEvents = 16;
  std::array<Event, kMaxEvents> items{};
  std::int32_t count = 0;
  std::int32_t dropped = 0;

  void push(const Event& e) {
    if (count < kMaxEvents) {
      items[count++] = e;
    } else {
      ++dropped;
    }
  }
  bool has(EventType type) const {
    for (int i = 0; i < count; ++i) {
      if (items[i].type == type) return true;
    }
    return false;
  }
  const Event* find(EventType type) const {
    for (int i = 0; i < count; ++i) {
      if (items[i].type == type) return &items[i];
    }
    return nullptr;
  }
  const Event* begin() const { return items.data(); }
  const Event* end() const { return items.data() + count; }
};

const char* to_string(EventType type);
const char* to_string(CollisionKind kind);

}  // namespace sslrl::sim
