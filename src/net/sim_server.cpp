#include "net/sim_server.hpp"

#include <algorithm>
#include <chrono>
#include <deque>
#include <cmath>
#include <limits>
#include <ostream>
#include <random>
#include <vector>

#include <fmt/format.h>

#include "net/bridge.hpp"
#include "net/codec.hpp"
#include "net/referee.hpp"
#include "net/ssl_log.hpp"
#include "sim/step.hpp"

namespace sslrl::net {

namespace {

constexpr double kMaxSpeed = 100.0;
constexpr int kMaxDatagramsPerDrain = 1000;  // a flood cannot starve the simulation

double unix_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}
// Removes robot `index`, keeping the others in order (sim::State has no removal of its own).
void remove_robot(sim::State& s, int index) {
  for (int i = index; i + 1 < s.num_robots; ++i) s.robots[static_cast<std::size_t>(i)] = s.robots[static_cast<std::size_t>(i + 1)];
  --s.num_robots;
  s.robots[static_cast<std::size_t>(s.num_robots)] = sim::RobotState{};
}

bool finite_opt(const std::optional<double>& v) { return !v || std::isfinite(*v); }

enum class Port { control, blue, yellow, grsim };

const char* team_name(sim::Team t) { return t == sim::Team::blue ? "blue" : "yellow"; }

// A random version-4 UUID for the tracked-vision source: constant while the server runs.
std::string make_uuid() {
  std::random_device rd;
  std::uniform_int_distribution<int> hex(0, 15);
  std::string u = "xxxxxxxx-xxxx-4xxx-yxxx-xxxxxxxxxxxx";
  for (char& c : u) {
    if (c == 'x' || c == 'y') {
      const int v = c == 'x' ? hex(rd) : 8 + hex(rd) % 4;
      c = "0123456789abcdef"[v];
    }
  }
  return u;
}

}  // namespace

std::string describe(const ServerCounters& c) {
  return fmt::format(
      "frames {}, vision packets {} ({} send failures), tracked packets {}, referee packets {}, datagrams received {}, "
      "malformed {}, oversized {}, robot commands {}, simulator commands {}, grSim packets {}, errors returned {}",
      c.frames, c.vision_sent, c.send_failures, c.tracked_sent, c.referee_sent, c.received, c.malformed, c.oversized,
      c.robot_commands, c.simulator_commands, c.grsim_packets, c.errors_returned);
}

struct SimServer::Impl {
  struct Slot {
    sim::RobotCommand command;
    double last = -std::numeric_limits<double>::infinity();  // simulated s of the last command
  };

  SimServerConfig config;
  sim::Model model;
  sim::State state;
  sim::Rng vision_rng{1};                 // the cameras' noise and misses
  struct InFlight {
    double due = 0.0;                     // simulated time it is sent at
    DetectionFrame frame;
  };
  std::deque<InFlight> in_flight;         // captured, waiting for the latency to pass
  UdpSocket control, blue, yellow, grsim, vision;  // `vision` sends tracked and referee packets too
  ServerCounters counters;
  std::array<Slot, sim::kMaxRobots> slots{};
  std::unique_ptr<LogWriter> log;
  std::vector<char> buffer = std::vector<char>(kMaxMessageBytes + 1);
  // Clocks: detections carry t_capture/t_sent on the wall clock (unix time, as ssl-vision
  // stamps them) and the simulated clock in t_capture_camera (the camera's own clock: epoch +
  // simulated time, running at --speed and standing still while paused).
  double epoch = unix_now();  // unix time of simulated time 0
  double speed = 1.0;
  std::ostream* status = nullptr;
  std::string uuid = make_uuid();
  std::vector<DetectionFrame> last_detections;  // each camera's last frame sent, re-sent while paused
  std::uint32_t next_frame = 0;
  std::optional<KickedBall> kicked;               // the last kick, until the ball stops
  // Scripted referee.
  std::uint32_t referee_counter = 0;
  std::size_t referee_step = 0;                  // next entry of referee_steps to apply
  RefereeCommand referee_command = RefereeCommand::halt;
  std::uint64_t referee_command_time_us = 0;
  double last_referee_sent = -std::numeric_limits<double>::infinity();  // simulated s
  double last_referee_wall = 0.0;

