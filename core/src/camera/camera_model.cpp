// The simulated top-down belt camera (camera_model.hpp): belt <-> pixel and its exact calibration.
#include "pickline/camera/camera_model.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace pickline::camera {

Validation CameraModel::validate() const {
  if (width < 16 || width > 20000)
    return Validation::invalid("width", fmt::format("width must be in [16, 20000] px, got {}", width));
  if (height < 16 || height > 20000)
    return Validation::invalid("height", fmt::format("height must be in [16, 20000] px, got {}", height));
  if (auto v = check_range_open_low("mm_per_px", mm_per_px, 0.0, 100.0, "mm/px"); !v.ok()) return v;
  if (auto v = check_range("center.x", center.x, -1e6, 1e6, "mm"); !v.ok()) return v;
  if (auto v = check_range("center.y", center.y, -1e6, 1e6, "mm"); !v.ok()) return v;
  if (auto v = check_range("yaw", yaw, -std::numbers::pi, std::numbers::pi, "rad"); !v.ok()) return v;
  if (auto v = check_range_open_low("frame_rate", frame_rate, 0.0, 1000.0, "1/s"); !v.ok()) return v;
  return check_range_open_low("exposure", exposure, 0.0, 1.0 / frame_rate, "s");
}

PixelPoint CameraModel::to_pixel(BeltPoint p) const noexcept {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double dx = p.x - center.x, dy = p.y - center.y;
  // u axis = (c, s), v axis = (s, -c) in the belt frame.
  return {0.5 * (width - 1) + (c * dx + s * dy) / mm_per_px, 0.5 * (height - 1) + (s * dx - c * dy) / mm_per_px};
}

BeltPoint CameraModel::to_belt(PixelPoint p) const noexcept {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double du = (p.u - 0.5 * (width - 1)) * mm_per_px, dv = (p.v - 0.5 * (height - 1)) * mm_per_px;
  return {center.x + c * du + s * dv, center.y + s * du - c * dv};
}

bool CameraModel::contains(const std::vector<BeltPoint>& outline, double margin) const noexcept {
  for (const auto& b : outline) {
    const PixelPoint p = to_pixel(b);
    if (p.u < -0.5 + margin || p.v < -0.5 + margin || p.u > width - 0.5 - margin || p.v > height - 0.5 - margin)
      return false;
  }
  return true;
}

bool CameraModel::touches(const std::vector<BeltPoint>& outline) const noexcept {
  for (const auto& b : outline) {
    const PixelPoint p = to_pixel(b);
    if (p.u >= -0.5 && p.v >= -0.5 && p.u <= width - 0.5 && p.v <= height - 0.5) return true;
  }
  return false;
}

CameraModel camera_model_for(const cell::Cell& cell) {
  CameraModel m;
  const double mid_x = 0.5 * (cell.camera.fov_x_min + cell.camera.fov_x_max);
  m.center = cell_to_belt(cell.conveyor, {mid_x, cell.conveyor.center_y});
  m.frame_rate = cell.camera.frame_rate;
  if (m.exposure > 1.0 / m.frame_rate) m.exposure = 0.5 / m.frame_rate;
  return m;
}

Calibration ideal_calibration(const CameraModel& camera, const CheckerboardPattern& pattern, const BoardPose& pose) {
  // pixel -> belt is affine: belt = center + R * S * (p - c); belt -> board is belt_to_board (affine).
  // Compose them on three points and solve for the 2x3 affine map pixel -> board.
  const PixelPoint p0{0.0, 0.0}, pu{1.0, 0.0}, pv{0.0, 1.0};
  const BoardPoint b0 = belt_to_board(pose, camera.to_belt(p0));
  const BoardPoint bu = belt_to_board(pose, camera.to_belt(pu));
  const BoardPoint bv = belt_to_board(pose, camera.to_belt(pv));
  Calibration c;
  c.image_width = camera.width;
  c.image_height = camera.height;
  c.pattern = pattern;
  c.homography = {bu.x - b0.x, bv.x - b0.x, b0.x, bu.y - b0.y, bv.y - b0.y, b0.y, 0.0, 0.0, 1.0};
  c.board_pose = pose;
  c.views = 1;
  return c;
}

}  // namespace pickline::camera
