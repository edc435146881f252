#pragma once
// Shared by the vision sub-commands (calibrate, detect, detect-bench, acquire, track): loading a
// calibration for --calib or from a cell file, and the JSON form of detections.
#include <nlohmann/json.hpp>

#include <optional>
#include <string>

#include "pickline/camera/calibration.hpp"
#include "pickline/camera/detection.hpp"
#include "pickline/cell/cell.hpp"

namespace pickline::cli {

//! A cell file with its optional camera calibration member.
struct CellWithCalibration {
  cell::Cell cell;
  std::optional<camera::Calibration> calibration;  //!< from /camera/calibration when the file has it
};

//! Loads --cell FILE (the default cell when empty), with its `/camera/calibration` member (the
//! calibration object of a calibration file; the cell reader checks it). Throws UsageError naming
//! --cell.
CellWithCalibration load_cell_with_calibration(const std::string& path);

//! Loads --calib FILE (UsageError naming --calib and the file).
camera::Calibration load_calibration_option(const std::string& path);

//! "x,y,angle_deg" -> board pose in the belt frame (angle converted to rad). UsageError naming option.
camera::BoardPose parse_board_pose(const std::string& text, const std::string& option);

//! JSON object of one detection (detect's format): kind, shape, partial, confidence, x_px, y_px,
//! area_px, angle_deg, and with a calibration x_mm, y_mm, area_mm2, length_mm, width_mm; with a
//! cell also x_cell_mm, y_cell_mm. `contour` adds the outline in pixels.
nlohmann::ordered_json detection_json(const camera::Detection& d, const cell::Cell* cell, bool contour);

}  // namespace pickline::cli