  double sim_time() const { return static_cast<double>(state.step) * model.timing.dt; }
  Slot& slot(sim::Team team, int id) { return slots[static_cast<std::size_t>(team) * 16 + static_cast<std::size_t>(id)]; }

  explicit Impl(SimServerConfig c) : config(std::move(c)), model(sim::make_model(config.model)) {
    state = sim::make_state(config.seed);
    vision_rng = sim::Rng(config.seed ^ 0x5EE5EE5EULL);
    speed = config.speed;
    // Kick-off-like formation: blue on the -x half facing +x, yellow mirrored.
    for (int team = 0; team < 2; ++team) {
      const int n = team == 0 ? config.blue : config.yellow;
      const double side = team == 0 ? -1.0 : 1.0;
      for (int i = 0; i < n && i < sim::kMaxRobotsPerTeam; ++i) {
        const sim::Vec2 pos{side * (0.6 + 0.5 * (i % 4)), -1.5 + 1.0 * (i / 4)};
        sim::add_robot(state, team == 0 ? sim::Team::blue : sim::Team::yellow, i, pos, team == 0 ? 0.0 : 3.14159265358979323846);
      }
    }
    sim::place_ball(model, state, config.ball.value_or(sim::Vec2{}));
    control = UdpSocket::bind({config.bind_address, config.control_port});
    blue = UdpSocket::bind({config.bind_address, config.blue_port});
    yellow = UdpSocket::bind({config.bind_address, config.yellow_port});
    grsim = UdpSocket::bind({config.bind_address, config.grsim_port});
    vision = UdpSocket::sender(config.multicast_interface, 1, config.bind_address);
    referee_command_time_us = static_cast<std::uint64_t>(unix_now() * 1e6);
    if (!config.log_path.empty()) log = std::make_unique<LogWriter>(config.log_path);
  }

  void say(const std::string& line) {
    if (status) *status << line << "\n" << std::flush;
  }

  void reply(const UdpSocket& s, const Endpoint& to, const std::string& bytes, std::size_t errors) {
    counters.errors_returned += errors;
    if (!s.send_to(to, bytes)) ++counters.send_failures;
  }

  // An answer to a datagram that is not a message of the port's type, as the ER-Force
  // simulator gives: the sender learns that it was read and refused.
  static SimulatorError unreadable(std::size_t size, const char* expected) {
    return {error_code::kUnreadable, fmt::format("{} bytes that are not a {} (truncated, another message, or a required field missing)",
                                                  size, expected)};
  }

  void handle_robot_control(sim::Team team, const UdpSocket& s, Bytes bytes, const Endpoint& from) {
    const auto msg = decode_robot_control(bytes);
    if (!msg) {
      ++counters.malformed;
      RobotControlResponse resp;
      resp.errors.push_back(unreadable(bytes.size(), "RobotControl"));
      reply(s, from, encode(resp), 1);
      return;
    }
    RobotControlResponse resp;
    for (const WireRobotCommand& w : msg->commands) {
      const int index = w.id >= 0 && w.id < 16 ? sim::find_robot(state, team, w.id) : -1;
      if (index < 0) {
        resp.errors.push_back({error_code::kUnknownRobot, fmt::format("{} robot {} is not on the field", team_name(team), w.id)});
        continue;
      }
      Slot& sl = slot(team, w.id);
      sl.command = to_sim(w, &resp.errors);
      sl.last = sim_time();
      ++counters.robot_commands;
      const sim::RobotState& r = state.robots[static_cast<std::size_t>(index)];
      resp.feedback.push_back({w.id, sim::in_kickable_area(model, r, state.ball.pos)});
    }
    reply(s, from, encode(resp), resp.errors.size());
  }

  bool inside_walls(sim::Vec2 p, double radius) const {
    return p.x > model.wall_min.x + radius && p.x < model.wall_max.x - radius && p.y > model.wall_min.y + radius &&
           p.y < model.wall_max.y - radius;
  }

