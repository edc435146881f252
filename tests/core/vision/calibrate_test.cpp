// Calibration against checkerboards drawn with a known mapping: corners in board order and in the
// board frame's convention (origin top-left, x along the longer side to the right), the homography,
// the lens model from several views, and the error cases (not found, too few views, degenerate
// pose, inconsistent sizes).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "board_drawing.hpp"
#include "pickline/camera/calibration.hpp"
#include "pickline/vision/calibrate.hpp"

namespace pc = pickline::camera;
namespace pv = pickline::vision;
namespace pt = pickline::testing;

namespace {

constexpr int kNx = 9, kNy = 6;
constexpr double kSq = 20.0;

cv::Matx33d similarity(double scale, double angle_deg, double tx, double ty, double p1 = 0, double p2 = 0) {
  const double a = angle_deg * std::numbers::pi / 180.0;
  return cv::Matx33d(scale * std::cos(a), -scale * std::sin(a), tx, scale * std::sin(a), scale * std::cos(a), ty, p1, p2, 1.0);
}

pc::Image to_image(const cv::Mat& m) { return pc::copy_image({m.data, m.cols, m.rows, m.step[0], pc::PixelFormat::Mono8}); }

}  // namespace

TEST(Calibrate, CornersAndHomographyMatchTheDrawing) {
  // 5 px/mm, turned 4 deg, a slight perspective.
  const cv::Matx33d H = similarity(5.0, 4.0, 200.0, 180.0, 2e-5, -1.5e-5);
  const cv::Mat img = pt::board_image(kNx, kNy, kSq, H, {1280, 1024});
  const pc::Image image = to_image(img);
  pv::CalibrationOptions o;
  o.pattern = {kNx, kNy, kSq};
  const auto r = pv::calibrate({{"drawn", image.view()}}, o);
  ASSERT_TRUE(r.ok()) << r.error.message;
  ASSERT_EQ(r.views[0].corners.size(), static_cast<std::size_t>(kNx * kNy));
  double worst = 0;
  for (int j = 0; j < kNy; ++j)
    for (int i = 0; i < kNx; ++i) {
      const auto e = pt::apply(H, i * kSq, j * kSq);
      const auto& c = r.views[0].corners[static_cast<std::size_t>(j * kNx + i)];
      worst = std::max(worst, std::hypot(c.u - e.x, c.v - e.y));
    }
  EXPECT_LT(worst, 0.1) << "corner error [px]";
  // The fitted homography maps pixels to the drawing's board coordinates.
  const pc::PixelMapping m(r.calibration);
  const cv::Matx33d Hi = H.inv();
  for (double u : {0.0, 400.0, 1279.0})
    for (double v : {0.0, 500.0, 1023.0}) {
      const auto b = m.to_board({u, v});
      const auto e = pt::apply(Hi, u, v);
      ASSERT_TRUE(b);
      EXPECT_NEAR(b->x, e.x, 0.05) << u << "," << v;
      EXPECT_NEAR(b->y, e.y, 0.05) << u << "," << v;
    }
  EXPECT_LT(r.calibration.rms_px, 0.1);
  EXPECT_NEAR(r.calibration.rms_mm, r.calibration.rms_px / 5.0, 0.01);
  EXPECT_FALSE(r.calibration.lens.has_value());
}

TEST(Calibrate, BoardFrameConventionUpsideDownAndPortraitPattern) {
  // The board turned 180 deg: its physical corner (0, 0) is at the bottom right, so the board frame
  // (origin nearest the image's top-left, x to the right) starts at the physical last corner.
  const cv::Matx33d H = similarity(5.0, 180.0 + 3.0, 1000.0, 800.0);
  const pc::Image upside = to_image(pt::board_image(kNx, kNy, kSq, H, {1280, 1024}));
  pv::CalibrationOptions o;
  o.pattern = {kNx, kNy, kSq};
  auto r = pv::calibrate({{"upside down", upside.view()}}, o);
  ASSERT_TRUE(r.ok()) << r.error.message;
  const auto first = r.views[0].corners.front();
  const auto expect = pt::apply(H, (kNx - 1) * kSq, (kNy - 1) * kSq);
  EXPECT_NEAR(first.u, expect.x, 0.15);
  EXPECT_NEAR(first.v, expect.y, 0.15);
  // x towards the image's right, y towards the bottom.
  const auto next_x = r.views[0].corners[1], next_y = r.views[0].corners[kNx];
  EXPECT_GT(next_x.u - first.u, 80.0);
  EXPECT_GT(next_y.v - first.v, 80.0);
  // The same 9 x 6 board given as 6x9: x is still the longer side (9 corners) to the right.
  const cv::Matx33d H2 = similarity(5.0, -2.0, 200.0, 200.0);
  const pc::Image upright = to_image(pt::board_image(kNx, kNy, kSq, H2, {1280, 1024}));
  o.pattern = {kNy, kNx, kSq};
  r = pv::calibrate({{"portrait pattern", upright.view()}}, o);
  ASSERT_TRUE(r.ok()) << r.error.message;
  for (int j = 0; j < kNy; ++j)
    for (int i = 0; i < kNx; ++i) {
      const auto e = pt::apply(H2, i * kSq, j * kSq);
      const auto& c = r.views[0].corners[static_cast<std::size_t>(j * kNx + i)];
      ASSERT_LT(std::hypot(c.u - e.x, c.v - e.y), 0.15) << i << "," << j;
    }
}

