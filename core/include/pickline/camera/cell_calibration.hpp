#pragma once
//! \file A camera calibration checked against the cell it is to go into (/camera/calibration).
//! The cell file holds no image size of its own: the cell's camera is camera_model_for(cell)
//! (camera_model.hpp: 1280 x 1024 px, the Basler acA1300-30gm of the paper's cell), and a
//! calibration made from images of another size would map the detector's pixels to wrong mm.

#include "pickline/camera/calibration.hpp"
#include "pickline/cell/cell.hpp"
#include "pickline/common/validation.hpp"

namespace pickline::camera {

//! Checks that `calibration` may go into `cell` at /camera/calibration: first the calibration's
//! own fields, as Cell::validate() checks them in a cell (fields "/camera/calibration/..."),
//! then its image size against the cell's camera. A size error names
//! "/camera/calibration/image_width" (or ".../image_height" when only the height differs), with
//! unit px, the camera's value as the rule and the calibration's as the value, and both sizes:
//! "/camera/calibration/image_width: calibration image width must be 1280 px, the cell camera's
//! width (calibration 1600 x 1200 px, cell camera 1280 x 1024 px), got 1600".
[[nodiscard]] Validation check_cell_calibration(const cell::Cell& cell, const Calibration& calibration);

}  // namespace pickline::camera