  void teleport_robot(const TeleportRobot& t, std::vector<SimulatorError>& errors) {
    if (!t.team) {
      errors.push_back({error_code::kUnknownTeam,
                        fmt::format("robot {}: its RobotId has no team (or UNKNOWN, or a value the protocol lacks); send YELLOW or BLUE",
                                    t.id)});
      return;
    }
    const sim::Team team = *t.team;
    const char* name = team_name(team);
    if (t.id < 0 || t.id >= sim::kMaxRobotsPerTeam) {
      errors.push_back({error_code::kInvalidValue, fmt::format("robot id {} is not in [0, 15]", t.id)});
      return;
    }
    if (!finite_opt(t.x) || !finite_opt(t.y) || !finite_opt(t.orientation) || !std::isfinite(t.vx) ||
        !std::isfinite(t.vy) || !std::isfinite(t.v_angular)) {
      errors.push_back({error_code::kInvalidValue, fmt::format("{} robot {}: a value is not finite", name, t.id)});
      return;
    }
    if (std::hypot(t.vx, t.vy) > kMaxWireSpeed || std::abs(t.v_angular) > kMaxWireAngularSpeed) {
      errors.push_back({error_code::kInvalidValue,
                        fmt::format("{} robot {}: velocity ({:.3g}, {:.3g}) m/s, {:.3g} rad/s is beyond {} m/s or {} rad/s; not teleported",
                                    name, t.id, t.vx, t.vy, t.v_angular, kMaxWireSpeed, kMaxWireAngularSpeed)});
      return;
    }
    if (t.by_force) {
      errors.push_back({error_code::kByForce, fmt::format("{} robot {}: by_force is not supported; teleported instead", name, t.id)});
    }
    int index = sim::find_robot(state, team, t.id);
    if (t.present && !*t.present) {
      if (index >= 0) remove_robot(state, index);
      return;
    }
    sim::Vec2 pos = index >= 0 ? state.robots[static_cast<std::size_t>(index)].pos : sim::Vec2{};
    if (t.x) pos.x = *t.x;
    if (t.y) pos.y = *t.y;
    if (!inside_walls(pos, model.robot.radius)) {
      errors.push_back({error_code::kOutsideField,
                        fmt::format("{} robot {}: ({:.3f}, {:.3f}) m is outside the walls", name, t.id, pos.x, pos.y)});
      return;
    }
    if (index < 0) {
      if (!t.present) {
        errors.push_back({error_code::kUnknownRobot, fmt::format("{} robot {} is not on the field; set present to add it", name, t.id)});
        return;
      }
      index = sim::add_robot(state, team, t.id, pos, t.orientation.value_or(0.0));
      if (index < 0) {
        errors.push_back({error_code::kTeamFull, fmt::format("{} team is full", name)});
        return;
      }
    }
    sim::RobotState& r = state.robots[static_cast<std::size_t>(index)];
    r.pos = pos;
    if (t.orientation) r.heading = sim::wrap_angle(*t.orientation);
    r.vel = {t.vx, t.vy};
    r.omega = t.v_angular;
    // A teleported robot starts afresh: stale commands would drive it off its new spot.
    slot(team, t.id) = {};
  }

  void teleport_ball(const TeleportBall& t, std::vector<SimulatorError>& errors) {
    if (!finite_opt(t.x) || !finite_opt(t.y) || !finite_opt(t.vx) || !finite_opt(t.vy)) {
      errors.push_back({error_code::kInvalidValue, "ball: a value is not finite"});
      return;
    }
    if ((t.z && *t.z != 0.0) || (t.vz && *t.vz != 0.0)) {
      errors.push_back({error_code::kBallHeight, "ball: the simulator is 2D; z and vz are ignored"});
    }
    if (t.by_force) {
      errors.push_back({error_code::kByForce, "ball: by_force is not supported; teleported instead"});
    }
    sim::Vec2 pos = state.ball.pos;
    if (t.x) pos.x = *t.x;
    if (t.y) pos.y = *t.y;
    if (!inside_walls(pos, model.ball.radius)) {
      errors.push_back({error_code::kOutsideField, fmt::format("ball: ({:.3f}, {:.3f}) m is outside the walls", pos.x, pos.y)});
      return;
    }
    sim::Vec2 vel{t.vx.value_or(0.0), t.vy.value_or(0.0)};
    const double v = sim::norm(vel);
    const double limit = model.kicker.max_kick_speed * 2.0;
    if (v > limit) {
      errors.push_back({error_code::kInvalidValue,
                        fmt::format("ball: speed {:.3g} m/s is beyond {} m/s; placed with {} m/s", v, limit, limit)});
      vel = vel * (limit / v);
    }
    sim::place_ball(model, state, pos, vel, !t.roll && v > 0.0);
    kicked.reset();
  }

