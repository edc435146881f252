#pragma once
//! \file The frames of the camera side, each a type so that a point says where it lives.
//!
//! - pixel: image coordinates [px], u to the right, v down, (0, 0) at the centre of the top-left
//!   pixel (OpenCV's convention).
//! - board: the calibration checkerboard [mm]; origin at the inner corner nearest the image's
//!   top-left, x along the pattern's longer side towards the image's right, y along the shorter
//!   side towards the image's bottom. Seen from the camera above the belt it is x right, y down:
//!   its z axis points into the belt.
//! - belt: the conveyor's frame [mm], fixed to the conveyor structure (not riding on the belt):
//!   origin on the belt's centre line at its entry (cell point (entry_x, center_y)), x downstream
//!   along travel, y across so that x, y, z-up are right-handed. A workpiece riding on the belt
//!   keeps y and advances in x by the belt travel (encoder counts / counts per mm).
//! - cell: the cell (world) frame of the planner, z up (pickline/cell/cell.hpp).

namespace pickline::cell {
struct ConveyorIn;  // cell/cell.hpp (which includes the camera calibration: no include here)
}  // namespace pickline::cell

namespace pickline::camera {

//! A point in the image [px].
struct PixelPoint {
  double u{0.0};  //!< to the right [px]
  double v{0.0};  //!< down [px]
  bool operator==(const PixelPoint&) const = default;
};

//! A point on the calibration board [mm].
struct BoardPoint {
  double x{0.0};  //!< along the pattern's longer side [mm]
  double y{0.0};  //!< along the shorter side [mm]
  bool operator==(const BoardPoint&) const = default;
};

//! A point in the belt frame [mm].
struct BeltPoint {
  double x{0.0};  //!< downstream from the belt's entry [mm]
  double y{0.0};  //!< across, from the centre line [mm]
  bool operator==(const BeltPoint&) const = default;
};

//! A point in the cell frame [mm] (on the belt surface).
struct CellPoint {
  double x{0.0};  //!< [mm]
  double y{0.0};  //!< [mm]
  bool operator==(const CellPoint&) const = default;
};

//! The board's pose on the belt, measured when the board lay on the belt for calibration: where
//! its origin is and where its +x axis points. Its +y axis points at angle - pi/2 (the board frame
//! is x right, y down as the camera sees it, so it is mirrored with respect to the belt frame).
struct BoardPose {
  double x{0.0};      //!< board origin, belt x [mm]
  double y{0.0};      //!< board origin, belt y [mm]
  double angle{0.0};  //!< direction of the board's +x axis in the belt frame [rad], in [-pi, pi]
  bool operator==(const BoardPose&) const = default;
};

//! Board -> belt (a mirror: det = -1).
[[nodiscard]] BeltPoint board_to_belt(const BoardPose& pose, BoardPoint p) noexcept;
//! Belt -> board.
[[nodiscard]] BoardPoint belt_to_board(const BoardPose& pose, BeltPoint p) noexcept;
//! Direction [rad] in the belt frame of a direction given in the board frame [rad].
[[nodiscard]] double board_to_belt_angle(const BoardPose& pose, double board_angle) noexcept;

//! Belt -> cell for conveyor I of a cell (direction, entry and centre line).
[[nodiscard]] CellPoint belt_to_cell(const cell::ConveyorIn& conveyor, BeltPoint p) noexcept;
//! Cell -> belt.
[[nodiscard]] BeltPoint cell_to_belt(const cell::ConveyorIn& conveyor, CellPoint p) noexcept;
//! A direction [rad] in the belt frame as a direction in the cell frame.
[[nodiscard]] double belt_to_cell_angle(const cell::ConveyorIn& conveyor, double belt_angle) noexcept;

//! Angle wrapped to [-pi, pi).
[[nodiscard]] double wrap_angle(double angle) noexcept;

}  // namespace pickline::camera
