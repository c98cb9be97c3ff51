#include "app/net_commands.hpp"

#include <fmt/format.h>

#include <atomic>
#include <charconv>
#include <chrono>
#include <csignal>
#include <cmath>
#include <filesystem>
#include <memory>
#include <iostream>
#include <limits>
#include <set>
#include <ostream>
#include <system_error>
#include <thread>

#include "app/atomic_file.hpp"
#include "app/option_values.hpp"
#include "app/scene.hpp"
#include "common/bounded_read.hpp"
#include "net/bridge.hpp"
#include "net/client.hpp"
#include "net/codec.hpp"
#include "net/referee.hpp"
#include "net/sim_server.hpp"
#include "net/ssl_log.hpp"
#include "rl/learner.hpp"
#include "rl/model_file.hpp"
#include "rl/td_value_iteration.hpp"
#include "skills/shoot.hpp"

namespace sslrl::app {

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_stop_signal(int) { g_stop.store(true); }

// SIGINT and SIGTERM end the command cleanly (counters printed, log closed).
void install_stop_handlers() {
  g_stop.store(false);
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

net::Endpoint endpoint_option(std::string_view option, const std::string& text,
                              std::optional<std::uint16_t> default_port = {}) {
  const auto e = net::parse_endpoint(text, default_port);
  if (!e) {
    throw InputError(fmt::format("{}: '{}' is not an address; expected A.B.C.D:PORT (IPv4) or localhost:PORT", option, text));
  }
  return *e;
}

std::uint32_t interface_option(std::string_view option, const std::string& text) {
  if (text.empty()) return 0;
  const auto a = net::parse_ipv4(text);
  if (!a) throw InputError(fmt::format("{}: '{}' is not an IPv4 interface address, e.g. 127.0.0.1", option, text));
  return *a;
}

sim::FieldPreset field_option(const std::string& text) {
  const auto p = sim::parse_field_preset(text);
  if (!p) throw InputError(fmt::format("--field: '{}' is not a field preset; allowed: {}", text, sim::kFieldPresetNames));
  return *p;
}

net::Protocol protocol_option(const std::string& text) {
  return text == "grsim" ? net::Protocol::grsim : net::Protocol::simulation;
}

std::string what_of(const std::system_error& e) { return e.what(); }

net::MoveKind velocity_frame_option(const std::string& text) {
  return text == "field" ? net::MoveKind::global : net::MoveKind::local;
}

int attack_option(const std::string& text) { return text == "-x" ? -1 : +1; }

// --referee ADDR|none and --referee-interface for play and eval --external. The default group
// is joined if it can be: without a network that carries multicast the client plays on without
// a referee (and says so); an address given explicitly must work.
net::RefereeConfig referee_option(const std::string& address, bool given, const std::string& iface_text,
                                  const std::string& iface_option, const std::string& attack, std::ostream& out) {
  net::RefereeConfig r;
  r.attack_sign = attack_option(attack);
  r.interface = interface_option(iface_option, iface_text);
  if (address == "none") {
    r.address.reset();
    return r;
  }
  r.address = endpoint_option("--referee", address, net::kRefereeGroup.port);
  try {
    net::RefereeListener probe(*r.address, r.interface);
  } catch (const std::system_error& e) {
    if (given) throw InputError(fmt::format("--referee: cannot listen on {}: {}", r.address->to_string(), what_of(e)));
    out << fmt::format("referee: cannot listen on {} ({}); playing without a referee\n", r.address->to_string(), what_of(e));
    r.address.reset();
  }
  return r;
}

// --referee "T:COMMAND,...": simulated seconds, increasing, and Referee.Command names.
std::vector<net::RefereeStep> referee_steps_option(const std::string& text) {
  std::vector<net::RefereeStep> steps;
  const std::string form = "T:COMMAND[,T:COMMAND...] with T in simulated seconds, increasing, e.g. 0:HALT,2:STOP,4:NORMAL_START";
  std::string_view rest = text;
  while (!rest.empty()) {
    const std::size_t comma = rest.find(',');
    const std::string_view item = rest.substr(0, comma);
    rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
    const std::size_t colon = item.find(':');
    if (colon == std::string_view::npos) throw InputError(fmt::format("--referee: '{}' is not {}", item, form));
    double t = 0.0;
    const std::string_view time = item.substr(0, colon);
    const auto [end, ec] = std::from_chars(time.data(), time.data() + time.size(), t);
    if (ec != std::errc{} || end != time.data() + time.size() || !std::isfinite(t) || t < 0.0 ||
        (!steps.empty() && t < steps.back().time)) {
      throw InputError(fmt::format("--referee: '{}' in '{}' is not a time; expected {}", time, item, form));
    }
    const auto command = net::parse_referee_command(item.substr(colon + 1));
    if (!command) {
      throw InputError(fmt::format("--referee: '{}' is not a referee command; allowed: {}", item.substr(colon + 1),
                                   net::referee_command_names()));
    }
    steps.push_back({t, *command});
  }
  if (steps.empty()) throw InputError(fmt::format("--referee: empty; expected {}", form));
  return steps;
}

ExperimentConfig load_experiment(const std::string& path, const WorldPreset* world = nullptr) {
  return path.empty() ? default_experiment(world) : load_experiment_file(path, {}, world);
}

}  // namespace

CLI::App* add_sim_server_command(CLI::App& app, SimServerOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "sim-server",
      "Run the simulator as an SSL simulator on the network: vision to the multicast group, robot "
      "control (simulation protocol) on 10301/10302, simulator control on 10300, grSim commands on 20011");
  cmd->add_option("--field", o.field, "Field preset: thesis, div_b or div_a (default div_b)");
  cmd->add_option("--blue", o.blue, "Blue robots at the start, 0-16 (default 6)")->check(integer_in(0, 16));
  cmd->add_option("--yellow", o.yellow, "Yellow robots at the start, 0-16 (default 6)")->check(integer_in(0, 16));
  cmd->add_option("--world", o.world,
                  fmt::format("World preset (ball, robots, kicker, cameras, noise, latency): {} or a world file "
                              "(default ideal: one exact camera)", shipped_world_names()));
  cmd->add_option("--vision-address", o.vision_address, "Where vision goes, multicast or unicast (default 224.5.23.2:10020)");
  cmd->add_flag("--localhost", o.localhost, "Bind the ports on 127.0.0.1 only and send multicast on the loopback interface");
  cmd->add_option("--speed", o.speed, "Simulated seconds per wall-clock second, 0.01-100 (default 1: real time)")
      ->check(number_in(0.01, 100.0));
  cmd->add_option("--duration", o.duration, "Stop after this many simulated seconds (default: run until SIGINT/SIGTERM)")
      ->check(number_in(0.0, 1e7));
  cmd->add_option("--control-port", o.control_port, "Simulator control port (default 10300; 0: any free port)")->check(integer_in(0, 65535));
  cmd->add_option("--blue-port", o.blue_port, "Blue robot control port (default 10301; 0: any)")->check(integer_in(0, 65535));
  cmd->add_option("--yellow-port", o.yellow_port, "Yellow robot control port (default 10302; 0: any)")->check(integer_in(0, 65535));
  cmd->add_option("--grsim-port", o.grsim_port, "grSim command port (default 20011; 0: any)")->check(integer_in(0, 65535));
  cmd->add_option("--log", o.log, "Write every vision packet sent to this SSL log file");
  cmd->add_option("--ball", o.ball, "Ball start position X,Y in m (default 0,0)");
  cmd->add_option("--seed", o.seed, "Seed of the cameras' noise and misses and of kick errors (default 1)")
      ->check(unsigned_in(0, std::numeric_limits<std::uint64_t>::max()));
  cmd->add_option("--tracked-address", o.tracked_address,
                  "Where tracked vision (TrackerWrapperPacket) goes, or none (default 224.5.23.2:10010)");
  cmd->add_option("--referee", o.referee,
                  "Publish scripted referee messages: T:COMMAND,... in simulated seconds, e.g. 0:HALT,2:STOP,4:NORMAL_START");
  cmd->add_option("--referee-address", o.referee_address, "Where the scripted referee messages go (default 224.5.23.1:10003)");
  cmd->add_option("--blue-attacks", o.blue_attacks, "+x or -x: the side the referee messages give blue (default +x)")
      ->check(CLI::IsMember({"+x", "-x"}));
  return cmd;
}