TEST(Calibrate, LensModelFromSeveralTiltedViews) {
  // A pinhole camera with barrel distortion looking at the board from three tilted poses.
  const cv::Matx33d K(1100, 0, 655, 0, 1095, 500, 0, 0, 1);
  const cv::Mat D = (cv::Mat_<double>(1, 5) << -0.12, 0.05, 0.0, 0.0, 0.0);
  const cv::Size size(1280, 1024);
  std::vector<pc::Image> images;
  std::vector<cv::Vec3d> rvecs{{0.25, -0.15, 0.05}, {-0.2, 0.25, -0.03}, {0.1, 0.3, 0.2}, {-0.3, -0.1, 0.0}};
  std::vector<cv::Vec3d> tvecs{{-85, -45, 420}, {-70, -60, 400}, {-90, -40, 440}, {-80, -55, 410}};
  // Undistortion map: for every distorted pixel, where it is in the ideal (pinhole) image.
  std::vector<cv::Point2f> pix;
  for (int v = 0; v < size.height; ++v)
    for (int u = 0; u < size.width; ++u) pix.emplace_back(static_cast<float>(u), static_cast<float>(v));
  std::vector<cv::Point2f> ideal;
  cv::undistortPoints(pix, ideal, K, D, cv::noArray(), K);
  cv::Mat mapx(size, CV_32F), mapy(size, CV_32F);
  for (int v = 0; v < size.height; ++v)
    for (int u = 0; u < size.width; ++u) {
      mapx.at<float>(v, u) = ideal[static_cast<std::size_t>(v * size.width + u)].x;
      mapy.at<float>(v, u) = ideal[static_cast<std::size_t>(v * size.width + u)].y;
    }
  for (std::size_t k = 0; k < rvecs.size(); ++k) {
    cv::Matx33d R;
    cv::Rodrigues(rvecs[k], R);
    // Board plane z = 0: ideal pixel = K [r1 r2 t] (x, y, 1).
    const cv::Matx33d H = K * cv::Matx33d(R(0, 0), R(0, 1), tvecs[k][0], R(1, 0), R(1, 1), tvecs[k][1], R(2, 0), R(2, 1), tvecs[k][2]);
    const cv::Mat pinhole = pt::board_image(kNx, kNy, kSq, H, size, 0.0);
    cv::Mat distorted;
    cv::remap(pinhole, distorted, mapx, mapy, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(60));
    images.push_back(to_image(distorted));
  }
  std::vector<pv::CalibrationView> views;
  for (std::size_t k = 0; k < images.size(); ++k) views.push_back({"view" + std::to_string(k), images[k].view()});
  pv::CalibrationOptions o;
  o.pattern = {kNx, kNy, kSq};
  const auto r = pv::calibrate(views, o);
  ASSERT_TRUE(r.ok()) << r.error.message;
  ASSERT_TRUE(r.calibration.lens.has_value());
  const auto& lens = *r.calibration.lens;
  EXPECT_NEAR(lens.fx, 1100, 15);
  EXPECT_NEAR(lens.fy, 1095, 15);
  EXPECT_NEAR(lens.cx, 655, 10);
  EXPECT_NEAR(lens.cy, 500, 10);
  EXPECT_NEAR(lens.distortion[0], -0.12, 0.03);
  EXPECT_EQ(r.calibration.views, 4);
  // The reference view (the first): raw pixels of the drawn corners map to their board points.
  std::vector<cv::Point3f> obj;
  for (int j = 0; j < kNy; ++j)
    for (int i = 0; i < kNx; ++i) obj.emplace_back(static_cast<float>(i * kSq), static_cast<float>(j * kSq), 0.0f);
  std::vector<cv::Point2f> projected;
  cv::projectPoints(obj, rvecs[0], tvecs[0], K, D, projected);
  const pc::PixelMapping m(r.calibration);
  double worst = 0;
  for (std::size_t i = 0; i < obj.size(); ++i) {
    const auto b = m.to_board({projected[i].x, projected[i].y});
    ASSERT_TRUE(b);
    worst = std::max(worst, std::hypot(b->x - obj[i].x, b->y - obj[i].y));
  }
  EXPECT_LT(worst, 0.15) << "mm";
}

