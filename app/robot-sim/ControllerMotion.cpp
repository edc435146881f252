// The simulated controller's motion model (docs/robot-sim.md, section 5).
#include "ControllerMotion.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace pickline::robotsim {

using kinematics::Elbow;
using kinematics::JointVector;
using kinematics::Pose;

namespace {

constexpr double kPi = 3.14159265358979323846;

motion::MotionLimits scaled(const motion::MotionLimits& l, const ModelScales& s) {
  return {l.max_velocity * s.speed, l.max_acceleration * s.accel, l.max_jerk * s.jerk};
}

// The limits of one move: velocity x SpeedFactor x SpeedL (or SpeedJ), acceleration x AccL.
motion::MotionLimits withRatios(const motion::MotionLimits& l, const MoveRatios& r) {
  return {l.max_velocity * r.speedFactor / 100.0 * r.speed / 100.0, l.max_acceleration * r.acc / 100.0,
          l.max_jerk};
}

Elbow elbowOf(const JointVector& q) { return q[1] >= 0.0 ? Elbow::Positive : Elbow::Negative; }

double deg(double rad) { return rad * 180.0 / kPi; }

}  // namespace

JointVector literalRotation(const kinematics::ScaraParameters& robot, const JointVector& q, double rotation) {
  // r is continuous on a SCARA (r = J1 + J2 + J4 in the base frame): take the turn of q4 that
  // gives exactly the commanded rotation when it is within the limits.
  const double phi = kinematics::forward(robot, q).rotation;
  const double turns = std::round((rotation - phi) / (2.0 * kPi));
  JointVector out = q;
  out[3] = q[3] + turns * 2.0 * kPi;
  return robot.joint_limits[3].contains(out[3], 1e-9) ? out : q;
}

const char* moveKindName(MoveKind kind) noexcept {
  switch (kind) {
    case MoveKind::MovL: return "MovL";
    case MoveKind::MovJ: return "MovJ";
    case MoveKind::Jump: return "Jump";
  }
  return "?";
}

ControllerLimits controllerLimits(const cell::Cell& cell, const ModelScales& scales) {
  ControllerLimits l;
  l.cartesian = scaled(cell.motion, scales);
  l.vertical = scaled(cell::vertical_limits(cell), scales);
  // Joint jerk: the joint's acceleration over the Cartesian model's a/J time (no joint jerk in the cell).
  const double jerkPerAcc = cell.motion.max_jerk / cell.motion.max_acceleration;
  for (int i = 0; i < 4; ++i) {
    const motion::MotionLimits j{cell.robot.joint_max_velocity[i], cell.robot.joint_max_acceleration[i],
                                 cell.robot.joint_max_acceleration[i] * jerkPerAcc};
    l.joints[i] = scaled(j, scales);
  }
  return l;
}

// ---- evaluation ----

PlannedMove::CartesianState PlannedMove::cartesianAt(double t) const {
  CartesianState c;
  c.pose = m_start;
  if (t >= m_duration) {
    c.pose = m_target;
    return c;
  }
  t = std::max(t, 0.0);
  if (m_kind == MoveKind::MovL) {
    const motion::ProfileState st = m_line.at(t);
    if (m_rotationOnly) {
      const double sign = m_target.rotation >= m_start.rotation ? 1.0 : -1.0;
      c.pose.rotation = m_start.rotation + sign * st.s;
      c.velocity[3] = sign * st.v;
      return c;
    }
    const double u = st.s / m_length;
    const double du = st.v / m_length;
    const double dx = m_target.x - m_start.x, dy = m_target.y - m_start.y, dz = m_target.z - m_start.z;
    const double dr = m_target.rotation - m_start.rotation;
    c.pose = {m_start.x + u * dx, m_start.y + u * dy, m_start.z + u * dz, m_start.rotation + u * dr};
    c.velocity = {du * dx, du * dy, du * dz, du * dr};
    return c;
  }
  // Jump
  const path::BlendedSample b = m_door.at(t);
  c.pose.x = b.x;
  c.pose.y = b.y;
  c.pose.z = b.z;
  c.velocity[0] = b.vx;
  c.velocity[1] = b.vy;
  c.velocity[2] = b.vz;
  const double dr = m_target.rotation - m_start.rotation;
  double u = 0.0, du = 0.0;
  if (m_door.level_distance > 1e-9 && m_robot) {
    // q4 moves linearly in joint space with the level distance (as the offline simulation's
    // door_level_sample), so a Jump the workbench's joint check accepted is never refused here:
    // r = r_0 + (q1 + q2 - q1_0 - q2_0) + u (q4_1 - q4_0), with q1, q2 from the tool point.
    const auto rotationAt = [&](const path::BlendedSample& s) {
      const auto ik = kinematics::inverse_with_elbow(*m_robot, {s.x, s.y, s.z, 0.0}, m_elbow, m_startJoints);
      const double q12 = ik.status == kinematics::IkStatus::Ok ? ik.q[0] + ik.q[1] : m_startJoints[0] + m_startJoints[1];
      const double frac = std::clamp(s.level_s / m_door.level_distance, 0.0, 1.0);
      return m_start.rotation + (q12 - m_startJoints[0] - m_startJoints[1]) +
             frac * (m_targetJoints[3] - m_startJoints[3]);
    };
    c.pose.rotation = rotationAt(b);
    constexpr double h = 1e-5;
    const double t2 = std::min(t + h, m_duration);
    c.velocity[3] = t2 > t ? (rotationAt(m_door.at(t2)) - c.pose.rotation) / (t2 - t) : 0.0;
    return c;
  }
  if (m_door.level_distance > 1e-9) {
    u = b.level_s / m_door.level_distance;
    du = b.level_v / m_door.level_distance;
  } else if (m_rotationBasis > 0.0) {
    // Start and target on one vertical: r follows the vertical distance travelled.
    const motion::ProfileState up = m_door.rise.at(t);
    const motion::ProfileState down = m_door.descent.at(t - m_door.times.t_descent_start);
    const bool descending = t >= m_door.times.t_descent_start;
    u = (up.s + (descending ? down.s : 0.0)) / m_rotationBasis;
    du = (up.v + (descending ? down.v : 0.0)) / m_rotationBasis;
  }
  c.pose.rotation = m_start.rotation + u * dr;
  c.velocity[3] = du * dr;
  return c;
}

