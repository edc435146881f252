// The one mapping from a cell and a state to the pick prediction problem (pick_problem.hpp) and
// of its answer back to the cell frame. The frames are converted by frames.hpp only.
#include "pickline/cell/pick_problem.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace pickline::cell {

pick::PickArea belt_pick_area(const Cell& cell) noexcept {
  const BeltFrame frame = belt_frame(cell.conveyor);
  const kinematics::Workspace ws = kinematics::workspace(cell.robot);
  pick::PickArea area;
  area.base = frame.to_belt_xy(CellPoint{cell.robot.base.x, cell.robot.base.y, cell.robot.base.z});
  area.r_min = ws.r_min;
  area.r_max = ws.r_max;
  const AxisInterval window = frame.x_range_to_belt(cell.pick_window.x_min, cell.pick_window.x_max);
  area.x_min = window.lo;
  area.x_max = window.hi;
  return area;
}

pick::PredictionInput prediction_input(const Cell& cell, const EffectorState& effector,
                                       const WorkpieceState& workpiece) {
  const BeltFrame frame = belt_frame(cell.conveyor);
  const MoveHeights h = pick_move_heights(cell, effector.position.z);
  pick::PredictionInput in;
  in.effector = frame.to_belt_xy(effector.position);
  in.workpiece = frame.to_belt_xy(workpiece.position);
  in.conveyor_velocity = cell.conveyor.speed;  // towards +x of the belt frame
  in.up_height = h.up;
  in.down_height = h.down;
  in.blend_radius = cell.heights.arc_radius;
  in.limits = door_path_limits(cell);
  in.door = cell.heights.door;
  in.arch = pick_move_arch(cell, effector.position.z);
  in.area = belt_pick_area(cell);
  in.arm = belt_level_move_arm(cell, effector_joints(cell, effector));
  return in;
}

kinematics::JointVector effector_joints(const Cell& cell, const EffectorState& effector) noexcept {
  if (effector.joints) return *effector.joints;
  kinematics::JointVector mid;
  for (int j = 0; j < kinematics::kJointCount; ++j)
    mid[j] = 0.5 * (cell.robot.joint_limits[j].min + cell.robot.joint_limits[j].max);
  const CellPoint& e = effector.position;
  kinematics::JointVector q =
      kinematics::inverse(cell.robot, kinematics::Pose{e.x, e.y, e.z, 0.0}, cell.strategy.elbow_rule, mid).q;
  q[3] = mid[3];
  return q;
}

pick::LevelMoveArm belt_level_move_arm(const Cell& cell, const kinematics::JointVector& q) noexcept {
  // The arm in the cell frame, then its base pose in the belt frame: a rotation about z keeps q1,
  // q2 and the elbow (frames.hpp), only the base axis and the q1 = 0 direction turn.
  pick::LevelMoveArm arm = pick::arm_from_robot(cell.robot, q);
  const BeltFrame frame = belt_frame(cell.conveyor);
  arm.base = frame.to_belt_xy(CellPoint{arm.base.x, arm.base.y, 0.0});
  arm.yaw = frame.yaw_to_belt(arm.yaw);
  return arm;
}

namespace {

constexpr double kMaxStateCoordinate = 1.0e6;  // [mm], pick::kMaxCoordinate

Validation check_state(std::string_view field, std::string_view label, double value) {
  return check_range(FieldName{field, label, "mm"}, value, Range{-kMaxStateCoordinate, kMaxStateCoordinate});
}

}  // namespace

Validation validate_pick_problem(const Cell& cell, const EffectorState& effector, const WorkpieceState& workpiece) {
  if (auto v = cell.validate(); !v.ok()) return v;
  const CellPoint& e = effector.position;
  const CellPoint& d = workpiece.position;
  if (auto v = check_state("effector.x", "E x (effector)", e.x); !v.ok()) return v;
  if (auto v = check_state("effector.y", "E y (effector)", e.y); !v.ok()) return v;
  if (auto v = check_state("effector.z", "E z (effector)", e.z); !v.ok()) return v;
  if (auto v = check_state("workpiece.x", "D x (workpiece)", d.x); !v.ok()) return v;
  if (auto v = check_state("workpiece.y", "D y (workpiece)", d.y); !v.ok()) return v;
  // The pick move rises from E to the approach height surface_z + L_down: E must be below it
  // (up > 0), by at least the arc radius (the door path's corners need up >= r).
  const MoveHeights h = pick_move_heights(cell, e.z);
  if (!(h.up > 0.0 && h.up >= cell.heights.arc_radius))
    return Validation::invalid(
        FieldName{"effector.z", "E z (effector)", "mm"}, format_value(e.z),
        fmt::format("below /conveyor/surface_z + /heights/down_height = {} mm by more than 0 and at least "
                    "/heights/arc_radius = {} mm (the pick move rises from E to the approach height)",
                    format_value(cell.conveyor.surface_z + cell.heights.down_height),
                    format_value(cell.heights.arc_radius)));
  // The level move must be able to start at E (inner circle, reach and joint limits of the arm):
  // named as the state's effector, with its cell-frame coordinates.
  const pick::PredictionInput in = prediction_input(cell, effector, workpiece);
  if (in.area.validate().ok() && (!in.arm || in.arm->validate().ok())) {
    if (Validation v = pick::validate_level_move_start(in.area, in.arm, in.effector, "effector"); !v.ok()) {
      v.label = "E (effector)";
      v.value = fmt::format("({}, {})", format_value(e.x), format_value(e.y));
      v.render();
      return v;
    }
  }
  // A valid cell and state give a valid problem; a rule missed above is still reported.
  if (auto v = in.validate(); !v.ok()) return with_prefix("problem.", v);
  return Validation::valid();
}

