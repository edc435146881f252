// Calibration (calibrate.hpp): checkerboard corners (cv::findChessboardCorners + cornerSubPix),
// reordered into the board frame; the lens model by
// cv::calibrateCamera when three or more views are given; the homography of the first view's
// undistorted corners to board millimetres; reprojection RMS in px and mm; degeneracy checks.
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <fmt/format.h>

#include <cmath>

#include "opencv_image.hpp"
#include "pickline/vision/calibrate.hpp"

namespace pickline::vision {

std::string_view to_string(CalibrationStatus status) noexcept {
  switch (status) {
    case CalibrationStatus::Ok:
      return "ok";
    case CalibrationStatus::InvalidInput:
      return "invalid_input";
    case CalibrationStatus::InconsistentSize:
      return "inconsistent_size";
    case CalibrationStatus::CheckerboardNotFound:
      return "checkerboard_not_found";
    case CalibrationStatus::TooFewViews:
      return "too_few_views";
    case CalibrationStatus::DegeneratePose:
      return "degenerate_pose";
  }
  return "invalid_input";
}

namespace {

cv::Mat to_gray(const camera::ImageView& image) {
  const cv::Mat m = detail::as_mat(image);
  cv::Mat gray;
  if (image.format == camera::PixelFormat::Rgb8) cv::cvtColor(m, gray, cv::COLOR_RGB2GRAY);
  else gray = m.clone();
  return gray;
}

// OpenCV returns the corners row by row of a cols x rows grid, starting at any corner. Reorder:
// board x = the grid axis with more corners, pointing towards the image's right; board y = the
// other axis, signed so that (x, y) has the image's handedness (towards the bottom for a board
// that is roughly aligned with the image).
std::vector<camera::PixelPoint> to_board_order(const std::vector<cv::Point2f>& found, int cols, int rows) {
  auto at = [&](int r, int c) { return found[static_cast<std::size_t>(r * cols + c)]; };
  // Mean direction along the column index (within a row) and along the row index.
  cv::Point2d along_c(0, 0), along_r(0, 0);
  for (int r = 0; r < rows; ++r) along_c += cv::Point2d(at(r, cols - 1) - at(r, 0));
  for (int c = 0; c < cols; ++c) along_r += cv::Point2d(at(rows - 1, c) - at(0, c));
  bool x_is_c;
  if (cols != rows) x_is_c = cols > rows;
  else x_is_c = std::abs(along_c.x) * std::hypot(along_r.x, along_r.y) >= std::abs(along_r.x) * std::hypot(along_c.x, along_c.y);
  cv::Point2d dx = x_is_c ? along_c : along_r, dy = x_is_c ? along_r : along_c;
  const bool flip_x = dx.x < 0 || (dx.x == 0 && dx.y < 0);
  if (flip_x) dx = -dx;
  const bool flip_y = dx.x * dy.y - dx.y * dy.x < 0;  // handedness against the (already flipped) x
  const int nx = x_is_c ? cols : rows, ny = x_is_c ? rows : cols;
  std::vector<camera::PixelPoint> out(static_cast<std::size_t>(nx * ny));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int gi = flip_x ? nx - 1 - i : i;
      const int gj = flip_y ? ny - 1 - j : j;
      const cv::Point2f p = x_is_c ? at(gj, gi) : at(gi, gj);
      out[static_cast<std::size_t>(j * nx + i)] = {p.x, p.y};
    }
  return out;
}

std::vector<cv::Point3f> board_points(const camera::CheckerboardPattern& p) {
  std::vector<cv::Point3f> pts;
  for (int j = 0; j < p.corners_y(); ++j)
    for (int i = 0; i < p.corners_x(); ++i)
      pts.emplace_back(static_cast<float>(i * p.square), static_cast<float>(j * p.square), 0.0f);
  return pts;
}

CalibrationResult fail(CalibrationResult r, CalibrationStatus status, std::string field, std::string message) {
  r.status = status;
  r.error = Validation::invalid(std::move(field), std::move(message));
  return r;
}

}  // namespace