Setpoint PlannedMove::at(double t, const JointVector& hint) const {
  Setpoint s;
  if (m_kind == MoveKind::MovJ) {
    const double tc = std::clamp(t, 0.0, m_duration);
    for (int i = 0; i < 4; ++i) {
      if (m_jointRatio[i] <= 0.0) {
        s.q[i] = m_startJoints[i];
        continue;
      }
      const motion::ProfileState st = m_jointProfiles[i].at(tc * m_jointRatio[i]);
      s.q[i] = m_startJoints[i] + m_jointSign[i] * st.s;
      s.qd[i] = t >= m_duration ? 0.0 : m_jointSign[i] * st.v * m_jointRatio[i];
    }
    if (t >= m_duration) s.q = m_targetJoints;
    s.pose = kinematics::forward(*m_robot, s.q);
    const Eigen::Vector4d v = kinematics::jacobian(*m_robot, s.q) * s.qd;
    s.velocity = {v[0], v[1], v[2], v[3]};
    return s;
  }
  const CartesianState c = cartesianAt(t);
  s.pose = c.pose;
  s.velocity = c.velocity;
  const kinematics::IkResult ik = kinematics::inverse_with_elbow(*m_robot, c.pose, m_elbow, hint);
  s.q = ik.status == kinematics::IkStatus::Ok ? ik.q : hint;
  const Eigen::Matrix4d jac = kinematics::jacobian(*m_robot, s.q);
  const Eigen::FullPivLU<Eigen::Matrix4d> lu(jac);
  if (lu.isInvertible()) {
    const Eigen::Vector4d v(c.velocity[0], c.velocity[1], c.velocity[2], c.velocity[3]);
    s.qd = lu.solve(v);
  }
  return s;
}

// ---- planning ----