CLI::App* add_play_command(CLI::App& app, PlayOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "play", "Play a skill in an SSL simulator (or on a field) from its vision: sslrl sim-server, grSim, ER-Force");
  cmd->add_option("--skill", o.skill, "handcoded-shoot, or a model file written by 'sslrl train'");
  cmd->add_option("--config", o.config, "Experiment config of the model file (default: the embedded Experiment 1)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--team", o.team, "blue or yellow (default blue)")->check(CLI::IsMember({"blue", "yellow"}));
  cmd->add_option("--robot", o.robot, "Robot id, 0-15 (default 0)")->check(integer_in(0, 15));
  cmd->add_option("--vision", o.vision, "Vision address (default 224.5.23.2:10020, grSim's and ER-Force's)");
  cmd->add_option("--vision-interface", o.vision_interface, "Interface to join the vision multicast group on, e.g. 127.0.0.1");
  cmd->add_option("--control", o.control,
                  "Robot control address (default 127.0.0.1:10301 blue, :10302 yellow; 127.0.0.1:20011 with --protocol grsim)");
  cmd->add_option("--protocol", o.protocol, "simulation (SSL simulation protocol) or grsim (grSim_Packet)")
      ->check(CLI::IsMember({"simulation", "grsim"}));
  cmd->add_option("--target", o.target, "Shot target X,Y in m (default: the centre of the +x goal)");
  cmd->add_option("--field", o.field, "Field preset until the simulator's geometry arrives (default div_b)");
  cmd->add_option("--duration", o.duration, "Stop after this many wall-clock seconds (default: until SIGINT/SIGTERM)")
      ->check(number_in(0.0, 1e7));
  cmd->add_flag("--until-goal", o.until_goal, "Stop once the ball is in the +x goal (exit code 0), printing the time");
  cmd->add_option("--latency", o.latency, "s the tracker extrapolates beyond the capture time (default 0)")
      ->check(number_in(0.0, 1.0));
  cmd->add_option("--vision-kind", o.vision_kind,
                  "raw (SSL_WrapperPacket camera frames) or tracked (TrackerWrapperPacket; default address 224.5.23.2:10010)")
      ->check(CLI::IsMember({"raw", "tracked"}));
  cmd->add_option("--velocity-frame", o.velocity_frame,
                  "robot (local_velocity, every simulator takes it; default) or field (global_velocity)")
      ->check(CLI::IsMember({"robot", "field"}));
  cmd->add_option("--referee", o.referee, "Game controller's referee messages (default 224.5.23.1:10003), or none");
  cmd->add_option("--referee-interface", o.referee_interface, "Interface to join the referee group on (default: --vision-interface)");
  cmd->add_option("--attack", o.attack, "+x or -x: the goal the team attacks until a referee message says (default +x)")
      ->check(CLI::IsMember({"+x", "-x"}));
  return cmd;
}

