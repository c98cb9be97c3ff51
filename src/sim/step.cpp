#include "sim/step.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "common/cpu.hpp"
#include "common/lanes4.hpp"

namespace sslrl::sim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Gap left between bodies after a push-out, so the next sweep starts outside.
constexpr double kSkin = 1e-7;  // m
// Impacts slower than this are contacts, not collisions worth an event.
constexpr double kEventSpeed = 0.01;  // m/s
// Added to the reach of every test that skips exact work on a bound (a bounding box, a
// squared length), so that what it skips is farther than the exact test's rounding could
// ever reach: the shortcuts change no bit of the results.
constexpr double kSlack = 1e-6;  // m
// How far a robot may move (driving, or pushed) from where the robot-robot broad phase saw it
// before the pairs it found, those within this much more than touching, no longer hold. About
// one control step of driving at full speed: the broad phase runs about once a step.
constexpr double kPairMargin = 0.08;  // m
// From this many robots on, the robot-robot pass looks for candidate pairs by sort and sweep
// first; below, it tests all of at most 10 pairs (a round number, not tuned).
constexpr int kBroadPhaseMinRobots = 6;

// Up to this many sub-steps a control step, robots work out the cos and sin of their
// heading only when something needs them (see Scratch); with more, all of them at once.
constexpr int kMaxLazySubsteps = 16;

// Per-sub-step scratch shared by the stages; lives on the stack of step().
struct Scratch {
  // m, robot centres at the start of the sub-step (plain doubles: no per-step zeroing)
  double start_x[kMaxRobots];
  double start_y[kMaxRobots];
  // The heading of the robots as cos and sin: from std::cos and std::sin of the heading at the
  // start of the step, turned by each sub-step's small rotation. Only robots that need it (the
  // ball is near, or a command is in the robot frame) work it out, on first use (heading()):
  // bit i of heading_known says cos_h[i] and sin_h[i] are current, and move_robots keeps them
  // so from then on. For the others it records each sub-step's turn, which heading() replays:
  // the same operations in the same order as keeping them current from the start, so the same
  // bits, and a robot far from the ball costs no sincos.
  double cos_h[kMaxRobots];
  double sin_h[kMaxRobots];
  std::uint32_t heading_known = 0;
  double heading_at_start[kMaxRobots];     // rad
  int turns_recorded = 0;                  // sub-steps with a turn in `turns`
  // rad, by sub-step, of robots not yet known (the AVX2 lanes write it for known ones too, where
  // nothing reads it)
  double turns[kMaxLazySubsteps][kMaxRobots];
  std::uint32_t armed = 0;                 // bit i: robot i's kicker may fire in this sub-step
  // Bit i: robot i may be at a wall or a goal after its motion in this sub-step, or another
  // robot pushed it since. resolve_robots() looks at no other robot.
  std::uint32_t may_touch_static = 0;
  // Bit i: robot i is near enough to the ball to see it with its kicker, as push_out() left
  // the ball (all robots if it moved the ball). fire_kickers() looks at no other robot.
  std::uint32_t near_ball = 0;
  // The robot-robot broad phase (find_candidate_pairs), kept from sub-step to sub-step while
  // it holds: the robot centres it saw, and bit j of candidates[i] for robots i < j that may
  // touch.
  bool candidates_hold = false;
  double seen_x[kMaxRobots];
  double seen_y[kMaxRobots];
  std::uint32_t candidates[kMaxRobots];

  Vec2 start(int i) const { return {start_x[i], start_y[i]}; }
  void set_start(int i, Vec2 p) {
    start_x[i] = p.x;
    start_y[i] = p.y;
  }
};

// Records a collision unless one of the same kind between the same bodies is already recorded
// in this step. The key is compared as the values passed in (in registers): compared from an
// Event built just before, it is read back as one word from four byte stores, which waits on
// store forwarding (4 % of an 11 v 11 step, with robots at the walls).
void push_collision(StepEvents& events, CollisionKind kind, int robot, int other, Vec2 where, double speed,
                    bool front = false) {
  const auto r = static_cast<std::int8_t>(robot);
  const auto o = static_cast<std::int8_t>(other);
  for (const Event& x : events) {
    if (x.type == EventType::collision && x.collision == kind && x.robot == r && x.other == o) return;
  }
  events.push(Event{.type = EventType::collision,
                    .collision = kind,
                    .robot = r,
                    .other = o,
                    .front = static_cast<std::uint8_t>(front ? 1 : 0),
                    .where = where,
                    .speed = speed});
}

// ---------------------------------------------------------------------------------------
// Robot body geometry: a circle of radius R cut by the flat kicker plate at u = d.

struct BodyContact {
  double dist;  // m, from the body surface to the point (negative inside)
  Vec2 normal;  // field frame, unit, from the body toward the point
  bool front;   // the closest surface is the flat plate
};

// Signed distance from the robot body to a point given relative to the robot centre.
BodyContact body_contact(const Model& m, double c, double s, Vec2 rel) {
  const double R = m.robot.radius;
  const double d = m.robot.front_distance;
  const double hw = m.front_half_width;
  const double u = c * rel.x + s * rel.y;   // forward
  const double w = -s * rel.x + c * rel.y;  // left
  const double len = std::sqrt(u * u + w * w);
  Vec2 n_local{1.0, 0.0};
  double dist;
  bool front = false;
  if (u > d) {
    if (std::abs(w) <= hw) {
      dist = u - d;
      front = true;
    } else if (R * u <= d * len) {
      // The radial projection lands on the arc behind the plate.
      dist = len - R;
      n_local = {u / len, w / len};
    } else {
      const Vec2 diff{u - d, w - std::copysign(hw, w)};
      const double dl = norm(diff);
      dist = dl;
      n_local = dl > 0.0 ? diff / dl : Vec2{1.0, 0.0};
    }
  } else if (len >= R) {
    dist = len - R;
    n_local = {u / len, w / len};
  } else {
    // Inside: the nearer of the plate and the arc.
    const double to_plate = u - d;
    const double to_arc = len - R;
    if (to_plate > to_arc) {
      dist = to_plate;
      front = true;
    } else {
      dist = to_arc;
      n_local = len > 0.0 ? Vec2{u / len, w / len} : Vec2{1.0, 0.0};
    }
  }
  return {dist, rotate(n_local, c, s), front};
}

// ---------------------------------------------------------------------------------------
// Stage: robots follow their commands under limits.

// cos and sin of a small angle (|x| < 0.1 rad: a sub-step's turn) by their Taylor series;
// the truncation error is below 2e-12 there, and the arithmetic is plain IEEE, so it is as
// deterministic as the rest of the step and much cheaper than a libm sincos.
void small_angle_cos_sin(double x, double& c, double& s) {
  if (std::abs(x) >= 0.1) {
    c = std::cos(x);
    s = std::sin(x);
    return;
  }
  const double x2 = x * x;
  c = 1.0 - x2 * (0.5 - x2 * (1.0 / 24.0 - x2 * (1.0 / 720.0)));
  s = x * (1.0 - x2 * (1.0 / 6.0 - x2 * (1.0 / 120.0 - x2 * (1.0 / 5040.0))));
}

// Bit i set for every robot i of the state.
std::uint32_t all_robots(const State& state) {
  return state.num_robots >= 32 ? ~0u : (1u << state.num_robots) - 1u;
}

// A length limit and the squared length above which it may clip.
struct LengthLimit {
  double limit;
  double clip_above;  // below limit^2 by a relative 1e-12, far more than rounding

  explicit LengthLimit(double l) : limit(l), clip_above(l > 0.0 ? l * l * (1.0 - 1e-12) : -1.0) {}
};

// `v` shortened to the limit if it is longer: the same bits as
//   if (norm(v) > limit) v *= limit / norm(v);
// but the square root and the division are taken only when the squared length is above
// clip_above, and every v whose rounded norm exceeds the limit is.
Vec2 clip_length(Vec2 v, const LengthLimit& l) {
  const double len_sq = norm_sq(v);
  if (len_sq > l.clip_above) {
    const double len = std::sqrt(len_sq);
    if (len > l.limit) v *= l.limit / len;
  }
  return v;
}

// Robot i's heading as a unit vector (cos, sin), worked out on first use in the step.
Vec2 heading(Scratch& scratch, int i) {
  if (((scratch.heading_known >> i) & 1u) == 0) {
    double c = std::cos(scratch.heading_at_start[i]);
    double s = std::sin(scratch.heading_at_start[i]);
    for (int k = 0; k < scratch.turns_recorded; ++k) {
      const double turn = scratch.turns[k][i];
      if (turn == 0.0) continue;
      double ct, st;
      small_angle_cos_sin(turn, ct, st);
      const double c1 = c * ct - s * st;
      s = s * ct + c * st;
      c = c1;
    }
    scratch.cos_h[i] = c;
    scratch.sin_h[i] = s;
    scratch.heading_known |= 1u << i;
  }
  return {scratch.cos_h[i], scratch.sin_h[i]};
}