std::optional<MoveRefusal> MovePlanner::checkTarget(const JointVector& startJoints, const Pose& target,
                                                    bool keepElbow, JointVector& targetJoints) const {
  const auto& robot = cell->robot;
  const double q3 = target.z - robot.base.z;
  if (!robot.joint_limits[2].contains(q3, 1e-9)) {
    return MoveRefusal{-40003, fmt::format("target z {:.6g} mm is outside the Z stroke [{:.6g}, {:.6g}] mm",
                                           target.z, robot.base.z + robot.joint_limits[2].min,
                                           robot.base.z + robot.joint_limits[2].max)};
  }
  const kinematics::IkSolutions sols = kinematics::inverse_all(robot, target, startJoints);
  std::array<bool, 2> reach{false, false}, rot{false, false};
  for (int e = 0; e < 2; ++e) {
    if (!sols.exists[e]) continue;
    reach[e] = robot.joint_limits[0].contains(sols.q[e][0], 1e-9) && robot.joint_limits[1].contains(sols.q[e][1], 1e-9);
    rot[e] = robot.joint_limits[3].contains(sols.q[e][3], 1e-9);
  }
  if (!reach[0] && !reach[1]) {
    const double r = std::hypot(target.x - robot.base.x, target.y - robot.base.y);
    const kinematics::Workspace ws = kinematics::workspace(robot);
    return MoveRefusal{-40001, fmt::format("target ({:.6g}, {:.6g}) mm is out of reach: {:.6g} mm from the base axis "
                                           "(annulus [{:.6g}, {:.6g}] mm, within the q1 and q2 limits)",
                                           target.x, target.y, r, ws.r_min, ws.r_max)};
  }
  if (keepElbow) {
    const int e = elbowOf(startJoints) == Elbow::Positive ? 0 : 1;
    if (!reach[e])
      return MoveRefusal{-1, fmt::format("target ({:.6g}, {:.6g}) mm is reachable only with the other elbow "
                                         "(a Cartesian move keeps the elbow, q2 = {:.6g} deg)",
                                         target.x, target.y, deg(startJoints[1]))};
    // The rotation is continuous along a Cartesian move: q4 ends at q4_0 + (phi_1 - phi_0) -
    // ((q1 + q2)_1 - (q1 + q2)_0); q1 has a single turn within its limits (|q1| < pi).
    JointVector q = sols.q[e];
    const double phi0 = kinematics::forward(robot, startJoints).rotation;
    q[3] = startJoints[3] + (target.rotation - phi0) - ((q[0] + q[1]) - (startJoints[0] + startJoints[1]));
    if (!robot.joint_limits[3].contains(q[3], 1e-9))
      return MoveRefusal{-40004, fmt::format("target rotation {:.6g} deg needs q4 = {:.6g} deg, outside [{:.6g}, {:.6g}] deg",
                                             deg(target.rotation), deg(q[3]), deg(robot.joint_limits[3].min),
                                             deg(robot.joint_limits[3].max))};
    targetJoints = q;
    (void)rot;
    return std::nullopt;
  }
  const kinematics::IkResult ik = kinematics::inverse(robot, target, cell->strategy.elbow_rule, startJoints);
  if (ik.status != kinematics::IkStatus::Ok)
    return MoveRefusal{-40004, fmt::format("target rotation {:.6g} deg needs q4 outside [{:.6g}, {:.6g}] deg",
                                           deg(target.rotation), deg(robot.joint_limits[3].min),
                                           deg(robot.joint_limits[3].max))};
  // r is literal (continuous) on a SCARA: the q4 turn that gives exactly the commanded rotation.
  const JointVector literal = literalRotation(robot, ik.q, target.rotation);
  if (std::abs(kinematics::forward(robot, literal).rotation - target.rotation) > 1e-6)
    return MoveRefusal{-40004, fmt::format("target rotation {:.6g} deg needs q4 outside [{:.6g}, {:.6g}] deg",
                                           deg(target.rotation), deg(robot.joint_limits[3].min),
                                           deg(robot.joint_limits[3].max))};
  targetJoints = literal;
  return std::nullopt;
}