  // RobotSpecs and RealismConfig: sslrl's model is fixed at start (docs/simulator.md), so every
  // request gets an error; the ER-Force custom types are read (and named in the message), any
  // other google.protobuf.Any is named by its type URL.
  void check_custom(const std::vector<AnyMessage>& custom, const char* where, bool robot_spec, std::vector<SimulatorError>& errors) {
    for (const AnyMessage& a : custom) {
      const bool known = robot_spec ? unpack_robot_spec_erforce(a).has_value() : unpack_realism_erforce(a).has_value();
      if (!known) {
        errors.push_back({error_code::kCustomType,
                          fmt::format("{}: custom type '{}' is not known to sslrl (known: {}); ignored", where, a.type_url,
                                      robot_spec ? "RobotSpecErForce" : "RealismConfigErForce")});
      }
    }
  }

  void handle_config(const SimulatorConfig& cfg, std::vector<SimulatorError>& errors) {
    if (cfg.geometry) {
      errors.push_back({error_code::kGeometry, "changing the geometry is not supported; restart sslrl sim-server with --field"});
    }
    for (const RobotSpecs& spec : cfg.robot_specs) {
      const std::string who = spec.team ? fmt::format("robot spec for {} robot {}", team_name(*spec.team), spec.id.value_or(-1))
                                        : fmt::format("robot spec for robot {} without a team", spec.id.value_or(-1));
      if (!spec.team) errors.push_back({error_code::kUnknownTeam, who + ": its RobotId has no team; send YELLOW or BLUE"});
      check_custom(spec.custom, who.c_str(), true, errors);
    }
    if (!cfg.robot_specs.empty()) {
      errors.push_back({error_code::kRobotSpecs,
                        fmt::format("{} robot spec(s) not applied: robots are fixed by the model (radius {} m, {} m/s; docs/simulator.md)",
                                    cfg.robot_specs.size(), model.robot.radius, model.robot.max_speed)});
    }
    if (cfg.realism) {
      check_custom(cfg.realism->custom, "realism config", false, errors);
      if (!cfg.realism->custom.empty()) {
        errors.push_back({error_code::kRealism, "realism configs are not applied; restart sslrl sim-server with --realism"});
      }
    }
    if (const auto& p = cfg.vision_port) {
      if (*p >= 1 && *p <= 65535) {
        config.vision.port = static_cast<std::uint16_t>(*p);
        say(fmt::format("vision now to {}", config.vision.to_string()));
      } else {
        errors.push_back({error_code::kInvalidValue, fmt::format("vision_port {} is not a port", *p)});
      }
    }
  }

  void handle_simulator_command(Bytes bytes, const Endpoint& from) {
    SimulatorResponse resp;
    const auto msg = decode_simulator_command(bytes);
    if (!msg) {
      ++counters.malformed;
      resp.errors.push_back(unreadable(bytes.size(), "SimulatorCommand"));
      reply(control, from, encode(resp), 1);
      return;
    }
    ++counters.simulator_commands;
    if (msg->control) {
      for (const TeleportRobot& t : msg->control->robots) teleport_robot(t, resp.errors);
      if (msg->control->ball) teleport_ball(*msg->control->ball, resp.errors);
      if (const auto& s = msg->control->simulation_speed) {
        if (std::isfinite(*s) && *s >= 0.0 && *s <= kMaxSpeed) {
          set_speed(*s);
        } else {
          resp.errors.push_back({error_code::kSpeed, fmt::format("simulation_speed {} is not in [0, {}]", *s, kMaxSpeed)});
        }
      }
    }
    if (msg->config) handle_config(*msg->config, resp.errors);
    reply(control, from, encode(resp), resp.errors.size());
  }

