#include "WorkbenchPlan.h"

#include <QString>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <string>

#include "CellMapping.h"
#include "pickline/sim/tracking_pick_planning.hpp"
#include "pickline/widgets/ProfilePlotData.h"

namespace pickline::gui {

const pick::PredictionResult& WorkbenchPlan::selectedPrediction() const {
  static const pick::PredictionResult none = [] {
    pick::PredictionResult r;
    r.status = pick::PredictionStatus::InvalidInput;
    return r;
  }();
  for (const auto& p : predictions)
    if (p.method == method) return p;
  return none;
}

Validation validateRequest(PlanRequest& r, bool checkPickProblem) {
  Validation v = r.cell.validate();
  if (v.ok()) {
    r.levelPlan = motion::plan_scurve(r.parameters.level);
    if (!r.levelPlan.ok()) v = r.levelPlan.error;
  }
  const double period = r.parameters.samplePeriod;
  if (v.ok()) v = motion::validate_sampling(r.levelPlan.profile.duration, period);
  if (v.ok() && r.levelPlan.profile.duration / period > kMaxPlotSamples) {
    // The core allows 50 million samples (for files); four plots of that many points would stall
    // the window, so the GUI asks for a coarser T_s instead.
    v = Validation::invalid(
        FieldName{"sample_period", "T_s (sample period)", "s"}, format_value(period),
        QStringLiteral("at least %1 s to plot this %2 s profile (the plots show at most %3 samples)")
            .arg(r.levelPlan.profile.duration / kMaxPlotSamples, 0, 'g', 3)
            .arg(r.levelPlan.profile.duration, 0, 'g', 4)
            .arg(static_cast<qlonglong>(kMaxPlotSamples))
            .toStdString());
  }
  if (v.ok() && checkPickProblem)
    v = cell::validate_pick_problem(r.cell, effectorState(r.cell, r.effector), workpieceState(r.cell, r.workpiece));
  if (v.ok() && checkPickProblem && r.parameters.pickMode == pick::PickMode::Tracking)
    v = trackingInput(r.cell, r.effector, r.workpiece).validate();
  return v;
}

pick::TrackingPickInput trackingInput(const cell::Cell& c, pick::Point2 effector, pick::Point2 workpiece) {
  const cell::EffectorState e = effectorState(c, effector);
  const cell::PlacePoint back{effector.x, effector.y, e.position.z};
  return sim::tracking_pick_input(c, e, workpieceState(c, workpiece), back);
}

std::size_t estimatedSamples(const PlanRequest& r) {
  const double period = r.parameters.samplePeriod;
  if (!(period > 0.0)) return 0;
  double samples = 0.0;
  if (!r.reuseLevelSamples) samples += r.levelPlan.profile.duration / period + 2.0;
  // The door path: up, the level move to the farthest point of the pick area (or E + L), down,
  // with the pick move's heights of the one mapping.
  const auto& c = r.cell;
  const pick::PredictionInput in =
      cell::prediction_input(c, effectorState(c, r.effector), workpieceState(c, r.workpiece));
  const double toArea = std::hypot(r.effector.x - c.robot.base.x, r.effector.y - c.robot.base.y) + in.area.r_max;
  const double level = std::max(toArea, std::max(r.parameters.level.distance, 1.0)) +
                       (std::numbers::pi - 2.0) * c.heights.arc_radius;
  const auto& limits = in.limits;
  const double door = motion::rest_to_rest_duration(in.up_height, limits.vertical_limits()) +
                      motion::rest_to_rest_duration(in.down_height, limits.vertical_limits()) +
                      motion::rest_to_rest_duration(level, limits.level);
  if (std::isfinite(door)) samples += door / period + 2.0;
  // The tracking pick: its plot samples (three axes) and the 1 ms joint checks of its meet-time
  // search (about a door path's worth of samples per candidate, a few candidates).
  if (r.parameters.pickMode == pick::PickMode::Tracking && std::isfinite(door))
    samples += 3.0 * (2.0 * door / period + 2.0) + 8.0 * (2.0 * door / 1e-3);
  return static_cast<std::size_t>(std::min(samples, 1e15));
}

kinematics::SampledTrajectory doorTrajectory(const path::DoorPath& path, double period) {
  kinematics::SampledTrajectory out;
  const auto samples = path.sample(period);
  out.reserve(samples.size());
  for (const auto& s : samples)
    if (out.empty() || s.t > out.back().t) out.push_back({s.t, s.x, s.y, s.z, 0.0});
  return out;
}

std::string describeViolation(const kinematics::JointViolation& v) {
  static constexpr const char* kNames[] = {"q1 (shoulder)", "q2 (elbow)", "q3 (quill)", "q4 (tool)"};
  if (v.kind == kinematics::ViolationKind::Unreachable)
    return QStringLiteral("the door path leaves the arm's reach at t = %1 s (sample %2)")
        .arg(v.time, 0, 'f', 3)
        .arg(static_cast<qulonglong>(v.sample))
        .toStdString();
  const bool linear = v.joint == kinematics::kZJoint;
  const double k = linear ? 1.0 : 180.0 / std::numbers::pi;
  const char* unit = v.kind == kinematics::ViolationKind::Position       ? (linear ? "mm" : "deg")
                     : v.kind == kinematics::ViolationKind::Velocity ? (linear ? "mm/s" : "deg/s")
                                                                     : (linear ? "mm/s^2" : "deg/s^2");
  const int j = std::clamp(v.joint, 0, 3);
  const auto kind = kinematics::to_string(v.kind);
  return QStringLiteral("joint limit: %1 %2 %3 %4 exceeds its limit %5 %4 at t = %6 s")
      .arg(QString::fromLatin1(kNames[j]), QString::fromLatin1(kind.data(), static_cast<qsizetype>(kind.size())))
      .arg(v.value * k, 0, 'g', 4)
      .arg(QString::fromLatin1(unit))
      .arg(v.limit * k, 0, 'g', 4)
      .arg(v.time, 0, 'f', 3)
      .toStdString();
}

namespace {

// Feasibility of what is shown, in words (WorkbenchPlan::problems).
void findProblems(WorkbenchPlan& plan) {
  const auto& c = plan.cell;
  const auto span = cell::belt_span(c.conveyor);
  const auto d = plan.workpiece;
  if (d.y < span.y_min || d.y > span.y_max)
    plan.problems.push_back(QStringLiteral("D is off conveyor I: y = %1 mm, the belt spans y = %2 to %3 mm")
                                .arg(d.y, 0, 'f', 1)
                                .arg(span.y_min, 0, 'f', 1)
                                .arg(span.y_max, 0, 'f', 1)
                                .toStdString());
  const auto& sel = plan.selectedPrediction();
  if (sel.reachable && plan.inputValidation.ok()) {
    // The level move E -> F as a straight line over the base: closest distance to the base axis.
    const auto& a = plan.input.area;
    const double ex = plan.input.effector.x - a.base.x, ey = plan.input.effector.y - a.base.y;
    const double fx = sel.pick_point.x - a.base.x, fy = sel.pick_point.y - a.base.y;
    const double dx = fx - ex, dy = fy - ey, len2 = dx * dx + dy * dy;
    const double u = len2 > 0.0 ? std::clamp(-(ex * dx + ey * dy) / len2, 0.0, 1.0) : 0.0;
    const double dist = std::hypot(ex + u * dx, ey + u * dy);
    if (dist < a.r_min)
      plan.problems.push_back(QStringLiteral("the level move E -> pick passes %1 mm from the base axis, inside the "
                                             "inner circle r_min = %2 mm (the robot's base column)")
                                  .arg(dist, 0, 'f', 1)
                                  .arg(a.r_min, 0, 'f', 1)
                                  .toStdString());
  }
  if (plan.isTracking()) {
    // The tracking pick is what is shown: the static door path's joint check is the comparison's.
    const auto& t = plan.tracking;
    if (plan.inputValidation.ok() && !t.planned())
      plan.problems.push_back(QStringLiteral("tracking pick: %1").arg(QString::fromLatin1(pick::to_string(t.status).data(),
                                                                                         static_cast<qsizetype>(pick::to_string(t.status).size())))
                                  .toStdString() +
                              (t.status == pick::TrackingPickStatus::InvalidInput && !t.error.message.empty()
                                   ? ": " + t.error.message
                                   : std::string()));
    if (t.planned() && t.joints.violation)
      plan.problems.push_back("tracking pick " + describeViolation(*t.joints.violation));
    return;
  }
  if (plan.joints && plan.joints->report.violation)
    plan.problems.push_back(describeViolation(*plan.joints->report.violation));
}

// The tracking pick of the plan and its figures beside the selected static pick's.
void planTracking(WorkbenchPlan& plan, const cell::EffectorState& effector) {
  const auto& c = plan.cell;
  plan.trackingInput = trackingInput(c, plan.effector, plan.workpiece);
  plan.tracking = pick::plan_tracking_pick(plan.trackingInput);
  const auto& t = plan.tracking;
  auto& f = plan.trackingFigures;
  f.planned = t.planned();
  f.reason = std::string(pick::to_string(t.status));
  f.staticPick = plan.selectedPrediction();
  const cell::BeltFrame frame = cell::belt_frame(c.conveyor);
  if (t.planned()) {
    f.meetTime = t.meet_time;
    f.gripStart = t.grip_start;
    f.followDuration = t.leave_start - t.meet_time;
    f.wait = std::max(0.0, t.meet_time - t.earliest_meet);
    f.candidates = t.candidates;
    const cell::CellPoint m = frame.to_cell(t.meeting, t.approach_z);
    f.meeting = {m.x, m.y};
    // Back at E: the leave ends above E at the lift height; the vertical descent to E's height.
    motion::ScurveInput down;
    down.distance = std::max(t.lift_z - effector.position.z, 0.0);
    down.limits = cell::vertical_limits(c);
    const auto d = motion::plan_scurve(down);
    f.cycleTime = t.duration + (d.ok() ? d.profile.duration : 0.0);
    // The joints of the plan as the core checked them (robot in the belt frame, the elbow and q4
    // of E held, the input's T_s): the frames are a rotation, so the joints are the cell's.
    kinematics::FeasibilityOptions opt;
    opt.rotation_mode = kinematics::RotationMode::Joint;
    opt.start_joints = plan.trackingInput.start_joints;
    if (plan.trackingInput.robot)
      plan.trackingJoints = std::make_shared<const kinematics::JointTrajectory>(kinematics::joint_trajectory(
          *plan.trackingInput.robot, t.sample(plan.trackingInput.sample_period), opt));
  }
  const auto& sp = f.staticPick;
  if (sp.reachable) {
    const double z = c.conveyor.surface_z;
    const cell::PlacePoint back{plan.effector.x, plan.effector.y, effector.position.z};
    const auto place = path::plan_door_path(
        cell::place_move_input(c, cell::CellPoint{sp.pick_point.x, sp.pick_point.y, z}, back, plan.input.limits));
    f.staticCycleValid = place.ok();
    if (place.ok()) f.staticCycleTime = sp.pick_time + c.strategy.grip_time + place.path.times.t_total;
  }
}

}  // namespace

WorkbenchPlan computePlan(const PlanRequest& r) {
  const auto start = std::chrono::steady_clock::now();
  WorkbenchPlan plan;
  plan.generation = r.generation;
  plan.cell = r.cell;
  plan.parameters = r.parameters;
  plan.effector = r.effector;
  plan.workpiece = r.workpiece;
  plan.method = r.method;
  plan.levelPlan = r.levelPlan;
  const double period = r.parameters.samplePeriod;
  plan.levelSamples =
      r.reuseLevelSamples
          ? r.reuseLevelSamples
          : std::make_shared<const std::vector<motion::ProfileState>>(r.levelPlan.profile.sample(period));

  // The one mapping (cell/pick_problem.hpp): the problem in the belt frame; what the GUI shows
  // (critical points, picks, door path) in the cell frame.
  const cell::EffectorState effector = effectorState(r.cell, r.effector);
  plan.input = cell::prediction_input(r.cell, effector, workpieceState(r.cell, r.workpiece));
  plan.inputValidation = plan.input.validate();
  if (plan.inputValidation.ok()) {
    plan.critical = cell::in_cell_frame(r.cell, pick::find_critical_points(plan.input));
    for (auto m : {pick::Method::Proposed, pick::Method::Ni, pick::Method::Exhaustive})
      plan.predictions.push_back(cell::in_cell_frame(r.cell, pick::predict(plan.input, m)));
  }

  // The door path of the pick cycle (or of a plain pick-height move of length L from E along x).
  const auto& sel = plan.selectedPrediction();
  const double z = r.cell.conveyor.surface_z;
  const cell::CellPoint target =
      sel.reachable ? cell::CellPoint{sel.pick_point.x, sel.pick_point.y, z}
                    : cell::CellPoint{r.effector.x + std::max(r.parameters.level.distance, 1.0), r.effector.y, z};
  const path::DoorPathInput door = cell::pick_move_input(r.cell, effector, target, plan.input.limits);
  const auto result = path::plan_door_path(door);
  if (result.ok()) {
    plan.doorPath = result.path;
    plan.doorPathValid = true;
    plan.doorIsPickCycle = sel.reachable;
    plan.doorSamples = std::make_shared<const std::vector<motion::ProfileState>>(
        widgets::doorPathSamples(result.path, period));
    // The 1 ms joint check of the path (at T_s), with the joints for the joint-space plot.
    plan.joints = std::make_shared<const kinematics::JointTrajectory>(
        kinematics::joint_trajectory(r.cell.robot, doorTrajectory(result.path, period)));
  } else {
    plan.doorSamples = std::make_shared<const std::vector<motion::ProfileState>>();
  }
  plan.pickMode = r.parameters.pickMode;
  if (plan.isTracking() && plan.inputValidation.ok()) planTracking(plan, effector);
  findProblems(plan);
  plan.computeMicroseconds =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  return plan;
}

}  // namespace pickline::gui