// Where a robot centre is clear of the boundary walls and the goals (resolve_robots()): inside
// [lo, hi] and |x| <= goal_x.
struct RobotBounds {
  Vec2 lo;
  Vec2 hi;
  double goal_x;

  explicit RobotBounds(const Model& m)
      : lo(m.wall_min + Vec2{m.robot.radius, m.robot.radius}),
        hi(m.wall_max - Vec2{m.robot.radius, m.robot.radius}),
        goal_x(0.5 * m.field.length - m.robot.radius - m.field.goal_wall_thickness) {}
  // One branch for the common case, a robot clear of every wall and both goals.
  bool clear(Vec2 p) const {
    return !((p.x < lo.x) | (p.x > hi.x) | (p.y < lo.y) | (p.y > hi.y) | (std::abs(p.x) > goal_x));
  }
  bool inside_walls(Vec2 p) const { return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y; }
};

// The limits of one sub-step of motion, and where a robot is clear of walls and goals.
struct MotionLimits {
  double h;       // s, the sub-step
  double dw_max;  // rad/s, the most the turn rate changes in a sub-step
  LengthLimit speed;
  LengthLimit dv;  // the most the velocity changes in a sub-step
  RobotBounds bounds;

  MotionLimits(const Model& m, double sub_dt)
      : h(sub_dt),
        dw_max(m.robot.max_angular_acceleration * sub_dt),
        speed(m.robot.max_speed),
        dv(m.robot.max_acceleration * sub_dt),
        bounds(m) {}
};

// Robot i's velocity target for this sub-step: the command, turned into the field frame by
// the heading at the start of the sub-step when it is in the robot frame.
Vec2 velocity_target(Scratch& scratch, const RobotCommand& cmd, int i) {
  if (cmd.frame != VelocityFrame::robot) return cmd.velocity;
  const Vec2 head = heading(scratch, i);
  return rotate(cmd.velocity, head.x, head.y);
}

// Robot i turns by `turn` in this sub-step: its heading, and its cos and sin if known (else
// the turn is recorded for heading()).
void turn_robot(Scratch& scratch, RobotState& r, int i, double turn) {
  const bool known = ((scratch.heading_known >> i) & 1u) != 0;
  if (turn != 0.0) {
    r.heading = wrap_angle(r.heading + turn);
    if (known) {
      const double c0 = scratch.cos_h[i];
      const double s0 = scratch.sin_h[i];
      double ct, st;
      small_angle_cos_sin(turn, ct, st);
      scratch.cos_h[i] = c0 * ct - s0 * st;
      scratch.sin_h[i] = s0 * ct + c0 * st;
    }
  }
  if (!known) scratch.turns[scratch.turns_recorded][i] = turn;
}

void move_robot(const RobotParams& rp, const MotionLimits& lim, RobotState& r, const RobotCommand& cmd,
                Scratch& scratch, int i) {
  scratch.set_start(i, r.pos);
  const Vec2 target = clip_length(velocity_target(scratch, cmd, i), lim.speed);
  // The velocity error shrinks at most by the acceleration limit, along its own direction.
  const Vec2 dv = clip_length(target - r.vel, lim.dv);
  const Vec2 v_new = r.vel + dv;
  r.pos += (r.vel + v_new) * (0.5 * lim.h);  // exact for constant acceleration
  r.vel = v_new;
  if (!lim.bounds.clear(r.pos)) scratch.may_touch_static |= 1u << i;

  const double w_target = std::clamp(cmd.omega, -rp.max_angular_speed, rp.max_angular_speed);
  const double w_new = r.omega + std::clamp(w_target - r.omega, -lim.dw_max, lim.dw_max);
  const double turn = (r.omega + w_new) * (0.5 * lim.h);
  r.omega = w_new;
  turn_robot(scratch, r, i, turn);
  r.kicker_recharge = std::max(0.0, r.kicker_recharge - lim.h);
}

#if defined(__x86_64__)
// move_robot() for robots [0, 4k), four at a time in AVX2 lanes: the same operations on each
// lane (no fused multiply-add: -ffp-contract=off), every branch a per-lane select, so the same
// bits. Gives 4k, where the scalar code goes on.
using lanes4::any;
using lanes4::M4;
using lanes4::splat4;
using lanes4::sqrt4;
using lanes4::V4;

__attribute__((target("avx2"))) inline V4 lanes(double a, double b, double c, double d) { return _mm256_setr_pd(a, b, c, d); }

// clip_length() on four vectors (x, y).
__attribute__((target("avx2"))) inline void clip_length4(V4& x, V4& y, const LengthLimit& l) {
  const V4 len_sq = x * x + y * y;
  const M4 above = len_sq > splat4(l.clip_above);
  if (!any(above)) return;
  const V4 len = sqrt4(len_sq);
  const M4 clip = above & (len > splat4(l.limit));
  const V4 scale = splat4(l.limit) / len;
  x = clip ? x * scale : x;
  y = clip ? y * scale : y;
}

// std::clamp(v, lo, hi) lane by lane: lo if v < lo, else hi if hi < v, else v.
__attribute__((target("avx2"))) inline V4 clamp4(V4 v, double lo, double hi) {
  const V4 l = splat4(lo);
  const V4 u = splat4(hi);
  return v < l ? l : (u < v ? u : v);
}

__attribute__((target("avx2"))) int move_robots_avx2(const RobotParams& rp, const MotionLimits& lim, State& state,
                                                     const Commands& commands, Scratch& scratch) {
  const int n4 = state.num_robots / 4;
  const V4 half_h = splat4(0.5 * lim.h);
  std::uint32_t may_touch_static = 0;  // kept in a register, stored once
  for (int g = 0; g < n4; ++g) {
    RobotState* r = &state.robots[4 * g];
    const RobotCommand* cmd = &commands.robot[4 * g];
    Vec2 t[4];
    for (int k = 0; k < 4; ++k) {
      scratch.set_start(4 * g + k, r[k].pos);
      t[k] = velocity_target(scratch, cmd[k], 4 * g + k);
    }
    V4 tx = lanes(t[0].x, t[1].x, t[2].x, t[3].x);
    V4 ty = lanes(t[0].y, t[1].y, t[2].y, t[3].y);
    clip_length4(tx, ty, lim.speed);
    const V4 vx = lanes(r[0].vel.x, r[1].vel.x, r[2].vel.x, r[3].vel.x);
    const V4 vy = lanes(r[0].vel.y, r[1].vel.y, r[2].vel.y, r[3].vel.y);
    V4 dvx = tx - vx;
    V4 dvy = ty - vy;
    clip_length4(dvx, dvy, lim.dv);
    const V4 nvx = vx + dvx;
    const V4 nvy = vy + dvy;
    const V4 px = lanes(r[0].pos.x, r[1].pos.x, r[2].pos.x, r[3].pos.x) + (vx + nvx) * half_h;
    const V4 py = lanes(r[0].pos.y, r[1].pos.y, r[2].pos.y, r[3].pos.y) + (vy + nvy) * half_h;
    const V4 ax = px < splat4(0.0) ? -px : px;
    const M4 not_clear = (px < splat4(lim.bounds.lo.x)) | (px > splat4(lim.bounds.hi.x)) |
                         (py < splat4(lim.bounds.lo.y)) | (py > splat4(lim.bounds.hi.y)) |
                         (ax > splat4(lim.bounds.goal_x));
    may_touch_static |= std::uint32_t{lanes4::bits(not_clear)} << (4 * g);
    const V4 om = lanes(r[0].omega, r[1].omega, r[2].omega, r[3].omega);
    const V4 w_target = clamp4(lanes(cmd[0].omega, cmd[1].omega, cmd[2].omega, cmd[3].omega),
                               -rp.max_angular_speed, rp.max_angular_speed);
    const V4 w_new = om + clamp4(w_target - om, -lim.dw_max, lim.dw_max);
    const V4 turn = (om + w_new) * half_h;
    const V4 left = lanes(r[0].kicker_recharge, r[1].kicker_recharge, r[2].kicker_recharge, r[3].kicker_recharge) -
                    splat4(lim.h);
    const V4 recharge = splat4(0.0) < left ? left : splat4(0.0);  // std::max(0.0, left)
    // turn_robot(): the heading turned where the turn is not zero (a lane leaving (-pi, pi]
    // wrapped by wrap_angle() alone), the cos and sin turned where known, and the turn
    // recorded for every lane (heading() reads it only for a robot not yet known).
    const V4 head = lanes(r[0].heading, r[1].heading, r[2].heading, r[3].heading);
    V4 turned = head + turn;
    const M4 wraps = (turned > splat4(kPi)) | (turned <= splat4(-kPi));
    if (any(wraps)) {
      for (int k = 0; k < 4; ++k) turned[k] = wrap_angle(turned[k]);
    }
    const M4 turns = turn != splat4(0.0);
    const V4 new_head = turns ? turned : head;
    const unsigned known = (scratch.heading_known >> (4 * g)) & 0xFu;
    if (known != 0) {
      const M4 known_lanes = M4{known & 1u, known & 2u, known & 4u, known & 8u} != M4{0, 0, 0, 0};
      const M4 update = known_lanes & turns;
      const V4 x2 = turn * turn;
      V4 ct = 1.0 - x2 * (0.5 - x2 * (1.0 / 24.0 - x2 * (1.0 / 720.0)));
      V4 st = turn * (1.0 - x2 * (1.0 / 6.0 - x2 * (1.0 / 120.0 - x2 * (1.0 / 5040.0))));
      const V4 size = turn < splat4(0.0) ? -turn : turn;
      const M4 large = size >= splat4(0.1);  // small_angle_cos_sin() takes std::cos and std::sin
      if (any(large & update)) {
        for (int k = 0; k < 4; ++k) {
          double c, sn;
          small_angle_cos_sin(turn[k], c, sn);
          ct[k] = c;
          st[k] = sn;
        }
      }
      const auto mask = reinterpret_cast<__m256i>(known_lanes);
      const auto upd = reinterpret_cast<__m256i>(update);
      const V4 c0 = _mm256_maskload_pd(&scratch.cos_h[4 * g], mask);
      const V4 s0 = _mm256_maskload_pd(&scratch.sin_h[4 * g], mask);
      _mm256_maskstore_pd(&scratch.cos_h[4 * g], upd, c0 * ct - s0 * st);
      _mm256_maskstore_pd(&scratch.sin_h[4 * g], upd, s0 * ct + c0 * st);
    }
    _mm256_storeu_pd(&scratch.turns[scratch.turns_recorded][4 * g], turn);
    for (int k = 0; k < 4; ++k) {
      r[k].pos = {px[k], py[k]};
      r[k].vel = {nvx[k], nvy[k]};
      r[k].heading = new_head[k];
      r[k].omega = w_new[k];
      r[k].kicker_recharge = recharge[k];
    }
  }
  scratch.may_touch_static |= may_touch_static;
  return 4 * n4;
}
#endif

