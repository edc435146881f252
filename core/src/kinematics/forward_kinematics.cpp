// Forward kinematics and the Jacobian of the 4-axis SCARA (conventions in scara.hpp).
#include <cmath>
#include <numbers>

#include "pickline/kinematics/scara.hpp"

namespace pickline::kinematics {

Pose forward(const ScaraParameters& robot, const JointVector& q) noexcept {
  const double a1 = robot.link_lengths[0];
  const double a2 = robot.link_lengths[1];
  // Planar two-link chain in the base frame, then the base rotation and translation.
  const double xb = a1 * std::cos(q[0]) + a2 * std::cos(q[0] + q[1]);
  const double yb = a1 * std::sin(q[0]) + a2 * std::sin(q[0] + q[1]);
  const double c = std::cos(robot.base.yaw);
  const double s = std::sin(robot.base.yaw);
  Pose pose;
  pose.x = robot.base.x + c * xb - s * yb;
  pose.y = robot.base.y + s * xb + c * yb;
  pose.z = robot.base.z + q[kZJoint];
  pose.rotation = robot.base.yaw + q[0] + q[1] + q[3];
  return pose;
}

Eigen::Matrix4d jacobian(const ScaraParameters& robot, const JointVector& q) noexcept {
  const double a1 = robot.link_lengths[0];
  const double a2 = robot.link_lengths[1];
  // The base yaw adds to q1 in the world frame: the world-frame Jacobian is the base-frame one
  // evaluated at q1 + yaw.
  const double t1 = q[0] + robot.base.yaw;
  const double t12 = t1 + q[1];
  Eigen::Matrix4d j = Eigen::Matrix4d::Zero();
  j(0, 0) = -a1 * std::sin(t1) - a2 * std::sin(t12);
  j(0, 1) = -a2 * std::sin(t12);
  j(1, 0) = a1 * std::cos(t1) + a2 * std::cos(t12);
  j(1, 1) = a2 * std::cos(t12);
  j(2, 2) = 1.0;
  j(3, 0) = 1.0;
  j(3, 1) = 1.0;
  j(3, 3) = 1.0;
  return j;
}

SingularityDistance singularity_distance(const ScaraParameters& robot, const JointVector& q) noexcept {
  const double a1 = robot.link_lengths[0];
  const double a2 = robot.link_lengths[1];
  const double q2 = std::abs(wrap_angle(q[1]));
  SingularityDistance d;
  d.joint = std::min(q2, std::numbers::pi - q2);
  // |det J| = a1 a2 |sin q2|: zero when the arm is stretched (q2 = 0) or folded (q2 = pi).
  d.manipulability = a1 * a2 * std::abs(std::sin(q[1]));
  const double r = std::sqrt(std::max(0.0, a1 * a1 + a2 * a2 + 2.0 * a1 * a2 * std::cos(q[1])));
  d.radial = std::min(a1 + a2 - r, r - std::abs(a1 - a2));
  d.radial = std::max(0.0, d.radial);
  return d;
}

}  // namespace pickline::kinematics