CellPoint pick_point_in_cell(const Cell& cell, const pick::PredictionResult& result) noexcept {
  return belt_frame(cell.conveyor).to_cell(result.pick_point, cell.conveyor.surface_z);
}

pick::PredictionResult in_cell_frame(const Cell& cell, pick::PredictionResult result) noexcept {
  const CellPoint p = pick_point_in_cell(cell, result);
  result.pick_point = {p.x, p.y};
  return result;
}

pick::CriticalPoints in_cell_frame(const Cell& cell, pick::CriticalPoints points) noexcept {
  const BeltFrame frame = belt_frame(cell.conveyor);
  for (std::size_t i = 0; i < points.point_count; ++i) {
    auto& p = points.points[i];
    p.x = frame.x_to_cell(p.x);
    p.y = frame.y_to_cell(p.y);
  }
  for (std::size_t i = 0; i < points.interval_count; ++i) {
    auto& iv = points.intervals[i];
    iv.x_begin = frame.x_to_cell(iv.x_begin);
    iv.x_end = frame.x_to_cell(iv.x_end);
  }
  return points;
}

pick::PredictionInput in_cell_frame(const Cell& cell, pick::PredictionInput input) noexcept {
  const BeltFrame frame = belt_frame(cell.conveyor);
  const auto xy = [&](pick::Point2 p) {
    const CellPoint c = frame.to_cell(p, 0.0);
    return pick::Point2{c.x, c.y};
  };
  input.effector = xy(input.effector);
  input.workpiece = xy(input.workpiece);
  input.area.base = xy(input.area.base);
  const AxisInterval window = frame.x_range_to_cell(input.area.x_min, input.area.x_max);
  input.area.x_min = window.lo;
  input.area.x_max = window.hi;
  return input;
}

path::DoorPathInput pick_move_input(const Cell& cell, const EffectorState& effector, const CellPoint& target,
                                    const path::DoorPathLimits& limits) {
  const MoveHeights h = pick_move_heights(cell, effector.position.z);
  const CellPoint& e = effector.position;
  return path::door_move_input({e.x, e.y, e.z}, target.x, target.y, h.up, h.down, cell.heights.arc_radius, limits);
}

path::DoorPathInput place_move_input(const Cell& cell, const CellPoint& from, const PlacePoint& to,
                                     const path::DoorPathLimits& limits) {
  const MoveHeights h = place_move_heights(cell, to);
  return path::door_move_input({from.x, from.y, from.z}, to.x, to.y, h.up, h.down, cell.heights.arc_radius, limits);
}

path::BlendedDoorInput pick_blended_move_input(const Cell& cell, const EffectorState& effector,
                                               const CellPoint& target, const path::DoorPathLimits& limits) {
  const MoveHeights h = pick_move_heights(cell, effector.position.z);
  path::BlendedDoorInput in;
  in.start = {effector.position.x, effector.position.y, effector.position.z};
  in.target_x = target.x;
  in.target_y = target.y;
  in.up_height = h.up;
  in.down_height = h.down;
  in.arch = pick_move_arch(cell, effector.position.z);
  in.limits = limits;
  return in;
}

path::BlendedDoorInput place_blended_move_input(const Cell& cell, const CellPoint& from, const PlacePoint& to,
                                                const path::DoorPathLimits& limits) {
  const MoveHeights h = place_move_heights(cell, to);
  path::BlendedDoorInput in;
  in.start = {from.x, from.y, from.z};
  in.target_x = to.x;
  in.target_y = to.y;
  in.up_height = h.up;
  in.down_height = h.down;
  in.arch = place_move_arch(cell, to);
  in.limits = limits;
  return in;
}

}  // namespace pickline::cell
