// sslrl: the command-line front door. Each subcommand lives in its own app/*_command.cpp;
// this file wires them into one CLI11 app and turns outcomes into exit codes:
//   0 success (also --help, --version), 1 runtime failure, 2 bad input (one line on stderr),
//   130 / 143 stopped by SIGINT / SIGTERM after saving (train, report).

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "app/bench_command.hpp"
#include "app/report_command.hpp"
#include "app/run_directory.hpp"
#include "app/net_commands.hpp"
#include "app/scene.hpp"
#include "app/serve_command.hpp"
#include "app/sim_command.hpp"
#include "app/train_command.hpp"
#include "app/version.hpp"
#include "dist/cluster.hpp"

namespace {

constexpr int kExitFailure = 1;
constexpr int kExitBadInput = 2;

// The deepest subcommand the user named, for "see 'sslrl sim --help'".
std::string command_path(const CLI::App& app) {
  std::string path = app.get_name();
  const CLI::App* current = &app;
  while (true) {
    const auto selected = current->get_subcommands();
    if (selected.empty()) break;
    current = selected.front();
    path += " " + current->get_name();
  }
  return path;
}

}  // namespace

namespace {

// The MPI job of this process, or nullptr when it has none of several ranks (or cannot have:
// a build without MPI started by mpirun).
const sslrl::dist::Cluster* cluster_of_several() {
  try {
    const sslrl::dist::Cluster& c = sslrl::dist::Cluster::world();
    return c.size() > 1 ? &c : nullptr;
  } catch (const std::exception&) {
    return nullptr;
  }
}

std::string rank_prefix() {
  const sslrl::dist::Cluster* c = cluster_of_several();
  return c ? fmt::format("rank {} of {}: ", c->rank(), c->size()) : std::string();
}

// Prints the error; under mpirun it ends every rank (the others would wait for this one).
int fail(int code, const std::string& message) {
  fmt::print(stderr, "sslrl: {}{}\n", rank_prefix(), message);
  if (const sslrl::dist::Cluster* c = cluster_of_several()) {
    fmt::print(stderr, "sslrl: ending every rank of the job; rerun the same command (train: with --resume) to "
                       "continue from the last checkpoints\n");
    c->abort(code);
  }
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace sslrl::app;

  CLI::App app(
      "sslrl: a RoboCup Small Size League simulator and reinforcement-learning toolkit. "
      "Exit codes: 0 success, 1 runtime failure, 2 bad input.",
      "sslrl");
  app.set_version_flag("--version", fmt::format("sslrl {} ({} build)", version(), build_type()),
                       "Print the version and exit");
  app.require_subcommand(1);
  app.footer("Run 'sslrl <command> --help' for a command's options; docs/cli.md has the details.");

  SimOptions sim_options;
  BenchOptions bench_options;
  CLI::App* sim = add_sim_command(app, sim_options);
  CLI::App* bench = add_bench_command(app, bench_options);
  TrainOptions train_options;
  EvalOptions eval_options;
  CLI::App* train = add_train_command(app, train_options);
  CLI::App* eval = add_eval_command(app, eval_options);
  ReportOptions report_options;
  CLI::App* report = add_report_command(app, report_options);
  ServeOptions serve_options;
  CLI::App* serve = add_serve_command(app, serve_options);
  SimServerOptions sim_server_options;
  PlayOptions play_options;
  ReplayOptions replay_options;
  ExternalEvalOptions external_options;
  CLI::App* sim_server = add_sim_server_command(app, sim_server_options);
  CLI::App* play = add_play_command(app, play_options);
  CLI::App* replay = add_replay_command(app, replay_options);
  add_external_eval_options(*eval, external_options);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line, always exit code 2: CLI11's own codes vary by error kind.
    fmt::print(stderr, "sslrl: error: {} (see '{} --help')\n", e.what(), command_path(app));
    return kExitBadInput;
  }

  try {
    if (sim->parsed()) return run_sim(sim_options, std::cout);
    if (bench->parsed()) return run_bench(bench_options, std::cout);
    if (train->parsed()) return run_train(train_options, std::cout);
    if (eval->parsed()) check_external_eval_options(*eval, external_options);
    if (eval->parsed() && external_options.active()) return run_external_eval(eval_options, external_options, std::cout);
    if (eval->parsed()) {
      eval_options.log = external_options.log;  // without --external: log the in-process episodes
      return run_eval(eval_options, std::cout);
    }
    if (report->parsed()) return run_report(report_options, std::cout);
    if (serve->parsed()) return run_serve(serve_options, std::cout);
    if (sim_server->parsed()) return run_sim_server(sim_server_options, std::cout);
    if (play->parsed()) return run_play(play_options, std::cout);
    if (replay->parsed()) return run_replay(replay_options, std::cout);
  } catch (const InputError& e) {
    return fail(kExitBadInput, fmt::format("error: {}", e.what()));
  } catch (const Interrupted& e) {
    // Stopped by SIGINT/SIGTERM after saving: 128 + signal, as a shell reports a killed job.
    // Under mpirun every rank stops after the same round, so none is left waiting.
    fmt::print(stderr, "sslrl: {}{}\n", rank_prefix(), e.what());
    return e.exit_code();
  } catch (const std::exception& e) {
    return fail(kExitFailure, fmt::format("error: {}", e.what()));
  }
  return kExitFailure;
}