void move_robots(const Model& m, State& state, const Commands& commands, double h,
                 Scratch& scratch) {
  const RobotParams& rp = m.robot;
  const MotionLimits lim(m, h);
  scratch.may_touch_static = 0;
  int i = 0;
#if defined(__x86_64__)
  if (state.num_robots >= 4 && cpu_has_avx2()) i = move_robots_avx2(rp, lim, state, commands, scratch);
#endif
  for (; i < state.num_robots; ++i) move_robot(rp, lim, state.robots[i], commands.robot[i], scratch, i);
  if (scratch.heading_known != all_robots(state)) ++scratch.turns_recorded;
}

// ---------------------------------------------------------------------------------------
// Stage: robots against robots, walls and goals. Robots are circles here (the flat front
// matters for the ball, not for robot-robot contacts).

// True if the box [lo, hi] is more than `reach` (plus kSlack) from the segment's own box
// along x or y: nothing in the box can come within `reach` of the segment. This is what keeps
// the exact tests to the segments of the near goal.
bool apart(const Segment& seg, Vec2 lo, Vec2 hi, double reach) {
  const double r = reach + kSlack;
  return lo.x > std::max(seg.a.x, seg.b.x) + r || hi.x < std::min(seg.a.x, seg.b.x) - r ||
         lo.y > std::max(seg.a.y, seg.b.y) + r || hi.y < std::min(seg.a.y, seg.b.y) - r;
}

// Closest point of segment ab to p.
Vec2 closest_on_segment(Vec2 a, Vec2 b, Vec2 p) {
  const Vec2 ab = b - a;
  const double t = std::clamp(dot(p - a, ab) / norm_sq(ab), 0.0, 1.0);
  return a + ab * t;
}

// Robots i < j, if they overlap: each moves half the overlap apart (equal masses), and an
// impulse along the normal conserves momentum. Returns true if they overlapped (and moved).
bool resolve_pair(const RobotParams& rp, State& state, int i, int j, StepEvents& events, std::uint32_t& pushed) {
  const double R = rp.radius;
  RobotState& a = state.robots[i];
  RobotState& b = state.robots[j];
  const Vec2 d = b.pos - a.pos;
  const double dist_sq = norm_sq(d);
  if (dist_sq >= 4.0 * R * R) return false;
  const double dist = std::sqrt(dist_sq);
  const Vec2 normal = dist > 0.0 ? d / dist : Vec2{1.0, 0.0};
  const double overlap = 2.0 * R - dist;
  a.pos -= normal * (0.5 * overlap + kSkin);
  b.pos += normal * (0.5 * overlap + kSkin);
  pushed |= (1u << i) | (1u << j);
  const double vn = dot(b.vel - a.vel, normal);
  if (vn < 0.0) {
    const double impulse = -(1.0 + rp.robot_restitution) * vn * 0.5;  // per unit mass
    a.vel -= normal * impulse;
    b.vel += normal * impulse;
    if (-vn > kEventSpeed) {
      push_collision(events, CollisionKind::robot_robot, i, j, a.pos + normal * R, -vn);
    }
  }
  return true;
}

// Every pair from (i, j) on, in the order i ascending, then j ascending.
void resolve_pairs_from(const RobotParams& rp, State& state, int i, int j, StepEvents& events,
                        std::uint32_t& pushed) {
  const int n = state.num_robots;
  for (; i < n; ++i, j = i + 1) {
    for (; j < n; ++j) resolve_pair(rp, state, i, j, events, pushed);
  }
}

// The broad phase of the robot-robot pass: where every robot was when it last ran, and the
// pairs of robots that were then within touching distance plus 2 kPairMargin. Until a robot
// has moved more than kPairMargin from there (driving, or pushed by a robot or a wall), a pair
// not among them cannot touch.
bool find_candidate_pairs(const Model& m, const State& state, Scratch& scratch) {
  const int n = state.num_robots;
  double* x = scratch.seen_x;
  double* y = scratch.seen_y;
  bool far = false;  // a position beyond any field (or not a number): no binning by it
  double x_min = kInf;
  double x_max = -kInf;
  for (int k = 0; k < n; ++k) {
    x[k] = state.robots[k].pos.x;
    y[k] = state.robots[k].pos.y;
    far |= !(std::abs(x[k]) < 1e6 && std::abs(y[k]) < 1e6);
    x_min = std::min(x_min, x[k]);
    x_max = std::max(x_max, x[k]);
  }
  if (far) return false;
  // Sort and sweep on x, the sort a counting sort into strips of x at least the reach wide
  // (0.1 % more, above the rounding of the strip index): two robots within the reach lie in
  // the same strip or in neighbouring ones.
  const double reach = 2.0 * m.robot.radius + 2.0 * kPairMargin + kSlack;
  const double reach_sq = reach * reach;
  constexpr int kStrips = 64;
  const double width = std::max(1.001 * reach, (x_max - x_min) / (kStrips - 1));
  const double per_width = 1.0 / width;
  auto strip_of = [&](double xk) { return std::min(kStrips - 1, static_cast<int>((xk - x_min) * per_width)); };
  // Strips 0 .. used - 1 hold robots (the strip index grows with x).
  const int used = strip_of(x_max) + 1;
  std::uint8_t strip[kMaxRobots];
  int first[kStrips + 2];  // robots of strip b: order[first[b]] .. order[first[b + 1] - 1]
  std::fill(first, first + used + 2, 0);
  for (int k = 0; k < n; ++k) {
    strip[k] = static_cast<std::uint8_t>(strip_of(x[k]));
    ++first[strip[k] + 2];
  }
  for (int b = 2; b < used + 2; ++b) first[b] += first[b - 1];
  std::int8_t order[kMaxRobots];
  for (int k = 0; k < n; ++k) order[first[strip[k] + 1]++] = static_cast<std::int8_t>(k);
  // Now first[b] is where strip b starts, and first[b + 1] where it ends.
  std::uint32_t* candidates = scratch.candidates;
  std::fill(candidates, candidates + n, 0u);
  for (int a = 0; a < n; ++a) {
    const int i = order[a];
    // The rest of robot i's strip and the whole next one.
    const int end = first[std::min(used, strip[i] + 2)];
    for (int b = a + 1; b < end; ++b) {
      const int j = order[b];
      const double dx = x[j] - x[i];
      const double dy = y[j] - y[i];
      // Without a branch: whether a pair is near is as good as random, and a mispredicted
      // branch costs more than the OR.
      const std::uint32_t near = dx * dx + dy * dy < reach_sq ? 1u : 0u;
      candidates[std::min(i, j)] |= near << std::max(i, j);
    }
  }
  return true;
}