CLI::App* add_replay_command(CLI::App& app, ReplayOptions& o) {
  CLI::App* cmd = app.add_subcommand("replay", "Read an SSL log file: print a summary, and send its vision packets out again");
  cmd->add_option("file", o.file, "SSL log file (SSL_LOG_FILE, version 1)")->required();
  cmd->add_option("--vision", o.vision, "Send the vision packets to this address, e.g. 224.5.23.2:10020 (default: summary only)");
  cmd->add_option("--tracked", o.tracked, "Send the tracked-vision packets to this address, e.g. 224.5.23.2:10010");
  cmd->add_option("--referee", o.referee, "Send the referee packets to this address, e.g. 224.5.23.1:10003");
  cmd->add_option("--vision-interface", o.vision_interface, "Interface for multicast, e.g. 127.0.0.1");
  cmd->add_option("--speed", o.speed, "Replay speed against the recorded times (default 1; 0: as fast as possible)")
      ->check(number_in(0.0, 1000.0));
  return cmd;
}

void add_external_eval_options(CLI::App& eval, ExternalEvalOptions& o) {
  eval.add_option("--external", o.external,
                  "Also play the test episodes in an external simulator through its control port (e.g. 127.0.0.1:10300)");
  eval.add_option("--vision", o.vision, "With --external: its vision address (default 224.5.23.2:10020)");
  eval.add_option("--vision-interface", o.vision_interface, "With --external: interface for the vision multicast group");
  eval.add_option("--control", o.control, "With --external: robot control address (default: the --external host, port 10301)");
  eval.add_option("--opponent-control", o.opponent_control,
                  "With --external: the keeper's team's control address (default: the --control host, port 10302; "
                  "grSim: its command port)");
  eval.add_option("--protocol", o.protocol, "With --external: simulation or grsim (teleports through grSim_Replacement)")
      ->check(CLI::IsMember({"simulation", "grsim"}));
  eval.add_option("--velocity-frame", o.velocity_frame, "With --external: robot (local_velocity, default) or field (global_velocity)")
      ->check(CLI::IsMember({"robot", "field"}));
  eval.add_option("--referee", o.referee, "With --external: referee messages to obey (default 224.5.23.1:10003), or none");
  eval.add_option("--referee-interface", o.referee_interface, "With --external: interface for the referee group");
  eval.add_option("--attack", o.attack, "With --external: +x or -x, the goal attacked until a referee message says (default +x)")
      ->check(CLI::IsMember({"+x", "-x"}));
  eval.add_option("--log", o.log,
                  "Write the test episodes' vision as an SSL log file (with --external: the vision received)");
}

