// Step 3 of the line simulation: plan one pick. Prediction of the pick point (pickline::pick),
// the pick move and the place move as door paths (sequential, or blended when the cell's
// heights.door says so: the prediction then uses the blended time model too), each checked in
// joint space, with the cell's
// joint-limit handling (reject, or slow down by time scaling and predict again). Both level moves
// obey the level-move rule (pickline/pick/level_move.hpp): the prediction only picks where the
// line from the robot clears the inner circle and the joint limits with the elbow held, and a
// place move whose line does not is not executed (docs/simulation.md: joint_limit miss).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "sim_internal.hpp"

namespace pickline::sim::detail {

namespace {

namespace pk = kinematics;

// Tool rotation [rad] for reaching (x, y, z) and gripping/releasing a piece whose orientation
// must be `target` [rad] up to `symmetry` [rad] (0 = any rotation fits). Chosen in joint space:
// among the equivalent rotations, the one whose q4 at the target is within q4's limits and
// closest to the present q4 (a round piece keeps q4). The moves interpolate q4 itself (see
// check_door_move), so end values within the limits keep the whole move within them.
double choose_rotation(const cell::Cell& cell, const kinematics::JointVector& q_now, double x, double y,
                       double z, double target, double symmetry) noexcept {
  const auto elbow = q_now[1] >= 0.0 ? kinematics::Elbow::Positive : kinematics::Elbow::Negative;
  const auto ik = kinematics::inverse_with_elbow(cell.robot, kinematics::Pose{x, y, z, 0.0}, elbow, q_now);
  const double base = cell.robot.base.yaw + ik.q[0] + ik.q[1];  // phi = base + q4
  const kinematics::JointRange r4 = cell.robot.joint_limits[3];
  if (symmetry <= 0.0) return base + std::clamp(q_now[3], r4.min, r4.max);
  // q4 candidates: target + k symmetry - base, k covering every turn within the limits.
  const double lo = r4.min;
  const double hi = r4.max;
  const double first = target - base;
  const double k_lo = std::ceil((lo - first) / symmetry);
  const double k_hi = std::floor((hi - first) / symmetry);
  double best = first + std::round((q_now[3] - first) / symmetry) * symmetry;
  double best_cost = std::numeric_limits<double>::infinity();
  for (double k = k_lo; k <= k_hi && k - k_lo < 64.0; k += 1.0) {
    const double q4 = first + k * symmetry;
    const double cost = std::abs(q4 - q_now[3]);
    if (cost < best_cost) {
      best_cost = cost;
      best = q4;
    }
  }
  return base + best;
}

// Closed-form check of a vertical (pure z) segment: joint 3 follows the path's S-curve exactly.
void check_vertical(const cell::Cell& cell, const motion::ScurveProfile& p, double t0, double sign,
                    pk::FeasibilityReport& rep) {
  if (p.duration <= 0.0) return;
  double a_peak = 0.0;
  double t_a = t0;
  for (const auto& b : p.boundaries)
    if (std::abs(b.a) > a_peak) {
      a_peak = std::abs(b.a);
      t_a = t0 + b.t;
    }
  const double v_peak = p.v_peak;
  rep.peak_velocity[pk::kZJoint] = std::max(rep.peak_velocity[pk::kZJoint], v_peak);
  rep.peak_acceleration[pk::kZJoint] = std::max(rep.peak_acceleration[pk::kZJoint], a_peak);
  const double v_lim = cell.robot.joint_max_velocity[pk::kZJoint];
  const double a_lim = cell.robot.joint_max_acceleration[pk::kZJoint];
  const double tol = 1.0 + 1e-6;
  pk::JointViolation v;
  v.joint = pk::kZJoint;
  if (v_peak > v_lim * tol) {
    // The peak is reached at the end of the acceleration phase (boundary 3).
    v = {pk::ViolationKind::Velocity, t0 + p.boundaries[3].t, pk::kZJoint, sign * v_peak, v_lim, 0};
  } else if (a_peak > a_lim * tol) {
    v = {pk::ViolationKind::Acceleration, t_a, pk::kZJoint, a_peak, a_lim, 0};
  } else {
    return;
  }
  if (!rep.violation || v.time < rep.violation->time) rep.violation = v;
}

}  // namespace

Validation check_move_sampling(const cell::Cell& cell) {
  const path::DoorPathLimits limits = cell::door_path_limits(cell);
  const double diameter = 2.0 * pk::workspace(cell.robot).r_max;
  double t_level = motion::rest_to_rest_duration(diameter, limits.level);
  if (cell.heights.door == path::DoorKind::Blended) {
    // A blended move is sampled whole (check_blended_move): its T_total is at most eq. (1)'s,
    // T_up + T_level + T_down, with the vertical moves at most the highest rise of any move.
    double h = std::max(cell.heights.up_height, cell.heights.down_height);
    double extra = 0.0;
    for (const auto& p : cell.output.place_points) extra = std::max(extra, cell.conveyor.surface_z - p.z);
    h += extra;
    t_level += 2.0 * motion::rest_to_rest_duration(h, limits.vertical_limits());
  }
  const double period = cell.strategy.sample_period;
  const double samples = std::floor(t_level / period) + 2.0;
  if (samples <= static_cast<double>(kMaxMoveSamples)) return Validation::valid();
  return Validation::invalid(
      "/motion", fmt::format("/motion: with F = {} mm/s, a_max = {} mm/s^2, J_max = {} mm/s^3 a level move across "
                             "the workspace ({:g} mm) lasts {:.6g} s; its joint check at /strategy/sample_period = "
                             "{} s takes {:.6g} samples, more than the limit of {} per move (raise the limits or "
                             "the sample period)",
                             format_value(limits.level.max_velocity), format_value(limits.level.max_acceleration),
                             format_value(limits.level.max_jerk), diameter, t_level, format_value(period), samples,
                             kMaxMoveSamples));
}

MoveCheck check_door_move(const cell::Cell& cell, const path::DoorPath& door, double /*rot_start*/,
                          double rot_end, const pk::JointVector& start_joints) {
  MoveCheck out;
  const double t_up = door.times.t_up;
  const double t_level = door.times.t_level;
  const double period = cell.strategy.sample_period;
  // Backstop of check_move_sampling(): never allocate for more than kMaxMoveSamples.
  if (!(std::floor(t_level / period) + 2.0 <= static_cast<double>(kMaxMoveSamples))) {
    out.report.status = pk::FeasibilityStatus::InvalidInput;
    out.report.error = Validation::invalid(
        "/strategy/sample_period",
        fmt::format("the level move lasts {:g} s: more than {} samples at {:g} s", t_level, kMaxMoveSamples, period));
    return out;
  }
  // q4 at the end: the tool rotation rot_end at the target, same elbow as now. The move
  // interpolates q4 linearly over the level segment (RotationMode::Joint), from the present q4.
  const auto elbow = start_joints[1] >= 0.0 ? pk::Elbow::Positive : pk::Elbow::Negative;
  const auto end_ik = pk::inverse_with_elbow(cell.robot, pk::Pose{door.p4.x, door.p4.y, door.p4.z, rot_end},
                                             elbow, start_joints);
  const double q4_start = start_joints[3];
  const double q4_end = rot_end - cell.robot.base.yaw - end_ik.q[0] - end_ik.q[1];
  // Sample the level segment (arcs included): everything but z is constant on the vertical ones.
  pk::SampledTrajectory traj;
  const auto n = static_cast<std::size_t>(std::floor(t_level / period));
  traj.reserve(n + 2);
  // The level S-curve and the path geometry directly (DoorPath::at would also search the
  // up/down pieces for every sample); the same sample the move timeline evaluates.
  auto push = [&](double t) { traj.push_back(door_level_sample(door, q4_start, q4_end, t)); };
  for (std::size_t i = 0; i <= n; ++i) push(t_up + static_cast<double>(i) * period);
  if (traj.back().t < t_up + t_level) push(t_up + t_level);
  pk::FeasibilityOptions opt;
  opt.start_joints = start_joints;
  opt.rotation_mode = pk::RotationMode::Joint;
  out.report = pk::check_joint_feasibility(cell.robot, traj, opt);
  if (out.report.status == pk::FeasibilityStatus::InvalidInput) return out;
  out.end_joints = end_ik.q;
  out.end_joints[3] = q4_end;
  out.end_joints[pk::kZJoint] = door.p4.z - cell.robot.base.z;

  // The vertical segments: z range (start, travel height, end) and joint 3's rates.
  const pk::JointRange zr = cell.robot.joint_limits[pk::kZJoint];
  for (double z : {door.p1.z, door.p2.z, door.p4.z}) {
    const double q3 = z - cell.robot.base.z;
    if (!zr.contains(q3, 1e-9)) {
      const double lim = q3 < zr.min ? zr.min : zr.max;
      pk::JointViolation v{
          pk::ViolationKind::Position, z == door.p4.z ? door.times.t_total : 0.0, pk::kZJoint, q3, lim, 0};
      if (!out.report.violation || v.time < out.report.violation->time) out.report.violation = v;
    }
  }
  check_vertical(cell, door.up_profile, 0.0, 1.0, out.report);
  check_vertical(cell, door.down_profile, t_up + t_level, -1.0, out.report);
  out.report.status =
      out.report.violation ? pk::FeasibilityStatus::Violation : pk::FeasibilityStatus::Feasible;
  return out;
}

MoveCheck check_blended_move(const cell::Cell& cell, const path::BlendedDoorPath& door, double rot_end,
                             const pk::JointVector& start_joints) {
  MoveCheck out;
  const double total = door.times.t_total;
  const double period = cell.strategy.sample_period;
  if (!(std::floor(total / period) + 2.0 <= static_cast<double>(kMaxMoveSamples))) {
    out.report.status = pk::FeasibilityStatus::InvalidInput;
    out.report.error = Validation::invalid(
        "/strategy/sample_period",
        fmt::format("the blended move lasts {:g} s: more than {} samples at {:g} s", total, kMaxMoveSamples, period));
    return out;
  }
  const auto elbow = start_joints[1] >= 0.0 ? pk::Elbow::Positive : pk::Elbow::Negative;
  const auto end_ik = pk::inverse_with_elbow(cell.robot, pk::Pose{door.p4.x, door.p4.y, door.p4.z, rot_end}, elbow,
                                             start_joints);
  const double q4_start = start_joints[3];
  const double q4_end = rot_end - cell.robot.base.yaw - end_ik.q[0] - end_ik.q[1];
  // The whole move: z changes while the tool moves horizontally, so nothing is constant on a piece.
  pk::SampledTrajectory traj;
  const auto n = static_cast<std::size_t>(std::floor(total / period));
  traj.reserve(n + 2);
  for (std::size_t i = 0; i <= n; ++i)
    traj.push_back(blended_move_sample(door, q4_start, q4_end, static_cast<double>(i) * period));
  if (traj.back().t < total) traj.push_back(blended_move_sample(door, q4_start, q4_end, total));
  pk::FeasibilityOptions opt;
  opt.start_joints = start_joints;
  opt.rotation_mode = pk::RotationMode::Joint;
  out.report = pk::check_joint_feasibility(cell.robot, traj, opt);
  if (out.report.status == pk::FeasibilityStatus::InvalidInput) return out;
  out.end_joints = end_ik.q;
  out.end_joints[3] = q4_end;
  out.end_joints[pk::kZJoint] = door.p4.z - cell.robot.base.z;
  const pk::JointRange zr = cell.robot.joint_limits[pk::kZJoint];
  for (double z : {door.p1.z, door.top_z, door.p4.z}) {
    const double q3 = z - cell.robot.base.z;
    if (!zr.contains(q3, 1e-9)) {
      const double lim = q3 < zr.min ? zr.min : zr.max;
      pk::JointViolation v{pk::ViolationKind::Position, z == door.p4.z ? total : 0.0, pk::kZJoint, q3, lim, 0};
      if (!out.report.violation || v.time < out.report.violation->time) out.report.violation = v;
    }
  }
  check_vertical(cell, door.rise, 0.0, 1.0, out.report);
  check_vertical(cell, door.descent, door.times.t_descent_start, -1.0, out.report);
  out.report.status =
      out.report.violation ? pk::FeasibilityStatus::Violation : pk::FeasibilityStatus::Feasible;
  return out;
}

pick::PickArea pick_area(const cell::Cell& cell, const BeltFrame& /*frame*/) noexcept {
  return cell::belt_pick_area(cell);
}

double area_exit_time(const pick::PickArea& area, const BeltFrame& frame, const Workpiece& w) noexcept {
  const auto stretches = pick::area_stretches(area, frame.frame.y_to_belt(w.y));
  if (stretches.empty()) return -std::numeric_limits<double>::infinity();
  const double x_end = stretches.items[stretches.count - 1].x_end;
  return w.arrival_time + (x_end - frame.entry_x) / frame.speed;
}

pick::PredictionInput prediction_input(const cell::Cell& cell, const BeltFrame& frame, const RobotState& robot,
                                       const Workpiece& w, double now) {
  return cell::prediction_input(cell, cell::EffectorState{{robot.x, robot.y, robot.z}, robot.q},
                                cell::WorkpieceState{frame.position_in_cell(w, now)});
}

pick::LevelMoveBlock check_place_level_move(const cell::Cell& cell, const kinematics::JointVector& pick_joints,
                                            double from_x, double from_y, double to_x, double to_y) {
  const pk::Workspace ws = pk::workspace(cell.robot);
  pick::PickArea area;  // cell frame; only the inner circle matters for the rule
  area.base = {cell.robot.base.x, cell.robot.base.y};
  area.r_min = ws.r_min;
  area.r_max = ws.r_max;
  const std::optional<pick::LevelMoveArm> arm = pick::arm_from_robot(cell.robot, pick_joints, false);
  if (!pick::validate_level_move_start(area, arm, {from_x, from_y}).ok()) return pick::LevelMoveBlock::JointQ2;
  return pick::check_level_move(area, arm, {from_x, from_y}, {to_x, to_y});
}

pick::PredictionResult predict_pick(const cell::Cell& cell, const BeltFrame& frame, const RobotState& robot,
                                    const Workpiece& w, double now) {
  return pick::predict(prediction_input(cell, frame, robot, w, now), cell.strategy.method);
}

PickPlan plan_pick(const cell::Cell& cell, const BeltFrame& frame, const RobotState& robot,
                   const Workpiece& w, double now, std::size_t place_index) {
  return plan_pick(cell, robot, w, frame.position_in_cell(w, now), place_index);
}

PickPlan plan_pick(const cell::Cell& cell, const RobotState& robot, const Workpiece& w,
                   const cell::CellPoint& position, std::size_t place_index) {
  PickPlan plan;
  const cell::PlacePoint& to = cell.output.place_points[place_index];
  const cell::EffectorState effector{{robot.x, robot.y, robot.z}, robot.q};  // q: the arm's elbow and turn
  const path::DoorPathLimits base_limits = cell::door_path_limits(cell);
  const bool slow_down = cell.strategy.joint_limit_handling == pk::JointLimitHandling::SlowDown;
  const double symmetry = shape_of(w.kind).symmetry;
  constexpr double kMinScale = 0.05;
  constexpr int kMaxRounds = 6;
  const bool blended = cell.heights.door == path::DoorKind::Blended;

  pick::PredictionInput in = cell::prediction_input(cell, effector, cell::WorkpieceState{position});

  auto scaled = [&](double s) {
    path::DoorPathLimits l;
    l.level = pk::scale_limits(base_limits.level, s);
    if (base_limits.vertical) l.vertical = pk::scale_limits(*base_limits.vertical, s);
    return l;
  };

  // Pick move: predict, plan the door path, check; slow down and predict again if allowed.
  double s = 1.0;
  MoveCheck pick_check;
  bool pick_ok = false;
  for (int round = 0; round < kMaxRounds; ++round) {
    in.limits = scaled(s);
    plan.prediction = pick::predict(in, cell.strategy.method);
    if (!plan.prediction.reachable) {
      // Slower limits made it unreachable: the joint limits are to blame.
      plan.outcome = round == 0 ? PlanOutcome::Unreachable : PlanOutcome::JointLimit;
      return plan;
    }
    const cell::CellPoint pick = cell::pick_point_in_cell(cell, plan.prediction);
    plan.pick_x = pick.x;
    plan.pick_y = pick.y;
    plan.pick_rotation = choose_rotation(cell, robot.q, pick.x, pick.y, pick.z, w.orientation, symmetry);
    const auto door = path::plan_door_path(cell::pick_move_input(cell, effector, pick, in.limits));
    if (!door.ok()) {
      plan.outcome = PlanOutcome::Unreachable;
      return plan;
    }
    if (blended) {
      const auto b = path::plan_blended_door_path(cell::pick_blended_move_input(cell, effector, pick, in.limits));
      if (!b.ok()) {
        plan.outcome = PlanOutcome::Unreachable;
        return plan;
      }
      pick_check = check_blended_move(cell, b.path, plan.pick_rotation, robot.q);
      if (pick_check.report.feasible()) {
        pick_ok = true;
        plan.pick_path = door.path;
        plan.pick_duration = b.path.times.t_total;
        plan.pick_blended = b.path;
        break;
      }
    } else {
      pick_check = check_door_move(cell, door.path, robot.rotation, plan.pick_rotation, robot.q);
      if (pick_check.report.feasible()) {
        pick_ok = true;
        plan.pick_path = door.path;
        plan.pick_duration = door.path.times.t_total;
        break;
      }
    }
    const double need = pk::required_time_scale(cell.robot, pick_check.report);
    if (!slow_down || need <= 0.0) break;
    s *= std::min(need, 1.0) * 0.99;
    if (s < kMinScale) break;
  }
  if (!pick_ok) {
    plan.outcome = PlanOutcome::JointLimit;
    return plan;
  }
  plan.time_scale = s;
  plan.pick_joints = pick_check.end_joints;

  // Place move: its level line must obey the level-move rule. It is not re-routed (a via point
  // would change the door path's time model) and the elbow is not changed (that needs the arm to
  // pass the stretched singularity): the pick is not executed.
  plan.place_blocked = check_place_level_move(cell, plan.pick_joints, plan.pick_x, plan.pick_y, to.x, to.y);
  if (plan.place_blocked != pick::LevelMoveBlock::None) {
    plan.outcome = PlanOutcome::JointLimit;
    return plan;
  }

  // The workpiece keeps its pose relative to the tool; it is released aligned with the pallet
  // (orientation 0 up to its symmetry).
  const double grip_offset = plan.pick_rotation - w.orientation;  // tool minus piece [rad]
  plan.place_rotation = choose_rotation(cell, plan.pick_joints, to.x, to.y, to.z, grip_offset, symmetry);
  const cell::CellPoint pick_point{plan.pick_x, plan.pick_y, cell.conveyor.surface_z};
  double sp = 1.0;
  for (int round = 0; round < kMaxRounds; ++round) {
    const auto door = path::plan_door_path(cell::place_move_input(cell, pick_point, to, scaled(sp)));
    if (!door.ok()) {
      plan.outcome = PlanOutcome::JointLimit;
      return plan;
    }
    std::optional<path::BlendedDoorPath> executed;
    if (blended) {
      const auto b = path::plan_blended_door_path(cell::place_blended_move_input(cell, pick_point, to, scaled(sp)));
      if (!b.ok()) {
        plan.outcome = PlanOutcome::JointLimit;
        return plan;
      }
      executed = b.path;
    }
    const MoveCheck c =
        executed ? check_blended_move(cell, *executed, plan.place_rotation, plan.pick_joints)
                 : check_door_move(cell, door.path, plan.pick_rotation, plan.place_rotation, plan.pick_joints);
    if (c.report.feasible()) {
      plan.place_duration = executed ? executed->times.t_total : door.path.times.t_total;
      plan.place_blended = std::move(executed);
      plan.place_scale = sp;
      plan.place_joints = c.end_joints;
      plan.place_path = door.path;
      plan.outcome = PlanOutcome::Planned;
      return plan;
    }
    const double need = pk::required_time_scale(cell.robot, c.report);
    if (!slow_down || need <= 0.0) break;
    sp *= std::min(need, 1.0) * 0.99;
    if (sp < kMinScale) break;
  }
  plan.outcome = PlanOutcome::JointLimit;
  return plan;
}

RobotState robot_at_place(const cell::Cell& cell, std::size_t index) {
  RobotState robot;
  const auto& p = cell.output.place_points[index];
  robot.x = p.x;
  robot.y = p.y;
  robot.z = p.z;
  robot.place_index = index;
  kinematics::JointVector mid;
  for (int j = 0; j < kinematics::kJointCount; ++j)
    mid[j] = 0.5 * (cell.robot.joint_limits[j].min + cell.robot.joint_limits[j].max);
  // Tool rotation with q4 in the middle of its range.
  const auto ik =
      kinematics::inverse(cell.robot, kinematics::Pose{p.x, p.y, p.z, 0.0}, cell.strategy.elbow_rule, mid);
  robot.q = ik.q;  // reachable: Cell::validate() checked the place points
  robot.q[3] = mid[3];
  robot.rotation = cell.robot.base.yaw + robot.q[0] + robot.q[1] + robot.q[3];
  return robot;
}

}  // namespace pickline::sim::detail

namespace pickline::sim {

PickPlanSummary plan_pick_from_place(const cell::Cell& cell, std::size_t place_index,
                                     const cell::CellPoint& workpiece, WorkpieceKind kind) {
  const detail::RobotState robot = detail::robot_at_place(cell, place_index);
  detail::Workpiece w;
  w.kind = kind;
  w.y = workpiece.y;
  w.detected = true;
  const std::size_t next = (place_index + 1) % cell.output.place_points.size();
  const detail::PickPlan plan =
      detail::plan_pick(cell, robot, w, {workpiece.x, workpiece.y, cell.conveyor.surface_z}, next);
  PickPlanSummary out;
  out.status = plan.outcome == detail::PlanOutcome::Planned       ? PickPlanStatus::Planned
               : plan.outcome == detail::PlanOutcome::JointLimit ? PickPlanStatus::JointLimit
                                                                 : PickPlanStatus::Unreachable;
  out.prediction = plan.prediction;
  out.pick = {plan.pick_x, plan.pick_y, cell.conveyor.surface_z};
  out.time_scale = plan.time_scale;
  return out;
}

}  // namespace pickline::sim
