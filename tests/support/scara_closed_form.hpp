#pragma once
// The SCARA's forward kinematics in closed form (docs/simulation.md), written out for the tests'
// expectations independently of kinematics::forward() and of the 3D view's actor chain:
// x_b = a1 cos q1 + a2 cos(q1 + q2), y_b likewise with sin, rotated by the base yaw and shifted
// by the base; z = base.z + q3. Joints: anything indexable as q[0..3] (JointVector, std::array).
#include <cmath>

#include "pickline/kinematics/scara.hpp"
#include "pickline/path/door_path.hpp"

namespace pickline::testing {

//! The tool point of joints q in the cell frame [mm].
template <class Joints>
path::Point3 handForward(const kinematics::ScaraParameters& r, const Joints& q) {
  const double a1 = r.link_lengths[0], a2 = r.link_lengths[1];
  const double xb = a1 * std::cos(q[0]) + a2 * std::cos(q[0] + q[1]);
  const double yb = a1 * std::sin(q[0]) + a2 * std::sin(q[0] + q[1]);
  const double c = std::cos(r.base.yaw), s = std::sin(r.base.yaw);
  return {r.base.x + c * xb - s * yb, r.base.y + s * xb + c * yb, r.base.z + q[2]};
}

//! The elbow (end of link 1) of joints q in the cell frame, at z = 0 [mm].
template <class Joints>
path::Point3 handElbow(const kinematics::ScaraParameters& r, const Joints& q) {
  const double a1 = r.link_lengths[0];
  const double c = std::cos(r.base.yaw), s = std::sin(r.base.yaw);
  const double xb = a1 * std::cos(q[0]), yb = a1 * std::sin(q[0]);
  return {r.base.x + c * xb - s * yb, r.base.y + s * xb + c * yb, 0.0};
}

}  // namespace pickline::testing