std::vector<camera::PixelPoint> find_board_corners(const camera::ImageView& image,
                                                   const camera::CheckerboardPattern& pattern) {
  if (!image.validate().ok() || !pattern.validate().ok()) return {};
  if (image.format != camera::PixelFormat::Mono8 && image.format != camera::PixelFormat::Rgb8) return {};
  try {
    const cv::Mat gray = to_gray(image);
    const cv::Size size(pattern.cols, pattern.rows);
    std::vector<cv::Point2f> corners;
    // FAST_CHECK first rejects images without a board quickly (a textured belt otherwise takes
    // the full search, tens of seconds).
    bool found = cv::findChessboardCorners(gray, size, corners,
                                           cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK);
    if (found) {
      // Sub-pixel: a search window of about a third of a square (at least 5 px) on each side.
      double spacing = 1e9;
      for (int r = 0; r < pattern.rows; ++r)
        for (int c = 0; c + 1 < pattern.cols; ++c) {
          const auto d = corners[static_cast<std::size_t>(r * pattern.cols + c + 1)] - corners[static_cast<std::size_t>(r * pattern.cols + c)];
          spacing = std::min(spacing, static_cast<double>(std::hypot(d.x, d.y)));
        }
      const int win = std::clamp(static_cast<int>(spacing / 3.0), 3, 25);
      cv::cornerSubPix(gray, corners, cv::Size(win, win), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
    }
    if (!found || corners.size() != static_cast<std::size_t>(pattern.cols * pattern.rows)) return {};
    return to_board_order(corners, pattern.cols, pattern.rows);
  } catch (const cv::Exception&) {
    return {};
  }
}

CalibrationResult calibrate(const std::vector<CalibrationView>& views, const CalibrationOptions& o) {
  CalibrationResult r;
  if (auto v = o.pattern.validate(); !v.ok())
    return fail(r, CalibrationStatus::InvalidInput, "pattern", v.message);
  if (o.min_lens_views < 3 || o.min_lens_views > 1000)
    return fail(r, CalibrationStatus::InvalidInput, "min_lens_views",
                fmt::format("min_lens_views must be in [3, 1000], got {}", o.min_lens_views));
  if (views.empty()) return fail(r, CalibrationStatus::TooFewViews, "image", "no image given: at least one view is needed");
  for (const auto& view : views) {
    if (auto v = view.image.validate(); !v.ok())
      return fail(r, CalibrationStatus::InvalidInput, view.name, fmt::format("{}: {}", view.name, v.message));
    if (view.image.format != camera::PixelFormat::Mono8 && view.image.format != camera::PixelFormat::Rgb8)
      return fail(r, CalibrationStatus::InvalidInput, view.name,
                  fmt::format("{}: unsupported pixel format {} (Mono8 or RGB8)", view.name, camera::to_string(view.image.format)));
    if (view.image.width != views.front().image.width || view.image.height != views.front().image.height)
      return fail(r, CalibrationStatus::InconsistentSize, view.name,
                  fmt::format("{} is {} x {} px but {} is {} x {} px: all views must come from the same camera setting",
                              view.name, view.image.width, view.image.height, views.front().name,
                              views.front().image.width, views.front().image.height));
  }
  const std::size_t n = views.size();
  if (n > 1 && n < static_cast<std::size_t>(o.min_lens_views))
    return fail(r, CalibrationStatus::TooFewViews, "image",
                fmt::format("too few views: a lens model needs at least {} views of the board in different poses, got {} "
                            "(one view gives the homography alone)",
                            o.min_lens_views, n));

  const auto& pattern = o.pattern;
  const int nx = pattern.corners_x(), ny = pattern.corners_y();
  for (const auto& view : views) {
    ViewResult vr;
    vr.name = view.name;
    vr.corners = find_board_corners(view.image, pattern);
    if (vr.corners.empty())
      return fail(r, CalibrationStatus::CheckerboardNotFound, view.name,
                  fmt::format("{}: checkerboard with {} x {} inner corners not found", view.name, pattern.cols, pattern.rows));
    r.views.push_back(std::move(vr));
  }

  const cv::Size image_size(views.front().image.width, views.front().image.height);
  const auto object = board_points(pattern);
  std::vector<std::vector<cv::Point2f>> image_points;
  for (const auto& vr : r.views) {
    std::vector<cv::Point2f> pts;
    for (const auto& p : vr.corners) pts.emplace_back(static_cast<float>(p.u), static_cast<float>(p.v));
    image_points.push_back(std::move(pts));
  }

  camera::Calibration cal;
  cal.image_width = image_size.width;
  cal.image_height = image_size.height;
  cal.pattern = pattern;
  cal.board_pose = o.board_pose;
  cal.views = static_cast<int>(n);
  cv::Mat K, D;
  try {
    if (n >= static_cast<std::size_t>(o.min_lens_views)) {
      std::vector<std::vector<cv::Point3f>> objects(n, object);
      std::vector<cv::Mat> rvecs, tvecs;
      cv::Mat std_intrinsics, std_extrinsics, per_view;
      const double rms = cv::calibrateCamera(objects, image_points, image_size, K, D, rvecs, tvecs, std_intrinsics,
                                             std_extrinsics, per_view, 0,
                                             cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-12));
      const double fx = K.at<double>(0, 0), fy = K.at<double>(1, 1);
      const double sfx = std_intrinsics.at<double>(0), sfy = std_intrinsics.at<double>(1);
      if (!std::isfinite(rms) || !(fx > 0) || !(fy > 0) || !std::isfinite(sfx) || sfx > 0.05 * fx || sfy > 0.05 * fy)
        return fail(r, CalibrationStatus::DegeneratePose, "image",
                    fmt::format("degenerate views: the focal length is not determined (fx = {:.1f} +- {:.1f} px); "
                                "tilt the board differently in each view",
                                fx, sfx));
      // The views must differ in orientation: the focal length is unobservable from boards that are
      // all parallel to each other (e.g. all lying flat under a top-down camera).
      double spread = 0.0;
      for (std::size_t a = 0; a < n; ++a)
        for (std::size_t b = a + 1; b < n; ++b) {
          cv::Matx33d Ra, Rb;
          cv::Rodrigues(rvecs[a], Ra);
          cv::Rodrigues(rvecs[b], Rb);
          const cv::Vec3d na(Ra(0, 2), Ra(1, 2), Ra(2, 2)), nb(Rb(0, 2), Rb(1, 2), Rb(2, 2));
          spread = std::max(spread, std::acos(std::clamp(na.dot(nb), -1.0, 1.0)));
        }
      if (spread < 5.0 * 3.14159265358979323846 / 180.0)
        return fail(r, CalibrationStatus::DegeneratePose, "image",
                    fmt::format("degenerate views: the board's orientation differs by only {:.1f} deg between views (at least "
                                "5 deg needed for a lens model); tilt the board differently in each view",
                                spread * 180.0 / 3.14159265358979323846));
      camera::LensModel lens;
      lens.fx = fx;
      lens.fy = fy;
      lens.cx = K.at<double>(0, 2);
      lens.cy = K.at<double>(1, 2);
      for (int i = 0; i < 5; ++i) lens.distortion[static_cast<std::size_t>(i)] = D.at<double>(i);
      cal.lens = lens;
      for (std::size_t i = 0; i < n; ++i) r.views[i].rms_px = per_view.at<double>(static_cast<int>(i));
    }

    // Homography of the reference view: undistorted corners -> board millimetres.
    std::vector<cv::Point2f> ref = image_points.front();
    if (cal.lens) cv::undistortPoints(image_points.front(), ref, K, D, cv::noArray(), K);
    std::vector<cv::Point2f> board2d;
    for (const auto& p : object) board2d.emplace_back(p.x, p.y);
    const cv::Mat H = cv::findHomography(ref, board2d, 0);
    if (H.empty())
      return fail(r, CalibrationStatus::DegeneratePose, views.front().name,
                  fmt::format("{}: degenerate pose: no homography fits the corners", views.front().name));
    cv::Mat Hn = H / H.at<double>(2, 2);
    for (int i = 0; i < 9; ++i) cal.homography[static_cast<std::size_t>(i)] = Hn.at<double>(i / 3, i % 3);
  } catch (const cv::Exception& e) {
    return fail(r, CalibrationStatus::DegeneratePose, "image", fmt::format("calibration failed: {}", e.what()));
  }

  // Degenerate pose: the board plane's horizon inside the image, or a local scale that changes too
  // much across it. Both from the homography alone at the image corners (a lens model would be
  // extrapolated there, beyond the corners it was fitted to).
  const camera::PixelMapping mapping(cal);
  const auto& h = cal.homography;
  std::array<double, 4> scales{};
  const std::array<camera::PixelPoint, 4> corners_img{{{0, 0}, {image_size.width - 1.0, 0}, {0, image_size.height - 1.0},
                                                        {image_size.width - 1.0, image_size.height - 1.0}}};
  double w0 = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& p = corners_img[i];
    const double w = h[6] * p.u + h[7] * p.v + h[8];
    if (i == 0) w0 = w;
    if (!(w * w0 > 0))
      return fail(r, CalibrationStatus::DegeneratePose, views.front().name,
                  fmt::format("{}: degenerate pose: the board plane's horizon lies inside the image", views.front().name));
    // |det J| of (u, v) -> board for a homography: det(H) / w^3.
    const double det = h[0] * (h[4] * h[8] - h[5] * h[7]) - h[1] * (h[3] * h[8] - h[5] * h[6]) + h[2] * (h[3] * h[7] - h[4] * h[6]);
    scales[i] = std::abs(det / (w * w * w));
  }
  const double smax = *std::max_element(scales.begin(), scales.end()), smin = *std::min_element(scales.begin(), scales.end());
  if (!(smin > 0) || std::sqrt(smax / smin) > o.max_scale_ratio)
    return fail(r, CalibrationStatus::DegeneratePose, views.front().name,
                fmt::format("{}: degenerate pose: the board is seen too obliquely (the scale changes by {:.1f}x across the image, "
                            "at most {:.1f}x allowed)",
                            views.front().name, std::sqrt(smax / std::max(smin, 1e-300)), o.max_scale_ratio));
  // Reprojection RMS of the reference view, in pixels (board -> image) and millimetres (image -> board).
  double sum_px = 0.0, sum_mm = 0.0;
  const auto& corners = r.views.front().corners;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const auto& c = corners[static_cast<std::size_t>(j * nx + i)];
      const camera::BoardPoint b{i * pattern.square, j * pattern.square};
      const auto px = mapping.to_pixel(b);
      const auto mm = mapping.to_board(c);
      if (!px || !mm)
        return fail(r, CalibrationStatus::DegeneratePose, views.front().name,
                    fmt::format("{}: degenerate pose: a corner maps to infinity", views.front().name));
      sum_px += (px->u - c.u) * (px->u - c.u) + (px->v - c.v) * (px->v - c.v);
      sum_mm += (mm->x - b.x) * (mm->x - b.x) + (mm->y - b.y) * (mm->y - b.y);
    }
  cal.rms_px = std::sqrt(sum_px / (nx * ny));
  cal.rms_mm = std::sqrt(sum_mm / (nx * ny));
  if (!cal.lens) r.views.front().rms_px = cal.rms_px;
  if (!(cal.rms_px <= o.max_rms_px))
    return fail(r, CalibrationStatus::DegeneratePose, views.front().name,
                fmt::format("{}: degenerate fit: reprojection RMS {:.2f} px exceeds {:.2f} px (a bent board, a wrong pattern "
                            "size or strong lens distortion without a lens model)",
                            views.front().name, cal.rms_px, o.max_rms_px));
  if (auto v = cal.validate(); !v.ok()) return fail(r, CalibrationStatus::DegeneratePose, v.field, v.message);
  r.calibration = cal;
  r.status = CalibrationStatus::Ok;
  return r;
}

}  // namespace pickline::vision
