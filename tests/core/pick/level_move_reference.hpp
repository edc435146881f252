#pragma once
// An independent check of the level-move rule and of "earliest feasible" for the tests, written
// without the library's level-move model or prediction methods:
//   * the inner circle by the exact point-segment distance,
//   * the joint limits by sampling the line through the kinematics' own inverse
//     (kinematics::inverse_all with the elbow held), q1 and q2 followed continuously,
//   * the time model by path::door_times (eq. (1)), the pick area by its definition.
// A sampled check cannot be exact, so it answers with margins: `clearly_blocked` (a sample breaks
// a rule by more than the margin) and `clearly_clear` (every sample keeps every rule by more than
// the margin, away from the arm's singular circles, where the samples are dense enough to bound
// what happens between them). A test only flags definite contradictions.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "pickline/kinematics/scara.hpp"
#include "pickline/path/door_path.hpp"
#include "pickline/pick/prediction_input.hpp"

namespace pickline::pick::testing {

//! Margins of the independent check.
inline constexpr double kIndependentRadiusMargin = 1e-6;    //!< [mm] on the inner circle
inline constexpr double kIndependentAngleMargin = 2e-3;     //!< [rad] on q1, q2 (sampling error < 4e-4 rad)
inline constexpr double kIndependentSingularMargin = 20.0;  //!< [mm] from r = a1 + a2 and r = |a1 - a2|
inline constexpr int kIndependentSamples = 256;             //!< samples along the line

struct IndependentVerdict {
  bool clearly_clear{false};
  bool clearly_blocked{false};
  LevelMoveBlock cause{LevelMoveBlock::None};  //!< when clearly blocked (precedence as documented)
  bool cause_sure{false};  //!< no rule of higher precedence was within its margin (cause is certain)
};

inline double segment_distance(Point2 c, Point2 a, Point2 b) {
  const double vx = b.x - a.x, vy = b.y - a.y, wx = c.x - a.x, wy = c.y - a.y;
  const double len2 = vx * vx + vy * vy;
  const double t = len2 > 0.0 ? std::clamp((wx * vx + wy * vy) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(wx - t * vx, wy - t * vy);
}

inline double wrap_pi(double a) {
  return a - 2.0 * std::numbers::pi * std::round(a / (2.0 * std::numbers::pi));
}

//! The level move E -> f of `in`, checked independently.
inline IndependentVerdict independent_level_move(const PredictionInput& in, Point2 f) {
  IndependentVerdict v;
  const Point2 e = in.effector;
  bool unsure = false;
  if (in.area.r_min > 0.0) {
    const double d = segment_distance(in.area.base, e, f);
    if (d < in.area.r_min - kIndependentRadiusMargin) {
      v.clearly_blocked = true;
      v.cause = LevelMoveBlock::InnerCircle;
      v.cause_sure = true;
      return v;
    }
    unsure = d < in.area.r_min + kIndependentRadiusMargin;
  }
  if (!in.arm) {
    v.clearly_clear = !unsure;
    return v;
  }
  const LevelMoveArm& a = *in.arm;
  kinematics::ScaraParameters robot;
  robot.base = {a.base.x, a.base.y, 0.0, a.yaw};
  robot.link_lengths = a.link_lengths;
  robot.joint_limits = {a.q1, a.q2, kinematics::JointRange{-1.0, 1.0}, kinematics::JointRange{-30.0, 30.0}};
  const int k = a.elbow == kinematics::Elbow::Positive ? 0 : 1;
  const kinematics::IkSolutions s0 = kinematics::inverse_all(robot, kinematics::Pose{e.x, e.y, 0.0, 0.0},
                                                             kinematics::JointVector(a.q1_hint, 0, 0, 0));
  double q1 = s0.q[k][0], q2 = s0.q[k][1];
  const double reach_hi = a.link_lengths[0] + a.link_lengths[1];
  const double reach_lo = std::abs(a.link_lengths[0] - a.link_lengths[1]);
  bool q1_broken = false, q2_broken = false, clear = !unsure, q2_near = false;
  for (int i = 1; i <= kIndependentSamples; ++i) {
    const double t = static_cast<double>(i) / kIndependentSamples;
    const double px = e.x + t * (f.x - e.x), py = e.y + t * (f.y - e.y);
    const double r = std::hypot(px - a.base.x, py - a.base.y);
    // Out of reach (q2 would have to pass 0 or pi); the stretched pose q2 = 0 itself belongs to
    // the positive elbow only (kinematics::inverse_all's convention), 1e-4 mm taken as "at it".
    const bool negative = a.elbow == kinematics::Elbow::Negative;
    if (r > reach_hi + 1e-6 || r < reach_lo - 1e-6 || (negative && r > reach_hi - 1e-4)) {
      q2_broken = true;
      break;
    }
    if (r > reach_hi - kIndependentSingularMargin || r < reach_lo + kIndependentSingularMargin) clear = false;
    const kinematics::IkSolutions s = kinematics::inverse_all(robot, kinematics::Pose{px, py, 0.0, 0.0},
                                                              kinematics::JointVector(q1, q2, 0, 0));
    if (!s.exists[k]) {
      q2_broken = true;
      break;
    }
    q1 += wrap_pi(s.q[k][0] - q1);  // continuous branches
    q2 += wrap_pi(s.q[k][1] - q2);
    if (q2 > a.q2.max + kIndependentAngleMargin || q2 < a.q2.min - kIndependentAngleMargin) {
      q2_broken = true;  // q2 takes precedence over q1: nothing left to decide
      break;
    }
    if (q1 > a.q1.max + kIndependentAngleMargin || q1 < a.q1.min - kIndependentAngleMargin) q1_broken = true;
    if (q2 > a.q2.max - kIndependentAngleMargin || q2 < a.q2.min + kIndependentAngleMargin) q2_near = true;
    if (q2_near || q1 > a.q1.max - kIndependentAngleMargin || q1 < a.q1.min + kIndependentAngleMargin)
      clear = false;
  }
  if (q2_broken || q1_broken) {
    v.clearly_blocked = true;
    v.cause = q2_broken ? LevelMoveBlock::JointQ2 : LevelMoveBlock::JointQ1;
    v.cause_sure = !unsure && (q2_broken || !q2_near);
    return v;
  }
  v.clearly_clear = clear;
  return v;
}

//! F at time t.
inline Point2 workpiece_at(const PredictionInput& in, double t) {
  return {in.workpiece.x + in.conveyor_velocity * t, in.workpiece.y};
}

//! The pick area by its definition (annulus around the base, window), with a margin [mm]
//! (> 0: strictly inside).
inline bool inside_area(const PredictionInput& in, Point2 p, double margin) {
  const double r = std::hypot(p.x - in.area.base.x, p.y - in.area.base.y);
  return r >= in.area.r_min + margin && r <= in.area.r_max - margin && p.x >= in.area.x_min + margin &&
         p.x <= in.area.x_max - margin;
}

//! g(t) = t - T_total(|E F(t)|) by the door path's time model.
inline double time_slack(const PredictionInput& in, double t) {
  const Point2 f = workpiece_at(in, t);
  const double h = std::hypot(f.x - in.effector.x, f.y - in.effector.y);
  return t - path::door_times(h, in.up_height, in.down_height, in.blend_radius, in.limits).t_total;
}

//! Time at which the workpiece leaves the pick window [s] (the end of any scan).
inline double window_exit_time(const PredictionInput& in) {
  return std::max((in.area.x_max - in.workpiece.x) / in.conveyor_velocity, 0.0);
}

//! Sample times of [t0, t1] for a scan: `samples` + 1 uniform ones plus the times at which the
//! workpiece crosses the area's boundaries (window ends, outer and inner circle), so that an area
//! stretch shorter than a sample step is not stepped over. Sorted.
inline std::vector<double> scan_times(const PredictionInput& in, double t0, double t1, int samples) {
  std::vector<double> t;
  t.reserve(static_cast<std::size_t>(samples) + 8);
  for (int i = 0; i <= samples; ++i) t.push_back(t0 + (t1 - t0) * i / samples);
  std::vector<double> xs{in.area.x_min, in.area.x_max};
  const double dy = in.workpiece.y - in.area.base.y;
  for (double r : {in.area.r_max, in.area.r_min})
    if (std::abs(dy) < r) {
      const double w = std::sqrt(r * r - dy * dy);
      xs.push_back(in.area.base.x - w);
      xs.push_back(in.area.base.x + w);
    }
  for (double x : xs) {
    const double tx = (x - in.workpiece.x) / in.conveyor_velocity;
    if (tx >= t0 && tx <= t1) t.push_back(tx);
  }
  std::sort(t.begin(), t.end());
  return t;
}

//! The earliest time at which a pick is in time, ignoring the level-move rule: a scan of
//! [0, window exit] (scan_times), then bisection to 1e-12 s. -1 if none.
inline double earliest_in_time(const PredictionInput& in, int samples = 4000) {
  auto ok = [&](double t) { return inside_area(in, workpiece_at(in, t), 0.0) && time_slack(in, t) >= 0.0; };
  double prev = 0.0;
  for (const double t : scan_times(in, 0.0, window_exit_time(in), samples)) {
    if (!ok(t)) {
      prev = t;
      continue;
    }
    if (t <= prev) return t;
    double lo = prev, hi = t;
    for (int k = 0; k < 100 && hi - lo > 1e-12; ++k) (ok(0.5 * (lo + hi)) ? hi : lo) = 0.5 * (lo + hi);
    return hi;
  }
  return -1.0;
}

//! The first sampled time in [t0, t1] (scan_times) at which a pick is clearly feasible: F inside
//! the area by 1e-6 mm, in time by 1e-9 s, the level move clearly clear. -1 if none.
inline double first_clearly_feasible(const PredictionInput& in, double t0, double t1, int samples = 2000) {
  for (const double t : scan_times(in, t0, t1, samples)) {
    const Point2 f = workpiece_at(in, t);
    if (!inside_area(in, f, kIndependentRadiusMargin) || !(time_slack(in, t) > 1e-9)) continue;
    if (independent_level_move(in, f).clearly_clear) return t;
  }
  return -1.0;
}

}  // namespace pickline::pick::testing