// One pass over the robot pairs, with the results of resolving every pair i < j in the order
// i ascending, then j ascending (each resolution sees the pushes of the ones before it). Only
// the candidate pairs are resolved, in the same order, while every robot is within
// kPairMargin of where the broad phase saw it; the broad phase runs again when one is not at
// the start of a pass, and the pass goes on over all pairs when one is pushed that far in it.
void resolve_robot_pairs(const Model& m, State& state, Scratch& scratch, StepEvents& events) {
  const RobotParams& rp = m.robot;
  const int n = state.num_robots;
  if (n < kBroadPhaseMinRobots) {
    resolve_pairs_from(rp, state, 0, 1, events, scratch.may_touch_static);
    return;
  }
  const double margin_sq = kPairMargin * kPairMargin;
  auto moved_far = [&](int k) {
    const double ex = state.robots[k].pos.x - scratch.seen_x[k];
    const double ey = state.robots[k].pos.y - scratch.seen_y[k];
    return !(ex * ex + ey * ey <= margin_sq);
  };
  if (scratch.candidates_hold) {
    bool any_far = false;
    for (int k = 0; k < n; ++k) any_far |= moved_far(k);
    scratch.candidates_hold = !any_far;
  }
  if (!scratch.candidates_hold) {
    if (!find_candidate_pairs(m, state, scratch)) {
      resolve_pairs_from(rp, state, 0, 1, events, scratch.may_touch_static);
      return;
    }
    scratch.candidates_hold = true;
  }
  for (int i = 0; i < n; ++i) {
    for (std::uint32_t rest = scratch.candidates[i]; rest != 0; rest &= rest - 1) {
      const int j = std::countr_zero(rest);
      if (resolve_pair(rp, state, i, j, events, scratch.may_touch_static) && (moved_far(i) || moved_far(j))) {
        scratch.candidates_hold = false;
        resolve_pairs_from(rp, state, i, j + 1, events, scratch.may_touch_static);
        return;
      }
    }
  }
}

void resolve_robots(const Model& m, State& state, Scratch& scratch, StepEvents& events) {
  const RobotParams& rp = m.robot;
  const double R = rp.radius;
  resolve_robot_pairs(m, state, scratch, events);
  // Boundary walls: axis-aligned, the robot stays inside. Only the robots move_robots() or a
  // push put where they may touch one (the others are clear). (Read before the loop: the
  // compiler cannot tell the model from the robots it writes.)
  const RobotBounds bounds(m);
  const Vec2 lo = bounds.lo;
  const Vec2 hi = bounds.hi;
  for (std::uint32_t rest = scratch.may_touch_static; rest != 0; rest &= rest - 1) {
    const int i = std::countr_zero(rest);
    RobotState& r = state.robots[i];
    if (bounds.clear(r.pos)) continue;
    bool hit = false;
    double impact = 0.0;
    if (r.pos.x < lo.x) { r.pos.x = lo.x; impact = std::max(impact, -r.vel.x); r.vel.x = std::max(0.0, r.vel.x); hit = true; }
    if (r.pos.x > hi.x) { r.pos.x = hi.x; impact = std::max(impact, r.vel.x); r.vel.x = std::min(0.0, r.vel.x); hit = true; }
    if (r.pos.y < lo.y) { r.pos.y = lo.y; impact = std::max(impact, -r.vel.y); r.vel.y = std::max(0.0, r.vel.y); hit = true; }
    if (r.pos.y > hi.y) { r.pos.y = hi.y; impact = std::max(impact, r.vel.y); r.vel.y = std::min(0.0, r.vel.y); hit = true; }
    // Goal walls and posts.
    if (std::abs(r.pos.x) > bounds.goal_x) {
      for (const Segment& seg : m.obstacles()) {
        const double reach = R + seg.half_thickness;
        if (apart(seg, r.pos, r.pos, reach)) continue;
        const Vec2 c = closest_on_segment(seg.a, seg.b, r.pos);
        const Vec2 d = r.pos - c;
        const double dist_sq = norm_sq(d);
        if (dist_sq >= reach * reach) continue;
        const double dist = std::sqrt(dist_sq);
        const Vec2 normal = dist > 0.0 ? d / dist : Vec2{-std::copysign(1.0, r.pos.x), 0.0};
        r.pos = c + normal * (reach + kSkin);
        const double vn = dot(r.vel, normal);
        if (vn < 0.0) {
          r.vel -= normal * vn;
          impact = std::max(impact, -vn);
        }
        hit = true;
      }
    }
    if (hit && impact > kEventSpeed) {
      push_collision(events, CollisionKind::robot_wall, i, -1, r.pos, impact);
    }
  }
}

// ---------------------------------------------------------------------------------------
// Stage: the ball under friction, with continuous collision.

enum class HitKind { none, wall, goal, robot };

struct Hit {
  double f = kInf;  // fraction of the sweep at first contact
  HitKind kind = HitKind::none;
  Vec2 normal;      // from the obstacle toward the ball
  int robot = -1;
  bool front = false;
  bool wall_x = false;  // wall hit: the x wall (else the y wall)
};

// First time a point moving p0 + f * dp, f in [0, 1], comes within `radius` of the capsule
// core segment ab. Starting inside does not count (the push-out pass handles it).
void sweep_capsule(Vec2 p0, Vec2 dp, Vec2 a, Vec2 b, double radius, Hit& hit) {
  const Vec2 ab = b - a;
  const double len = norm(ab);
  const Vec2 e = ab / len;
  const Vec2 n = perp(e);
  const double s0 = dot(p0 - a, n);
  const double ds = dot(dp, n);
  for (double sign : {1.0, -1.0}) {
    if (sign * s0 > radius && sign * ds < 0.0) {
      const double f = (sign * radius - s0) / ds;
      if (f >= 0.0 && f <= 1.0 && f < hit.f) {
        const double along = dot(p0 + dp * f - a, e);
        if (along >= 0.0 && along <= len) {
          hit.f = f;
          hit.kind = HitKind::goal;
          hit.normal = n * sign;
        }
      }
    }
  }
  const double qa = norm_sq(dp);
  if (qa <= 0.0) return;
  for (Vec2 c : {a, b}) {
    const Vec2 mc = p0 - c;
    const double qb = dot(mc, dp);
    const double qc = norm_sq(mc) - radius * radius;
    if (qc <= 0.0 || qb >= 0.0) continue;
    const double disc = qb * qb - qa * qc;
    if (disc < 0.0) continue;
    const double f = (-qb - std::sqrt(disc)) / qa;
    if (f >= 0.0 && f <= 1.0 && f < hit.f) {
      hit.f = f;
      hit.kind = HitKind::goal;
      hit.normal = (mc + dp * f) / radius;
    }
  }
}

// First contact of the ball with a moving robot body, by conservative advancement on the
// exact distance to the body (the robot moves linearly in the sweep; its heading is the one
// at the end of the sub-step, the push-out pass covers the rotation).
void sweep_robot(const Model& m, Scratch& scratch, const RobotState& r, int index,
                 Vec2 p0, Vec2 dp, Hit& hit) {
  const double rb = m.ball.radius;
  const Vec2 q0 = scratch.start(index);
  const Vec2 rel0 = p0 - q0;
  const Vec2 drel = dp - (r.pos - q0);
  const double reach = m.robot.radius + rb;
  // Broad phase: first the box around the relative path against the reach (no division),
  // then the closest approach of the relative path to the robot centre.
  const Vec2 rel1 = rel0 + drel;
  const double box = reach + kSlack;
  if (std::min(rel0.x, rel1.x) > box || std::max(rel0.x, rel1.x) < -box ||
      std::min(rel0.y, rel1.y) > box || std::max(rel0.y, rel1.y) < -box) {
    return;
  }
  const double dd = norm_sq(drel);
  const double f_close = dd > 0.0 ? std::clamp(-dot(rel0, drel) / dd, 0.0, 1.0) : 0.0;
  if (norm_sq(rel0 + drel * f_close) > reach * reach) return;
  const double speed = std::sqrt(dd);
  const Vec2 head = heading(scratch, index);
  double f = 0.0;
  for (int iter = 0; iter < 48; ++iter) {
    const BodyContact c = body_contact(m, head.x, head.y, rel0 + drel * f);
    const double gap = c.dist - rb;
    if (gap < 1e-9) {
      if (iter == 0) return;  // already touching: the push-out pass decides
      if (f < hit.f) {
        hit.f = f;
        hit.kind = HitKind::robot;
        hit.normal = c.normal;
        hit.robot = index;
        hit.front = c.front;
      }
      return;
    }
    if (speed <= 0.0) return;
    f += gap / speed;
    if (f > 1.0 || f >= hit.f) return;
  }
}

