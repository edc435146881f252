#pragma once
// The frames of the Dobot protocol in the simulator (docs/robot-sim.md, section 2): user 0 (and
// 2..9) = the robot base frame, user 1 = the cell frame. Internally everything is in the cell frame.
#include <array>
#include <cmath>

#include "pickline/kinematics/scara.hpp"
#include "pickline/link/dobot_commands.hpp"

namespace pickline::robotsim {

//! The user frame the cell frame is exposed as.
inline constexpr int kCellUserFrame = 1;

//! A pose given in user frame `user` (core units: mm, rad) as a cell-frame pose.
inline kinematics::Pose userToCell(const kinematics::BasePose& base, const link::CartesianPose& p, int user) {
  if (user == kCellUserFrame) return {p.x, p.y, p.z, p.r};
  const double c = std::cos(base.yaw), s = std::sin(base.yaw);
  return {base.x + c * p.x - s * p.y, base.y + s * p.x + c * p.y, base.z + p.z, p.r + base.yaw};
}

//! A cell-frame pose in user frame `user`.
inline link::CartesianPose cellToUser(const kinematics::BasePose& base, const kinematics::Pose& p, int user) {
  if (user == kCellUserFrame) return {p.x, p.y, p.z, p.rotation};
  const double c = std::cos(base.yaw), s = std::sin(base.yaw);
  const double dx = p.x - base.x, dy = p.y - base.y;
  return {c * dx + s * dy, -s * dx + c * dy, p.z - base.z, p.rotation - base.yaw};
}

//! A cell-frame velocity (vx, vy, vz, w) in the base frame (vz and w do not change).
inline std::array<double, 4> cellVelocityToBase(const kinematics::BasePose& base, const std::array<double, 4>& v) {
  const double c = std::cos(base.yaw), s = std::sin(base.yaw);
  return {c * v[0] + s * v[1], -s * v[0] + c * v[1], v[2], v[3]};
}

}  // namespace pickline::robotsim
