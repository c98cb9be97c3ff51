#include "io/recording.hpp"

#include <fmt/format.h>

#include <cmath>

namespace sslrl::io {

using nlohmann::json;

double round_frame_value(double v) {
  // Dividing the rounded integer (rather than multiplying by 1e-4) gives the double nearest
  // the decimal, which prints in its shortest form.
  const double r = std::round(v * kFrameSteps) / kFrameSteps;
  return r == 0.0 ? 0.0 : r;  // no "-0"
}

FrameEvent make_event(const sim::Event& e) {
  FrameEvent f;
  f.type = sim::to_string(e.type);
  f.robot = e.robot;
  f.x = round_frame_value(e.where.x);
  f.y = round_frame_value(e.where.y);
  f.speed = round_frame_value(e.speed);
  if (e.type == sim::EventType::goal || e.type == sim::EventType::ball_out) f.side = e.side;
  if (e.type == sim::EventType::collision) {
    f.kind = sim::to_string(e.collision);
    f.other = e.other;
    f.front = e.front;
  }
  return f;
}

Frame make_frame(const sim::State& state, const sim::StepEvents& events, double dt) {
  Frame f;
  f.step = state.step;
  f.time = round_frame_value(static_cast<double>(state.step) * dt);
  f.ball_x = round_frame_value(state.ball.pos.x);
  f.ball_y = round_frame_value(state.ball.pos.y);
  f.robots.reserve(static_cast<std::size_t>(state.num_robots));
  for (int i = 0; i < state.num_robots; ++i) {
    const sim::RobotState& r = state.robots[static_cast<std::size_t>(i)];
    f.robots.push_back({static_cast<int>(r.team), static_cast<int>(r.id), round_frame_value(r.pos.x),
                        round_frame_value(r.pos.y), round_frame_value(r.heading)});
  }
  for (const sim::Event& e : events) f.events.push_back(make_event(e));
  return f;
}

json frame_to_json(const Frame& f) {
  json robots = json::array();
  for (const RobotFrame& r : f.robots) robots.push_back({r.team, r.id, r.x, r.y, r.heading});
  json j = {{"s", f.step}, {"t", f.time}, {"b", {f.ball_x, f.ball_y}}, {"r", std::move(robots)}};
  if (!f.events.empty()) {
    json events = json::array();
    for (const FrameEvent& e : f.events) {
      json je = {{"type", e.type}, {"robot", e.robot}, {"x", e.x}, {"y", e.y}, {"speed", e.speed}};
      if (e.type == "goal" || e.type == "ball_out") je["side"] = e.side;
      if (!e.kind.empty()) {
        je["kind"] = e.kind;
        if (e.other >= 0) je["other"] = e.other;
        if (e.front != 0) je["front"] = e.front;
      }
      events.push_back(std::move(je));
    }
    j["e"] = std::move(events);
  }
  return j;
}

namespace {

const json& member(const json& j, const char* key) {
  if (!j.is_object() || !j.contains(key)) throw RecordingError(fmt::format("missing key '{}'", key));
  return j.at(key);
}

double number(const json& j, const char* what) {
  if (!j.is_number()) throw RecordingError(fmt::format("'{}' is not a number", what));
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw RecordingError(fmt::format("'{}' is not finite", what));
  return v;
}

int integer(const json& j, const char* what) {
  if (!j.is_number_integer()) throw RecordingError(fmt::format("'{}' is not an integer", what));
  return j.get<int>();
}

std::string text(const json& j, const char* what) {
  if (!j.is_string()) throw RecordingError(fmt::format("'{}' is not a string", what));
  return j.get<std::string>();
}

}  // namespace

Frame frame_from_json(const json& j) {
  Frame f;
  const json& s = member(j, "s");
  if (!s.is_number_unsigned()) throw RecordingError("'s' is not a step count");
  f.step = s.get<std::uint64_t>();
  f.time = number(member(j, "t"), "t");
  const json& b = member(j, "b");
  if (!b.is_array() || b.size() != 2) throw RecordingError("'b' is not [x, y]");
  f.ball_x = number(b[0], "b[0]");
  f.ball_y = number(b[1], "b[1]");
  const json& robots = member(j, "r");
  if (!robots.is_array()) throw RecordingError("'r' is not an array");
  for (const json& r : robots) {
    if (!r.is_array() || r.size() != 5) throw RecordingError("a robot is not [team, id, x, y, heading]");
    f.robots.push_back({integer(r[0], "team"), integer(r[1], "id"), number(r[2], "x"),
                        number(r[3], "y"), number(r[4], "heading")});
  }
  if (j.contains("e")) {
    const json& events = j.at("e");
    if (!events.is_array()) throw RecordingError("'e' is not an array");
    for (const json& je : events) {
      FrameEvent e;
      e.type = text(member(je, "type"), "type");
      e.robot = integer(member(je, "robot"), "robot");
      e.x = number(member(je, "x"), "x");
      e.y = number(member(je, "y"), "y");
      e.speed = number(member(je, "speed"), "speed");
      if (je.contains("side")) e.side = integer(je.at("side"), "side");
      if (je.contains("kind")) e.kind = text(je.at("kind"), "kind");
      if (je.contains("other")) e.other = integer(je.at("other"), "other");
      if (je.contains("front")) e.front = integer(je.at("front"), "front");
      f.events.push_back(std::move(e));
    }
  }
  return f;
}

std::string encode_recording(const Recording& r) {
  json frames = json::array();
  for (const Frame& f : r.frames) frames.push_back(frame_to_json(f));
  json j = {{"format", "sslrl-recording"},
            {"version", kRecordingVersion},
            {"experiment", r.experiment},
            {"policy", r.policy},
            {"episode", r.episode},
            {"seed", r.seed},
            {"outcome", r.outcome},
            {"decisions", r.decisions},
            {"time_to_goal_s", r.time_to_goal ? json(*r.time_to_goal) : json(nullptr)},
            {"dt", r.dt},
            {"frames", std::move(frames)}};
  return j.dump();
}

Recording decode_recording(std::string_view input, std::string_view source) {
  try {
    const json j = json::parse(input);
    if (text(member(j, "format"), "format") != "sslrl-recording") {
      throw RecordingError("not an sslrl recording ('format')");
    }
    if (const int v = integer(member(j, "version"), "version"); v != kRecordingVersion) {
      throw RecordingError(fmt::format("version {} is not supported (this build reads {})", v, kRecordingVersion));
    }
    Recording r;
    r.experiment = text(member(j, "experiment"), "experiment");
    r.policy = text(member(j, "policy"), "policy");
    r.episode = integer(member(j, "episode"), "episode");
    const json& seed = member(j, "seed");
    if (!seed.is_number_unsigned()) throw RecordingError("'seed' is not an unsigned integer");
    r.seed = seed.get<std::uint64_t>();
    r.outcome = text(member(j, "outcome"), "outcome");
    r.decisions = integer(member(j, "decisions"), "decisions");
    const json& ttg = member(j, "time_to_goal_s");
    if (!ttg.is_null()) r.time_to_goal = number(ttg, "time_to_goal_s");
    r.dt = number(member(j, "dt"), "dt");
    if (!(r.dt > 0)) throw RecordingError("'dt' is not positive");
    const json& frames = member(j, "frames");
    if (!frames.is_array()) throw RecordingError("'frames' is not an array");
    r.frames.reserve(frames.size());
    for (const json& f : frames) r.frames.push_back(frame_from_json(f));
    return r;
  } catch (const json::exception& e) {
    throw RecordingError(fmt::format("{}: {}", source, e.what()));
  } catch (const RecordingError& e) {
    throw RecordingError(fmt::format("{}: {}", source, e.what()));
  }
}

json index_entry(const Recording& r, const std::string& file) {
  int events = 0;
  for (const Frame& f : r.frames) events += static_cast<int>(f.events.size());
  return {{"file", file},         {"episode", r.episode},
          {"seed", r.seed},       {"policy", r.policy},
          {"outcome", r.outcome}, {"frames", r.frames.size()},
          {"events", events},     {"time_to_goal_s", r.time_to_goal ? json(*r.time_to_goal) : json(nullptr)}};
}

std::string recording_file_name(int episode) { return fmt::format("episode_{:04d}.json", episode); }

}  // namespace sslrl::io
