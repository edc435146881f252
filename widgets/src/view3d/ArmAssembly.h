#pragma once
// Internal to pickline_widgets: the SCARA arm of the 3D cell view, drawn from the cell's
// kinematics (base column, link 1, link 2, quill, tool) and posed by its joints. Every part is an
// actor whose transform is the kinematic chain up to it:
//   T_base = Trans(base.x, base.y, 0) Rz(yaw)        column
//   T_1    = T_base Rz(q1)                            link 1 (x in [0, a1])
//   T_2    = T_1 Trans(a1, 0, 0) Rz(q2)               link 2 (x in [0, a2])
//   T_q    = T_2 Trans(a2, 0, base.z + q3)            quill (its lower end is the tool flange)
//   T_tool = T_q Rz(q4)                               tool; its tip (local origin) is the TCP
// so the drawn tool tip is where the chain puts it (tests compare it with kinematics::forward()).
#include <array>
#include <memory>

#include "pickline/kinematics/scara.hpp"
#include "pickline/path/door_path.hpp"

class vtkRenderer;

namespace pickline::widgets::view3d {

class ArmAssembly {
 public:
  //! `ghost`: every part translucent orange (the live robot drawn over the planned one).
  ArmAssembly(vtkRenderer* renderer, bool ghost);
  ~ArmAssembly();
  ArmAssembly(const ArmAssembly&) = delete;
  ArmAssembly& operator=(const ArmAssembly&) = delete;

  //! Rebuilds the parts for `robot`; the column stands on the floor at `floorZ` [mm].
  void setRobot(const kinematics::ScaraParameters& robot, double floorZ);
  //! Poses the arm: q1, q2 [rad], q3 [mm], q4 [rad].
  void setJoints(const kinematics::JointVector& q);
  [[nodiscard]] const kinematics::JointVector& joints() const;
  void setVisible(bool visible);
  [[nodiscard]] bool isVisible() const;
  //! Drawn as resting (dimmed) when no pose is known.
  void setDimmed(bool dimmed);
  //! Ghost arm only: drawn grey and fainter (the last pose of a lost link) instead of orange.
  void setStale(bool stale);
  [[nodiscard]] bool isStale() const;

  //! The tool tip as drawn: the tool actor's transform applied to its local origin [mm].
  [[nodiscard]] path::Point3 toolTip() const;
  //! The drawn joint axes at link height: base axis, elbow, wrist (quill axis) [mm].
  [[nodiscard]] std::array<path::Point3, 3> jointAxes() const;
  //! Height of the top of link 2 [mm] (the highest fixed part).
  [[nodiscard]] double topZ() const;

 private:
  struct Private;
  std::unique_ptr<Private> d;
};

}  // namespace pickline::widgets::view3d
