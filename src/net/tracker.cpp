#include "net/tracker.hpp"

#include <cmath>

namespace sslrl::net {

void Kalman1d::predict(double dt, double a) {
  // x' = x + v dt; process noise from white acceleration of deviation a.
  x += v * dt;
  const double q = a * a;
  const double dt2 = dt * dt;
  pxx += dt * (2.0 * pxv + dt * pvv) + q * dt2 * dt2 / 4.0;
  pxv += dt * pvv + q * dt2 * dt / 2.0;
  pvv += q * dt2;
}

double Kalman1d::update(double z, double sigma, double gate) {
  double s = pxx + sigma * sigma;
  const double normalized = std::abs(z - x) / std::sqrt(s);
  if (normalized > gate) {
    // A jump the motion model cannot explain: forget the velocity and let this measurement
    // (and the next) set it afresh.
    pvv += 100.0;
    pxx += sigma * sigma * normalized;
    pxv = 0.0;
    s = pxx + sigma * sigma;
  }
  const double kx = pxx / s;
  const double kv = pxv / s;
  const double innovation = z - x;
  x += kx * innovation;
  v += kv * innovation;
  const double pxx0 = pxx, pxv0 = pxv;
  pxx -= kx * pxx0;
  pxv -= kx * pxv0;
  pvv -= kv * pxv0;
  return normalized;
}

namespace {

void start(Track& tr, double t, sim::Vec2 p, double heading, double sigma, double angle_sigma) {
  tr.valid = true;
  tr.t = t;
  tr.x = {p.x, 0.0, sigma * sigma, 0.0, 4.0};
  tr.y = {p.y, 0.0, sigma * sigma, 0.0, 4.0};
  tr.heading = {heading, 0.0, angle_sigma * angle_sigma, 0.0, 25.0};
}

}  // namespace

void Tracker::reset() {
  ball_ = {};
  for (Track& t : robots_) t = {};
  latest_t_ = 0.0;
}

void Tracker::update(const DetectionFrame& f) {
  const double t = f.t_capture;
  if (!std::isfinite(t)) return;
  if (t > latest_t_) latest_t_ = t;
  const TrackerParams& p = params_;
  // Ball: the detection closest to the track (or any, without a track).
  const DetectedBall* best = nullptr;
  double best_d = 1e300;
  for (const DetectedBall& b : f.balls) {
    if (!std::isfinite(b.pos.x) || !std::isfinite(b.pos.y)) continue;
    const double d = ball_.valid ? sim::norm(b.pos - ball_at(t).pos) : 0.0;
    if (d < best_d) {
      best_d = d;
      best = &b;
    }
  }
  if (ball_.valid && t - ball_.t > p.lost_after) ball_.valid = false;
  if (best) {
    if (!ball_.valid || (best_d > p.ball_gate && t - ball_.t > 0.1)) {
      start(ball_, t, best->pos, 0.0, p.position_noise, p.angle_noise);
    } else if (best_d <= p.ball_gate && t > ball_.t) {
      const double dt = t - ball_.t;
      ball_.x.predict(dt, p.ball_acceleration);
      ball_.y.predict(dt, p.ball_acceleration);
      ball_.x.update(best->pos.x, p.position_noise, p.maneuver_gate);
      ball_.y.update(best->pos.y, p.position_noise, p.maneuver_gate);
      ball_.t = t;
    }
  }
  for (const DetectedRobot& r : f.robots) {
    if (r.id < 0 || r.id >= 16 || !std::isfinite(r.pos.x) || !std::isfinite(r.pos.y) || !std::isfinite(r.orientation)) continue;
    Track& tr = slot(r.team, r.id);
    if (tr.valid && t - tr.t > p.lost_after) tr.valid = false;
    if (!tr.valid) {
      start(tr, t, r.pos, r.orientation, p.position_noise, p.angle_noise);
      continue;
    }
    if (t <= tr.t) continue;  // an older frame from another camera
    const double dt = t - tr.t;
    tr.x.predict(dt, p.robot_acceleration);
    tr.y.predict(dt, p.robot_acceleration);
    tr.heading.predict(dt, p.robot_angular_acceleration);
    tr.x.update(r.pos.x, p.position_noise);
    tr.y.update(r.pos.y, p.position_noise);
    // Unwrap: measure the orientation next to the predicted heading.
    const double z = tr.heading.x + sim::wrap_angle(r.orientation - tr.heading.x);
    tr.heading.update(z, p.angle_noise);
    tr.t = t;
  }
}

DetectedBall Tracker::ball_at(double t, sim::Vec2* vel) const {
  const double dt = t - ball_.t;
  if (vel) *vel = ball_.vel();
  return {ball_.pos() + ball_.vel() * dt, 0.0, 1.0};
}

const Track* Tracker::robot(sim::Team team, int id) const {
  if (id < 0 || id >= 16) return nullptr;
  const Track& t = robots_[static_cast<std::size_t>(team) * 16 + static_cast<std::size_t>(id)];
  return t.valid ? &t : nullptr;
}

std::optional<sim::Observation> Tracker::observation(sim::Team team, int id, double t) const {
  if (!ball_.valid) return std::nullopt;
  sim::Observation o;
  sim::Vec2 v;
  o.ball_pos = ball_at(t, &v).pos;
  o.ball_vel = v;
  {
    const Track* tr = robot(team, id);
    if (!tr) return std::nullopt;
    const double dt = t - tr->t;
    sim::RobotObservation& r = o.robots[static_cast<std::size_t>(o.num_robots++)];
    r.pos = tr->pos() + tr->vel() * dt;
    r.vel = tr->vel();
    r.heading = sim::wrap_angle(tr->heading.x + tr->heading.v * dt);
    r.omega = tr->heading.v;
  }
  return o;
}

}  // namespace sslrl::net
