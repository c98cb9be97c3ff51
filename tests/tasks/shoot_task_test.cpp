#include "tasks/shoot_task.hpp"

#include <gtest/gtest.h>

#include <map>
#include <vector>

namespace sslrl::tasks {
namespace {

std::map<int, int> run_handcoded(const ShootTask& task, int episodes, std::uint64_t seed0) {
  std::map<int, int> outcomes;
  for (int i = 0; i < episodes; ++i) {
    ShootState s = task.reset(seed0 + static_cast<std::uint64_t>(i));
    rl::Transition t;
    while (!t.terminal) t = task.step_handcoded(s);
    ++outcomes[t.outcome];
  }
  return outcomes;
}

TEST(ShootTask, HandcodedShooterScoresOnStationaryBall) {
  const ShootTask task(ShootTaskConfig{});
  const std::map<int, int> outcomes = run_handcoded(task, 200, 1000);
  for (auto [k, v] : outcomes) std::printf("%s: %d\n", std::string(outcome_name(k)).c_str(), v);
  EXPECT_GE(outcomes.count(kGoal) ? outcomes.at(kGoal) : 0, 180);
}

}  // namespace
}  // namespace sslrl::tasks