void check_external_eval_options(const CLI::App& eval, const ExternalEvalOptions& o) {
  if (o.active()) return;
  // --log alone logs the in-process episodes (run_eval).
  for (const char* name : {"--vision", "--vision-interface", "--control", "--opponent-control", "--protocol",
                           "--velocity-frame", "--referee", "--referee-interface", "--attack"}) {
    if (eval.count(name) > 0) throw InputError(fmt::format("eval: {} only applies with --external ADDR", name));
  }
}

std::int64_t write_episode_log(const ExperimentConfig& x, const tasks::ShootTask& task,
                               web::EpisodePolicy policy, int episodes, const std::string& path) {
  net::LogWriter log(path);
  const sim::Model& model = task.model();
  const double dt = model.timing.dt;
  const auto seeds = rl::test_episode_seeds(x.learner.test_seed, episodes);
  const auto geometry_every = static_cast<std::uint64_t>(std::max(1.0, std::round(1.0 / dt)));
  // Times from the epoch of the log's first packet; each episode starts 1 s after the last ended.
  const double epoch = static_cast<double>(std::chrono::duration_cast<std::chrono::seconds>(
                                               std::chrono::system_clock::now().time_since_epoch())
                                               .count());
  double episode_start = 0.0;
  std::uint32_t frame_number = 0;
  // One clock for everything: records, t_capture and t_sent all carry epoch + t (unix time); the
  // camera clock (t_capture_camera) the simulated time, as sim-server sends it.
  auto write = [&](const net::VisionPacket& p, double t) {
    log.write({static_cast<std::int64_t>(std::llround((epoch + t) * 1e9)),
               static_cast<std::int32_t>(net::LogMessageType::vision_2014), net::encode(p)});
  };
  for (int i = 0; i < episodes; ++i) {
    tasks::ShootEpisode s = task.reset(seeds[static_cast<std::size_t>(i)]);
    const std::uint64_t first_step = s.world().step;
    // The log's cameras: the world's, with a generator of their own per episode.
    sim::Rng cameras(rl::derive_seed(seeds[static_cast<std::size_t>(i)], rl::kTestStream, 99));
    auto frame = [&](const sim::State& w) {
      const double t = episode_start + static_cast<double>(w.step - first_step) * dt;
      // Everything of a frame is logged when it is sent, the model's latency after capture.
      if ((w.step - first_step) % geometry_every == 0) {
        net::VisionPacket g;
        g.geometry = net::geometry_of(model);
        write(g, t + model.vision.latency);
      }
      for (net::DetectionFrame& f : net::detect(model, w, frame_number, epoch + t, epoch + t + model.vision.latency, cameras)) {
        f.t_capture_camera = epoch + t;
        net::VisionPacket p;
        p.detection = std::move(f);
        write(p, t + model.vision.latency);
      }
      ++frame_number;
    };
    frame(s.world());
    const tasks::FrameObserver observe = [&](const sim::State& w, const sim::StepEvents&) { frame(w); };
    for (int k = 0; k <= task.max_world_steps() && s.outcome() == tasks::kNone; ++k) {
      policy.step(task, s, observe);
    }
    episode_start += static_cast<double>(s.world().step - first_step) * dt + 1.0;
  }
  log.flush();
  return log.records();
}