void sweep_walls(const Model& m, Vec2 p0, Vec2 dp, Hit& hit) {
  const double rb = m.ball.radius;
  const Vec2 lo = m.wall_min + Vec2{rb, rb};
  const Vec2 hi = m.wall_max - Vec2{rb, rb};
  const Vec2 p1 = p0 + dp;
  auto axis = [&](double p, double d, double end, double low, double high, bool is_x) {
    double f = kInf;
    double nsign = 0.0;
    if (end > high && d > 0.0 && p <= high) {
      f = (high - p) / d;
      nsign = -1.0;
    } else if (end < low && d < 0.0 && p >= low) {
      f = (low - p) / d;
      nsign = 1.0;
    }
    if (f < hit.f) {
      hit.f = f;
      hit.kind = HitKind::wall;
      hit.normal = is_x ? Vec2{nsign, 0.0} : Vec2{0.0, nsign};
      hit.wall_x = is_x;
    }
  };
  axis(p0.x, dp.x, p1.x, lo.x, hi.x, true);
  axis(p0.y, dp.y, p1.y, lo.y, hi.y, false);
}

// The ball leaves a kick along the robot heading at the kick speed, plus the share of its
// incoming velocity (relative to the robot) the kicker keeps: all of the tangential part
// and a reflected share of the normal part (grSim's kicker model). The result is capped at
// the rule limit.
void kick(const Model& m, State& state, int index, const RobotCommand& cmd, StepEvents& events,
          Scratch& scratch) {
  RobotState& r = state.robots[index];
  BallState& b = state.ball;
  const KickerParams& k = m.kicker;
  const Vec2 head = heading(scratch, index);
  const Vec2 side = perp(head);
  const Vec2 rel_v = b.vel - r.vel;
  const double vn = dot(rel_v, head);
  const double vt = dot(rel_v, side);
  double ks = cmd.kick_speed > 0.0 ? cmd.kick_speed : k.default_kick_speed;
  // A real kicker misses its commanded speed: scaled, plus noise drawn from the world's
  // generator (only when there is noise, so a noise-free world draws nothing).
  ks *= k.speed_scale;
  if (k.speed_noise > 0.0) ks = std::max(0.0, ks + k.speed_noise * state.rng.normal());
  if (k.weak_kick_rate > 0.0 && state.rng.uniform() < k.weak_kick_rate) ks *= k.weak_kick_factor;
  ks = std::min(ks, k.max_kick_speed);
  Vec2 out = r.vel + head * (ks + k.normal_share * std::max(0.0, -vn)) + side * (k.tangential_share * vt);
  const double speed = norm(out);
  if (speed > k.max_kick_speed) out *= k.max_kick_speed / speed;
  b.vel = out;
  b.roll_speed = m.ball.slide_to_roll_ratio * norm(out);
  // Start the ball just clear of the plate so its first sweep begins outside the body.
  const double u = dot(b.pos - r.pos, head);
  const double clear = m.robot.front_distance + m.ball.radius + kSkin;
  if (u < clear) b.pos += head * (clear - u);
  r.kicker_recharge = k.recharge_time;
  const double offset = dot(b.pos - r.pos, side);
  events.push(Event{.type = EventType::kick,
                    .robot = static_cast<std::int8_t>(index),
                    .other = -1,
                    .where = b.pos,
                    .speed = norm(out),
                    .offset = offset});
}

// The farthest a ball centre can be from a robot centre for its kicker to see it (a bound on
// the kickable box's far corner).
double kick_reach(const Model& m) {
  return m.robot.front_distance + m.ball.radius + m.kicker.kickable_depth + m.kicker.kickable_half_width;
}

bool kickable(const Model& m, Scratch& scratch, const RobotState& r, int index, Vec2 p) {
  const Vec2 rel = p - r.pos;
  const double reach = kick_reach(m);
  if (norm_sq(rel) > reach * reach) return false;
  const Vec2 head = heading(scratch, index);
  const double c = head.x;
  const double s = head.y;
  const double u = c * rel.x + s * rel.y;
  const double w = -s * rel.x + c * rel.y;
  const double d = m.robot.front_distance;
  return u >= d && u <= d + m.ball.radius + m.kicker.kickable_depth &&
         std::abs(w) <= m.kicker.kickable_half_width;
}

bool kicker_ready(const State& state, const Scratch& scratch, int index) {
  // The recharge counts down in sub-steps; the tolerance absorbs the round-off of that sum so
  // a kicker is ready after exactly ceil(recharge_time / sub_dt) sub-steps.
  return ((scratch.armed >> index) & 1u) != 0 && state.robots[index].kicker_recharge <= 1e-9;
}

// Reflects the ball off a robot body at contact normal n (relative to the body's surface
// velocity there). The robot is taken as infinitely heavy next to the ball (2 kg vs 46 g).
void bounce_off_robot(const Model& m, State& state, int index, Vec2 n, bool front,
                      StepEvents& events) {
  const RobotState& r = state.robots[index];
  BallState& b = state.ball;
  const Vec2 arm = b.pos - r.pos;
  const Vec2 surface_v = r.vel + perp(arm) * r.omega;
  const Vec2 rel = b.vel - surface_v;
  const double vn = dot(rel, n);
  if (vn >= 0.0) return;
  const Vec2 vt = rel - n * vn;
  const Vec2 rel_out = vt * (1.0 - m.ball.robot_tangential_damping) - n * (m.ball.robot_restitution * vn);
  b.vel = surface_v + rel_out;
  b.roll_speed = m.ball.slide_to_roll_ratio * norm(b.vel);
  if (-vn > kEventSpeed) {
    push_collision(events, CollisionKind::ball_robot, index, -1, b.pos - n * m.ball.radius, -vn, front);
  }
}

void bounce_off_static(const Model& m, BallState& b, Vec2 n, CollisionKind kind,
                       StepEvents& events) {
  const double vn = dot(b.vel, n);
  if (vn >= 0.0) return;
  b.vel -= n * ((1.0 + m.ball.wall_restitution) * vn);
  if (-vn > kEventSpeed) {
    push_collision(events, kind, -1, -1, b.pos - n * m.ball.radius, -vn);
  }
}

bool near_goals(const Model& m, Vec2 p0, Vec2 p1) {
  const double reach = 0.5 * m.field.length - m.field.goal_wall_thickness - m.ball.radius;
  return std::max(std::abs(p0.x), std::abs(p1.x)) > reach;
}

// Moves the ball out of anything it overlaps (a robot that turned or drove into it, a
// wall it was placed against) and gives it the velocity of the surface pushing it.
void push_out(const Model& m, State& state, const Commands& commands, Scratch& scratch,
              StepEvents& events) {
  BallState& b = state.ball;
  const double rb = m.ball.radius;
  const double touch = m.robot.radius + rb;
  const double near = std::max(touch, kick_reach(m));
  const Vec2 start = b.pos;
  std::uint32_t near_ball = 0;
  for (int i = 0; i < state.num_robots; ++i) {
    const RobotState& r = state.robots[i];
    const Vec2 rel = b.pos - r.pos;
    const double dist_sq = norm_sq(rel);
    if (dist_sq <= near * near) near_ball |= 1u << i;
    if (dist_sq >= touch * touch) continue;
    const Vec2 head = heading(scratch, i);
    const BodyContact c = body_contact(m, head.x, head.y, rel);
    if (c.dist >= rb) continue;
    b.pos += c.normal * (rb - c.dist + kSkin);
    if (c.front && kicker_ready(state, scratch, i) && kickable(m, scratch, r, i, b.pos)) {
      kick(m, state, i, commands.robot[i], events, scratch);
    } else {
      bounce_off_robot(m, state, i, c.normal, c.front, events);
    }
  }
  if (near_goals(m, b.pos, b.pos)) {
    for (const Segment& seg : m.obstacles()) {
      const double reach = rb + seg.half_thickness;
      if (apart(seg, b.pos, b.pos, reach)) continue;
      const Vec2 c = closest_on_segment(seg.a, seg.b, b.pos);
      const Vec2 d = b.pos - c;
      const double dist_sq = norm_sq(d);
      if (dist_sq >= reach * reach) continue;
      const double dist = std::sqrt(dist_sq);
      const Vec2 n = dist > 0.0 ? d / dist : Vec2{-std::copysign(1.0, b.pos.x), 0.0};
      b.pos = c + n * (reach + kSkin);
      bounce_off_static(m, b, n, CollisionKind::ball_goal, events);
    }
  }
  const Vec2 lo = m.wall_min + Vec2{rb, rb};
  const Vec2 hi = m.wall_max - Vec2{rb, rb};
  if (b.pos.x < lo.x) { b.pos.x = lo.x; bounce_off_static(m, b, {1, 0}, CollisionKind::ball_wall, events); }
  if (b.pos.x > hi.x) { b.pos.x = hi.x; bounce_off_static(m, b, {-1, 0}, CollisionKind::ball_wall, events); }
  if (b.pos.y < lo.y) { b.pos.y = lo.y; bounce_off_static(m, b, {0, 1}, CollisionKind::ball_wall, events); }
  if (b.pos.y > hi.y) { b.pos.y = hi.y; bounce_off_static(m, b, {0, -1}, CollisionKind::ball_wall, events); }
  // A robot not near the ball where it is now cannot see it (kickable() says no on the same
  // squared distance).
  scratch.near_ball = same_bits(b.pos, start) ? near_ball : all_robots(state);
}

