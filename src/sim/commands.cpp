#include "sim/commands.hpp"

namespace sslrl::sim {

const char* to_string(EventType type) {
  switch (type) {
    case EventType::kick: return "kick";
    case EventType::goal: return "goal";
    case EventType::ball_out: return "ball_out";
    case EventType::collision: return "collision";
    case EventType::timeout: return "timeout";
  }
  return "?";
}

const char* to_string(CollisionKind kind) {
  switch (kind) {
    case CollisionKind::none: return "none";
    case CollisionKind::ball_robot: return "ball_robot";
    case CollisionKind::ball_wall: return "ball_wall";
    case CollisionKind::ball_goal: return "ball_goal";
    case CollisionKind::robot_robot: return "robot_robot";
    case CollisionKind::robot_wall: return "robot_wall";
  }
  return "?";
}

}  // namespace sslrl::sim
