#pragma once
//! \file Kinematics of a 4-axis SCARA: two revolute links in the horizontal plane (q1, q2), a
//! prismatic vertical axis (q3) and a tool rotation (q4).
//!
//! Conventions (docs/simulation.md): the base frame sits at `base` (x, y, z) and is rotated by
//! `base.yaw` about the vertical axis. In the base frame
//!   x_b = a1 cos q1 + a2 cos(q1 + q2),   y_b = a1 sin q1 + a2 sin(q1 + q2),
//!   z   = base.z + q3,                   phi = base.yaw + q1 + q2 + q4,
//! where (x, y, z) is the tool point and phi the tool's rotation about the vertical, both in the
//! world (cell) frame. The elbow configuration is the sign of q2.
//!
//! Units everywhere: mm, rad, s (joint 3 in mm, mm/s, mm/s^2; the others in rad, rad/s, rad/s^2).

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string_view>

#include "pickline/common/validation.hpp"

namespace pickline::kinematics {

//! Number of joints of the SCARA (q1, q2, q3 = Z, q4 = tool rotation).
inline constexpr int kJointCount = 4;
//! Index of the prismatic Z joint in every joint array.
inline constexpr int kZJoint = 2;

//! Upper bounds accepted by validate() (they keep every intermediate far from overflow).
inline constexpr double kMaxLinkLength = 1.0e5;      //!< longest link [mm]
inline constexpr double kMaxBaseCoordinate = 1.0e6;  //!< largest |base x, y, z| [mm]
inline constexpr double kMaxRevoluteRange =
    4.0 * 3.14159265358979323846;                   //!< largest |q1|,|q2|,|q4| limit [rad]
inline constexpr double kMaxJointVelocity = 1.0e6;  //!< largest joint velocity limit [rad/s or mm/s]
inline constexpr double kMaxJointAcceleration =
    1.0e9;  //!< largest joint acceleration limit [rad/s^2 or mm/s^2]

//! Joint positions, velocities or accelerations: q1 [rad], q2 [rad], q3 [mm], q4 [rad].
using JointVector = Eigen::Vector4d;

//! Pose of the robot base in the cell frame.
struct BasePose {
  double x{0.0};    //!< base axis x [mm]
  double y{0.0};    //!< base axis y [mm]
  double z{0.0};    //!< height of the tool point when q3 = 0 [mm]
  double yaw{0.0};  //!< rotation of the base frame about the vertical [rad], in [-pi, pi]
  bool operator==(const BasePose&) const = default;
};

//! Closed interval of one joint's position.
struct JointRange {
  double min{0.0};  //!< lower limit [rad, or mm for q3]
  double max{0.0};  //!< upper limit [rad, or mm for q3], > min
  [[nodiscard]] bool contains(double value, double tolerance = 0.0) const noexcept {
    return value >= min - tolerance && value <= max + tolerance;
  }
  bool operator==(const JointRange&) const = default;
};

//! Geometry and joint limits of a SCARA. Defaults: a 600 mm arm (325 + 275 mm) in the style of
//! common 6 kg SCARAs, base turned so that q1 = 0 points along +y, towards conveyor I.
struct ScaraParameters {
  BasePose base{0.0, 0.0, 200.0, 1.5707963267948966};  //!< base pose in the cell frame
  std::array<double, 2> link_lengths{325.0, 275.0};    //!< a1, a2 [mm], each in (0, 1e5]
  //! Position limits q1 [rad], q2 [rad], q3 [mm] (the Z stroke, tool z = base.z + q3), q4 [rad].
  std::array<JointRange, 4> joint_limits{JointRange{-2.2, 2.2}, JointRange{-2.6, 2.6},
                                         JointRange{-210.0, 0.0}, JointRange{-6.283, 6.283}};
  //! Velocity limits, each > 0: q1, q2 [rad/s], q3 [mm/s], q4 [rad/s].
  std::array<double, 4> joint_max_velocity{7.3, 12.0, 1100.0, 40.0};
  //! Acceleration limits, each > 0: q1, q2 [rad/s^2], q3 [mm/s^2], q4 [rad/s^2].
  std::array<double, 4> joint_max_acceleration{30.0, 50.0, 12000.0, 200.0};