void move_ball(const Model& m, State& state, const Commands& commands, double h,
               Scratch& scratch, StepEvents& events) {
  BallState& b = state.ball;
  double remaining = h;
  // A few contacts per sub-step at most (a ball squeezed between a robot and a wall).
  for (int iter = 0; iter < 4 && remaining > 0.0; ++iter) {
    // A ball at rest: what ball_free_flight returns for it, without its square root.
    BallState end = b;
    if (norm_sq(b.vel) <= 0.0) {
      end.vel = {};
    } else {
      end = ball_free_flight(m.ball, b, remaining);
    }
    const Vec2 p0 = b.pos;
    const Vec2 dp = end.pos - p0;
    Hit hit;
    // A ball that does not move cannot sweep into a wall or a goal (both sweeps find nothing
    // for dp = 0); robots can still run into it.
    const bool moves = !(dp.x == 0.0 && dp.y == 0.0);
    if (moves) sweep_walls(m, p0, dp, hit);
    if (moves && near_goals(m, p0, end.pos)) {
      const Vec2 lo{std::min(p0.x, end.pos.x), std::min(p0.y, end.pos.y)};
      const Vec2 hi{std::max(p0.x, end.pos.x), std::max(p0.y, end.pos.y)};
      for (const Segment& seg : m.obstacles()) {
        const double reach = m.ball.radius + seg.half_thickness;
        if (apart(seg, lo, hi, reach)) continue;
        sweep_capsule(p0, dp, seg.a, seg.b, reach, hit);
      }
    }
    for (int i = 0; i < state.num_robots; ++i) sweep_robot(m, scratch, state.robots[i], i, p0, dp, hit);
    if (hit.kind == HitKind::none) {
      b = end;
      break;
    }
    // Contact: the ball is at the hit point with its velocity interpolated over the sweep.
    const double f = hit.f;
    b.pos = p0 + dp * f;
    b.vel = b.vel + (end.vel - b.vel) * f;
    for (int i = 0; i < state.num_robots; ++i) {
      scratch.set_start(i, scratch.start(i) + (state.robots[i].pos - scratch.start(i)) * f);
    }
    switch (hit.kind) {
      case HitKind::wall:
        bounce_off_static(m, b, hit.normal, CollisionKind::ball_wall, events);
        break;
      case HitKind::goal:
        bounce_off_static(m, b, hit.normal, CollisionKind::ball_goal, events);
        break;
      case HitKind::robot:
        if (hit.front && kicker_ready(state, scratch, hit.robot) &&
            kickable(m, scratch, state.robots[hit.robot], hit.robot, b.pos)) {
          kick(m, state, hit.robot, commands.robot[hit.robot], events, scratch);
        } else {
          bounce_off_robot(m, state, hit.robot, hit.normal, hit.front, events);
        }
        break;
      case HitKind::none:
        break;
    }
    remaining *= (1.0 - f);
  }
  push_out(m, state, commands, scratch, events);
}

// Stage: armed kickers fire when their break-beam sees the ball.
void fire_kickers(const Model& m, State& state, const Commands& commands, Scratch& scratch,
                  StepEvents& events) {
  // Only robots near the ball (push_out()), in index order; a kick may move the ball, and
  // then every armed robot after it is looked at.
  for (std::uint32_t rest = scratch.armed & scratch.near_ball; rest != 0; rest &= rest - 1) {
    const int i = std::countr_zero(rest);
    if (!kicker_ready(state, scratch, i)) continue;
    if (kickable(m, scratch, state.robots[i], i, state.ball.pos)) {
      kick(m, state, i, commands.robot[i], events, scratch);
      rest |= scratch.armed & all_robots(state) & ~((2u << i) - 1u);
    }
  }
}

// ---------------------------------------------------------------------------------------
// Once per control step.

void apply_rules(const Model& m, State& state, StepEvents& events) {
  const BallState& b = state.ball;
  const double rb = m.ball.radius;
  const double half_l = 0.5 * m.field.length;
  const double half_w = 0.5 * m.field.width;
  const std::int8_t side = b.pos.x > 0.0 ? 1 : -1;
  const bool over_goal_line = std::abs(b.pos.x) > half_l + rb;
  const bool between_posts = std::abs(b.pos.y) < 0.5 * m.field.goal_width;
  if (over_goal_line && between_posts) {
    if (state.ball_in_goal == 0) {
      state.ball_in_goal = side;
      events.push(Event{.type = EventType::goal,
                        .robot = -1,
                        .other = -1,
                        .side = side,
                        .where = b.pos,
                        .speed = norm(b.vel)});
    }
  } else {
    const bool outside = over_goal_line || std::abs(b.pos.y) > half_w + rb;
    if (outside && state.ball_out == 0) {
      state.ball_out = 1;
      events.push(Event{.type = EventType::ball_out,
                        .robot = -1,
                        .other = -1,
                        .side = over_goal_line ? side : std::int8_t{0},
                        .where = b.pos,
                        .speed = norm(b.vel)});
    }
    if (!outside) {
      state.ball_out = 0;
      if (std::abs(b.pos.x) <= half_l - rb) state.ball_in_goal = 0;
    }
  }
  const int max_steps = m.timing.max_steps;
  if (max_steps > 0 && state.timed_out == 0 && state.step >= static_cast<std::uint64_t>(max_steps)) {
    state.timed_out = 1;
    events.push(Event{.type = EventType::timeout, .robot = -1, .other = -1, .where = b.pos});
  }
}

// ---------------------------------------------------------------------------------------
// Closed-form free motion (Model::free_motion = closed_form).

// Upper bounds on a speed |v|. Exact is the rounded norm; L1 is |vx| + |vy|, no square root,
// above the norm by up to a factor sqrt(2) (and above its rounding by far more than kSlack
// covers).
struct ExactSpeed {
  static double of(Vec2 v) { return std::sqrt(norm_sq(v)); }
};
struct L1Speed {
  static double of(Vec2 v) { return std::abs(v.x) + std::abs(v.y); }
};

// What a body can reach in one control step: a robot moves at most |v| dt + a dt^2 / 2 under
// its acceleration limit (also when sub-stepped: sub-step k's speed is within |v| + k a h), a
// ball under friction at most |v| dt. Every bound carries kSlack, so what they call out of
// reach is out of reach by far more than rounding. Speed gives |v|: ExactSpeed where the answer
// itself decides results (the closed-form model takes the free step on it), L1Speed where any
// sound answer gives the same results (the sub-stepped step only skips stages that would find
// nothing).
template <class Speed>
struct StepReach {
  const Model& m;
  double dt, R, ball_reach, ball_touch, step_bound;
  Vec2 ball_lo, ball_hi;
  RobotBounds robot;

  StepReach(const Model& model, const BallState& b)
      : m(model),
        dt(model.timing.dt),
        R(model.robot.radius),
        ball_reach(Speed::of(b.vel) * dt + kSlack),
        ball_touch(model.ball_touch_reach),
        step_bound(0.5 * model.robot.max_acceleration * dt * dt + kSlack),
        ball_lo(model.wall_min + Vec2{model.ball.radius, model.ball.radius}),
        ball_hi(model.wall_max - Vec2{model.ball.radius, model.ball.radius}),
        robot(model) {}

  // The ball can reach a wall or a goal (as near_goals() sees it).
  bool ball_at_static(const BallState& b) const {
    return b.pos.x - ball_reach <= ball_lo.x || b.pos.x + ball_reach >= ball_hi.x ||
           b.pos.y - ball_reach <= ball_lo.y || b.pos.y + ball_reach >= ball_hi.y ||
           std::abs(b.pos.x) + ball_reach >= 0.5 * m.field.length - m.field.goal_wall_thickness - m.ball.radius;
  }
  double robot_reach(const RobotState& r) const { return Speed::of(r.vel) * dt + step_bound; }
  bool robot_at_wall(const RobotState& r, double ri) const {
    return r.pos.x - ri <= robot.lo.x || r.pos.x + ri >= robot.hi.x || r.pos.y - ri <= robot.lo.y ||
           r.pos.y + ri >= robot.hi.y;
  }
  bool robot_at_goal(const RobotState& r, double ri) const { return std::abs(r.pos.x) + ri >= robot.goal_x; }
  // The robot can touch the ball or see it with its kicker.
  bool robot_at_ball(const RobotState& r, double ri, const BallState& b) const {
    const double near = ball_touch + ri + ball_reach;
    return norm_sq(b.pos - r.pos) <= near * near;
  }
  bool robots_meet(const RobotState& a, double ra, const RobotState& b, double rb) const {
    const double near = 2.0 * R + ra + rb;
    return norm_sq(a.pos - b.pos) <= near * near;
  }
};

