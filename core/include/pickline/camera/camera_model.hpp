#pragma once
//! \file The simulated belt camera: an ideal top-down camera (no lens distortion) over the belt.
//! Image u runs along the belt's +x (turned by `yaw`), image v along the belt's -y (a camera looking
//! down: x right, y down in the image, z into the belt). Used by the renderer, the ground truth and
//! the vision benchmark; a real camera is described by its Calibration instead.

#include "pickline/camera/calibration.hpp"
#include "pickline/camera/frames.hpp"
#include "pickline/cell/cell.hpp"
#include "pickline/common/validation.hpp"

namespace pickline::camera {

struct CameraModel {
  int width{1280};           //!< [px], in [16, 20000]
  int height{1024};          //!< [px], in [16, 20000]
  double mm_per_px{0.2};     //!< pixel size on the belt [mm/px], in (0, 100]
  BeltPoint center{400.0, 0.0};  //!< belt point under the image centre [mm]
  double yaw{0.0};           //!< image u axis direction in the belt frame [rad], in [-pi, pi]
  double frame_rate{30.0};   //!< frames per second [1/s], in (0, 1000]
  double exposure{0.005};    //!< exposure time [s], in (0, 1 / frame_rate]

  [[nodiscard]] Validation validate() const;
  //! Belt -> pixel (pixel centres at integer coordinates).
  [[nodiscard]] PixelPoint to_pixel(BeltPoint p) const noexcept;
  //! Pixel -> belt.
  [[nodiscard]] BeltPoint to_belt(PixelPoint p) const noexcept;
  //! True when every point is inside the image with `margin` pixels to spare.
  [[nodiscard]] bool contains(const std::vector<BeltPoint>& outline, double margin = 0.0) const noexcept;
  //! True when at least one point is inside the image.
  [[nodiscard]] bool touches(const std::vector<BeltPoint>& outline) const noexcept;
  bool operator==(const CameraModel&) const = default;
};

//! The camera over a cell's camera field of view: centred on (fov_x_min + fov_x_max) / 2 on the
//! belt's centre line, 30 fps from camera.frame_rate, 1280 x 1024 at 0.2 mm/px.
[[nodiscard]] CameraModel camera_model_for(const cell::Cell& cell);

//! What a perfect calibration of this camera gives for a board lying at `pose` (homography exact,
//! no lens model, RMS 0): the reference for tests and the benchmark's "ideal" mode.
[[nodiscard]] Calibration ideal_calibration(const CameraModel& camera, const CheckerboardPattern& pattern,
                                            const BoardPose& pose);

}  // namespace pickline::camera