  void handle_grsim(Bytes bytes) {
    const auto msg = decode_grsim(bytes);
    if (!msg) {
      ++counters.malformed;
      return;
    }
    ++counters.grsim_packets;
    // grSim answers nothing on this port; problems only count.
    std::vector<SimulatorError> errors;
    if (msg->commands) {
      const sim::Team team = msg->commands->yellow ? sim::Team::yellow : sim::Team::blue;
      for (const GrsimRobotCommand& g : msg->commands->robots) {
        if (g.id < 0 || g.id >= 16 || sim::find_robot(state, team, g.id) < 0) continue;
        Slot& sl = slot(team, g.id);
        sl.command = to_sim(g, &errors);
        sl.last = sim_time();
        ++counters.robot_commands;
      }
    }
    if (msg->replacement) {
      for (const GrsimRobotReplacement& r : msg->replacement->robots) {
        TeleportRobot t;
        t.team = r.yellow ? sim::Team::yellow : sim::Team::blue;  // grSim's flag: always a team
        t.id = r.id;
        t.x = r.x;
        t.y = r.y;
        t.orientation = r.dir * 3.14159265358979323846 / 180.0;
        t.present = r.turn_on.value_or(true);
        teleport_robot(t, errors);
      }
      if (const auto& b = msg->replacement->ball) {
        TeleportBall t;
        t.x = b->x;
        t.y = b->y;
        t.vx = b->vx;
        t.vy = b->vy;
        teleport_ball(t, errors);
      }
    }
  }

  void drain(const UdpSocket& s, Port port) {
    for (int n = 0; n < kMaxDatagramsPerDrain; ++n) {
      const auto d = s.receive(buffer);
      if (!d) return;
      ++counters.received;
      if (d->wire_size > kMaxMessageBytes) {
        ++counters.oversized;
        continue;
      }
      const Bytes bytes(buffer.data(), d->size);
      switch (port) {
        case Port::control: handle_simulator_command(bytes, d->from); break;
        case Port::blue: handle_robot_control(sim::Team::blue, s, bytes, d->from); break;
        case Port::yellow: handle_robot_control(sim::Team::yellow, s, bytes, d->from); break;
        case Port::grsim: handle_grsim(bytes); break;
      }
    }
  }

  void drain_all() {
    drain(control, Port::control);
    drain(blue, Port::blue);
    drain(yellow, Port::yellow);
    drain(grsim, Port::grsim);
  }

  // Pacing anchor: simulated time `anchor_sim` was due at steady time `anchor_wall`.
  double anchor_wall = 0.0;
  double anchor_sim = 0.0;
  void set_speed(double s) {
    if (s != speed) say(fmt::format("simulation speed {}x", s));
    speed = s;
    anchor_wall = steady_now();
    anchor_sim = sim_time();
  }

  void step_once() {
    sim::Commands commands;
    const double now = sim_time();
    for (int i = 0; i < state.num_robots; ++i) {
      const sim::RobotState& r = state.robots[static_cast<std::size_t>(i)];
      const Slot& sl = slot(r.team, r.id);
      // Robots without a command for command_timeout stop (kicker off), as on a real field.
      if (now - sl.last <= config.command_timeout + 1e-9) commands.robot[static_cast<std::size_t>(i)] = sl.command;
    }
    const sim::StepEvents events = sim::step(model, state, commands);
    ++counters.frames;
    note_kicks(events);
  }

  // The last kick as a tracker reports it (KickedBall): where, how fast, by whom, and where the
  // ball will stop under the model's friction; dropped once the ball is at rest or touched again.
  void note_kicks(const sim::StepEvents& events) {
    for (const sim::Event& e : events) {
      if (e.type != sim::EventType::kick || e.robot < 0) continue;
      const sim::RobotState& r = state.robots[static_cast<std::size_t>(e.robot)];
      KickedBall k;
      k.pos = e.where;
      k.vel = state.ball.vel;
      k.start_timestamp = unix_now();
      sim::BallState b = state.ball;
      const double dist = sim::ball_stopping_distance(model.ball, b);
      const double v = sim::norm(b.vel);
      if (v > 0) k.stop_pos = b.pos + b.vel * (dist / v);
      k.robot_team = r.team;
      k.robot_id = r.id;
      kicked = k;
    }
    if (kicked && sim::norm(state.ball.vel) < 1e-3) kicked.reset();
  }

