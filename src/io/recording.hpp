#pragma once
// Episode recordings and the frame encoding the live viewer streams: one frame per 60 Hz
// control step with every robot (team, id, x, y, heading), the ball and the step's events.
//
// JSON of a frame (compact: the viewer streams 60 of these per second to each client):
//   {"s": step, "t": s since reset, "b": [x, y], "r": [[team, id, x, y, heading], ...],
//    "e": [{"type": "kick"|"goal"|"ball_out"|"collision"|"timeout", "robot": i,
//           "x": m, "y": m, "speed": m/s, "side": +1|-1|0, "kind": collision kind,
//           "other": i, "front": 0|1}, ...]}
// team 0 = blue, 1 = yellow; "e" is left out when the step had no event; the optional keys
// of an event only when they apply. Positions and angles are rounded to 1e-4 (0.1 mm,
// 0.1 mrad) to keep the text short.
//
// A recording file (sslrl eval --record DIR writes DIR/episode_NNNN.json and DIR/index.json):
//   {"format": "sslrl-recording", "version": 1, "experiment": name, "policy": name,
//    "episode": i, "seed": s, "outcome": "goal"|"missed"|..., "decisions": n,
//    "time_to_goal_s": s or null, "dt": s, "frames": [frame, ...]}

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "sim/commands.hpp"
#include "sim/state.hpp"

namespace sslrl::io {

inline constexpr int kRecordingVersion = 1;
inline constexpr double kFrameSteps = 1e4;  // frame values are rounded to 1 / kFrameSteps (m, rad)

struct RobotFrame {
  int team = 0;          // 0 blue, 1 yellow
  int id = 0;
  double x = 0, y = 0;   // m, field frame
  double heading = 0;    // rad, field frame
  bool operator==(const RobotFrame&) const = default;
};

struct FrameEvent {
  std::string type;      // sim::to_string(EventType): kick, goal, ball_out, collision, timeout
  int robot = -1;        // robot index, -1 none
  double x = 0, y = 0;   // m, where
  double speed = 0;      // m/s: kick speed or impact speed
  int side = 0;          // goal / ball_out side
  std::string kind;      // collision kind, empty for other events
  int other = -1;        // second robot of a robot-robot collision
  int front = 0;         // ball_robot: the ball met the kicker plate
  bool operator==(const FrameEvent&) const = default;
};

struct Frame {
  std::uint64_t step = 0;
  double time = 0;       // s since reset
  double ball_x = 0, ball_y = 0;  // m
  std::vector<RobotFrame> robots;
  std::vector<FrameEvent> events;
  bool operator==(const Frame&) const = default;
};

// Rounds to the frame resolution, so a frame built here equals its decoded JSON.
double round_frame_value(double v);

Frame make_frame(const sim::State& state, const sim::StepEvents& events, double dt);
FrameEvent make_event(const sim::Event& e);

nlohmann::json frame_to_json(const Frame& f);
// Throws RecordingError for a value of the wrong shape.
Frame frame_from_json(const nlohmann::json& j);

struct Recording {
  std::string experiment;
  std::string policy;
  int episode = 0;
  std::uint64_t seed = 0;
  std::string outcome;              // tasks::outcome_name of the final outcome, or "truncated"
  int decisions = 0;
  std::optional<double> time_to_goal;  // s
  double dt = 1.0 / 60.0;           // s per frame
  std::vector<Frame> frames;
  bool operator==(const Recording&) const = default;
};

class RecordingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::string encode_recording(const Recording& r);
// `source` names the text in errors. Throws RecordingError for anything malformed.
Recording decode_recording(std::string_view text, std::string_view source);

// One line of DIR/index.json per recording: {file, episode, seed, outcome, frames, events}.
nlohmann::json index_entry(const Recording& r, const std::string& file);
std::string recording_file_name(int episode);  // "episode_0007.json"

}  // namespace sslrl::io