int run_sim_server(const SimServerOptions& o, std::ostream& out) {
  net::SimServerConfig c;
  const sim::FieldPreset preset = field_option(o.field);
  c.model.field = sim::field_preset(preset);
  const WorldPreset world = load_world(o.world);
  world.apply(c.model);
  c.blue = o.blue;
  c.yellow = o.yellow;
  c.vision = endpoint_option("--vision-address", o.vision_address);
  c.bind_address = o.localhost ? net::kLoopback : 0;
  c.multicast_interface = o.localhost ? net::kLoopback : 0;
  c.speed = o.speed;
  c.duration = o.duration;
  c.control_port = static_cast<std::uint16_t>(o.control_port);
  c.blue_port = static_cast<std::uint16_t>(o.blue_port);
  c.yellow_port = static_cast<std::uint16_t>(o.yellow_port);
  c.grsim_port = static_cast<std::uint16_t>(o.grsim_port);
  c.log_path = o.log;
  c.seed = o.seed;
  if (o.tracked_address != "none") {
    c.tracked = endpoint_option("--tracked-address", o.tracked_address);
  } else {
    c.tracked.reset();
  }
  if (!o.referee.empty()) {
    c.referee_steps = referee_steps_option(o.referee);
    c.referee = endpoint_option("--referee-address", o.referee_address, net::kRefereeGroup.port);
  }
  c.blue_on_positive_half = o.blue_attacks == "-x";
  if (!o.ball.empty()) {
    c.ball = parse_vec2_option("--ball", o.ball);
    const sim::Model m = sim::make_model(c.model);
    if (std::abs(c.ball->x) > m.wall_max.x - m.ball.radius || std::abs(c.ball->y) > m.wall_max.y - m.ball.radius) {
      throw InputError(fmt::format("--ball: ({}, {}) m is outside the walls of {}", c.ball->x, c.ball->y, o.field));
    }
  }
  if (!o.log.empty()) {
    if (const std::string e = check_output_path(o.log); !e.empty()) throw InputError(fmt::format("--log: {}", e));
  }
  std::unique_ptr<net::SimServer> server;
  try {
    server = std::make_unique<net::SimServer>(c);
  } catch (const std::system_error& e) {
    throw InputError(what_of(e));
  }
  install_stop_handlers();
  out << fmt::format("sslrl sim-server: field {}, {} blue + {} yellow robots, world {}, speed {}x, vision to {}, tracked to {}{}\n",
                     o.field, o.blue, o.yellow, world.name, o.speed, c.vision.to_string(),
                     c.tracked ? c.tracked->to_string() : "nowhere",
                     c.referee ? fmt::format(", referee to {}", c.referee->to_string()) : "");
  out << fmt::format("ports: control={} blue={} yellow={} grsim={}\n", server->control_port(), server->blue_port(),
                     server->yellow_port(), server->grsim_port())
      << std::flush;
  server->run(g_stop, &out);
  out << "counters: " << net::describe(server->counters()) << "\n" << std::flush;
  return 0;
}

