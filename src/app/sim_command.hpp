#pragma once
// `sslrl sim [SCENE.toml] [options]`: runs a scene headless and reports events, the final
// state and the result; --json writes the whole trajectory. Options compose on top of the
// scene (the built-in one without a file); docs/cli.md describes each.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "app/scene.hpp"

namespace sslrl::app {

struct SimOptions {
  std::string scene_path;            // empty: the built-in scene
  std::optional<std::string> field;  // preset name, already checked by the parser
  std::optional<int> steps;          // control steps
  std::optional<std::uint64_t> seed;
  std::optional<std::string> ball;      // "X,Y", m
  std::optional<std::string> ball_vel;  // "VX,VY", m/s
  std::vector<std::string> robots;      // each TEAM,ID,X,Y,HEADING[,VX,VY]
  std::vector<std::string> commands;  // each TEAM,ID,T0,T1,VX,VY,OMEGA[,FRAME[,KICK[,KICK_SPEED]]]
  std::string json_path;              // empty: no JSON output
  bool quiet = false;                 // no per-event lines
};

// Adds the `sim` subcommand to `parent`, parsing into `options`. Values that can be checked
// alone (preset names, ranges, the forms of --robot and --command, the --json directory) are
// checked by the parser, so they fail before anything runs.
CLI::App* add_sim_command(CLI::App& parent, SimOptions& options);

// The scene to run: the file (or the built-in scene) with the options applied, validated.
// --robot with the (team, id) of a scene robot moves that robot, else adds one; robots named
// by --command lose their scene commands in favour of the --command ones. Throws InputError.
Scene compose_scene(const SimOptions& options);

// Runs the command; returns the exit code (0 ok, 1 output could not be written). Throws
// InputError for bad input, before any output file exists.
int run_sim(const SimOptions& options, std::ostream& out);

}  // namespace sslrl::app
