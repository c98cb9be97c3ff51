#pragma once
// Small helpers shared by the simulator tests: build a scene, run it, collect events.

#include <functional>
#include <vector>

#include "sim/commands.hpp"
#include "sim/model.hpp"
#include "sim/state.hpp"
#include "sim/step.hpp"

namespace sslrl::sim::testing {

inline constexpr double kPi = 3.14159265358979323846;

// Runs up to `steps` control steps with fixed commands; returns every event. Stops early
// when `until` says so.
inline std::vector<Event> run(const Model& m, State& s, const Commands& c, int steps,
                              const std::function<bool(const State&)>& until = {}) {
  std::vector<Event> all;
  for (int i = 0; i < steps; ++i) {
    const StepEvents ev = step(m, s, c);
    all.insert(all.end(), ev.begin(), ev.end());
    if (until && until(s)) break;
  }
  return all;
}

inline int count(const std::vector<Event>& events, EventType type,
                 CollisionKind kind = CollisionKind::none) {
  int n = 0;
  for (const Event& e : events) {
    if (e.type == type && (kind == CollisionKind::none || e.collision == kind)) ++n;
  }
  return n;
}

}  // namespace sslrl::sim::testing