// True if in one control step no robot can reach a wall, a goal, another robot or the ball
// (nor see it with its kicker), and the ball cannot reach a wall or a goal. The robot-robot
// pairs come last: a step that is not free mostly fails on a wall or the ball first.
template <class Speed>
bool nothing_within_reach(const Model& m, const State& state) {
  const BallState& b = state.ball;
  const StepReach<Speed> at(m, b);
  if (at.ball_at_static(b)) return false;
  const int n = state.num_robots;
  double reach[kMaxRobots];
  for (int i = 0; i < n; ++i) {
    const RobotState& r = state.robots[i];
    reach[i] = at.robot_reach(r);
    if (at.robot_at_wall(r, reach[i]) || at.robot_at_goal(r, reach[i]) || at.robot_at_ball(r, reach[i], b)) {
      return false;
    }
  }
  for (int i = 1; i < n; ++i) {
    for (int j = 0; j < i; ++j) {
      if (at.robots_meet(state.robots[i], reach[i], state.robots[j], reach[j])) return false;
    }
  }
  return true;
}

// Which stages of a sub-stepped control step can find nothing, by the bounds of StepReach
// (L1Speed). `robots`: no robot can reach a wall, a goal or another robot (resolve_robots()
// does nothing). `ball`: the ball can reach no wall or goal and no robot can reach it
// (move_ball() is the free flight and push_out() and fire_kickers() do nothing). A robot that
// meets a wall stays within its bound, since the wall's clamp moves it toward where it was (a
// projection onto the box it starts in); pushes out of a goal or another robot have no such
// bound, so a robot that can meet either makes the ball not free.
struct FreeParts {
  bool robots = false;
  bool ball = false;
};

FreeParts free_parts(const Model& m, const State& state) {
  const BallState& b = state.ball;
  const StepReach<L1Speed> at(m, b);
  bool robots = true;
  bool ball = !at.ball_at_static(b);
  const int n = state.num_robots;
  double reach[kMaxRobots];
  for (int i = 0; i < n; ++i) {
    const RobotState& r = state.robots[i];
    reach[i] = at.robot_reach(r);
    if (at.robot_at_ball(r, reach[i], b) || at.robot_at_goal(r, reach[i])) {
      ball = false;
      robots = false;
    } else if (at.robot_at_wall(r, reach[i])) {
      robots = false;
      ball = ball && at.robot.inside_walls(r.pos);
    }
    if (!robots && !ball) return {};
  }
  for (int i = 1; i < n && (robots || ball); ++i) {
    for (int j = 0; j < i; ++j) {
      if (at.robots_meet(state.robots[i], reach[i], state.robots[j], reach[j])) return {};
    }
  }
  return {robots, ball};
}

// One closed-form control step of a free robot. `c` and `s` are the cos and sin of its
// heading (used only for a robot-frame command, then turned with the heading).
void closed_form_robot(const RobotParams& rp, double dt, RobotState& r, const RobotCommand& cmd, double& c,
                       double& s) {
  // The turn rate ramps toward the command at the angular limit, then holds.
  const double w_target = std::clamp(cmd.omega, -rp.max_angular_speed, rp.max_angular_speed);
  const double dw = w_target - r.omega;
  const double alpha = rp.max_angular_acceleration;
  double w_new;
  double turn;
  if (dw == 0.0) {
    turn = w_target * dt;
    w_new = w_target;
  } else if (std::abs(dw) <= alpha * dt) {
    const double t_reach = std::abs(dw) / alpha;
    turn = (r.omega + w_target) * (0.5 * t_reach) + w_target * (dt - t_reach);
    w_new = w_target;
  } else {
    w_new = r.omega + std::copysign(alpha * dt, dw);
    turn = (r.omega + w_new) * (0.5 * dt);
  }
  // The velocity error shrinks at the acceleration limit along its own direction until the
  // target is reached; a robot-frame command is turned by the heading at mid-step.
  Vec2 target = cmd.velocity;
  if (cmd.frame == VelocityFrame::robot) {
    double c_half = 1.0;
    double s_half = 0.0;
    if (turn != 0.0) small_angle_cos_sin(0.5 * turn, c_half, s_half);
    const double c_mid = c * c_half - s * s_half;
    const double s_mid = s * c_half + c * s_half;
    target = rotate(target, c_mid, s_mid);
    c = c_mid * c_half - s_mid * s_half;
    s = s_mid * c_half + c_mid * s_half;
  }
  target = clip_length(target, LengthLimit(rp.max_speed));
  const Vec2 error = target - r.vel;
  const double a = rp.max_acceleration;
  const double error_sq = norm_sq(error);
  const double dv = a * dt;
  if (error_sq == 0.0) {
    r.pos += r.vel * dt;
  } else if (error_sq <= dv * dv) {
    // Reached within the step, at t_reach = |error| / a.
    const double t_reach = std::sqrt(error_sq) / a;
    r.pos += (r.vel + target) * (0.5 * t_reach) + target * (dt - t_reach);
    r.vel = target;
  } else {
    // a dt along the error: a dt / |error| = a dt |error| / |error|^2, so that the square root
    // and the division run side by side rather than one after the other.
    const Vec2 dv_vec = error * (dv * std::sqrt(error_sq) * (1.0 / error_sq));
    r.pos += (r.vel + dv_vec * 0.5) * dt;
    r.vel += dv_vec;
  }
  if (turn != 0.0) r.heading = wrap_angle(r.heading + turn);
  r.omega = w_new;
  r.kicker_recharge = std::max(0.0, r.kicker_recharge - dt);
}

// How many control steps from `state` under `commands` are surely free (as
// nothing_within_reach() asks of each) and quiet (apply_rules() can neither fire an event nor
// change a flag: no flag set, the ball inside the field lines, no timeout due), at most `cap`. A robot's velocity
// only ever moves toward its target, so its speed stays within S = max(|v|, |target|) and it
// moves at most S dt a step; the ball, under friction alone, at most |v| dt. Each clearance g
// (less kSlack) closed at q per step lasts ceil(g / q) - 1 whole steps.
int free_horizon(const Model& m, const State& state, const Commands& commands, int cap) {
  const double dt = m.timing.dt;
  const double R = m.robot.radius;
  const double rb = m.ball.radius;
  const BallState& b = state.ball;
  if (state.ball_in_goal != 0 || state.ball_out != 0) return 0;
  if (m.timing.max_steps > 0 && state.timed_out == 0) {
    const auto due = static_cast<std::uint64_t>(m.timing.max_steps);
    if (state.step + 1 >= due) return 0;
    cap = static_cast<int>(std::min<std::uint64_t>(static_cast<std::uint64_t>(cap), due - 1 - state.step));
  }
  double steps = cap;  // the least of every clearance's whole steps, as a double
  auto lasts = [&](double g, double q) {
    g -= kSlack;
    if (g <= 0.0) {
      steps = 0.0;
    } else if (q > 0.0) {
      steps = std::min(steps, std::ceil(g / q) - 1.0);
    }
  };
  const double ball_q = std::sqrt(norm_sq(b.vel)) * dt;
  const Vec2 ball_lo = m.wall_min + Vec2{rb, rb};
  const Vec2 ball_hi = m.wall_max - Vec2{rb, rb};
  lasts(std::min({b.pos.x - ball_lo.x, ball_hi.x - b.pos.x, b.pos.y - ball_lo.y, ball_hi.y - b.pos.y}), ball_q);
  lasts(0.5 * m.field.length - m.field.goal_wall_thickness - rb - std::abs(b.pos.x), ball_q);
  lasts(0.5 * m.field.width + rb - std::abs(b.pos.y), ball_q);
  const double ball_touch = m.ball_touch_reach;
  const RobotBounds bounds(m);
  const Vec2 lo = bounds.lo;
  const Vec2 hi = bounds.hi;
  const double goal_x = bounds.goal_x;
  double q[kMaxRobots];
  for (int i = 0; i < state.num_robots && steps > 0.0; ++i) {
    const RobotState& r = state.robots[i];
    const double target = std::min(std::sqrt(norm_sq(commands.robot[i].velocity)), m.robot.max_speed);
    q[i] = std::max(std::sqrt(norm_sq(r.vel)), target) * dt;
    lasts(std::min({r.pos.x - lo.x, hi.x - r.pos.x, r.pos.y - lo.y, hi.y - r.pos.y}), q[i]);
    lasts(goal_x - std::abs(r.pos.x), q[i]);
    lasts(std::sqrt(norm_sq(b.pos - r.pos)) - ball_touch, q[i] + ball_q);
    for (int j = 0; j < i; ++j) lasts(std::sqrt(norm_sq(state.robots[j].pos - r.pos)) - 2.0 * R, q[i] + q[j]);
  }
  return static_cast<int>(steps);
}

}  // namespace