  //! Checks every field; the message names the field (e.g. "link_lengths[0]") and its range.
  [[nodiscard]] Validation validate() const;
  bool operator==(const ScaraParameters&) const = default;
};

//! A tool pose in the cell frame.
struct Pose {
  double x{0.0};         //!< tool point x [mm]
  double y{0.0};         //!< tool point y [mm]
  double z{0.0};         //!< tool point z [mm]
  double rotation{0.0};  //!< tool rotation about the vertical [rad]
  bool operator==(const Pose&) const = default;
};

//! Elbow configuration: the sign of q2.
enum class Elbow {
  Positive,  //!< q2 >= 0 ("lefty" seen from above with q1 = 0 pointing away from the viewer)
  Negative,  //!< q2 < 0 ("righty")
};

//! "positive" or "negative".
[[nodiscard]] std::string_view to_string(Elbow elbow) noexcept;

//! How inverse kinematics chooses between the two elbow configurations.
enum class ElbowRule {
  Nearest,         //!< the solution within limits closest to the current joints (largest joint move
                   //!< normalised by the joint's velocity limit, i.e. the shortest joint-time); keeps
                   //!< the current elbow on ties
  PreferPositive,  //!< q2 >= 0 when it is within limits, otherwise q2 < 0
  PreferNegative,  //!< q2 < 0 when it is within limits, otherwise q2 >= 0
};

//! "nearest", "prefer_positive" or "prefer_negative".
[[nodiscard]] std::string_view to_string(ElbowRule rule) noexcept;

//! Forward kinematics: tool pose in the cell frame for joints q.
[[nodiscard]] Pose forward(const ScaraParameters& robot, const JointVector& q) noexcept;

//! Why an inverse-kinematics query has no solution.
enum class IkStatus {
  Ok,            //!< a solution within all joint limits exists
  InvalidInput,  //!< a coordinate is not finite
  OutOfReach,    //!< the horizontal distance to the base axis is outside [|a1 - a2|, a1 + a2]
  JointLimit,    //!< geometrically reachable, but every elbow violates a joint limit
};

//! "ok", "invalid_input", "out_of_reach" or "joint_limit".
[[nodiscard]] std::string_view to_string(IkStatus status) noexcept;

//! Both geometric solutions of one pose, before joint limits are applied.
struct IkSolutions {
  IkStatus status{IkStatus::InvalidInput};  //!< Ok if at least one solution is within limits
  std::array<JointVector, 2> q{};           //!< [0] elbow positive, [1] elbow negative
  std::array<bool, 2> within_limits{};      //!< whether q[i] respects every position limit
  std::array<bool, 2> exists{};             //!< whether q[i] exists geometrically
};

//! Inverse kinematics, both elbows. q1 and q4 are defined up to turns of 2 pi: among the turns
//! within the joint's limits the one closest to `hint` [rad] is taken (the principal value if
//! none is within limits).
[[nodiscard]] IkSolutions inverse_all(const ScaraParameters& robot, const Pose& pose,
                                      const JointVector& hint = JointVector::Zero()) noexcept;

//! Result of inverse().
struct IkResult {
  IkStatus status{IkStatus::InvalidInput};  //!< Ok when q is valid
  JointVector q{JointVector::Zero()};       //!< the chosen joints
  Elbow elbow{Elbow::Positive};             //!< elbow of q
};

//! Inverse kinematics with a choosing rule. `current` [rad, mm] is used by ElbowRule::Nearest and
//! as the hint for the turns of q1 and q4; pass the robot's present joints.
[[nodiscard]] IkResult inverse(const ScaraParameters& robot, const Pose& pose, ElbowRule rule,
                               const JointVector& current) noexcept;

//! Inverse kinematics keeping a given elbow (used along a trajectory so the arm never flips).
[[nodiscard]] IkResult inverse_with_elbow(const ScaraParameters& robot, const Pose& pose, Elbow elbow,
                                          const JointVector& hint) noexcept;

//! Horizontal workspace: the annulus around the base axis reachable with q2 within its limits.
//! q1's limits cut a sector out of it; reachable() checks both.
struct Workspace {
  double r_min{0.0};  //!< inner radius [mm]: sqrt(a1^2 + a2^2 + 2 a1 a2 cos q2) at the largest |q2|
  double r_max{0.0};  //!< outer radius [mm]: the same at the smallest |q2|
  double z_min{0.0};  //!< lowest tool z [mm] (base.z + q3 min)
  double z_max{0.0};  //!< highest tool z [mm] (base.z + q3 max)
};

//! Workspace annulus from link lengths and the q2 limits; z range from the Z stroke.
[[nodiscard]] Workspace workspace(const ScaraParameters& robot) noexcept;

//! True if some elbow reaches (x, y, z) [mm] with every position limit respected (rotation is
//! not restricted: q4 is chosen freely).
[[nodiscard]] bool reachable(const ScaraParameters& robot, double x, double y, double z) noexcept;

//! Jacobian d(x, y, z, phi)/d(q1, q2, q3, q4) in the cell frame [mm/rad, mm/mm, rad/rad].
[[nodiscard]] Eigen::Matrix4d jacobian(const ScaraParameters& robot, const JointVector& q) noexcept;

//! How far a configuration is from the arm's singularities (q2 = 0: stretched, q2 = +-pi: folded).
struct SingularityDistance {
  double joint{0.0};           //!< min(|q2|, pi - |q2|) after wrapping q2 into [-pi, pi] [rad]
  double radial{0.0};          //!< min(a1 + a2 - r, r - |a1 - a2|): distance to the singular circles [mm]
  double manipulability{0.0};  //!< |det J| = a1 a2 |sin q2| [mm^2]
};

//! Distance to the singularity of configuration q.
[[nodiscard]] SingularityDistance singularity_distance(const ScaraParameters& robot,
                                                       const JointVector& q) noexcept;

//! Wraps an angle into [-pi, pi) [rad].
[[nodiscard]] double wrap_angle(double angle) noexcept;

}  // namespace pickline::kinematics
