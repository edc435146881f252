// The frames of a cell (frames.hpp, docs/frames.md): the belt frame is the cell frame rotated by
// 0 or pi about z; the base frame is the robot's pose in the cell.
#include "pickline/cell/frames.hpp"

#include <cmath>
#include <numbers>

namespace pickline::cell {

AxisInterval BeltFrame::x_range_to_belt(double x_min_cell, double x_max_cell) const noexcept {
  const double a = sign * x_min_cell, b = sign * x_max_cell;
  return a <= b ? AxisInterval{a, b} : AxisInterval{b, a};
}

AxisInterval BeltFrame::x_range_to_cell(double lo_belt, double hi_belt) const noexcept {
  const double a = sign * lo_belt, b = sign * hi_belt;
  return a <= b ? AxisInterval{a, b} : AxisInterval{b, a};
}

double BeltFrame::yaw_to_belt(double yaw_cell) const noexcept {
  return sign > 0.0 ? yaw_cell : kinematics::wrap_angle(yaw_cell + std::numbers::pi);
}

double BeltFrame::yaw_to_cell(double yaw_belt) const noexcept {
  return sign > 0.0 ? yaw_belt : kinematics::wrap_angle(yaw_belt - std::numbers::pi);
}

kinematics::BasePose BeltFrame::base_to_belt(const kinematics::BasePose& base) const noexcept {
  return {sign * base.x, sign * base.y, base.z, yaw_to_belt(base.yaw)};
}

BeltFrame belt_frame(const ConveyorIn& conveyor) noexcept {
  return BeltFrame{conveyor.direction == BeltDirection::PositiveX ? 1.0 : -1.0};
}

BasePoint BaseFrame::to_base(const CellPoint& p) const noexcept {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double dx = p.x - pose.x, dy = p.y - pose.y;
  return {c * dx + s * dy, -s * dx + c * dy, p.z - pose.z};
}

CellPoint BaseFrame::to_cell(const BasePoint& p) const noexcept {
  // The same transform as kinematics::forward (scara.hpp): rotate by yaw, then translate.
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  return {pose.x + c * p.x - s * p.y, pose.y + s * p.x + c * p.y, pose.z + p.z};
}

BaseFrame base_frame(const kinematics::ScaraParameters& robot) noexcept { return BaseFrame{robot.base}; }

}  // namespace pickline::cell