void move_free_robot_closed_form(const RobotParams& rp, double dt, RobotState& r, const RobotCommand& cmd) {
  double c = 1.0;
  double s = 0.0;
  if (cmd.frame == VelocityFrame::robot) {
    c = std::cos(r.heading);
    s = std::sin(r.heading);
  }
  closed_form_robot(rp, dt, r, cmd, c, s);
}

int advance_free(const Model& m, State& state, const Commands& commands, int max_steps) {
  const double dt = m.timing.dt;
  double c[kMaxRobots];
  double s[kMaxRobots];
  for (int i = 0; i < state.num_robots; ++i) {
    c[i] = 1.0;
    s[i] = 0.0;
    if (commands.robot[i].frame == VelocityFrame::robot) {
      c[i] = std::cos(state.robots[i].heading);
      s[i] = std::sin(state.robots[i].heading);
    }
  }
  int taken = 0;
  while (taken < max_steps) {
    const int free = free_horizon(m, state, commands, max_steps - taken);
    if (free == 0) break;
    for (int k = 0; k < free; ++k) {
      for (int i = 0; i < state.num_robots; ++i) closed_form_robot(m.robot, dt, state.robots[i], commands.robot[i], c[i], s[i]);
      if (norm_sq(state.ball.vel) > 0.0) state.ball = ball_free_flight(m.ball, state.ball, dt);
      ++state.step;
    }
    taken += free;
  }
  return taken;
}

BallState ball_free_flight(const BallParams& p, const BallState& b, double h) {
  BallState out = b;
  double speed = norm(b.vel);
  if (speed <= 0.0) {
    out.vel = {};
    return out;
  }
  const Vec2 dir = b.vel / speed;
  double travelled = 0.0;
  double t = h;
  // Sliding: until the speed falls to the rolling speed.
  if (speed > b.roll_speed && p.sliding_deceleration > 0.0) {
    const double t_slide = (speed - b.roll_speed) / p.sliding_deceleration;
    const double ts = std::min(t, t_slide);
    travelled += speed * ts - 0.5 * p.sliding_deceleration * ts * ts;
    speed -= p.sliding_deceleration * ts;
    t -= ts;
    if (ts == t_slide) speed = std::min(speed, b.roll_speed);
  }
  if (t > 0.0 && speed > 0.0) {
    const double a = p.rolling_deceleration;
    const double t_roll = a > 0.0 ? speed / a : kInf;
    if (t_roll <= t) {
      travelled += 0.5 * speed * t_roll;
      speed = 0.0;
    } else {
      travelled += speed * t - 0.5 * a * t * t;
      speed -= a * t;
    }
  }
  out.pos = b.pos + dir * travelled;
  out.vel = dir * speed;
  out.roll_speed = std::min(b.roll_speed, speed);
  return out;
}

double ball_stopping_distance(const BallParams& p, const BallState& b) {
  const double speed = norm(b.vel);
  const double roll = std::min(speed, b.roll_speed);
  double d = 0.0;
  if (speed > roll) d += (speed * speed - roll * roll) / (2.0 * p.sliding_deceleration);
  if (roll > 0.0) d += roll * roll / (2.0 * p.rolling_deceleration);
  return d;
}

namespace {

// Time to cover `d` from speed v under deceleration a (a > 0), or infinity if it stops first.
double time_to_cover(double v, double a, double d) {
  if (d <= 0.0) return 0.0;
  if (a <= 0.0) return v > 0.0 ? d / v : kInf;
  const double disc = v * v - 2.0 * a * d;
  if (disc < 0.0) return kInf;
  return (v - std::sqrt(disc)) / a;
}

}  // namespace

double ball_time_to_distance(const BallParams& p, const BallState& b, double distance) {
  const double speed = norm(b.vel);
  const double roll = std::min(speed, b.roll_speed);
  double t = 0.0;
  double left = distance;
  if (speed > roll && p.sliding_deceleration > 0.0) {
    const double d_slide = (speed * speed - roll * roll) / (2.0 * p.sliding_deceleration);
    if (left <= d_slide) return time_to_cover(speed, p.sliding_deceleration, left);
    t += (speed - roll) / p.sliding_deceleration;
    left -= d_slide;
  }
  return t + time_to_cover(roll, p.rolling_deceleration, left);
}

double ball_speed_at_distance(const BallParams& p, const BallState& b, double distance) {
  const double speed = norm(b.vel);
  const double roll = std::min(speed, b.roll_speed);
  double left = distance;
  if (speed > roll && p.sliding_deceleration > 0.0) {
    const double d_slide = (speed * speed - roll * roll) / (2.0 * p.sliding_deceleration);
    if (left <= d_slide) return std::sqrt(std::max(0.0, speed * speed - 2.0 * p.sliding_deceleration * left));
    left -= d_slide;
  }
  return std::sqrt(std::max(0.0, roll * roll - 2.0 * p.rolling_deceleration * left));
}

void move_free_robot(const RobotParams& rp, const TimingParams& timing, RobotState& r, const RobotCommand& cmd) {
  const double h = timing.dt / timing.substeps;
  const double dv_max = rp.max_acceleration * h;
  const double dw_max = rp.max_angular_acceleration * h;
  const LengthLimit speed_limit(rp.max_speed);
  const LengthLimit dv_limit(dv_max);
  for (int sub = 0; sub < timing.substeps; ++sub) {
    Vec2 target = cmd.velocity;
    if (cmd.frame == VelocityFrame::robot) target = rotate(target, r.heading);
    target = clip_length(target, speed_limit);
    const Vec2 dv = clip_length(target - r.vel, dv_limit);
    const Vec2 v_new = r.vel + dv;
    r.pos += (r.vel + v_new) * (0.5 * h);
    r.vel = v_new;
    const double w_target = std::clamp(cmd.omega, -rp.max_angular_speed, rp.max_angular_speed);
    const double w_new = r.omega + std::clamp(w_target - r.omega, -dw_max, dw_max);
    r.heading = wrap_angle(r.heading + (r.omega + w_new) * (0.5 * h));
    r.omega = w_new;
  }
}

bool in_kickable_area(const Model& m, const RobotState& r, Vec2 ball_pos) {
  const double c = std::cos(r.heading);
  const double s = std::sin(r.heading);
  const Vec2 rel = ball_pos - r.pos;
  const double u = c * rel.x + s * rel.y;
  const double w = -s * rel.x + c * rel.y;
  const double d = m.robot.front_distance;
  return u >= d && u <= d + m.ball.radius + m.kicker.kickable_depth &&
         std::abs(w) <= m.kicker.kickable_half_width;
}

StepEvents step(const Model& m, State& state, const Commands& commands) {
  StepEvents events;
  if (m.free_motion == FreeMotion::closed_form && nothing_within_reach<ExactSpeed>(m, state)) {
    const double dt = m.timing.dt;
    for (int i = 0; i < state.num_robots; ++i) {
      move_free_robot_closed_form(m.robot, dt, state.robots[i], commands.robot[i]);
    }
    if (norm_sq(state.ball.vel) > 0.0) state.ball = ball_free_flight(m.ball, state.ball, dt);
    ++state.step;
    apply_rules(m, state, events);
    return events;
  }
  Scratch scratch;
  std::uint32_t auto_armed = 0;
  std::uint32_t now_armed = 0;
  for (int i = 0; i < state.num_robots; ++i) {
    if (commands.robot[i].kick == KickMode::auto_kick) auto_armed |= 1u << i;
    if (commands.robot[i].kick == KickMode::kick_now) now_armed |= 1u << i;
  }
  // Heading trigonometry at most once per control step (see Scratch); the sub-steps rotate it
  // incrementally.
  for (int i = 0; i < state.num_robots; ++i) scratch.heading_at_start[i] = state.robots[i].heading;
  if (m.timing.substeps > kMaxLazySubsteps) {
    for (int i = 0; i < state.num_robots; ++i) heading(scratch, i);
  }
  const double h = m.sub_dt;
  // The stages that can find nothing in this control step are skipped (free_parts()): the same
  // bits.
  const FreeParts free = free_parts(m, state);
  for (int sub = 0; sub < m.timing.substeps; ++sub) {
    // An explicit kick looks for the ball in the first sub-step only; auto-kick watches the
    // break-beam through every sub-step.
    scratch.armed = auto_armed | (sub == 0 ? now_armed : 0u);
    move_robots(m, state, commands, h, scratch);
    if (!free.robots) resolve_robots(m, state, scratch, events);
    if (free.ball) {
      BallState& b = state.ball;
      if (norm_sq(b.vel) <= 0.0) {
        b.vel = {};
      } else {
        b = ball_free_flight(m.ball, b, h);
      }
    } else {
      move_ball(m, state, commands, h, scratch, events);
      fire_kickers(m, state, commands, scratch, events);
    }
  }
  ++state.step;
  apply_rules(m, state, events);
  return events;
}

}  // namespace sslrl::sim