  void log_packet(LogMessageType type, const std::string& bytes, double unix_time) {
    if (log) log->write({static_cast<std::int64_t>(std::llround(unix_time * 1e9)), static_cast<std::int32_t>(type), bytes});
  }

  void send_packet(const VisionPacket& p, double t) {
    const std::string bytes = encode(p);
    if (vision.send_to(config.vision, bytes)) {
      ++counters.vision_sent;
    } else {
      ++counters.send_failures;
    }
    log_packet(LogMessageType::vision_2014, bytes, t);
  }

  // The cameras' frames. `fresh`: the simulation has stepped since the last frame, so every
  // camera captures the state now (the model's noise, misses and occlusion) and each frame goes
  // out once it is the model's latency old in simulated time. Paused, the last frame of each
  // camera goes out again, with a new number and capture time, as a real field's cameras keep
  // sending a scene that does not move. t_capture and t_sent are wall-clock unix time (as
  // ssl-vision stamps them); t_capture_camera is the simulated clock (epoch + simulated time).
  void send_vision(bool fresh) {
    const double now = unix_now();
    const std::uint32_t frame_number = next_frame++;
    const double sim_now = sim_time();
    const double wall_latency = speed > 0 ? model.vision.latency / speed : 0.0;
    if (fresh || last_detections.empty()) {
      for (DetectionFrame& f : detect(model, state, frame_number, now, now + wall_latency, vision_rng)) {
        f.t_capture_camera = epoch + sim_now;
        in_flight.push_back({sim_now + model.vision.latency, std::move(f)});
      }
      while (!in_flight.empty() && in_flight.front().due <= sim_now + 1e-9) {
        DetectionFrame f = std::move(in_flight.front().frame);
        in_flight.pop_front();
        f.t_sent = now;
        const auto same_camera = [&](const DetectionFrame& d) { return d.camera_id == f.camera_id; };
        if (auto it = std::find_if(last_detections.begin(), last_detections.end(), same_camera); it != last_detections.end()) {
          *it = f;
        } else {
          last_detections.push_back(f);
        }
        VisionPacket p;
        p.detection = std::move(f);
        p.source = VisionSource::other;
        send_packet(p, now);
      }
    } else {
      for (const DetectionFrame& last : last_detections) {
        VisionPacket p;
        p.detection = last;
        p.detection->frame_number = frame_number;
        p.detection->t_capture = now - model.vision.latency;
        p.detection->t_sent = now;
        p.source = VisionSource::other;
        send_packet(p, now);
      }
    }
    const auto every = static_cast<std::uint32_t>(std::max(1.0, std::round(config.geometry_interval / model.timing.dt)));
    if (frame_number % every == 0) {
      VisionPacket g;
      g.geometry = geometry_of(model);
      g.source = VisionSource::other;
      send_packet(g, now);
    }
    if (config.tracked) send_tracked(frame_number, now);
  }

  // What a perfect tracker would report: the simulator's own state, every object visible.
  void send_tracked(std::uint32_t frame_number, double now) {
    TrackerPacket t;
    t.uuid = uuid;
    t.source_name = "sslrl sim-server";
    TrackedFrame f;
    f.frame_number = frame_number;
    f.timestamp = now;
    TrackedBall b;
    b.pos = state.ball.pos;
    b.vel = state.ball.vel;
    b.visibility = 1.0;
    f.balls.push_back(b);
    for (int i = 0; i < state.num_robots; ++i) {
      const sim::RobotState& r = state.robots[static_cast<std::size_t>(i)];
      TrackedRobot tr;
      tr.team = r.team;
      tr.id = r.id;
      tr.pos = r.pos;
      tr.orientation = sim::wrap_angle(r.heading);
      tr.vel = r.vel;
      tr.vel_angular = r.omega;
      tr.visibility = 1.0;
      f.robots.push_back(tr);
    }
    f.kicked_ball = kicked;
    f.capabilities = {3};  // CAPABILITY_DETECT_KICKED_BALLS
    t.frame = f;
    const std::string bytes = encode(t);
    if (vision.send_to(*config.tracked, bytes)) {
      ++counters.tracked_sent;
    } else {
      ++counters.send_failures;
    }
    log_packet(LogMessageType::tracker_2020, bytes, now);
  }

