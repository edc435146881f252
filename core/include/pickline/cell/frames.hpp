#pragma once
//! \file The frames of a cell and the one place that converts between them (docs/frames.md).
//!
//!  - cell frame (world): x, y horizontal, z up. Every coordinate of the cell file is in it;
//!    conveyor I's surface is the plane z = conveyor.surface_z and the belt runs along x.
//!  - base frame (robot base): origin at robot.base (x, y, z), rotated by robot.base.yaw about
//!    z. The SCARA equations of kinematics/scara.hpp are written in it (x_b, y_b).
//!  - belt frame (conveyor I): x along the direction of travel (+x downstream), z up, right-
//!    handed. For a +x belt it is the cell frame itself; for a -x belt it is the cell frame
//!    rotated by pi about the cell's z axis (x and y both reversed), never mirrored. Its origin is
//!    the cell origin (not the belt's entry): see docs/frames.md for why. The pick prediction
//!    (pick::PredictionInput) is posed in this frame.
//!
//! Points carry their frame in their type: CellPoint, BasePoint, BeltPoint. pick::Point2 is a
//! horizontal point of the belt frame (the prediction's type). Units: mm, rad.

#include "pickline/cell/cell.hpp"
#include "pickline/kinematics/scara.hpp"
#include "pickline/pick/pick_area.hpp"

namespace pickline::cell {

//! A point in the cell frame [mm].
struct CellPoint {
  double x{0.0};  //!< [mm]
  double y{0.0};  //!< [mm]
  double z{0.0};  //!< [mm], up
  bool operator==(const CellPoint&) const = default;
};

//! A point in the robot base frame [mm] (origin at the base axis at base.z, x_b at q1 = 0).
struct BasePoint {
  double x{0.0};  //!< x_b [mm]
  double y{0.0};  //!< y_b [mm]
  double z{0.0};  //!< height above base.z [mm] (= q3 for the tool point)
  bool operator==(const BasePoint&) const = default;
};

//! A point in the belt frame of conveyor I [mm].
struct BeltPoint {
  double x{0.0};  //!< along the direction of travel, downstream positive [mm]
  double y{0.0};  //!< across the belt, to the left of the direction of travel [mm]
  double z{0.0};  //!< up [mm] (the cell's z)
  bool operator==(const BeltPoint&) const = default;
};

//! An interval along one axis, lo <= hi [mm].
struct AxisInterval {
  double lo{0.0};  //!< [mm]
  double hi{0.0};  //!< [mm]
  bool operator==(const AxisInterval&) const = default;
};

//! The belt frame of conveyor I relative to the cell frame: a rotation by 0 or pi about z.
struct BeltFrame {
  double sign{1.0};  //!< +1: the belt frame is the cell frame (+x belt); -1: rotated by pi (-x belt)

  //! Cell -> belt and back.
  [[nodiscard]] BeltPoint to_belt(const CellPoint& p) const noexcept { return {sign * p.x, sign * p.y, p.z}; }
  [[nodiscard]] CellPoint to_cell(const BeltPoint& p) const noexcept { return {sign * p.x, sign * p.y, p.z}; }
  //! A horizontal point: cell (x, y) -> belt pick::Point2, and a belt pick::Point2 -> cell at height z.
  [[nodiscard]] pick::Point2 to_belt_xy(const CellPoint& p) const noexcept { return {sign * p.x, sign * p.y}; }
  [[nodiscard]] CellPoint to_cell(const pick::Point2& p, double z) const noexcept {
    return {sign * p.x, sign * p.y, z};
  }
  //! One coordinate along the belt (x) or across it (y): the frames are separable.
  [[nodiscard]] double x_to_belt(double x_cell) const noexcept { return sign * x_cell; }
  [[nodiscard]] double x_to_cell(double x_belt) const noexcept { return sign * x_belt; }
  [[nodiscard]] double y_to_belt(double y_cell) const noexcept { return sign * y_cell; }
  [[nodiscard]] double y_to_cell(double y_belt) const noexcept { return sign * y_belt; }
  //! An x range of the cell (e.g. the pick window) as a belt-frame range, and back.
  [[nodiscard]] AxisInterval x_range_to_belt(double x_min_cell, double x_max_cell) const noexcept;
  [[nodiscard]] AxisInterval x_range_to_cell(double lo_belt, double hi_belt) const noexcept;
  //! A rotation about z (tool or base yaw) [rad]: cell -> belt and back, wrapped to [-pi, pi).
  [[nodiscard]] double yaw_to_belt(double yaw_cell) const noexcept;
  [[nodiscard]] double yaw_to_cell(double yaw_belt) const noexcept;
  //! The robot's base pose (x, y, z, yaw) in the belt frame.
  [[nodiscard]] kinematics::BasePose base_to_belt(const kinematics::BasePose& base_in_cell) const noexcept;

  bool operator==(const BeltFrame&) const = default;
};

//! The belt frame of conveyor I.
[[nodiscard]] BeltFrame belt_frame(const ConveyorIn& conveyor) noexcept;

//! The robot's base frame relative to the cell frame (its pose in the cell).
struct BaseFrame {
  kinematics::BasePose pose;  //!< base axis (x, y), base.z and yaw in the cell frame [mm, rad]

  [[nodiscard]] BasePoint to_base(const CellPoint& p) const noexcept;
  [[nodiscard]] CellPoint to_cell(const BasePoint& p) const noexcept;
  bool operator==(const BaseFrame&) const = default;
};

//! The base frame of a robot.
[[nodiscard]] BaseFrame base_frame(const kinematics::ScaraParameters& robot) noexcept;

}  // namespace pickline::cell