int run_play(const PlayOptions& o, std::ostream& out) {
  net::PlayConfig pc;
  net::ClientConfig& cc = pc.client;
  cc.team = o.team == "yellow" ? sim::Team::yellow : sim::Team::blue;
  cc.robot = o.robot;
  cc.protocol = protocol_option(o.protocol);
  cc.velocity = velocity_frame_option(o.velocity_frame);
  cc.vision_kind = o.vision_kind == "tracked" ? net::VisionKind::tracked : net::VisionKind::raw;
  // Tracked vision has its own default address (the raw default is grSim's and ER-Force's).
  const bool vision_given = o.vision != PlayOptions{}.vision;
  cc.vision = endpoint_option("--vision", cc.vision_kind == net::VisionKind::tracked && !vision_given ? "224.5.23.2:10010" : o.vision);
  cc.multicast_interface = interface_option("--vision-interface", o.vision_interface);
  const std::uint16_t default_port =
      cc.protocol == net::Protocol::grsim ? 20011 : (cc.team == sim::Team::blue ? 10301 : 10302);
  cc.control = o.control.empty() ? net::Endpoint{net::kLoopback, default_port}
                                 : endpoint_option("--control", o.control, default_port);
  cc.latency = o.latency;
  cc.referee = referee_option(o.referee, o.referee != PlayOptions{}.referee, o.referee_interface.empty() ? o.vision_interface : o.referee_interface,
                              o.referee_interface.empty() ? "--vision-interface" : "--referee-interface", o.attack, out);
  pc.model.field = sim::field_preset(field_option(o.field));
  pc.duration = o.duration;
  pc.until_goal = o.until_goal;
  std::optional<sim::Vec2> target;
  if (!o.target.empty()) target = parse_vec2_option("--target", o.target);

  std::function<net::Skill(const sim::Model&)> make_skill;
  if (o.skill == "handcoded-shoot") {
    make_skill = [target, id = perception::RobotId{cc.team, cc.robot}](const sim::Model& m) -> net::Skill {
      const sim::Vec2 goal = target.value_or(sim::Vec2{0.5 * m.field.length, 0.0});
      auto shooter = std::make_shared<skills::Shooter>();
      return [m, goal, shooter, id](const perception::Belief& b, double) { return shooter->command(m, b, id, goal); };
    };
  } else {
    if (!std::filesystem::exists(o.skill)) {
      throw InputError(fmt::format("--skill: '{}' is neither handcoded-shoot nor an existing model file", o.skill));
    }
    const ExperimentConfig x = load_experiment(o.config);
    std::shared_ptr<rl::Mlp> mlp;
    try {
      mlp = std::make_shared<rl::Mlp>(load_skill_model(o.skill, x).mlp);
    } catch (const rl::ModelFileError& e) {
      throw InputError(e.what());
    }
    const double gamma = x.learner.gamma;
    const tasks::ShootTaskConfig task_config = x.task;
    pc.kick_speed = task_config.kick_speed;
    cc.tracker = task_config.tracker;  // the robot's software of the experiment ([agent.tracker])
    if (target) throw InputError("--target: a learned skill aims as its experiment says (its [target])");
    if (cc.team != sim::Team::blue || cc.robot != 0) {
      throw InputError("--team/--robot: a learned skill plays blue 0, the agent of its experiment");
    }
    make_skill = [task_config, mlp, gamma](const sim::Model& m) -> net::Skill {
      // The task's physics come from the experiment; the field from the simulator's geometry.
      tasks::ShootTaskConfig tc = task_config;
      tc.model.field = m.field;
      tc.agent_model.field = m.field;
      auto task = std::make_shared<const tasks::ShootTask>(tc);
      return net::learned_skill(task, mlp, gamma);
    };
  }
  std::unique_ptr<net::PlayResult> result;
  install_stop_handlers();
  out << fmt::format("sslrl play: {} {} {}, vision {} ({}), control {} ({}, {} frame), referee {}\n", o.skill, o.team, o.robot,
                     cc.vision.to_string(), o.vision_kind, cc.control.to_string(), o.protocol, o.velocity_frame,
                     cc.referee.address ? cc.referee.address->to_string() : "none")
      << std::flush;
  try {
    result = std::make_unique<net::PlayResult>(net::play(pc, make_skill, g_stop, &out));
  } catch (const std::system_error& e) {
    throw InputError(what_of(e));
  }
  for (const net::SimulatorError& e : result->errors) out << fmt::format("simulator error {}: {}\n", e.code, e.message);
  out << fmt::format("frames {}, commands sent {}{}\n", result->frames, result->commands,
                     result->goal ? fmt::format(", goal after {:.2f} s", result->goal_time) : "");
  if (o.until_goal && !result->goal) return 1;
  return 0;
}

