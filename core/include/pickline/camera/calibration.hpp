#pragma once
//! \file The camera calibration as plain data (no OpenCV): checkerboard pattern, the homography
//! from (undistorted) pixels to the board plane, the optional lens model, the board's pose on the
//! belt, and the fit quality. Produced by pickline_vision's calibrate(), stored by
//! calibration_json.hpp, used by detection to go from pixels to the belt frame.
//! Frames: pickline/camera/frames.hpp. Units: px, mm, rad.

#include <array>
#include <optional>

#include "pickline/camera/frames.hpp"
#include "pickline/common/validation.hpp"

namespace pickline::camera {

//! A checkerboard, counted in inner corners (OpenCV's pattern size).
struct CheckerboardPattern {
  int cols{9};          //!< inner corners along one side, in [2, 200]
  int rows{6};          //!< inner corners along the other side, in [2, 200]
  double square{20.0};  //!< side of one square [mm], in (0, 1000]

  [[nodiscard]] Validation validate() const;
  //! Inner corners along the board's x axis (the longer side) and y axis.
  [[nodiscard]] int corners_x() const noexcept { return cols >= rows ? cols : rows; }
  [[nodiscard]] int corners_y() const noexcept { return cols >= rows ? rows : cols; }
  bool operator==(const CheckerboardPattern&) const = default;
};

//! Pinhole camera with OpenCV's radial-tangential distortion (k1, k2, p1, p2, k3).
struct LensModel {
  double fx{1000.0};  //!< focal length in pixels along u [px], > 0
  double fy{1000.0};  //!< focal length in pixels along v [px], > 0
  double cx{640.0};   //!< principal point u [px]
  double cy{512.0};   //!< principal point v [px]
  std::array<double, 5> distortion{};  //!< k1, k2, p1, p2, k3 [-], each |.| <= 100

  [[nodiscard]] Validation validate() const;
  bool operator==(const LensModel&) const = default;
};

//! Result of a calibration.
struct Calibration {
  int image_width{0};           //!< width of the images it was made from [px], in [1, 100000]
  int image_height{0};          //!< height [px], in [1, 100000]
  CheckerboardPattern pattern;  //!< the board used
  //! Undistorted pixel -> board [mm] (row-major 3x3, h22 = 1). Without a lens model the pixel is
  //! the raw pixel.
  std::array<double, 9> homography{1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  std::optional<LensModel> lens;  //!< lens model when several views were given
  BoardPose board_pose;           //!< the board's pose on the belt (belt frame)
  double rms_px{0.0};             //!< reprojection RMS of the corners [px], >= 0
  double rms_mm{0.0};             //!< the same on the board [mm], >= 0
  int views{1};                   //!< images used, >= 1

  //! Checks every field; `field` is the JSON member (e.g. "homography/8").
  [[nodiscard]] Validation validate() const;
  bool operator==(const Calibration&) const = default;
};

//! Lens: distorted (as seen) pixel -> ideal pixel of the same camera matrix (iterative inverse).
[[nodiscard]] PixelPoint undistort_pixel(const LensModel& lens, PixelPoint distorted) noexcept;
//! Lens: ideal pixel -> distorted pixel (the forward model).
[[nodiscard]] PixelPoint distort_pixel(const LensModel& lens, PixelPoint ideal) noexcept;

//! The mapping pixel <-> board <-> belt of a calibration (inverse homography precomputed).
class PixelMapping {
 public:
  explicit PixelMapping(const Calibration& calibration);

  //! Raw image pixel -> board [mm]; nullopt when the pixel maps to infinity (behind the horizon).
  [[nodiscard]] std::optional<BoardPoint> to_board(PixelPoint pixel) const noexcept;
  //! Board [mm] -> raw image pixel; nullopt if not in front of the camera.
  [[nodiscard]] std::optional<PixelPoint> to_pixel(BoardPoint board) const noexcept;
  //! Raw pixel -> belt [mm].
  [[nodiscard]] std::optional<BeltPoint> to_belt(PixelPoint pixel) const noexcept;
  //! Belt [mm] -> raw pixel.
  [[nodiscard]] std::optional<PixelPoint> to_pixel(BeltPoint belt) const noexcept;
  //! d(belt)/d(pixel) at a pixel, row-major [dx/du, dx/dv, dy/du, dy/dv] [mm/px] (central differences).
  [[nodiscard]] std::array<double, 4> belt_jacobian(PixelPoint pixel) const noexcept;
  [[nodiscard]] const Calibration& calibration() const noexcept { return calibration_; }

 private:
  Calibration calibration_;
  std::array<double, 9> inverse_{};
};

}  // namespace pickline::camera
