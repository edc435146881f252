// The calibration's mapping chain: raw pixel -> (lens: undistort) -> ideal pixel -> (homography)
// -> board [mm] -> (board pose) -> belt [mm], and back. Plain C++; the same formulas as OpenCV's
// radial-tangential model so that a lens model from cv::calibrateCamera maps identically.
#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "pickline/camera/calibration.hpp"

namespace pickline::camera {

Validation CheckerboardPattern::validate() const {
  if (cols < 2 || cols > 200)
    return Validation::invalid("pattern/cols", fmt::format("pattern/cols must be in [2, 200] inner corners, got {}", cols));
  if (rows < 2 || rows > 200)
    return Validation::invalid("pattern/rows", fmt::format("pattern/rows must be in [2, 200] inner corners, got {}", rows));
  return check_range_open_low("pattern/square", square, 0.0, 1000.0, "mm");
}

Validation LensModel::validate() const {
  if (auto v = check_range_open_low("lens/fx", fx, 0.0, 1e7, "px"); !v.ok()) return v;
  if (auto v = check_range_open_low("lens/fy", fy, 0.0, 1e7, "px"); !v.ok()) return v;
  if (auto v = check_range("lens/cx", cx, -1e6, 1e6, "px"); !v.ok()) return v;
  if (auto v = check_range("lens/cy", cy, -1e6, 1e6, "px"); !v.ok()) return v;
  for (std::size_t i = 0; i < distortion.size(); ++i) {
    const std::string field = fmt::format("lens/distortion/{}", i);
    if (auto v = check_range(field.c_str(), distortion[i], -100.0, 100.0, "(-)"); !v.ok()) return v;
  }
  return Validation::valid();
}

Validation Calibration::validate() const {
  if (image_width < 1 || image_width > 100000)
    return Validation::invalid("image_width",
                               fmt::format("image_width must be in [1, 100000] px, got {}", image_width));
  if (image_height < 1 || image_height > 100000)
    return Validation::invalid("image_height",
                               fmt::format("image_height must be in [1, 100000] px, got {}", image_height));
  if (auto v = pattern.validate(); !v.ok()) return v;
  for (std::size_t i = 0; i < homography.size(); ++i) {
    const std::string field = fmt::format("homography/{}", i);
    if (auto v = check_range(field.c_str(), homography[i], -1e12, 1e12, "(-)"); !v.ok()) return v;
  }
  const auto& h = homography;
  const double det = h[0] * (h[4] * h[8] - h[5] * h[7]) - h[1] * (h[3] * h[8] - h[5] * h[6]) +
                     h[2] * (h[3] * h[7] - h[4] * h[6]);
  if (!(std::abs(det) > 1e-300))
    return Validation::invalid("homography", "homography must be invertible, its determinant is 0");
  if (lens)
    if (auto v = lens->validate(); !v.ok()) return v;
  if (auto v = check_range("board_pose/x", board_pose.x, -1e6, 1e6, "mm"); !v.ok()) return v;
  if (auto v = check_range("board_pose/y", board_pose.y, -1e6, 1e6, "mm"); !v.ok()) return v;
  if (auto v = check_range("board_pose/angle", board_pose.angle, -std::numbers::pi, std::numbers::pi, "rad"); !v.ok())
    return v;
  if (auto v = check_range("rms_px", rms_px, 0.0, 1e6, "px"); !v.ok()) return v;
  if (auto v = check_range("rms_mm", rms_mm, 0.0, 1e6, "mm"); !v.ok()) return v;
  if (views < 1 || views > 10000)
    return Validation::invalid("views", fmt::format("views must be in [1, 10000], got {}", views));
  return Validation::valid();
}

PixelPoint distort_pixel(const LensModel& lens, PixelPoint ideal) noexcept {
  const double x = (ideal.u - lens.cx) / lens.fx;
  const double y = (ideal.v - lens.cy) / lens.fy;
  const auto& d = lens.distortion;  // k1, k2, p1, p2, k3
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  const double xd = x * radial + 2.0 * d[2] * x * y + d[3] * (r2 + 2.0 * x * x);
  const double yd = y * radial + d[2] * (r2 + 2.0 * y * y) + 2.0 * d[3] * x * y;
  return {lens.fx * xd + lens.cx, lens.fy * yd + lens.cy};
}

PixelPoint undistort_pixel(const LensModel& lens, PixelPoint distorted) noexcept {
  // Fixed-point iteration x = (x_d - tangential(x)) / radial(x) (OpenCV's undistortPoints), run
  // until the forward model reproduces the input to 1e-9 px or 50 iterations.
  const double xd = (distorted.u - lens.cx) / lens.fx;
  const double yd = (distorted.v - lens.cy) / lens.fy;
  const auto& d = lens.distortion;
  double x = xd, y = yd;
  for (int i = 0; i < 50; ++i) {
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
    const double dx = 2.0 * d[2] * x * y + d[3] * (r2 + 2.0 * x * x);
    const double dy = d[2] * (r2 + 2.0 * y * y) + 2.0 * d[3] * x * y;
    if (!(std::abs(radial) > 1e-12)) break;
    x = (xd - dx) / radial;
    y = (yd - dy) / radial;
    const PixelPoint back = distort_pixel(lens, {lens.fx * x + lens.cx, lens.fy * y + lens.cy});
    if (std::abs(back.u - distorted.u) < 1e-9 && std::abs(back.v - distorted.v) < 1e-9) break;
  }
  return {lens.fx * x + lens.cx, lens.fy * y + lens.cy};
}

namespace {

std::array<double, 9> invert3(const std::array<double, 9>& m) {
  const double a = m[0], b = m[1], c = m[2], d = m[3], e = m[4], f = m[5], g = m[6], h = m[7], i = m[8];
  const double A = e * i - f * h, B = -(d * i - f * g), C = d * h - e * g;
  const double det = a * A + b * B + c * C;
  if (!(std::abs(det) > 1e-300)) return {};
  const double k = 1.0 / det;
  return {A * k, -(b * i - c * h) * k, (b * f - c * e) * k, B * k, (a * i - c * g) * k,
          -(a * f - c * d) * k,       C * k, -(a * h - b * g) * k, (a * e - b * d) * k};
}

// Applies a homography; nullopt when the point maps to (or behind) infinity.
std::optional<std::array<double, 2>> apply(const std::array<double, 9>& h, double x, double y) {
  const double w = h[6] * x + h[7] * y + h[8];
  if (!(std::abs(w) > 1e-12) || !std::isfinite(w)) return std::nullopt;
  return std::array<double, 2>{(h[0] * x + h[1] * y + h[2]) / w, (h[3] * x + h[4] * y + h[5]) / w};
}

}  // namespace

PixelMapping::PixelMapping(const Calibration& calibration)
    : calibration_(calibration), inverse_(invert3(calibration.homography)) {}

std::optional<BoardPoint> PixelMapping::to_board(PixelPoint pixel) const noexcept {
  if (calibration_.lens) pixel = undistort_pixel(*calibration_.lens, pixel);
  const auto r = apply(calibration_.homography, pixel.u, pixel.v);
  if (!r) return std::nullopt;
  return BoardPoint{(*r)[0], (*r)[1]};
}

std::optional<PixelPoint> PixelMapping::to_pixel(BoardPoint board) const noexcept {
  const auto r = apply(inverse_, board.x, board.y);
  if (!r) return std::nullopt;
  PixelPoint p{(*r)[0], (*r)[1]};
  if (calibration_.lens) p = distort_pixel(*calibration_.lens, p);
  return p;
}

std::optional<BeltPoint> PixelMapping::to_belt(PixelPoint pixel) const noexcept {
  const auto b = to_board(pixel);
  if (!b) return std::nullopt;
  return board_to_belt(calibration_.board_pose, *b);
}

std::optional<PixelPoint> PixelMapping::to_pixel(BeltPoint belt) const noexcept {
  return to_pixel(belt_to_board(calibration_.board_pose, belt));
}

std::array<double, 4> PixelMapping::belt_jacobian(PixelPoint pixel) const noexcept {
  constexpr double h = 0.5;  // [px]
  const auto xp = to_belt({pixel.u + h, pixel.v}), xm = to_belt({pixel.u - h, pixel.v});
  const auto yp = to_belt({pixel.u, pixel.v + h}), ym = to_belt({pixel.u, pixel.v - h});
  if (!xp || !xm || !yp || !ym) return {0.0, 0.0, 0.0, 0.0};
  return {(xp->x - xm->x) / (2 * h), (yp->x - ym->x) / (2 * h), (xp->y - xm->y) / (2 * h),
          (yp->y - ym->y) / (2 * h)};
}

}  // namespace pickline::camera
