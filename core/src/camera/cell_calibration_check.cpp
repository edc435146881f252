// A calibration against the cell it goes into (cell_calibration.hpp): the cell's own validation of
// /camera/calibration, then the image size against the cell's camera model.
#include "pickline/camera/cell_calibration.hpp"

#include <fmt/format.h>

#include "pickline/camera/camera_model.hpp"

namespace pickline::camera {

Validation check_cell_calibration(const cell::Cell& cell, const Calibration& calibration) {
  // The calibration's fields: the cell's validation names them as cell members (one rule, one place).
  cell::Cell with = cell;
  with.camera.calibration = calibration;
  if (auto v = with.validate(); !v.ok()) return v;

  const CameraModel camera = camera_model_for(cell);
  const bool width_ok = calibration.image_width == camera.width;
  if (width_ok && calibration.image_height == camera.height) return Validation::valid();
  const FieldName name = width_ok ? FieldName{"/camera/calibration/image_height", "calibration image height", "px"}
                                  : FieldName{"/camera/calibration/image_width", "calibration image width", "px"};
  const int wanted = width_ok ? camera.height : camera.width;
  const int given = width_ok ? calibration.image_height : calibration.image_width;
  return Validation::invalid(name, fmt::format("{}", given),
                             fmt::format("{} px, the cell camera's {} (calibration {} x {} px, cell camera {} x {} px)",
                                         wanted, width_ok ? "height" : "width", calibration.image_width,
                                         calibration.image_height, camera.width, camera.height),
                             fmt::format("[{}, {}]", wanted, wanted));
}

}  // namespace pickline::camera