  // The scripted referee: the command of the last step whose time has come, a message every
  // referee_interval and at once when the command changes.
  void send_referee(bool paused) {
    if (!config.referee) return;
    bool changed = false;
    while (referee_step < config.referee_steps.size() && config.referee_steps[referee_step].time <= sim_time() + 1e-9) {
      const RefereeCommand c = config.referee_steps[referee_step++].command;
      if (c != referee_command || referee_counter == 0) {
        referee_command = c;
        ++referee_counter;
        referee_command_time_us = static_cast<std::uint64_t>(unix_now() * 1e6);
        changed = true;
      }
    }
    const double now = unix_now();
    const bool due = paused ? now - last_referee_wall >= config.referee_interval
                            : sim_time() - last_referee_sent >= config.referee_interval - 1e-9;
    if (!changed && !due) return;
    last_referee_sent = sim_time();
    last_referee_wall = now;
    Referee r;
    r.source_identifier = uuid;
    r.packet_timestamp_us = static_cast<std::uint64_t>(now * 1e6);
    r.stage = 1;  // NORMAL_FIRST_HALF
    r.command = referee_command;
    r.command_counter = referee_counter;
    r.command_timestamp_us = referee_command_time_us;
    r.yellow.name = "yellow";
    r.blue.name = "blue";
    r.yellow.timeouts = r.blue.timeouts = 4;
    r.yellow.timeout_time_us = r.blue.timeout_time_us = 300000000;
    r.blue_team_on_positive_half = config.blue_on_positive_half;
    r.status_message = "sslrl sim-server scripted referee";
    const std::string bytes = encode(r);
    if (vision.send_to(*config.referee, bytes)) {
      ++counters.referee_sent;
    } else {
      ++counters.send_failures;
    }
    log_packet(LogMessageType::referee_2013, bytes, now);
  }

  void run(const std::atomic<bool>& stop) {
    const UdpSocket* sockets[] = {&control, &blue, &yellow, &grsim};
    anchor_wall = steady_now();
    anchor_sim = sim_time();
    send_referee(false);
    send_vision(true);
    while (!stop.load()) {
      if (config.duration > 0 && sim_time() >= config.duration - 1e-9) break;
      const double dt = model.timing.dt;
      // Paused, the cameras still run: a frame every dt of wall time.
      const double due = speed > 0 ? anchor_wall + (sim_time() + dt - anchor_sim) / speed : steady_now() + dt;
      const bool running = speed > 0;
      while (!stop.load()) {
        const double remaining = due - steady_now();
        if (remaining <= 0) break;
        const std::uint32_t ready = wait_readable(sockets, std::min(remaining, 0.05));
        if (ready & 1u) drain(control, Port::control);
        if (ready & 2u) drain(blue, Port::blue);
        if (ready & 4u) drain(yellow, Port::yellow);
        if (ready & 8u) drain(grsim, Port::grsim);
        if ((speed > 0) != running) break;  // paused or resumed by a command just read
      }
      drain_all();
      if (stop.load() || (speed > 0) != running) continue;
      if (!running) {
        send_vision(false);
        send_referee(true);
        continue;
      }
      step_once();
      send_referee(false);
      send_vision(true);
      // Far behind (a stalled machine): start a new schedule rather than burst to catch up.
      if (steady_now() - due > 0.25) {
        anchor_wall = steady_now();
        anchor_sim = sim_time();
      }
    }
    if (log) log->flush();
  }
};

SimServer::SimServer(SimServerConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {}
SimServer::~SimServer() = default;

void SimServer::run(const std::atomic<bool>& stop, std::ostream* status) {
  impl_->status = status;
  impl_->run(stop);
}

const ServerCounters& SimServer::counters() const { return impl_->counters; }
std::uint16_t SimServer::control_port() const { return impl_->control.local_port(); }
std::uint16_t SimServer::blue_port() const { return impl_->blue.local_port(); }
std::uint16_t SimServer::yellow_port() const { return impl_->yellow.local_port(); }
std::uint16_t SimServer::grsim_port() const { return impl_->grsim.local_port(); }
std::uint32_t SimServer::sending_address() const { return impl_->vision.local_address(); }
const sim::State& SimServer::state() const { return impl_->state; }

}  // namespace sslrl::net
