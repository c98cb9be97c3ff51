#pragma once
// Helpers shared by the net tests.

#include "net/wire_types.hpp"
#include "sim/vec2.hpp"

namespace sslrl::net::test_support {

// A wire robot command with the fields the tests vary.
inline WireRobotCommand wire(int id, MoveKind move, sim::Vec2 velocity = {}, double angular = 0.0) {
  WireRobotCommand w;
  w.id = id;
  w.move = move;
  w.velocity = velocity;
  w.angular = angular;
  return w;
}

}  // namespace sslrl::net::test_support