int run_replay(const ReplayOptions& o, std::ostream& out) {
  // Logs are read whole: a FIFO or device would block or never end.
  constexpr std::size_t kMaxLogFileBytes = std::size_t{2} << 30;  // 2 GiB
  if (const std::string problem = regular_file_problem(o.file, kMaxLogFileBytes); !problem.empty()) {
    throw InputError(fmt::format("log file '{}' {}", o.file, problem));
  }
  net::LogContents log;
  try {
    log = net::read_log(o.file);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  using Type = net::LogMessageType;
  std::optional<net::Endpoint> to_vision, to_tracked, to_referee;
  if (!o.vision.empty()) to_vision = endpoint_option("--vision", o.vision);
  if (!o.tracked.empty()) to_tracked = endpoint_option("--tracked", o.tracked);
  if (!o.referee.empty()) to_referee = endpoint_option("--referee", o.referee);
  const std::uint32_t iface = interface_option("--vision-interface", o.vision_interface);
  std::array<std::int64_t, 8> by_type{};
  std::int64_t detections = 0, geometries = 0, bad_vision = 0, tracked_frames = 0, bad_tracked = 0, bad_referee = 0;
  std::set<std::string> referee_commands;
  // The span of the messages' receive times (index and blank records carry none).
  std::optional<std::int64_t> first_ns, last_ns;
  for (const net::LogRecord& r : log.records) {
    by_type[static_cast<std::size_t>(std::clamp(r.type, 0, 7))]++;
    if (r.type != static_cast<int>(Type::blank) && r.type != static_cast<int>(Type::index_2021)) {
      first_ns = std::min(first_ns.value_or(r.timestamp_ns), r.timestamp_ns);
      last_ns = std::max(last_ns.value_or(r.timestamp_ns), r.timestamp_ns);
    }
    if (r.type == static_cast<int>(Type::vision_2014)) {
      const auto p = net::decode_vision(r.message);
      if (!p) {
        ++bad_vision;
      } else {
        detections += p->detection ? 1 : 0;
        geometries += p->geometry ? 1 : 0;
      }
    } else if (r.type == static_cast<int>(Type::tracker_2020)) {
      const auto t = net::decode_tracked(r.message);
      if (!t) {
        ++bad_tracked;
      } else {
        tracked_frames += t->frame ? 1 : 0;
      }
    } else if (r.type == static_cast<int>(Type::referee_2013)) {
      const auto ref = net::decode_referee(r.message);
      if (!ref) {
        ++bad_referee;
      } else {
        referee_commands.insert(std::string(net::referee_command_name(ref->command)));
      }
    }
  }
  const double span = first_ns ? static_cast<double>(*last_ns - *first_ns) * 1e-9 : 0.0;
  std::string index = "no index";
  if (log.index) {
    index = fmt::format("index of {} records ({})", log.index->offsets.size(),
                        log.index->matches ? "matches the records" : "does NOT match the records");
  } else if (log.damaged_index) {
    index = "a damaged index record";
  }
  out << fmt::format("{}: SSL log version {}{}, {} records over {:.2f} s, {}{}\n", o.file, log.version,
                     log.compressed ? " (gzip)" : "", log.records.size(), span, index,
                     log.truncated ? " (cut off after the last complete record)" : "");
  std::string commands;
  for (const std::string& c : referee_commands) commands += (commands.empty() ? "" : " ") + c;
  out << fmt::format("  vision 2014: {} ({} detection, {} geometry, {} undecodable); tracker: {} ({} frames, {} undecodable); "
                     "referee: {} ({} undecodable{}); other: {}\n",
                     by_type[4], detections, geometries, bad_vision, by_type[5], tracked_frames, bad_tracked, by_type[3],
                     bad_referee, commands.empty() ? "" : "; commands " + commands,
                     static_cast<std::int64_t>(log.records.size()) - by_type[4] - by_type[3] - by_type[5]);
  if (!to_vision && !to_tracked && !to_referee) return 0;
  install_stop_handlers();
  net::UdpSocket sender = net::UdpSocket::sender(iface);
  const auto wall0 = std::chrono::steady_clock::now();
  const std::int64_t t0 = first_ns.value_or(0);
  std::int64_t sent_vision = 0, sent_tracked = 0, sent_referee = 0;
  for (const net::LogRecord& r : log.records) {
    if (g_stop.load()) break;
    const std::optional<net::Endpoint>* to = nullptr;
    std::int64_t* count = nullptr;
    if (r.type == static_cast<int>(Type::vision_2014)) {
      to = &to_vision;
      count = &sent_vision;
    } else if (r.type == static_cast<int>(Type::tracker_2020)) {
      to = &to_tracked;
      count = &sent_tracked;
    } else if (r.type == static_cast<int>(Type::referee_2013)) {
      to = &to_referee;
      count = &sent_referee;
    }
    if (!to || !*to) continue;
    if (o.speed > 0) {
      const auto due = wall0 + std::chrono::nanoseconds(static_cast<std::int64_t>(static_cast<double>(r.timestamp_ns - t0) / o.speed));
      std::this_thread::sleep_until(due);
    }
    if (sender.send_to(**to, r.message)) ++*count;
  }
  if (to_vision) out << fmt::format("sent {} vision packets to {}\n", sent_vision, to_vision->to_string());
  if (to_tracked) out << fmt::format("sent {} tracked-vision packets to {}\n", sent_tracked, to_tracked->to_string());
  if (to_referee) out << fmt::format("sent {} referee packets to {}\n", sent_referee, to_referee->to_string());
  return 0;
}

int run_external_eval(const EvalOptions& eo, const ExternalEvalOptions& o, std::ostream& out) {
  if (eo.model.empty() && eo.policy.empty()) throw InputError("eval: give --model FILE or --policy handcoded|random");
  if (eo.policy != "handcoded" && eo.model.empty()) {
    throw InputError("--external: plays --model FILE or --policy handcoded");
  }
  net::ExternalEvalConfig ec;
  net::ClientConfig& cc = ec.client;
  cc.protocol = protocol_option(o.protocol);
  cc.velocity = velocity_frame_option(o.velocity_frame);
  cc.simulator_control = endpoint_option("--external", o.external, cc.protocol == net::Protocol::grsim ? 20011 : 10300);
  cc.vision = endpoint_option("--vision", o.vision);
  cc.multicast_interface = interface_option("--vision-interface", o.vision_interface);
  const std::uint16_t robot_port = cc.protocol == net::Protocol::grsim ? cc.simulator_control.port : 10301;
  cc.control = o.control.empty() ? net::Endpoint{cc.simulator_control.address, robot_port}
                                 : endpoint_option("--control", o.control, robot_port);
  const std::uint16_t opponent_port = cc.protocol == net::Protocol::grsim ? cc.control.port : 10302;
  cc.opponent_control = o.opponent_control.empty() ? net::Endpoint{cc.control.address, opponent_port}
                                                   : endpoint_option("--opponent-control", o.opponent_control, opponent_port);
  cc.referee = referee_option(o.referee, o.referee != ExternalEvalOptions{}.referee,
                              o.referee_interface.empty() ? o.vision_interface : o.referee_interface,
                              o.referee_interface.empty() ? "--vision-interface" : "--referee-interface", o.attack, std::cerr);
  if (!eo.json.empty()) {
    if (const std::string e = check_output_path(eo.json); !e.empty()) throw InputError(fmt::format("--json: {}", e));
  }
  if (!o.log.empty()) {
    if (const std::string e = check_output_path(o.log); !e.empty()) throw InputError(fmt::format("--log: {}", e));
    ec.log_path = o.log;
  }
  const WorldPreset world = load_world(eo.world);
  const ExperimentConfig x = load_experiment(eo.config, &world);
  const tasks::ShootTask task(x.task);
  cc.tracker = x.task.tracker;  // the robot's software of the experiment ([agent.tracker])
  const int episodes = eo.episodes.value_or(x.test_episodes);
  std::shared_ptr<rl::Mlp> mlp;
  if (!eo.model.empty()) {
    try {
      mlp = std::make_shared<rl::Mlp>(load_skill_model(eo.model, x).mlp);
    } catch (const rl::ModelFileError& e) {
      throw InputError(e.what());
    }
  }
  const std::string name = mlp ? "learned" : "handcoded";
  // Ours first, on the same test episodes.
  const tasks::EvaluationSummary ours = mlp ? evaluate_learned(x, task, *mlp, episodes, eo.threads)
                                            : evaluate_handcoded(x, task, episodes, eo.threads);
  out << x.title << " (" << x.source << "), " << episodes << " test episodes from seed " << x.learner.test_seed << "\n";
  out << summary_line(name + " (sslrl " + x.world + ")", ours) << "\n" << std::flush;

  const auto seeds = rl::test_episode_seeds(x.learner.test_seed, episodes);
  auto shared_task = std::make_shared<const tasks::ShootTask>(x.task);
  const double gamma = x.learner.gamma;
  auto make_skill = [&](const tasks::ShootEpisode&) -> net::Skill {
    return mlp ? net::learned_skill(shared_task, mlp, gamma) : net::handcoded_skill(shared_task);
  };
  install_stop_handlers();
  net::ExternalRun run;
  try {
    run = net::run_external_episodes(task, seeds, make_skill, ec, g_stop, &std::cerr);
  } catch (const std::system_error& e) {
    throw InputError(what_of(e));
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  const std::vector<tasks::EpisodeResult>& results = run.results;
  const tasks::EvaluationSummary theirs = tasks::summarize(results);
  if (!run.error.empty()) {
    out << fmt::format("stopped after {} of {} episodes: {}\n", results.size(), episodes, run.error);
  }
  out << summary_line(name + " (" + o.external + ")", theirs) << "\n";
  // In-process is the reference: the external rate agrees when it lies inside our 95% interval.
  const tasks::Interval a = ours.ci95();
  const bool agree = theirs.success_rate() >= a.lo - 1e-12 && theirs.success_rate() <= a.hi + 1e-12;
  out << fmt::format("external success rate {:.1f}% is {} sslrl's 95% CI {:.1f}-{:.1f}% (sslrl {:.1f}%)\n",
                     100.0 * theirs.success_rate(), agree ? "inside" : "OUTSIDE", 100.0 * a.lo, 100.0 * a.hi,
                     100.0 * ours.success_rate());
  if (!eo.json.empty()) {
    AtomicFile f(eo.json);
    f.stream() << "{\"sslrl\": " << summary_json(x, name, ours) << ",\n \"external\": " << summary_json(x, name, theirs)
               << ",\n \"external_address\": \"" << o.external << "\", \"agree\": " << (agree ? "true" : "false") << "}\n";
    f.commit();
  }
  return results.size() == static_cast<std::size_t>(episodes) ? 0 : 1;
}

}  // namespace sslrl::app
