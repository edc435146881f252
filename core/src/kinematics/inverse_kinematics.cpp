// Inverse kinematics of the 4-axis SCARA: both elbows, joint-limit checks, the elbow choosing rule.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "pickline/kinematics/scara.hpp"

namespace pickline::kinematics {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Slack on the law of cosines: |cos q2| up to 1 + kReachSlack is clamped to 1 (rounding at the
// circle r = a1 + a2 or r = |a1 - a2|), beyond it the point is out of reach.
constexpr double kReachSlack = 1e-12;
// Slack on joint position limits so that a limit value itself (e.g. the Z stroke end at a pick)
// is admissible after rounding.
constexpr double kLimitSlack = 1e-9;

// Among angle + 2 pi k, the value inside [range.min, range.max] closest to hint; if none is
// inside, the principal value of angle. Returns whether it is inside.
bool choose_turn(double angle, const JointRange& range, double hint, double& out) noexcept {
  const double base = wrap_angle(angle);
  // k such that base + 2 pi k is near the hint, then the neighbours, keeping admissible ones.
  const double k0 = std::round((hint - base) / kTwoPi);
  bool found = false;
  double best = base;
  double best_cost = 0.0;
  for (double dk = -2.0; dk <= 2.0; dk += 1.0) {
    const double candidate = base + (k0 + dk) * kTwoPi;
    if (!range.contains(candidate, kLimitSlack)) continue;
    const double cost = std::abs(candidate - hint);
    if (!found || cost < best_cost) {
      found = true;
      best = candidate;
      best_cost = cost;
    }
  }
  if (!found) {
    // The hint may be far away (e.g. 0 when the range is [3, 9]): try every admissible turn.
    const double k_lo = std::ceil((range.min - kLimitSlack - base) / kTwoPi);
    const double k_hi = std::floor((range.max + kLimitSlack - base) / kTwoPi);
    for (double k = k_lo; k <= k_hi && k - k_lo < 8.0; k += 1.0) {
      const double candidate = base + k * kTwoPi;
      const double cost = std::abs(candidate - hint);
      if (!found || cost < best_cost) {
        found = true;
        best = candidate;
        best_cost = cost;
      }
    }
  }
  out = best;
  return found;
}

bool within_position_limits(const ScaraParameters& robot, const JointVector& q) noexcept {
  for (int j = 0; j < kJointCount; ++j)
    if (!robot.joint_limits[j].contains(q[j], kLimitSlack)) return false;
  return true;
}

}  // namespace

IkSolutions inverse_all(const ScaraParameters& robot, const Pose& pose, const JointVector& hint) noexcept {
  IkSolutions out;
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.z) ||
      !std::isfinite(pose.rotation) || !hint.allFinite()) {
    out.status = IkStatus::InvalidInput;
    return out;
  }
  const double a1 = robot.link_lengths[0];
  const double a2 = robot.link_lengths[1];
  const double c = std::cos(robot.base.yaw);
  const double s = std::sin(robot.base.yaw);
  const double dx = pose.x - robot.base.x;
  const double dy = pose.y - robot.base.y;
  const double xb = c * dx + s * dy;
  const double yb = -s * dx + c * dy;
  const double r2 = xb * xb + yb * yb;
  // Law of cosines for the elbow angle.
  double c2 = (r2 - a1 * a1 - a2 * a2) / (2.0 * a1 * a2);
  if (!std::isfinite(c2) || c2 > 1.0 + kReachSlack || c2 < -1.0 - kReachSlack) {
    out.status = IkStatus::OutOfReach;
    return out;
  }
  c2 = std::clamp(c2, -1.0, 1.0);
  const double s2 = std::sqrt(std::max(0.0, 1.0 - c2 * c2));
  const double q3 = pose.z - robot.base.z;
  bool any = false;
  for (int e = 0; e < 2; ++e) {
    const double q2 = std::atan2(e == 0 ? s2 : -s2, c2);
    // At r = 0 (a1 == a2, folded) q1 is arbitrary: atan2(0, 0) = 0 is as good as any.
    const double q1_raw = std::atan2(yb, xb) - std::atan2(a2 * std::sin(q2), a1 + a2 * std::cos(q2));
    double q1 = 0.0;
    double q2_turned = 0.0;
    double q4 = 0.0;
    bool ok1 = choose_turn(q1_raw, robot.joint_limits[0], hint[0], q1);
    bool ok2 = choose_turn(q2, robot.joint_limits[1], q2, q2_turned);
    const double q4_raw = pose.rotation - robot.base.yaw - q1 - q2_turned;
    bool ok4 = choose_turn(q4_raw, robot.joint_limits[3], hint[3], q4);
    JointVector q(q1, q2_turned, q3, q4);
    out.q[e] = q;
    out.exists[e] = true;
    out.within_limits[e] = ok1 && ok2 && ok4 && within_position_limits(robot, q);
    any = any || out.within_limits[e];
  }
  // A stretched or folded arm has one configuration: q2 = 0 belongs to the positive elbow only.
  if (s2 == 0.0 && c2 > 0.0) {
    out.exists[1] = false;
    out.within_limits[1] = false;
    any = out.within_limits[0];
  }
  out.status = any ? IkStatus::Ok : IkStatus::JointLimit;
  return out;
}

