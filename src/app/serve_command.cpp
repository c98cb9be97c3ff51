#include "app/option_values.hpp"
#include "app/serve_command.hpp"

#include "app/report_command.hpp"

#include <fmt/format.h>
#include <pthread.h>
#include <signal.h>

#include <filesystem>
#include <ostream>
#include <thread>

#include "app/scene.hpp"
#include "rl/model_file.hpp"
#include "web/server.hpp"

namespace sslrl::app {

namespace fs = std::filesystem;

web::ViewerExperiment viewer_experiment(const ExperimentConfig& x) {
  web::ViewerExperiment v;
  v.name = x.name;
  v.title = x.title;
  v.task = x.task;
  v.gamma = x.learner.gamma;
  v.test_seed = x.learner.test_seed;
  const auto shapes = skill_shapes(x);
  v.mlp_shapes.assign(shapes.begin(), shapes.end());
  return v;
}

CLI::App* add_serve_command(CLI::App& app, ServeOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "serve",
      "Serve the browser viewer: the live simulator (60 Hz, play/pause/step/reset, speed, "
      "experiment and policy, drag the ball or a robot), replays of recorded episodes and a "
      "training dashboard. Prints the URL; stops on Ctrl-C.");
  cmd->add_option("--host", o.host, "Address to bind: an IPv4 or IPv6 address or localhost (default 127.0.0.1: this machine only)")
      ->check([](const std::string& h) { return web::check_bind_host(h); });
  cmd->add_option("--allow-host", o.allow_hosts,
                  "A host name the page may be opened under besides the address (e.g. the machine's name with "
                  "--host 0.0.0.0); requests naming another Host are refused");
  cmd->add_option("--port", o.port, "TCP port; 0 picks a free one")->check(integer_in(0, 65535));
  cmd->add_option("--run", o.run, "Run directory of 'sslrl train' for the dashboard (followed live)");
  cmd->add_option("--records", o.records, "Directory written by 'sslrl eval --record' for the replay");
  cmd->add_option("--model", o.model, "Model file to offer as the 'learned' live policy");
  cmd->add_option("--experiment", o.experiments, "More experiment configs (TOML) for the live view")
      ->check(CLI::ExistingFile);
  cmd->add_option("--world", o.world,
                  fmt::format("World the live episodes play in: {} or a world file (default {})", shipped_world_names(),
                              kDefaultWorld));
  return cmd;
}

namespace {

std::shared_ptr<const rl::Mlp> load_mlp(const fs::path& path, const ExperimentConfig& x, const char* option) {
  try {
    return std::make_shared<const rl::Mlp>(load_skill_model(path.string(), x).mlp);
  } catch (const rl::ModelFileError& e) {
    throw InputError(fmt::format("{}: {}", option, e.what()));
  }
}

void require_directory(const std::string& dir, const char* option) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(fmt::format("{}: '{}' is not a directory", option, dir));
}

}  // namespace

int run_serve(const ServeOptions& o, std::ostream& out) {
  // Everything checked before anything starts.
  const WorldPreset world = load_world(o.world);
  const ExperimentConfig base = default_experiment(&world);
  std::vector<web::ViewerExperiment> experiments{viewer_experiment(base)};
  // Every shipped experiment and variant (Experiment 1 is the default above).
  for (const ReportEntry& e : select_experiments("")) {
    const ExperimentConfig x = parse_experiment(e.text, fmt::format("experiments/{}.toml", e.stem), e.variant, &world);
    if (x.name != base.name) experiments.push_back(viewer_experiment(x));
  }
  for (const std::string& file : o.experiments) {
    experiments.push_back(viewer_experiment(load_experiment_file(file, {}, &world)));
  }
  std::vector<web::LiveModel> models;
  if (!o.model.empty()) models.push_back({"learned", load_mlp(o.model, base, "--model")});

  web::ServerOptions options;
  options.host = o.host;
  options.port = o.port;
  options.allowed_hosts = o.allow_hosts;
  if (!o.run.empty()) {
    require_directory(o.run, "--run");
    web::RunSource run{o.run, viewer_experiment(base)};
    ExperimentConfig run_config = base;
    const fs::path config = fs::path(o.run) / "config.toml";
    if (fs::exists(config)) {
      run_config = load_experiment_file(config.string(), {}, &world);
      run.experiment = viewer_experiment(run_config);
      if (run.experiment.name == base.name) {
        run.experiment.name += " (run)";
      }
      experiments.push_back(run.experiment);
    }
    const fs::path model = fs::path(o.run) / "model.sslrl";
    if (fs::exists(model) && o.model.empty()) {
      models.push_back({"learned", load_mlp(model, run_config, "--run")});
    }
    options.run = std::move(run);
  }
  if (!o.records.empty()) {
    require_directory(o.records, "--records");
    options.records = o.records;
  }

  // SIGINT and SIGTERM are taken by sigwait below, in this thread only: block them before
  // any thread starts so every thread inherits the mask.
  // A client that vanishes mid-write must not kill the server: cpp-httplib sends without
  // MSG_NOSIGNAL, so a write to a closed socket would raise SIGPIPE. Ignored, the write just
  // fails and that client's stream ends.
  signal(SIGPIPE, SIG_IGN);
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  web::FrameHub hub;
  web::LiveSession live(std::move(experiments), std::move(models), hub);
  web::ViewerServer server(options, live, hub);
  int port = 0;
  try {
    port = server.bind();
  } catch (const std::runtime_error& e) {
    throw InputError(fmt::format("--host/--port: {}", e.what()));
  }
  live.start();
  bool ok = true;
  std::thread http([&] { ok = server.listen(); });
  out << "sslrl viewer: http://" << (o.host.find(':') != std::string::npos ? "[" + o.host + "]" : o.host)
      << ":" << port << "/" << std::endl;
  int signal_number = 0;
  sigwait(&stop_signals, &signal_number);
  server.stop();
  http.join();
  live.stop();
  out << "stopped (" << (signal_number == SIGINT ? "SIGINT" : "SIGTERM") << ")" << std::endl;
  return ok ? 0 : 1;
}

}  // namespace sslrl::app
