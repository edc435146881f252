#pragma once
//! \file Feasible level moves (issue 8, section 3; docs/prediction.md section 5).
//!
//! The door path's level move runs on the straight line E -> F in the horizontal plane (its corner
//! arcs lie in the vertical plane over the same line). A move is *feasible* only if that line
//!   * stays outside the inner workspace circle: no point closer than r_min to the area's base
//!     (always checked: PickArea::r_min), and, when the arm is described (LevelMoveArm),
//!   * keeps joint q2 within its limits with the elbow held: the line stays inside the annulus
//!     the held elbow reaches (its inner circle around the arm's base, and the target inside its
//!     outer circle),
//!   * keeps joint q1 within its limits along the line (q1 followed continuously from its value at
//!     the start, the elbow held as kinematics::inverse_with_elbow does along a trajectory).
//! q3 (Z) is not involved (the level move keeps z; the simulation checks the Z stroke) and q4 is
//! interpolated in joint space between end values chosen inside its limits.
//!
//! Boundaries: "enters the inner circle" = passes closer than r_min - kLevelMoveRadiusSlack (1 + r_min)
//! to the centre; a joint limit is broken when q1 or q2 passes it by more than kLevelMoveAngleSlack
//! (the inverse kinematics' slack). A move that only touches a circle or a limit is feasible.
//!
//! Units: mm, rad.

#include <array>
#include <optional>
#include <string_view>

#include "pickline/common/validation.hpp"
#include "pickline/kinematics/scara.hpp"
#include "pickline/pick/pick_area.hpp"

namespace pickline::pick {

//! Relative slack on the circles of the level-move rule: a line that comes closer than
//! r (1 - slack) - slack to a centre enters the circle of radius r [-].
inline constexpr double kLevelMoveRadiusSlack = 1e-9;
//! Slack on the joint limits along a level move [rad] (as kinematics::inverse_all's).
inline constexpr double kLevelMoveAngleSlack = 1e-9;

//! The arm that executes the level move, in the frame of the prediction (x along the belt's
//! travel). A SCARA's horizontal geometry, its q1 / q2 ranges and the elbow in use, held during
//! the move (the arm cannot change elbow without passing the stretched singularity).
//! Build it from a robot with arm_from_robot().
struct LevelMoveArm {
  Point2 base{0.0, 0.0};  //!< base axis position [mm]
  //! Rotation of the base frame (q1 = 0 direction) about the vertical [rad], in [-2 pi, 2 pi]
  //! (the wider range admits mirrored frames: yaw' = pi - yaw).
  double yaw{1.5707963267948966};
  std::array<double, 2> link_lengths{325.0, 275.0};      //!< a1, a2 [mm], each in (0, 1e5]
  kinematics::JointRange q1{-2.2, 2.2};                  //!< q1 range [rad], |bounds| <= 4 pi, max > min
  kinematics::JointRange q2{-2.6, 2.6};                  //!< q2 range [rad], |bounds| <= 4 pi, max > min
  kinematics::Elbow elbow{kinematics::Elbow::Positive};  //!< the elbow in use (sign of q2), held
  //! The present q1 [rad], |.| <= 4 pi: at E the turn of q1 within its limits closest to it is
  //! taken (matters only when the q1 range is wider than 2 pi).
  double q1_hint{0.0};

  //! Checks every field; the message names the field ("yaw", "link_lengths[0]", "q1.max", ...)
  //! and its allowed range.
  [[nodiscard]] Validation validate() const;
  bool operator==(const LevelMoveArm&) const = default;
};

//! The arm of `robot` (cell frame) for a move that starts at the joints `present` [rad, mm]
//! (elbow = sign of present q2, as kinematics::check_joint_feasibility holds it). With
//! `mirror_x` the arm is expressed in the mirrored frame x' = -x (a -x belt seen as a +x belt):
//! base.x' = -base.x, yaw' = pi - yaw, q1' = -q1, q2' = -q2, the elbow flips.
[[nodiscard]] LevelMoveArm arm_from_robot(const kinematics::ScaraParameters& robot,
                                          const kinematics::JointVector& present,
                                          bool mirror_x = false) noexcept;

//! What makes a level move infeasible (in this order of precedence).
enum class LevelMoveBlock {
  None,         //!< the move is feasible
  InnerCircle,  //!< the line enters the inner workspace circle (area.r_min around area.base)
  JointQ2,      //!< q2 leaves its limits with the elbow held (inside the elbow's inner circle or
                //!< the target beyond its outer circle)
  JointQ1,      //!< q1 leaves its limits along the line
};

//! "none", "inner circle", "joint q2 limit", "joint q1 limit".
[[nodiscard]] std::string_view to_string(LevelMoveBlock block) noexcept;

//! Whether the start of a level move is admissible: outside the inner circle (within the slack)
//! and, with an arm, reachable with its elbow within the q1 / q2 limits. The message names
//! `field` and says why.
[[nodiscard]] Validation validate_level_move_start(const PickArea& area,
                                                   const std::optional<LevelMoveArm>& arm, Point2 from,
                                                   const char* field = "effector");

//! Checks the level move from -> to against the rule above (area must be valid, arm valid, `from`
//! admissible: see validate_level_move_start).
[[nodiscard]] LevelMoveBlock check_level_move(const PickArea& area, const std::optional<LevelMoveArm>& arm,
                                              Point2 from, Point2 to) noexcept;

}  // namespace pickline::pick