IkResult inverse_with_elbow(const ScaraParameters& robot, const Pose& pose, Elbow elbow,
                            const JointVector& hint) noexcept {
  const IkSolutions all = inverse_all(robot, pose, hint);
  IkResult result;
  result.elbow = elbow;
  if (all.status == IkStatus::InvalidInput || all.status == IkStatus::OutOfReach) {
    result.status = all.status;
    return result;
  }
  const int e = elbow == Elbow::Positive ? 0 : 1;
  if (!all.exists[e]) {
    // Only the stretched configuration exists; it is the positive elbow's.
    result.status = IkStatus::OutOfReach;
    return result;
  }
  result.q = all.q[e];
  result.status = all.within_limits[e] ? IkStatus::Ok : IkStatus::JointLimit;
  return result;
}

IkResult inverse(const ScaraParameters& robot, const Pose& pose, ElbowRule rule,
                 const JointVector& current) noexcept {
  const IkSolutions all = inverse_all(robot, pose, current);
  IkResult result;
  result.status = all.status;
  if (all.status != IkStatus::Ok) {
    // Report the geometric positive solution for diagnostics when there is one.
    if (all.exists[0]) result.q = all.q[0];
    return result;
  }
  int pick = 0;
  if (all.within_limits[0] != all.within_limits[1]) {
    pick = all.within_limits[0] ? 0 : 1;
  } else {
    switch (rule) {
      case ElbowRule::PreferPositive:
        pick = 0;
        break;
      case ElbowRule::PreferNegative:
        pick = 1;
        break;
      case ElbowRule::Nearest: {
        // Joint-time distance: the slowest joint decides how long the move takes.
        double cost[2];
        for (int e = 0; e < 2; ++e) {
          double worst = 0.0;
          for (int j = 0; j < kJointCount; ++j)
            worst = std::max(worst, std::abs(all.q[e][j] - current[j]) / robot.joint_max_velocity[j]);
          cost[e] = worst;
        }
        const int current_elbow = current[1] >= 0.0 ? 0 : 1;
        if (std::abs(cost[0] - cost[1]) <= 1e-12 * std::max(1.0, cost[0]))
          pick = current_elbow;
        else
          pick = cost[0] < cost[1] ? 0 : 1;
        break;
      }
    }
  }
  result.q = all.q[pick];
  result.elbow = pick == 0 ? Elbow::Positive : Elbow::Negative;
  return result;
}

Workspace workspace(const ScaraParameters& robot) noexcept {
  const double a1 = robot.link_lengths[0];
  const double a2 = robot.link_lengths[1];
  const JointRange q2 = robot.joint_limits[1];
  // r(q2) = sqrt(a1^2 + a2^2 + 2 a1 a2 cos q2) depends on cos q2 only; over the interval
  // [q2.min, q2.max] cos q2 takes every value between its extremes (the interval is connected).
  double cos_max = std::max(std::cos(q2.min), std::cos(q2.max));
  double cos_min = std::min(std::cos(q2.min), std::cos(q2.max));
  // Interior extrema: cos = 1 at multiples of 2 pi, cos = -1 at odd multiples of pi.
  const double k_lo = std::ceil(q2.min / kTwoPi);
  if (k_lo * kTwoPi <= q2.max) cos_max = 1.0;
  const double m_lo = std::ceil((q2.min - std::numbers::pi) / kTwoPi);
  if (m_lo * kTwoPi + std::numbers::pi <= q2.max) cos_min = -1.0;
  auto radius = [&](double cq) { return std::sqrt(std::max(0.0, a1 * a1 + a2 * a2 + 2.0 * a1 * a2 * cq)); };
  Workspace w;
  w.r_min = radius(cos_min);
  w.r_max = radius(cos_max);
  w.z_min = robot.base.z + robot.joint_limits[kZJoint].min;
  w.z_max = robot.base.z + robot.joint_limits[kZJoint].max;
  return w;
}

bool reachable(const ScaraParameters& robot, double x, double y, double z) noexcept {
  const JointVector hint(0.5 * (robot.joint_limits[0].min + robot.joint_limits[0].max), 0.0, 0.0,
                         0.5 * (robot.joint_limits[3].min + robot.joint_limits[3].max));
  const IkSolutions all = inverse_all(robot, Pose{x, y, z, 0.0}, hint);
  if (all.status == IkStatus::Ok) return true;
  if (all.status != IkStatus::JointLimit) return false;
  // The rotation is free: some tool rotation puts q4 inside its (non-empty) range, so only
  // q1 (already turned into range where possible), q2 and q3 decide.
  for (int e = 0; e < 2; ++e) {
    if (!all.exists[e]) continue;
    bool ok = true;
    for (int j = 0; j < 3 && ok; ++j) ok = robot.joint_limits[j].contains(all.q[e][j], kLimitSlack);
    if (ok) return true;
  }
  return false;
}

}  // namespace pickline::kinematics
