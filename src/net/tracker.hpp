#pragma once
// A tracker in the style SSL teams run between vision and their AI: one constant-velocity
// Kalman filter per object and axis (x, y, and the unwrapped heading of robots), fed with the
// detections of every camera in capture-time order, and queried at a later time to make up
// for vision latency. Position measurement noise and acceleration noise are parameters.

#include <array>
#include <cstdint>
#include <optional>

#include "net/wire_types.hpp"
#include "sim/observe.hpp"
#include "sim/state.hpp"

namespace sslrl::net {

struct TrackerParams {
  double position_noise = 0.003;       // m, standard deviation of a detected position
  double angle_noise = 0.02;           // rad, of a detected orientation
  double ball_acceleration = 1.0;      // m/s^2, process noise of a rolling ball
  double maneuver_gate = 4.0;          // innovations beyond this many deviations (a kick, a
                                       // collision) reopen the velocity estimate
  double robot_acceleration = 6.0;     // m/s^2
  double robot_angular_acceleration = 40.0;  // rad/s^2
  double lost_after = 0.5;             // s without a detection: the object is dropped
  double ball_gate = 0.5;              // m, a ball detection farther than this from the track is
                                       // taken only if the track has had no update for 0.1 s
};

// One coordinate: [position, velocity] with its covariance.
struct Kalman1d {
  double x = 0.0, v = 0.0;
  double pxx = 1.0, pxv = 0.0, pvv = 1.0;
  void predict(double dt, double accel_sigma);
  // Returns the innovation in standard deviations.
  double update(double z, double sigma, double gate = 1e300);
};

struct Track {
  bool valid = false;
  double t = 0.0;                      // s, capture time of the last update
  Kalman1d x, y, heading;              // heading unwrapped, rad
  sim::Vec2 pos() const { return {x.x, y.x}; }
  sim::Vec2 vel() const { return {x.v, y.v}; }
};

class Tracker {
 public:
  explicit Tracker(TrackerParams params = {}) : params_(params) {}

  void update(const DetectionFrame& frame);
  void reset();

  // Newest capture time seen, s.
  double latest_time() const { return latest_t_; }
  bool has_ball() const { return ball_.valid; }
  // State extrapolated to time `t` (s, capture clock) at constant velocity.
  DetectedBall ball_at(double t, sim::Vec2* vel = nullptr) const;
  const Track* robot(sim::Team team, int id) const;
  // An observation for the skills with robot (team, id) in slot 0: the ball and the robot
  // extrapolated to time t. nullopt if either is not tracked.
  std::optional<sim::Observation> observation(sim::Team team, int id, double t) const;

 private:
  Track& slot(sim::Team team, int id) { return robots_[static_cast<std::size_t>(team) * 16 + static_cast<std::size_t>(id)]; }

  TrackerParams params_;
  Track ball_;
  std::array<Track, 32> robots_{};
  double latest_t_ = 0.0;
};

}  // namespace sslrl::net
