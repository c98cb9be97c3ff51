#include "net/client.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <cmath>
#include <ostream>
#include <stdexcept>

#include <fmt/format.h>

#include "net/bridge.hpp"
#include "net/codec.hpp"
#include "perception/vision_link.hpp"
#include "rl/learned_policy.hpp"
#include "skills/goalkeeper.hpp"

namespace sslrl::net {

namespace {

UdpSocket open_vision(Endpoint vision, std::uint32_t iface) {
  return vision.is_multicast() ? UdpSocket::multicast_receiver(vision, iface) : UdpSocket::bind(vision, true);
}

// Reads the referee, reports a change, and turns vision and commands to the side the team
// attacks (net/referee.hpp).
void follow(RefereeGate& referee, VisionClient& vision, CommandSender& sender, std::ostream* status) {
  if (const std::string line = referee.poll(); !line.empty() && status) *status << line << "\n" << std::flush;
  vision.set_mirrored(referee.mirrored());
  sender.set_mirrored(referee.mirrored());
}

bool in_goal(const sim::Model& m, sim::Vec2 ball) {
  return ball.x > 0.5 * m.field.length && std::abs(ball.y) < 0.5 * m.field.goal_width;
}
bool out_of_field(const sim::Model& m, sim::Vec2 ball) {
  return std::abs(ball.x) > 0.5 * m.field.length || std::abs(ball.y) > 0.5 * m.field.width;
}

}  // namespace

VisionClient::VisionClient(Endpoint vision, std::uint32_t iface, VisionKind kind)
    : socket_(open_vision(vision, iface)), kind_(kind), buffer_(kMaxMessageBytes + 1) {}

void VisionClient::take(DetectionFrame f, std::vector<DetectionFrame>& out) {
  if (f.t_capture_camera) {
    const auto [it, first] = camera_offset_.try_emplace(f.camera_id, f.t_capture - *f.t_capture_camera);
    (void)first;
    f.t_capture = *f.t_capture_camera + it->second;
  }
  if (mirrored_) mirror(f);
  out.push_back(std::move(f));
}

namespace {
DetectionFrame as_detections(const TrackedFrame& t) {
  DetectionFrame f;
  f.frame_number = t.frame_number;
  f.t_capture = f.t_sent = t.timestamp;
  for (const TrackedBall& b : t.balls) f.balls.push_back({b.pos, b.z, b.visibility.value_or(1.0)});
  for (const TrackedRobot& r : t.robots) {
    if (r.team) f.robots.push_back({*r.team, r.id, r.pos, r.orientation, r.visibility.value_or(1.0), 0.0});
  }
  return f;
}
}  // namespace

std::vector<DetectionFrame> VisionClient::poll(double timeout_s) {
  std::vector<DetectionFrame> frames;
  const UdpSocket* s[] = {&socket_};
  if (!wait_readable(s, timeout_s)) return frames;
  while (auto d = socket_.receive(buffer_)) {
    ++received_;
    if (d->truncated()) {
      ++malformed_;
      continue;
    }
    const Bytes bytes(buffer_.data(), d->size);
    LogMessageType type = LogMessageType::vision_2014;
    if (kind_ == VisionKind::tracked) {
      auto t = decode_tracked(bytes);
      if (!t) {
        ++malformed_;
        continue;
      }
      if (!source_uuid_) source_uuid_ = t->uuid;
      if (t->uuid != *source_uuid_) {
        ++other_sources_;
        continue;
      }
      type = LogMessageType::tracker_2020;
      if (t->frame) {
        tracked_ = t->frame;
        take(as_detections(*t->frame), frames);
      }
    } else {
      auto p = decode_vision(bytes);
      if (!p) {
        ++malformed_;
        continue;
      }
      if (p->geometry) geometry_ = p->geometry;
      if (p->detection) take(std::move(*p->detection), frames);
    }
    if (log_) {
      const double now = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
      log_->write({static_cast<std::int64_t>(now * 1e9), static_cast<std::int32_t>(type), std::string(bytes.data(), bytes.size())});
    }
  }
  return frames;
}

void VisionClient::log_to(const std::string& path) { log_ = std::make_shared<LogWriter>(path); }

namespace {
// A simulator on this host is answered from the loopback interface only.
std::uint32_t local_side(Endpoint to) { return (to.address >> 24) == 127 ? kLoopback : 0; }
}  // namespace

CommandSender::CommandSender(Endpoint to, Protocol protocol, sim::Team team, MoveKind move)
    : socket_(UdpSocket::bind({local_side(to), 0})), to_(to), protocol_(protocol), team_(team),
      move_(move == MoveKind::global ? MoveKind::global : MoveKind::local), buffer_(kMaxMessageBytes + 1) {}

void CommandSender::send(int id, const sim::RobotCommand& command, double heading, double default_kick_speed) {
  std::string bytes;
  sim::RobotCommand c = command;
  if (mirrored_) {
    // The robot frame is the same in both worlds; a field-frame velocity and the heading turn.
    if (c.frame == sim::VelocityFrame::field) c.velocity = c.velocity * -1.0;
    heading = sim::wrap_angle(heading + 3.14159265358979323846);
  }
  if (protocol_ == Protocol::simulation) {
    RobotControl rc;
    rc.commands.push_back(to_wire(id, c, heading, default_kick_speed, move_));
    bytes = encode(rc);
  } else {
    GrsimPacket p;
    p.commands = GrsimCommands{0.0, team_ == sim::Team::yellow, {to_grsim(id, c, heading, default_kick_speed)}};
    bytes = encode(p);
  }
  if (socket_.send_to(to_, bytes)) ++sent_;
}

void CommandSender::stop(int id) { send(id, sim::RobotCommand{}, 0.0, 0.0); }

void CommandSender::teleport(const Endpoint& control, const SimulatorControl& command) {
  SimulatorControl c = command;
  if (mirrored_) mirror(c);
  if (protocol_ == Protocol::simulation) {
    SimulatorCommand cmd;
    cmd.control = c;
    socket_.send_to(control, encode(cmd));
    return;
  }
  GrsimPacket p;
  GrsimReplacement rep;
  if (c.ball) rep.ball = GrsimBallReplacement{c.ball->x, c.ball->y, c.ball->vx.value_or(0.0), c.ball->vy.value_or(0.0)};
  for (const TeleportRobot& t : c.robots) {
    rep.robots.push_back({t.x.value_or(0.0), t.y.value_or(0.0), t.orientation.value_or(0.0) * 180.0 / 3.14159265358979323846,
                          t.id, t.team == sim::Team::yellow, t.present});
  }
  p.replacement = rep;
  socket_.send_to(control, encode(p));  // grSim takes replacements on its command port
}

std::vector<SimulatorError> CommandSender::drain_responses() {
  std::vector<SimulatorError> errors;
  while (auto d = socket_.receive(buffer_)) {
    if (d->wire_size > kMaxMessageBytes) continue;
    ++responses_;
    const Bytes b(buffer_.data(), d->size);
    // Both answers are lists of SimulatorError in field 1; a RobotControlResponse may carry
    // feedback in field 2.
    if (auto r = decode_robot_control_response(b)) {
      errors.insert(errors.end(), r->errors.begin(), r->errors.end());
    } else {
      errors.push_back({"UNDECODABLE_RESPONSE",
                        fmt::format("{} bytes from {} are neither a RobotControlResponse nor a SimulatorResponse", d->size,
                                    d->from.to_string())});
    }
  }
  return errors;
}

Skill learned_skill(std::shared_ptr<const tasks::ShootTask> task, std::shared_ptr<const rl::Mlp> mlp, double gamma) {
  struct Held {
    Held(const tasks::ShootTask& t, const rl::Mlp& m, double g) : policy(t, m, g) {}
    rl::LearnedPolicy<tasks::ShootTask> policy;
    sim::RobotCommand command;
    double next = -std::numeric_limits<double>::infinity();
    double start = 0.0;
  };
  auto held = std::make_shared<Held>(*task, *mlp, gamma);
  const double dt = task->model().timing.dt;
  const double period = task->replan_steps() * dt;
  return [task, mlp, held, period, dt](const perception::Belief& belief, double t) {
    if (t >= held->next - 1e-9) {
      if (!std::isfinite(held->next)) held->start = t;
      const tasks::AgentView view{belief, static_cast<std::int32_t>(std::lround((t - held->start) / dt))};
      const int a = held->policy(view);
      held->command = task->command(a, task->kick_speed_for(task->plan(view)));
      // The next decision one period of capture time later (a lost frame does not shift it).
      held->next = std::isfinite(held->next) ? held->next + period : t + period;
      if (held->next <= t) held->next = t + period;
    }
    return held->command;
  };
}

Skill handcoded_skill(std::shared_ptr<const tasks::ShootTask> task) {
  auto agent = std::make_shared<tasks::HandcodedAgent>(*task);
  return [task, agent](const perception::Belief& belief, double) { return (*agent)(tasks::AgentView{belief, 0}); };
}

namespace {

void feed(perception::Perceiver& eyes, const std::vector<DetectionFrame>& frames) {
  for (const DetectionFrame& f : frames) eyes.take(to_camera_frame(f));
}

// Our robot's software, as in training: the tracker and the filter of its own robot.
perception::Perceiver eyes_of(const ClientConfig& cc, const sim::Model& model) {
  return perception::Perceiver(cc.tracker, 0.0,
                               perception::SelfTracker(model.robot, model.timing, {cc.team, cc.robot}));
}

}  // namespace

PlayResult play(const PlayConfig& config, const std::function<Skill(const sim::Model&)>& make_skill,
                const std::atomic<bool>& stop, std::ostream* status) {
  const ClientConfig& cc = config.client;
  VisionClient vision(cc.vision, cc.multicast_interface, cc.vision_kind);
  CommandSender sender(cc.control, cc.protocol, cc.team, cc.velocity);
  RefereeGate referee(cc.referee, cc.team);
  sim::ModelParams params = config.model;
  sim::Model model = sim::make_model(params);
  perception::Perceiver eyes = eyes_of(cc, model);
  Skill skill = make_skill(model);
  bool have_geometry = false;
  PlayResult result;
  const double start = steady_now();
  double last_vision = start;
  double first_t = -1.0;
  while (!stop.load()) {
    const double now = steady_now();
    if (config.duration > 0 && now - start >= config.duration) break;
    if (now - last_vision > cc.vision_timeout) {
      throw std::runtime_error(fmt::format("no vision from {} for {:.1f} s", cc.vision.to_string(), cc.vision_timeout));
    }
    follow(referee, vision, sender, status);
    const auto frames = vision.poll(0.05);
    if (!have_geometry && vision.geometry()) {
      params.field = field_from_geometry(*vision.geometry(), params.field);
      if (sim::validate(params).empty()) {
        model = sim::make_model(params);
        skill = make_skill(model);
        if (status) *status << fmt::format("geometry: field {:.2f} x {:.2f} m, goal {:.2f} m\n", params.field.length, params.field.width, params.field.goal_width) << std::flush;
      }
      have_geometry = true;
    }
    if (frames.empty()) continue;
    last_vision = steady_now();
    feed(eyes, frames);
    result.frames += frames.size();
    const double t = eyes.tracker().latest_time();
    if (first_t < 0) first_t = t;
    const perception::Belief belief = eyes.belief(t + cc.latency);
    const perception::RobotBelief* me = belief.robot(cc.team, cc.robot);
    if (!me || !belief.ball.valid) continue;
    // A goal is what vision has seen (the belief at the last capture), never the ball predicted
    // a latency ahead: a predicted goal may not happen.
    if (config.until_goal && in_goal(model, eyes.belief(t).ball.pos)) {
      result.goal = true;
      result.goal_time = t - first_t;
      sender.stop(cc.robot);
      break;
    }
    const sim::RobotCommand c = referee.constrain(skill(belief, t + cc.latency), me->pos, me->heading, belief.ball.pos);
    sender.send(cc.robot, c, me->heading, config.kick_speed);
    eyes.sent(t + cc.latency, c);
    ++result.commands;
    for (SimulatorError& e : sender.drain_responses()) {
      if (result.errors.size() < 8) result.errors.push_back(std::move(e));
    }
  }
  sender.stop(cc.robot);
  return result;
}

ExternalRun run_external_episodes(const tasks::ShootTask& task, std::span<const std::uint64_t> seeds,
                                  const MakeEpisodeSkill& make_skill, const ExternalEvalConfig& config,
                                  const std::atomic<bool>& stop, std::ostream* status) {
  const ClientConfig& cc = config.client;
  const tasks::ShootTaskConfig& tc = task.config();
  const sim::Model& model = task.model();
  VisionClient vision(cc.vision, cc.multicast_interface, cc.vision_kind);
  if (!config.log_path.empty()) vision.log_to(config.log_path);
  CommandSender sender(cc.control, cc.protocol, cc.team, cc.velocity);
  RefereeGate referee(cc.referee, cc.team);
  // The keeper (the other team) is ours to play too; a receiver just stands.
  const sim::Team other_team = cc.team == sim::Team::blue ? sim::Team::yellow : sim::Team::blue;
  CommandSender keeper_sender(cc.opponent_control, cc.protocol, other_team, cc.velocity);
  ExternalRun run;
  const double episode_limit = tc.max_decisions * tc.decision_steps * model.timing.dt;  // s, the task's n_max
  auto wait_frames = [&](double timeout) {
    follow(referee, vision, sender, status);
    keeper_sender.set_mirrored(referee.mirrored());
    return vision.poll(timeout);
  };
  // The experiment's robots in the simulator: ours at (cc.team, cc.robot), the keeper at
  // (other team, 0), the receiver at (cc.team, cc.robot + 1).
  const int receiver_id = (cc.robot + 1) % sim::kMaxRobotsPerTeam;

  // The episodes only mean the same thing on the same field: wait for the simulator's geometry
  // (sent about once a second) and refuse another field.
  for (const double until = steady_now() + config.geometry_timeout; !vision.geometry() && steady_now() < until && !stop.load();) {
    (void)wait_frames(0.05);
  }
  if (const auto& g = vision.geometry()) {
    const sim::FieldParams& f = model.field;
    if (std::abs(g->field_length - f.length) > 0.01 || std::abs(g->field_width - f.width) > 0.01 ||
        std::abs(g->goal_width - f.goal_width) > 0.01) {
      throw std::invalid_argument(fmt::format(
          "the simulator at {} plays on a {:.2f} x {:.2f} m field with a {:.2f} m goal, the experiment on {:.2f} x {:.2f} m "
          "with a {:.2f} m goal; start it with the experiment's field (sslrl sim-server --field thesis for Experiment 1)",
          cc.simulator_control.to_string(), g->field_length, g->field_width, g->goal_width, f.length, f.width, f.goal_width));
    }
  } else if (status) {
    *status << "no geometry received: the field is assumed to be the experiment's\n";
  }

  bool cleared = false;  // the simulator's other robots taken off the field
  for (std::size_t k = 0; k < seeds.size() && !stop.load(); ++k) {
    const tasks::ShootEpisode start = task.reset(seeds[k]);
    const sim::State& w0 = start.world();
    struct Placed {
      sim::Team team;
      int id;
      sim::Vec2 pos;
      double heading;
    };
    std::vector<Placed> placed{{cc.team, cc.robot, w0.robots[tasks::ShootTask::kAgent].pos,
                                w0.robots[tasks::ShootTask::kAgent].heading}};
    if (task.has_keeper()) {
      placed.push_back({other_team, 0, w0.robots[tasks::ShootTask::kOther].pos, w0.robots[tasks::ShootTask::kOther].heading});
    } else if (task.is_pass()) {
      placed.push_back({cc.team, receiver_id, w0.robots[tasks::ShootTask::kOther].pos, w0.robots[tasks::ShootTask::kOther].heading});
    }
    const sim::Vec2 ball = w0.ball.pos;
    SimulatorControl tele;
    tele.ball = TeleportBall{ball.x, ball.y, std::nullopt, w0.ball.vel.x, w0.ball.vel.y, std::nullopt};
    for (const Placed& p : placed) {
      TeleportRobot tr;
      tr.team = p.team;
      tr.id = p.id;
      tr.x = p.pos.x;
      tr.y = p.pos.y;
      tr.orientation = p.heading;
      tr.present = true;
      tele.robots.push_back(tr);
    }
    if (!cleared) {
      // Every other robot leaves the field, so that nothing but the experiment is in the way.
      for (const sim::Team team : {sim::Team::blue, sim::Team::yellow}) {
        for (int id = 0; id < sim::kMaxRobotsPerTeam; ++id) {
          bool ours = false;
          for (const Placed& p : placed) ours = ours || (p.team == team && p.id == id);
          if (ours) continue;
          TeleportRobot tr;
          tr.team = team;
          tr.id = id;
          tr.present = false;
          tele.robots.push_back(tr);
        }
      }
      cleared = true;
    }
    const bool moving_start = sim::norm(w0.ball.vel) > 0.0;

    // Teleport until vision shows the start state within the tolerance (a datagram may be
    // lost; a simulator may need a frame or two), the frames of all cameras merged by the
    // tracker, as every decision is made.
    perception::Perceiver eyes = eyes_of(cc, model);
    sender.stop(cc.robot);
    if (task.has_keeper()) keeper_sender.stop(0);
    const double settle_start = steady_now();
    double last_teleport = -1.0;
    bool settled = false;
    double t0 = 0.0;
    while (!stop.load() && steady_now() - settle_start < config.settle_timeout * 3) {
      // Teleported again if the start has not shown after a second (a lost packet); the
      // tracker needs that long to see the robots at rest through a realistic simulator's noise.
      if (steady_now() - last_teleport > 1.0) {
        sender.teleport(cc.simulator_control, tele);
        last_teleport = steady_now();
        eyes.reset();  // what came before the teleport is no evidence
      }
      const auto frames = wait_frames(0.05);
      feed(eyes, frames);
      if (frames.empty() || steady_now() - last_teleport < 0.05) continue;
      const perception::Belief b = eyes.belief(eyes.tracker().latest_time());
      bool ok = b.ball.valid && sim::norm(b.ball.pos - ball) < config.start_tolerance + (moving_start ? 0.1 : 0.0);
      ok = ok && (moving_start || sim::norm(b.ball.vel) < config.start_rest_speed);
      for (const Placed& p : placed) {
        const perception::RobotBelief* r = b.robot(p.team, p.id);
        ok = ok && r && sim::norm(r->pos - p.pos) < config.start_tolerance &&
             std::abs(sim::wrap_angle(r->heading - p.heading)) < config.start_heading_tolerance &&
             sim::norm(r->vel) < config.start_rest_speed;
      }
      if (ok) {
        settled = true;
        t0 = eyes.tracker().latest_time();
        break;
      }
    }
    if (!settled) {
      if (!stop.load()) {
        run.error = fmt::format(
            "episode {}: the simulator did not show the teleported start state (within {:.0f} mm and {:.2f} rad) in {:.1f} s "
            "(vision {}, control {})",
            k + 1, 1e3 * config.start_tolerance, config.start_heading_tolerance, config.settle_timeout * 3,
            cc.vision.to_string(), cc.simulator_control.to_string());
      }
      break;
    }
    sender.drain_responses();

    // The keeper's software: the same frames, its reaction delay later.
    perception::VisionLink keeper_link(1e-3 * tc.keeper_delay_ms + 0.1);
    perception::Perceiver keeper_eyes(cc.tracker, 1e-3 * tc.keeper_delay_ms,
                                      perception::SelfTracker(model.robot, model.timing, {other_team, 0}));
    Skill skill = make_skill(start);
    tasks::EpisodeResult er;
    bool kicked = false;
    double kick_t = 0.0;
    sim::Vec2 last_ball = ball;
    bool near_keeper = false;
    double last_vision = steady_now();
    while (!stop.load() && er.outcome == tasks::kNone) {
      const auto frames = wait_frames(0.05);
      if (frames.empty()) {
        if (steady_now() - last_vision > cc.vision_timeout) {
          run.error = fmt::format("episode {}: no vision from {} for {:.1f} s", k + 1, cc.vision.to_string(), cc.vision_timeout);
          break;
        }
        continue;
      }
      last_vision = steady_now();
      feed(eyes, frames);
      for (const DetectionFrame& f : frames) keeper_link.push(to_camera_frame(f));
      const double t = eyes.tracker().latest_time() + cc.latency;
      const perception::Belief belief = eyes.belief(t);
      const perception::RobotBelief* me = belief.robot(cc.team, cc.robot);
      if (!me || !belief.ball.valid) continue;
      const double elapsed = t - cc.latency - t0;
      const double speed = sim::norm(belief.ball.vel);
      if (task.has_keeper()) {
        keeper_eyes.catch_up(keeper_link, t);
        const perception::Belief kb = keeper_eyes.belief(t);
        const sim::RobotCommand kc = skills::goalkeeper(model, kb, {other_team, 0}, tc.keeper, start.keeper_spot_y());
        const perception::RobotBelief* kr = kb.robot(other_team, 0);
        keeper_sender.send(0, kc, kr ? kr->heading : 0.0, 0.0);
        keeper_eyes.sent(t, kc);
        if (const perception::RobotBelief* kn = belief.robot(other_team, 0); kn && kicked) {
          near_keeper = near_keeper || sim::norm(belief.ball.pos - kn->pos) <
                                           model.robot.radius + model.ball.radius + 0.02;
        }
      }
      if (!kicked) {
        // A ball faster than it started (a rolling start ball is no kick), still near the
        // robot (the tracker needs two or three frames to see the new speed).
        if (speed > config.kick_detect_speed + (moving_start ? sim::norm(w0.ball.vel) : 0.0) &&
            sim::norm(belief.ball.pos - me->pos) < 1.0) {
          kicked = true;
          kick_t = t;
        } else if (sim::norm(belief.ball.pos - me->pos) > tc.d_max) {
          er.outcome = tasks::kBallLost;
        } else if (elapsed >= episode_limit - 1e-9) {
          er.outcome = tasks::kTimeout;
        }
      }
      if (kicked) {
        if (task.is_pass()) {
          const perception::RobotBelief* r = belief.robot(cc.team, receiver_id);
          if (r) {
            const sim::Vec2 seg = belief.ball.pos - last_ball;
            const double len2 = sim::dot(seg, seg);
            const double u = len2 > 0.0 ? std::clamp(sim::dot(r->pos - last_ball, seg) / len2, 0.0, 1.0) : 0.0;
            if (sim::norm(last_ball + seg * u - r->pos) <= tc.receive_radius) {
              er.outcome = speed > tc.receive_max_speed ? tasks::kTooFast : tasks::kGoal;
              if (er.outcome == tasks::kGoal) er.time_to_goal = elapsed;
            }
          }
        } else if (in_goal(model, belief.ball.pos)) {
          er.outcome = tasks::kGoal;
          er.time_to_goal = elapsed;
        }
        if (er.outcome == tasks::kNone &&
            (out_of_field(model, belief.ball.pos) || speed < tc.stopped_speed || t - kick_t > tc.shot_timeout)) {
          er.outcome = near_keeper ? tasks::kSaved : tasks::kMissed;
        }
        sender.stop(cc.robot);  // the agent stands still while the shot plays out, as in the task
      } else if (er.outcome == tasks::kNone) {
        const sim::RobotCommand c = referee.constrain(skill(belief, t), me->pos, me->heading, belief.ball.pos);
        sender.send(cc.robot, c, me->heading, tc.kick_speed);
        eyes.sent(t, c);
      }
      last_ball = belief.ball.pos;
      er.decisions = static_cast<int>(elapsed / (tc.decision_steps * model.timing.dt)) + 1;
    }
    sender.stop(cc.robot);
    if (task.has_keeper()) keeper_sender.stop(0);
    if (!run.error.empty()) break;
    if (er.outcome == tasks::kNone) break;  // stopped
    run.results.push_back(er);
    if (status) {
      *status << fmt::format("episode {:>3}/{}: {}{}\n", k + 1, seeds.size(), task.outcome_name(er.outcome),
                             er.outcome == tasks::kGoal ? fmt::format(" after {:.2f} s", er.time_to_goal) : "")
              << std::flush;
    }
  }
  return run;
}

}  // namespace sslrl::net
