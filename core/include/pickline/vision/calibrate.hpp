#pragma once
//! \file Camera calibration from checkerboard images (OpenCV calib3d behind plain structs):
//! sub-pixel inner corners in the board frame's order, the homography undistorted pixel -> board
//! [mm] of the reference view (the first image: the board lying on the belt at the pose the cell
//! records), and with three or more views a lens model (cv::calibrateCamera) applied first.
//! Board frame: pickline/camera/frames.hpp. Errors name the view and say what is wrong.

#include <string>
#include <string_view>
#include <vector>

#include "pickline/camera/calibration.hpp"
#include "pickline/camera/image.hpp"
#include "pickline/common/validation.hpp"

namespace pickline::vision {

//! Outcome of calibrate().
enum class CalibrationStatus {
  Ok,                    //!< calibrated
  InvalidInput,          //!< bad pattern, empty or unsupported image
  InconsistentSize,      //!< the views differ in size
  CheckerboardNotFound,  //!< no checkerboard of the given pattern in a view
  TooFewViews,           //!< 2 views: one gives a homography, a lens model needs at least 3
  DegeneratePose,        //!< the board is seen too obliquely, the views are too alike, or the fit is poor
};

//! "ok", "invalid_input", "inconsistent_size", "checkerboard_not_found", "too_few_views", "degenerate_pose".
[[nodiscard]] std::string_view to_string(CalibrationStatus status) noexcept;

//! One image of the board, with the name used in messages (e.g. its file name).
struct CalibrationView {
  std::string name;        //!< for messages
  camera::ImageView image;  //!< Mono8 or RGB8
};

//! What to calibrate.
struct CalibrationOptions {
  camera::CheckerboardPattern pattern;  //!< the board
  camera::BoardPose board_pose;         //!< where the board of the first view lies on the belt
  int min_lens_views{3};                //!< views needed for a lens model, in [3, 1000]
  double max_rms_px{2.0};               //!< a worse reprojection RMS is a degenerate fit [px], in (0, 100]
  double max_scale_ratio{3.0};          //!< largest/smallest local scale over the image before the pose counts as degenerate [-], in (1, 100]
};

//! Corners found in one view.
struct ViewResult {
  std::string name;                         //!< the view's name
  std::vector<camera::PixelPoint> corners;  //!< board order: index j * corners_x + i is board point (i, j) * square
  double rms_px{0.0};                       //!< reprojection RMS of this view [px]
};

//! Result of calibrate().
struct CalibrationResult {
  CalibrationStatus status{CalibrationStatus::InvalidInput};  //!< outcome
  Validation error;                //!< field = the view's name (or the option), message = what is wrong
  camera::Calibration calibration;  //!< when ok()
  std::vector<ViewResult> views;    //!< per view (corners found so far)
  [[nodiscard]] bool ok() const noexcept { return status == CalibrationStatus::Ok; }
};

//! Inner corners of the pattern, sub-pixel, in board order. Empty when the board is not found.
[[nodiscard]] std::vector<camera::PixelPoint> find_board_corners(const camera::ImageView& image,
                                                                 const camera::CheckerboardPattern& pattern);

//! Calibrates from one view (homography) or from min_lens_views or more (lens model + homography of
//! the first view).
[[nodiscard]] CalibrationResult calibrate(const std::vector<CalibrationView>& views, const CalibrationOptions& options);

}  // namespace pickline::vision