TEST(Calibrate, ErrorsNameTheViewAndTheProblem) {
  const pc::Image board = to_image(pt::board_image(kNx, kNy, kSq, similarity(5.0, 2.0, 200, 180), {1280, 1024}));
  cv::Mat blank(1024, 1280, CV_8UC1, cv::Scalar(90));
  const pc::Image empty = to_image(blank);
  pv::CalibrationOptions o;
  o.pattern = {kNx, kNy, kSq};
  auto r = pv::calibrate({{"belt.png", empty.view()}}, o);
  EXPECT_EQ(r.status, pv::CalibrationStatus::CheckerboardNotFound);
  EXPECT_EQ(r.error.field, "belt.png");
  EXPECT_NE(r.error.message.find("belt.png"), std::string::npos);
  EXPECT_NE(r.error.message.find("9 x 6"), std::string::npos);
  r = pv::calibrate({{"a.png", board.view()}, {"b.png", board.view()}}, o);
  EXPECT_EQ(r.status, pv::CalibrationStatus::TooFewViews);
  EXPECT_NE(r.error.message.find("at least 3"), std::string::npos) << r.error.message;
  r = pv::calibrate({}, o);
  EXPECT_EQ(r.status, pv::CalibrationStatus::TooFewViews);
  const pc::Image small = to_image(cv::Mat(480, 640, CV_8UC1, cv::Scalar(90)));
  r = pv::calibrate({{"a.png", board.view()}, {"b.png", board.view()}, {"small.png", small.view()}}, o);
  EXPECT_EQ(r.status, pv::CalibrationStatus::InconsistentSize);
  EXPECT_EQ(r.error.field, "small.png");
  // Three views from the same fronto-parallel pose: the focal length is not determined.
  r = pv::calibrate({{"a.png", board.view()}, {"b.png", board.view()}, {"c.png", board.view()}}, o);
  EXPECT_EQ(r.status, pv::CalibrationStatus::DegeneratePose) << r.error.message;
  o.pattern.cols = 1;
  r = pv::calibrate({{"a.png", board.view()}}, o);
  EXPECT_EQ(r.status, pv::CalibrationStatus::InvalidInput);
  EXPECT_EQ(r.error.field, "pattern");
  o.pattern.cols = kNx;
  const std::vector<std::uint8_t> px(64 * 64 * 2);
  r = pv::calibrate({{"deep.png", {px.data(), 64, 64, 128, pc::PixelFormat::Mono16}}}, o);
  EXPECT_EQ(r.status, pv::CalibrationStatus::InvalidInput);
  EXPECT_NE(r.error.message.find("Mono16"), std::string::npos);
}

TEST(Calibrate, ObliqueViewIsADegeneratePose) {
  // A keystone: the board seen from a steep angle (strong perspective in v).
  const cv::Matx33d H = similarity(5.0, 0.0, 140.0, 420.0, 0.0, 2.5e-3);
  const pc::Image img = to_image(pt::board_image(kNx, kNy, kSq, H, {1280, 1024}));
  // The local scale of the image -> board map at the image corners, from H itself: |det J|.
  const cv::Matx33d Hi = H.inv();
  auto local = [&](double u, double v) {
    const double h = 0.5;
    const auto a = pt::apply(Hi, u + h, v), b = pt::apply(Hi, u - h, v), c = pt::apply(Hi, u, v + h), d = pt::apply(Hi, u, v - h);
    const double j00 = (a.x - b.x) / (2 * h), j10 = (a.y - b.y) / (2 * h), j01 = (c.x - d.x) / (2 * h), j11 = (c.y - d.y) / (2 * h);
    return std::abs(j00 * j11 - j01 * j10);
  };
  double smin = 1e300, smax = 0;
  for (double u : {0.0, 1279.0})
    for (double v : {0.0, 1023.0}) smin = std::min(smin, local(u, v)), smax = std::max(smax, local(u, v));
  const double ratio = std::sqrt(smax / smin);
  ASSERT_GT(ratio, 1.3);
  pv::CalibrationOptions o;
  o.pattern = {kNx, kNy, kSq};
  o.max_scale_ratio = 0.95 * ratio;
  auto r = pv::calibrate({{"steep.png", img.view()}}, o);
  EXPECT_EQ(r.status, pv::CalibrationStatus::DegeneratePose) << r.error.message;
  EXPECT_NE(r.error.message.find("obliquely"), std::string::npos) << r.error.message;
  o.max_scale_ratio = 1.05 * ratio;
  r = pv::calibrate({{"steep.png", img.view()}}, o);
  EXPECT_TRUE(r.ok()) << r.error.message;
}