std::optional<MoveRefusal> MovePlanner::checkPath(const JointVector& startJoints,
                                                  const std::function<std::optional<PlannedMove>(double)>& build,
                                                  PlannedMove& result) const {
  double scale = 1.0;
  for (int round = 0; round < 10; ++round) {
    std::optional<PlannedMove> move = build(scale);
    if (!move) return MoveRefusal{-1, "the move could not be planned"};
    const double T = move->duration();
    kinematics::SampledTrajectory samples;
    const auto n = static_cast<std::size_t>(std::floor(T / samplePeriod));
    samples.reserve(n + 2);
    for (std::size_t i = 0; i <= n; ++i) {
      const double t = static_cast<double>(i) * samplePeriod;
      const Pose p = move->cartesianAt(t).pose;
      samples.push_back({t, p.x, p.y, p.z, p.rotation});
    }
    if (T - static_cast<double>(n) * samplePeriod > 1e-12) {
      const Pose p = move->cartesianAt(T).pose;
      samples.push_back({T, p.x, p.y, p.z, p.rotation});
    }
    kinematics::FeasibilityOptions options;
    options.rotation_mode = kinematics::RotationMode::Tool;
    options.start_joints = startJoints;
    const kinematics::FeasibilityReport report = kinematics::check_joint_feasibility(cell->robot, samples, options);
    if (report.status == kinematics::FeasibilityStatus::InvalidInput)
      return MoveRefusal{-1, "joint check: " + report.error.message};
    if (report.feasible()) {
      result = std::move(*move);
      result.m_scale = scale;
      // The joints at the end of the continuous path (turns of q1 and q4 followed step by step).
      JointVector q = startJoints;
      for (const auto& s : samples) {
        const auto ik = kinematics::inverse_with_elbow(cell->robot, {s.x, s.y, s.z, s.rotation}, result.m_elbow, q);
        if (ik.status == kinematics::IkStatus::Ok) q = ik.q;
      }
      result.m_targetJoints = q;
      return std::nullopt;
    }
    const kinematics::JointViolation& v = *report.violation;
    const bool atEnd = v.sample + 1 == samples.size();
    switch (v.kind) {
      case kinematics::ViolationKind::Unreachable:
        return MoveRefusal{-1, fmt::format("the path leaves the workspace at t = {:.4f} s (sample {})", v.time, v.sample)};
      case kinematics::ViolationKind::Position:
        if (atEnd && v.joint == 3)
          return MoveRefusal{-40004, fmt::format("the rotation ends with q4 = {:.6g} deg, beyond its limit {:.6g} deg",
                                                 deg(v.value), deg(v.limit))};
        return MoveRefusal{-1, fmt::format("the path passes the position limit of joint {} at t = {:.4f} s "
                                           "(value {:.6g}, limit {:.6g}; rad or mm)",
                                           v.joint + 1, v.time, v.value, v.limit)};
      case kinematics::ViolationKind::Velocity:
      case kinematics::ViolationKind::Acceleration: {
        const double s = kinematics::required_time_scale(cell->robot, report, options);
        const double next = scale * std::min(s, 1.0) * 0.99;
        if (!(next >= 0.05))
          return MoveRefusal{-1, fmt::format("joint {} {} limit needs a slow-down below 5 %", v.joint + 1,
                                             kinematics::to_string(v.kind))};
        scale = next;
        break;
      }
    }
  }
  return MoveRefusal{-1, "the joint limits still fail after 10 slow-down rounds"};
}

PlanOutcome MovePlanner::planLine(const JointVector& startJoints, const Pose& target, const MoveRatios& ratios) const {
  PlanOutcome out;
  JointVector targetJoints;
  if (auto refusal = checkTarget(startJoints, target, true, targetJoints)) {
    out.refusal = refusal;
    return out;
  }
  PlannedMove base;
  base.m_kind = MoveKind::MovL;
  base.m_robot = &cell->robot;
  base.m_start = kinematics::forward(cell->robot, startJoints);
  base.m_target = target;
  base.m_startJoints = startJoints;
  base.m_targetJoints = targetJoints;
  base.m_elbow = elbowOf(startJoints);
  const double length = std::sqrt((target.x - base.m_start.x) * (target.x - base.m_start.x) +
                                  (target.y - base.m_start.y) * (target.y - base.m_start.y) +
                                  (target.z - base.m_start.z) * (target.z - base.m_start.z));
  const double rotation = std::abs(target.rotation - base.m_start.rotation);
  base.m_length = length;
  if (length <= 1e-9 && rotation <= 1e-12) {  // nothing to do: a zero-length move
    out.move = base;
    return out;
  }
  base.m_rotationOnly = length <= 1e-9;
  const motion::MotionLimits moveLimits =
      withRatios(base.m_rotationOnly ? limits.joints[3] : limits.cartesian, ratios);
  auto build = [&](double scale) -> std::optional<PlannedMove> {
    PlannedMove m = base;
    const auto plan = motion::plan_scurve({base.m_rotationOnly ? rotation : length, 0.0, 0.0,
                                           kinematics::scale_limits(moveLimits, scale)});
    if (!plan.ok()) return std::nullopt;
    m.m_line = plan.profile;
    m.m_duration = plan.profile.duration;
    return m;
  };
  PlannedMove result;
  if (auto refusal = checkPath(startJoints, build, result)) {
    out.refusal = refusal;
    return out;
  }
  out.move = std::move(result);
  return out;
}

