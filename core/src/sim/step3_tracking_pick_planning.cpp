// Step 3 of the line simulation, tracking mode: the tracking pick of one workpiece from the one
// mapping cell::prediction_input (pickline/sim/tracking_pick_planning.hpp), and its comparison
// with the static pick of plan_pick (docs/tracking-pick.md, section 8).
#include <algorithm>
#include <cmath>
#include <memory>

#include "pickline/sim/tracking_pick_planning.hpp"
#include "sim_internal.hpp"

namespace pickline::sim {

namespace pk = kinematics;

pick::TrackingPickInput tracking_pick_input(const cell::Cell& cell, const cell::EffectorState& effector,
                                            const cell::WorkpieceState& workpiece,
                                            const std::optional<cell::PlacePoint>& leave_to, bool hold_norm) {
  pick::TrackingPickInput in;
  in.problem = cell::prediction_input(cell, effector, workpiece);
  in.effector_z = effector.position.z;
  in.lift_height = cell.heights.up_height;
  in.grip_time = cell.strategy.grip_time;
  const cell::BeltFrame frame = cell::belt_frame(cell.conveyor);
  if (leave_to) in.leave_target = frame.to_belt_xy(cell::CellPoint{leave_to->x, leave_to->y, leave_to->z});
  in.hold_norm = hold_norm;
  pk::ScaraParameters robot = cell.robot;
  robot.base = frame.base_to_belt(cell.robot.base);
  in.robot = robot;
  in.start_joints = cell::effector_joints(cell, effector);
  in.sample_period = std::clamp(cell.strategy.sample_period, 1e-4, 0.1);
  return in;
}

namespace {

motion::ScurveProfile vertical_move(double distance, const motion::MotionLimits& limits) {
  motion::ScurveInput in;
  in.distance = std::max(distance, 0.0);
  in.limits = limits;
  return motion::plan_scurve(in).profile;
}

}  // namespace

TrackingPickSummary plan_tracking_pick_from_place(const cell::Cell& cell, std::size_t place_index,
                                                  const cell::CellPoint& workpiece, bool hold_norm) {
  const detail::RobotState robot = detail::robot_at_place(cell, place_index);
  const std::size_t next = (place_index + 1) % cell.output.place_points.size();
  const cell::PlacePoint& to = cell.output.place_points[next];
  const cell::EffectorState effector{{robot.x, robot.y, robot.z}, robot.q};
  const pick::TrackingPickInput in = tracking_pick_input(
      cell, effector, cell::WorkpieceState{{workpiece.x, workpiece.y, cell.conveyor.surface_z}}, to, hold_norm);
  TrackingPickSummary out;
  out.plan = pick::plan_tracking_pick(in);
  out.tracking_status = out.plan.status;
  switch (out.plan.status) {
    case pick::TrackingPickStatus::Planned: out.status = PickPlanStatus::Planned; break;
    case pick::TrackingPickStatus::JointLimit: out.status = PickPlanStatus::JointLimit; break;
    default: out.status = PickPlanStatus::Unreachable; break;
  }
  if (!out.plan.planned()) return out;
  const cell::BeltFrame frame = cell::belt_frame(cell.conveyor);
  out.meeting = frame.to_cell(out.plan.meeting, out.plan.approach_z);
  out.grip = frame.to_cell(out.plan.grip_point, out.plan.grip_z);
  out.place_descent = vertical_move(out.plan.lift_z - to.z, cell::vertical_limits(cell));
  out.cycle_time = out.plan.duration + out.place_descent.duration + cell.strategy.release_time;
  return out;
}

namespace detail {

PickPlan plan_tracking(const cell::Cell& cell, const RobotState& robot, const Workpiece& w,
                       const cell::CellPoint& position, std::size_t place_index) {
  (void)w;  // the tracking pick holds q4 (the tool's rotation is not matched to the piece)
  PickPlan out;
  const cell::PlacePoint& to = cell.output.place_points[place_index];
  const cell::EffectorState effector{{robot.x, robot.y, robot.z}, robot.q};
  const pick::TrackingPickInput in = tracking_pick_input(
      cell, effector, cell::WorkpieceState{{position.x, position.y, cell.conveyor.surface_z}}, to);
  auto motion = std::make_shared<TrackingMotion>();
  motion->plan = pick::plan_tracking_pick(in);
  const pick::TrackingPickPlan& p = motion->plan;
  pick::PredictionResult& pr = out.prediction;
  pr.method = cell.strategy.method;
  pr.iterations = p.candidates;
  switch (p.status) {
    case pick::TrackingPickStatus::Planned: pr.status = pick::PredictionStatus::Reachable; break;
    case pick::TrackingPickStatus::InvalidInput: pr.status = pick::PredictionStatus::InvalidInput; break;
    case pick::TrackingPickStatus::NoIntersection: pr.status = pick::PredictionStatus::NoIntersection; break;
    case pick::TrackingPickStatus::AlreadyPassed: pr.status = pick::PredictionStatus::AlreadyPassed; break;
    default: pr.status = pick::PredictionStatus::TooLate; break;
  }
  pr.error = p.error;
  if (!p.planned()) {
    out.outcome = p.status == pick::TrackingPickStatus::JointLimit ? PlanOutcome::JointLimit : PlanOutcome::Unreachable;
    return out;
  }
  const cell::BeltFrame frame = cell::belt_frame(cell.conveyor);
  motion->belt_sign = frame.sign;
  motion->start_joints = robot.q;
  motion->place_descent = [&] {
    motion::ScurveInput d;
    d.distance = std::max(p.lift_z - to.z, 0.0);
    d.limits = cell::vertical_limits(cell);
    return motion::plan_scurve(d).profile;
  }();
  // The descent onto the place point: q3 within its range, its rates within joint 3's limits.
  const pk::JointRange zr = cell.robot.joint_limits[pk::kZJoint];
  double a_peak = 0.0;
  for (const auto& b : motion->place_descent.boundaries) a_peak = std::max(a_peak, std::abs(b.a));
  const double tol = 1.0 + 1e-6;
  if (!zr.contains(to.z - cell.robot.base.z, 1e-9) ||
      motion->place_descent.v_peak > cell.robot.joint_max_velocity[pk::kZJoint] * tol ||
      a_peak > cell.robot.joint_max_acceleration[pk::kZJoint] * tol) {
    out.outcome = PlanOutcome::JointLimit;
    return out;
  }
  pr.reachable = true;
  pr.pick_point = p.grip_point;
  pr.pick_time = p.grip_start;
  pr.wait_time = std::max(0.0, p.meet_time - p.earliest_meet);
  pr.t_total = pr.pick_time - pr.wait_time;
  pr.t_up = p.rise.duration;
  pr.t_down = p.follow.t_grip_start;
  pr.t_level = pr.t_total - pr.t_up - pr.t_down;
  pr.at_entry = p.at_entry;
  pr.level_distance = std::hypot(p.meeting.x - p.start.x, p.meeting.y - p.start.y);
  const cell::CellPoint grip = frame.to_cell(p.grip_point, p.grip_z);
  out.pick_x = grip.x;
  out.pick_y = grip.y;
  const pk::Elbow elbow = robot.q[1] >= 0.0 ? pk::Elbow::Positive : pk::Elbow::Negative;
  auto joints_at = [&](double x, double y, double z) {
    pk::JointVector q = pk::inverse_with_elbow(cell.robot, pk::Pose{x, y, z, 0.0}, elbow, robot.q).q;
    q[3] = robot.q[3];
    return q;
  };
  out.pick_joints = joints_at(grip.x, grip.y, grip.z);
  out.place_joints = joints_at(to.x, to.y, to.z);
  const double base = cell.robot.base.yaw;
  out.pick_rotation = base + out.pick_joints[0] + out.pick_joints[1] + out.pick_joints[3];
  out.place_rotation = base + out.place_joints[0] + out.place_joints[1] + out.place_joints[3];
  out.place_duration = motion->duration() - p.grip_end;
  out.tracking = std::move(motion);
  out.outcome = PlanOutcome::Planned;
  return out;
}

}  // namespace detail

namespace {

// 1 - peak / limit, the smallest over q1..q3 (q4 is held).
void margins(const pk::ScaraParameters& robot, const pk::FeasibilityReport& r, double& v, double& a) {
  for (int j = 0; j < 3; ++j) {
    v = std::min(v, 1.0 - r.peak_velocity[j] / robot.joint_max_velocity[j]);
    a = std::min(a, 1.0 - r.peak_acceleration[j] / robot.joint_max_acceleration[j]);
  }
}

pk::SampledTrajectory door_samples(const path::DoorPath& door, double period, double q4) {
  pk::SampledTrajectory out;
  for (const path::PathSample& s : door.sample(period)) {
    if (!out.empty() && s.t - out.back().t < 0.25 * period) continue;
    out.push_back({s.t, s.x, s.y, s.z, q4});
  }
  return out;
}

}  // namespace

PickModeComparison compare_pick_modes(const cell::Cell& cell, std::size_t place_index,
                                      const cell::CellPoint& workpiece, const std::vector<double>& offsets,
                                      bool hold_norm) {
  PickModeComparison out;
  out.offsets = offsets;
  const cell::BeltFrame frame = cell::belt_frame(cell.conveyor);
  const double v_c = cell.conveyor.speed;
  const double period = cell.strategy.sample_period;
  // The workpiece at time t since now, cell frame.
  auto piece_at = [&](double t) {
    return cell::CellPoint{workpiece.x + frame.sign * v_c * t, workpiece.y, cell.conveyor.surface_z};
  };

  // Static: the simulation's plan (prediction, pick and place door paths, joint handling).
  {
    const detail::RobotState robot = detail::robot_at_place(cell, place_index);
    detail::Workpiece w;
    w.y = workpiece.y;
    w.detected = true;
    const std::size_t next = (place_index + 1) % cell.output.place_points.size();
    const detail::PickPlan plan =
        detail::plan_pick(cell, robot, w, {workpiece.x, workpiece.y, cell.conveyor.surface_z}, next);
    PickModeFigures& f = out.static_pick;
    if (plan.outcome == detail::PlanOutcome::Planned) {
      f.planned = true;
      const double T = plan.prediction.pick_time;             // arrival at F: the grip starts
      const double start = T - plan.pick_path.times.t_total;  // the door path starts after the wait
      f.pick_time = T;
      f.cycle_time = T + cell.strategy.grip_time + plan.place_path.times.t_total + cell.strategy.release_time;
      auto tool_at = [&](double t) -> path::Point3 {
        if (t < start) return {robot.x, robot.y, robot.z};
        if (t < T) {
          const path::PathSample s = plan.pick_path.at(t - start);
          return {s.x, s.y, s.z};
        }
        if (t < T + cell.strategy.grip_time) return plan.pick_path.p4;
        const path::PathSample s = plan.place_path.at(t - T - cell.strategy.grip_time);
        return {s.x, s.y, s.z};
      };
      for (double d : offsets) {
        const path::Point3 tool = tool_at(T + d);
        const cell::CellPoint piece = piece_at(T + d);
        f.position_error.push_back(std::hypot(tool.x - piece.x, tool.y - piece.y));
        f.height_error.push_back(tool.z - cell.conveyor.surface_z);
      }
      f.velocity_margin = f.acceleration_margin = 1.0;
      pk::FeasibilityOptions opt;
      opt.rotation_mode = pk::RotationMode::Joint;
      opt.start_joints = robot.q;
      margins(cell.robot, pk::check_joint_feasibility(cell.robot, door_samples(plan.pick_path, period, robot.q[3]), opt),
              f.velocity_margin, f.acceleration_margin);
      opt.start_joints = plan.pick_joints;
      opt.start_joints->operator[](3) = robot.q[3];
      margins(cell.robot, pk::check_joint_feasibility(cell.robot, door_samples(plan.place_path, period, robot.q[3]), opt),
              f.velocity_margin, f.acceleration_margin);
    }
  }

  // Tracking.
  {
    const TrackingPickSummary s = plan_tracking_pick_from_place(cell, place_index, workpiece, hold_norm);
    PickModeFigures& f = out.tracking;
    if (s.status == PickPlanStatus::Planned) {
      f.planned = true;
      const pick::TrackingPickPlan& p = s.plan;
      f.pick_time = p.grip_start;
      f.cycle_time = s.cycle_time;
      const pick::Point2 d0 = frame.to_belt_xy(workpiece);
      for (double d : offsets) {
        const double t = p.grip_start + d;
        const path::TrackingSample tool = p.at(t);
        const double px = d0.x + v_c * t, py = d0.y;  // belt frame
        f.position_error.push_back(std::hypot(tool.x - px, tool.y - py));
        f.height_error.push_back(tool.z - p.grip_z);
      }
      f.velocity_margin = f.acceleration_margin = 1.0;
      margins(cell.robot, p.joints, f.velocity_margin, f.acceleration_margin);
      // The descent to the place point: pure z, joint 3 follows the S-curve.
      const double vz = s.place_descent.v_peak;
      double az = 0.0;
      for (const auto& b : s.place_descent.boundaries) az = std::max(az, std::abs(b.a));
      f.velocity_margin = std::min(f.velocity_margin, 1.0 - vz / cell.robot.joint_max_velocity[pk::kZJoint]);
      f.acceleration_margin = std::min(f.acceleration_margin, 1.0 - az / cell.robot.joint_max_acceleration[pk::kZJoint]);
    }
  }
  return out;
}

}  // namespace pickline::sim
