#pragma once
// An experiment config (experiments/*.toml): the task, the MLP, the learner and the
// evaluation, all from one file, validated with errors that name the file, the key and the
// allowed range. docs/experiments.md describes the schema and every value.

#include <array>
#include <cstdint>
#include <string>
#include <span>
#include <string_view>
#include <vector>

#include "rl/learner.hpp"
#include "rl/mlp.hpp"
#include "rl/model_file.hpp"
#include "app/world.hpp"
#include "tasks/shoot_task.hpp"

namespace sslrl::app {

struct ExperimentConfig {
  std::string source;              // file path as given, or "<embedded exp1>"
  std::string text;                // the TOML itself, stored in model files
  std::string name;                // e.g. "exp1_stationary_ball", "exp2_moving_ball-rho_095"
  std::string variant;             // the [variants.NAME] applied, or empty
  std::string title;
  std::string world;               // the world preset the task's model is in, e.g. "realistic"
  tasks::ShootTaskConfig task;     // its model: field, then the world, then [world.model]
  sim::FieldPreset field = sim::FieldPreset::thesis;   // [world] field
  std::vector<ModelOverride> world_overrides;          // [world.model], applied over the world
  std::string algorithm = "td_value_iteration";  // [learning] algorithm: or "q_learning"
  rl::MlpShape mlp;                // inputs from the task, outputs from the algorithm
  std::uint64_t mlp_seed = 7;
  rl::LearnerConfig learner;       // test_episodes = the evaluations during training
  int test_episodes = 500;         // the final evaluation
};

// Throws InputError (app/scene.hpp) naming the source, line and key.
// `variant` names a [variants.NAME] table whose sections override the file's (empty: none).
// The task plays in `world` (the default: the realistic preset).
ExperimentConfig parse_experiment(std::string_view text, std::string_view source,
                                  std::string_view variant = {}, const WorldPreset* world = nullptr);
ExperimentConfig load_experiment_file(const std::string& path, std::string_view variant = {},
                                      const WorldPreset* world = nullptr);
// The same experiment in another world (the agent, the learner and everything else unchanged).
ExperimentConfig in_world(const ExperimentConfig& x, const WorldPreset& world);
// The task's model in `world`: the field, the world's overrides, the experiment's own.
sim::ModelParams world_model(const ExperimentConfig& x, const WorldPreset& world);
std::string read_experiment_text(const std::string& path);

// The learners a config can name in [learning] algorithm (and `--learners` of the report).
inline constexpr std::string_view kLearners[] = {"td_value_iteration", "q_learning"};
// x trained by `algorithm` instead: the same config with the network's outputs for that
// learner (1 for V(s), one per action for Q(s, .)). Throws InputError for an unknown name.
void use_learner(ExperimentConfig& x, std::string_view algorithm);
// A learned skill's model for x: a value function (TD value iteration) or Q(s, .) of x's
// task, whichever the file holds; anything else is refused (rl::ModelFileError).
rl::LoadedModel load_skill_model(const std::string& path, const ExperimentConfig& x);
// The two shapes: the value function's, then Q(s, .)'s.
std::array<rl::MlpShape, 2> skill_shapes(const ExperimentConfig& x);
// The names of the file's variants, in the order of their [variants.NAME] headers.
std::vector<std::string> experiment_variants(std::string_view text, std::string_view source);

// Experiment 1 as shipped in experiments/exp1_stationary_ball.toml, compiled in so the
// README's main command runs without a file.
std::string_view default_experiment_text();

// The experiment files shipped in experiments/, compiled in, sorted by file name.
struct ShippedExperiment {
  std::string_view stem;  // file name without .toml, e.g. "exp5_competitive_keeper"
  std::string_view text;
};
std::span<const ShippedExperiment> shipped_experiments();
ExperimentConfig default_experiment(const WorldPreset* world = nullptr);

}  // namespace sslrl::app