PlanOutcome MovePlanner::planJoint(const JointVector& startJoints, const Pose& target, const MoveRatios& ratios) const {
  PlanOutcome out;
  JointVector targetJoints;
  if (auto refusal = checkTarget(startJoints, target, false, targetJoints)) {
    out.refusal = refusal;
    return out;
  }
  PlannedMove m;
  m.m_kind = MoveKind::MovJ;
  m.m_robot = &cell->robot;
  m.m_start = kinematics::forward(cell->robot, startJoints);
  m.m_target = kinematics::forward(cell->robot, targetJoints);
  m.m_target.rotation = target.rotation;  // FK gives the same angle up to turns: keep the commanded one
  m.m_startJoints = startJoints;
  m.m_targetJoints = targetJoints;
  m.m_elbow = elbowOf(targetJoints);
  std::array<double, 4> durations{0.0, 0.0, 0.0, 0.0};
  for (int i = 0; i < 4; ++i) {
    const double d = targetJoints[i] - startJoints[i];
    m.m_jointSign[i] = d >= 0.0 ? 1.0 : -1.0;
    if (std::abs(d) <= 1e-12) continue;
    const auto plan = motion::plan_scurve({std::abs(d), 0.0, 0.0, withRatios(limits.joints[i], ratios)});
    if (!plan.ok()) {
      out.refusal = MoveRefusal{-1, "joint " + std::to_string(i + 1) + ": " + plan.error.message};
      return out;
    }
    m.m_jointProfiles[i] = plan.profile;
    durations[i] = plan.profile.duration;
  }
  const double T = *std::max_element(durations.begin(), durations.end());
  m.m_duration = T;
  // Exact time scaling of joint i to the common duration: p_i(t T_i / T) is the time-optimal
  // profile for the limits (s v, s^2 a, s^3 j) with s = T_i / T, so every joint starts and ends together.
  for (int i = 0; i < 4; ++i) m.m_jointRatio[i] = T > 0.0 && durations[i] > 0.0 ? durations[i] / T : 0.0;
  out.move = std::move(m);
  return out;
}

PlanOutcome MovePlanner::planJump(const JointVector& startJoints, const Pose& target, const MoveRatios& ratios,
                                  const ArchParameters& arch) const {
  PlanOutcome out;
  JointVector targetJoints;
  if (auto refusal = checkTarget(startJoints, target, true, targetJoints)) {
    out.refusal = refusal;
    return out;
  }
  const Pose start = kinematics::forward(cell->robot, startJoints);
  if (!(arch.zLimit > target.z + 1e-9)) {
    out.refusal = MoveRefusal{-40003, fmt::format("Jump target z {:.6g} mm is not below zLimit {:.6g} mm (cell frame)",
                                                  target.z, arch.zLimit)};
    return out;
  }
  if (!(arch.zLimit > start.z + 1e-9)) {
    out.refusal = MoveRefusal{-1, fmt::format("Jump start z {:.6g} mm is not below zLimit {:.6g} mm (cell frame)",
                                              start.z, arch.zLimit)};
    return out;
  }
  PlannedMove base;
  base.m_kind = MoveKind::Jump;
  base.m_robot = &cell->robot;
  base.m_start = start;
  base.m_target = target;
  base.m_startJoints = startJoints;
  base.m_targetJoints = targetJoints;
  base.m_elbow = elbowOf(startJoints);
  path::BlendedDoorInput input;
  input.start = {start.x, start.y, start.z};
  input.target_x = target.x;
  input.target_y = target.y;
  input.up_height = arch.zLimit - start.z;
  input.down_height = arch.zLimit - target.z;
  input.arch.start_height = std::clamp(arch.startHeight, 0.0, input.up_height);
  input.arch.end_height = std::clamp(arch.endHeight, 0.0, input.down_height);
  base.m_rotationBasis = input.up_height + input.down_height;
  const motion::MotionLimits level = withRatios(limits.cartesian, ratios);
  const motion::MotionLimits vertical = withRatios(limits.vertical, ratios);
  std::string planError;
  auto build = [&](double scale) -> std::optional<PlannedMove> {
    PlannedMove m = base;
    path::BlendedDoorInput in = input;
    in.limits.level = kinematics::scale_limits(level, scale);
    in.limits.vertical = kinematics::scale_limits(vertical, scale);
    const auto plan = path::plan_blended_door_path(in);
    if (!plan.ok()) {
      planError = plan.error.message;
      return std::nullopt;
    }
    m.m_door = plan.path;
    m.m_duration = plan.path.times.t_total;
    return m;
  };
  PlannedMove result;
  if (auto refusal = checkPath(startJoints, build, result)) {
    if (!planError.empty()) refusal->reason += ": " + planError;
    out.refusal = refusal;
    return out;
  }
  out.move = std::move(result);
  return out;
}

PlanOutcome MovePlanner::plan(MoveKind kind, const JointVector& startJoints, const Pose& target,
                              const MoveRatios& ratios, const ArchParameters& arch) const {
  switch (kind) {
    case MoveKind::MovL: return planLine(startJoints, target, ratios);
    case MoveKind::MovJ: return planJoint(startJoints, target, ratios);
    case MoveKind::Jump: return planJump(startJoints, target, ratios, arch);
  }
  return {};
}

}  // namespace pickline::robotsim
