// The detector on scenes drawn independently with plain OpenCV (several belts, sizes and formats)
// and on the renderer's frames (seeded property test): kind, position, angle, partial pieces,
// unknown shapes, empty belts, and every kind of bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "pickline/camera/camera_model.hpp"
#include "pickline/camera/workpiece_geometry.hpp"
#include "pickline/vision/detector.hpp"
#include "pickline/vision/renderer.hpp"
#include "property_env.hpp"
#include "scene_drawing.hpp"

namespace pc = pickline::camera;
namespace pv = pickline::vision;
namespace pt = pickline::testing;
using K = pickline::sim::WorkpieceKind;
constexpr double kPi = std::numbers::pi;

namespace {

// Five pieces laid out on a grid with random jitter and angles (no overlaps).
pt::DrawnScene scene(pt::Background b, cv::Size size, double mm_per_px, std::uint64_t seed) {
  pt::DrawnScene s;
  s.mm_per_px = mm_per_px;
  s.rgb = pt::background(b, size, seed);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> j(-0.03, 0.03), a(-kPi, kPi);
  // Laid out so that no piece touches another or the frame at any angle (cable in the lower row).
  const double at[5][2] = {{0.18, 0.28}, {0.5, 0.28}, {0.6, 0.72}, {0.22, 0.72}, {0.82, 0.28}};
  for (const auto& shape : pickline::sim::workpiece_shapes()) {
    const auto k = static_cast<std::size_t>(shape.kind);
    s.pieces.push_back({shape.kind, (at[k][0] + j(rng)) * size.width, (at[k][1] + j(rng)) * size.height, a(rng)});
  }
  for (const auto& p : s.pieces) pt::draw_piece(s.rgb, p, mm_per_px);
  pt::degrade(s.rgb, 0.7, 2.0, seed + 1);
  return s;
}

const pc::Detection* nearest(const pv::DetectResult& r, double u, double v) {
  const pc::Detection* best = nullptr;
  double bd = 1e9;
  for (const auto& d : r.detections) {
    const double dist = std::hypot(d.centroid_px.u - u, d.centroid_px.v - v);
    if (dist < bd) bd = dist, best = &d;
  }
  return bd < 5.0 ? best : nullptr;
}

void expect_scene_found(const pt::DrawnScene& s, bool color, bool calibrated, const std::string& what) {
  const pv::Detector det({}, calibrated ? std::optional(s.calibration()) : std::nullopt);
  const pc::Image img = s.image(color);
  const auto r = det.detect(img.view());
  ASSERT_TRUE(r.ok()) << r.error.message;
  EXPECT_EQ(r.detections.size(), s.pieces.size()) << what;
  for (const auto& p : s.pieces) {
    const auto* d = nearest(r, p.u, p.v);
    const std::string name(pickline::sim::shape_of(p.kind).name);
    ASSERT_NE(d, nullptr) << what << ": " << name << " not found";
    EXPECT_FALSE(d->partial) << what << " " << name;
    EXPECT_LT(std::hypot(d->centroid_px.u - p.u, d->centroid_px.v - p.v), 0.25) << what << " " << name;
    const bool round_without_scale = !calibrated && !color && pc::is_round(p.kind);
    if (round_without_scale) {
      // Mono without a calibration: a round sheet's size is unknown, white and green are ambiguous.
      EXPECT_FALSE(d->kind.has_value()) << what << " " << name;
      EXPECT_EQ(d->shape, pc::Shape::Round);
    } else {
      EXPECT_EQ(d->kind, p.kind) << what << " " << name << " got " << pc::kind_name(d->kind);
    }
    if (calibrated) {
      ASSERT_TRUE(d->calibrated);
      EXPECT_NEAR(d->position.x, p.u * s.mm_per_px, 0.06) << what << " " << name;
      EXPECT_NEAR(d->position.y, -p.v * s.mm_per_px, 0.06) << what << " " << name;
      EXPECT_NEAR(d->area_mm2, pc::workpiece_area(p.kind), 0.04 * pc::workpiece_area(p.kind)) << what << " " << name;
      const double sym = pickline::sim::shape_of(p.kind).symmetry;
      if (sym > 0) {
        EXPECT_LT(pc::angle_distance(d->angle, p.angle, sym), 1.0 * kPi / 180) << what << " " << name;
      }
    }
  }
}

}  // namespace

TEST(Detector, DrawnScenesOnDifferentBeltsSizesAndFormats) {
  struct Case {
    pt::Background b;
    cv::Size size;
    double mm_per_px;
  };
  const std::vector<Case> cases{{pt::Background::Uniform, {1280, 1024}, 0.2},
                                {pt::Background::Gradient, {1280, 1024}, 0.2},
                                {pt::Background::Blotchy, {1280, 1024}, 0.2},
                                {pt::Background::Light, {1280, 1024}, 0.2},
                                {pt::Background::Blotchy, {800, 600}, 0.34},
                                {pt::Background::Gradient, {1600, 1200}, 0.16}};
  int n = 0;
  for (const auto& c : cases)
    for (bool color : {false, true})
      for (bool calibrated : {false, true}) {
        const std::string what = "case " + std::to_string(n) + (color ? " color" : " mono") + (calibrated ? " calibrated" : "");
        expect_scene_found(scene(c.b, c.size, c.mm_per_px, 100 + static_cast<std::uint64_t>(n)), color, calibrated, what);
        ++n;
      }
}

TEST(Detector, EmptyBeltsGiveNoDetections) {
  for (auto b : {pt::Background::Uniform, pt::Background::Gradient, pt::Background::Blotchy, pt::Background::Light}) {
    cv::Mat m = pt::background(b, {1280, 1024}, 9);
    pt::degrade(m, 0.7, 2.5, 10);
    const pc::Image img = pc::copy_image({m.data, m.cols, m.rows, m.step[0], pc::PixelFormat::Rgb8});
    const auto r = pv::Detector().detect(img.view());
    ASSERT_TRUE(r.ok());
    EXPECT_TRUE(r.detections.empty()) << static_cast<int>(b) << ": " << r.detections.size();
  }
  // The renderer's belt, with texture and vignetting.
  pv::RenderConfig rc;
  rc.belt_texture = 10;
  const auto frame = pv::BeltRenderer(rc).render({}, 123.0, 100, 0.005, 1);
  EXPECT_TRUE(pv::Detector().detect(frame.view()).detections.empty());
}

TEST(Detector, PiecesCutByTheFrameEdgeArePartialNotAWrongKind) {
  for (bool color : {false, true}) {
    pt::DrawnScene s;
    s.rgb = pt::background(pt::Background::Uniform, {1280, 1024}, 3);
    s.pieces = {{K::RedSquare, 20.0, 300.0, 0.3},      // 20 px of 100 inside... centre 20 px from the left edge
                {K::BlueTriangle, 1270.0, 700.0, 0.0},  // right edge
                {K::WhiteRound, 600.0, 1020.0, 0.0}};   // bottom edge
    for (const auto& p : s.pieces) pt::draw_piece(s.rgb, p, 0.2);
    pt::degrade(s.rgb, 0.7, 2.0, 4);
    const auto r = pv::Detector({}, s.calibration()).detect(s.image(color).view());
    ASSERT_TRUE(r.ok());
    ASSERT_EQ(r.detections.size(), 3u);
    for (const auto& d : r.detections) {
      EXPECT_TRUE(d.partial) << d.centroid_px.u << "," << d.centroid_px.v;
      EXPECT_EQ(d.shape, pc::Shape::Other);
      // Cut pieces: in mono nothing is claimed; in colour only the kind of that colour.
      const auto* truth = &s.pieces[0];
      for (const auto& p : s.pieces)
        if (std::hypot(p.u - d.centroid_px.u, p.v - d.centroid_px.v) < std::hypot(truth->u - d.centroid_px.u, truth->v - d.centroid_px.v))
          truth = &p;
      if (!color) {
        EXPECT_FALSE(d.kind.has_value());
      } else if (d.kind) {
        EXPECT_EQ(*d.kind, truth->kind);
      }
    }
  }
}

TEST(Detector, ShapesThatAreNoneOfTheFiveAreUnknown) {
  pt::DrawnScene s;
  s.rgb = pt::background(pt::Background::Uniform, {1280, 1024}, 5);
  // An ellipse 40 x 20 mm, a 5-point star, two red squares touching, a 40 mm square (size off).
  cv::ellipse(s.rgb, cv::Point(250, 250), cv::Size(100, 50), 20, 0, 360, cv::Scalar(200, 200, 200), cv::FILLED, cv::LINE_AA);
  std::vector<cv::Point> star;
  for (int i = 0; i < 10; ++i) {
    const double r = i % 2 ? 40 : 100, a = i * kPi / 5;
    star.emplace_back(static_cast<int>(700 + r * std::cos(a)), static_cast<int>(300 + r * std::sin(a)));
  }
  cv::fillPoly(s.rgb, std::vector<std::vector<cv::Point>>{star}, cv::Scalar(30, 60, 215), cv::LINE_AA);
  cv::rectangle(s.rgb, cv::Rect(300, 650, 100, 100), cv::Scalar(215, 30, 30), cv::FILLED);
  cv::rectangle(s.rgb, cv::Rect(400, 650, 100, 100), cv::Scalar(215, 30, 30), cv::FILLED);
  cv::rectangle(s.rgb, cv::Rect(900, 650, 200, 200), cv::Scalar(215, 30, 30), cv::FILLED);
  pt::degrade(s.rgb, 0.7, 2.0, 6);
  for (bool color : {false, true}) {
    const auto r = pv::Detector({}, s.calibration()).detect(s.image(color).view());
    ASSERT_TRUE(r.ok());
    ASSERT_EQ(r.detections.size(), 4u);
    for (const auto& d : r.detections)
      EXPECT_FALSE(d.kind.has_value()) << (color ? "color " : "mono ") << d.centroid_px.u << "," << d.centroid_px.v
                                       << " got " << pc::kind_name(d.kind);
  }
}

TEST(Detector, BadInputIsAClearErrorNeverACrash) {
  const pv::Detector det;
  auto r = det.detect({});
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error.field, "image.size");
  const std::vector<std::uint8_t> px(64 * 48 * 2, 0);
  r = det.detect({px.data(), 64, 48, 128, pc::PixelFormat::Mono16});
  EXPECT_EQ(r.error.field, "image.format");
  EXPECT_NE(r.error.message.find("Mono16"), std::string::npos);
  r = det.detect({px.data(), 64, 48, 10, pc::PixelFormat::Mono8});
  EXPECT_EQ(r.error.field, "image.stride");
  // Against a calibration of another size.
  pc::Calibration cal;
  cal.image_width = 1280;
  cal.image_height = 1024;
  const pv::Detector calibrated({}, cal);
  r = calibrated.detect({px.data(), 64, 48, 64, pc::PixelFormat::Mono8});
  EXPECT_EQ(r.error.field, "image.size");
  EXPECT_NE(r.error.message.find("1280 x 1024"), std::string::npos) << r.error.message;
  // An invalid config or calibration.
  pv::DetectorConfig bad;
  bad.threshold_sigma = 0;
  EXPECT_EQ(pv::Detector(bad).detect({px.data(), 64, 48, 64, pc::PixelFormat::Mono8}).error.field, "threshold_sigma");
  cal.image_width = 0;
  EXPECT_EQ(pv::Detector({}, cal).config_error().field, "calibration.image_width");
  // Tiny and flat images: no crash, nothing found.
  const std::vector<std::uint8_t> flat(8 * 8, 77);
  r = det.detect({flat.data(), 8, 8, 8, pc::PixelFormat::Mono8});
  EXPECT_TRUE(r.ok()) << r.error.message;
  EXPECT_TRUE(r.detections.empty());
}

TEST(DetectorProperty, RenderedFramesWithRandomLook) {
  std::mt19937_64 rng(pickline::testing::property_seed(23));
  std::uniform_real_distribution<double> unit(0, 1);
  const std::size_t cases = pickline::testing::property_cases(12);
  for (std::size_t c = 0; c < cases; ++c) {
    pv::RenderConfig rc;
    rc.seed = rng();
    rc.format = c % 2 ? pc::PixelFormat::Rgb8 : pc::PixelFormat::Mono8;
    // Mono separates by grey level only: the blue sheet (grey 66) needs a belt that is clearly darker
    // than it, with texture well below the contrast. Colour frames separate by colour too.
    const bool mono = rc.format == pc::PixelFormat::Mono8;
    rc.belt_brightness = mono ? 15 + 20 * unit(rng) : 15 + 105 * unit(rng);
    rc.belt_texture = (mono ? 7 : 12) * unit(rng);
    rc.noise_sigma = 3 * unit(rng);
    rc.vignetting = (mono ? 0.3 : 0.4) * unit(rng);
    rc.gradient = 0.3 * (unit(rng) - 0.5);
    const double exposure = 0.001 + 0.009 * unit(rng), speed = 50 + 150 * unit(rng);
    const pv::BeltRenderer renderer(rc);
    const pc::CameraModel& cam = rc.camera;
    // One piece of each kind, well inside the frame, not touching at any angle (kinds in enum order).
    std::vector<pc::ScenePiece> pieces;
    const double xs[5] = {-85, 15, 30, -85, 85}, ys[5] = {45, 70, -45, -60, 55};
    for (std::size_t i = 0; i < 5; ++i)
      pieces.push_back({i, static_cast<K>(i), {cam.center.x + xs[i] + 6 * (unit(rng) - 0.5), ys[i] + 6 * (unit(rng) - 0.5)},
                        (2 * unit(rng) - 1) * kPi});
    const auto img = renderer.render(pieces, 1000 * unit(rng), speed, exposure, c);
    const auto cal = pc::ideal_calibration(cam, {9, 7, 20}, {300, 60, 0});
    const auto r = pv::Detector({}, cal).detect(img.view());
    ASSERT_TRUE(r.ok()) << r.error.message;
    ASSERT_EQ(r.detections.size(), 5u) << "case " << c;
    for (const auto& p : pieces) {
      const pc::Detection* d = nullptr;
      for (const auto& x : r.detections)
        if (std::hypot(x.position.x - p.position.x, x.position.y - p.position.y) < 3) d = &x;
      ASSERT_NE(d, nullptr) << "case " << c << " kind " << static_cast<int>(p.kind);
      EXPECT_EQ(d->kind, p.kind) << "case " << c;
      EXPECT_LT(std::hypot(d->position.x - p.position.x, d->position.y - p.position.y), 0.15) << "case " << c;
      const double sym = pickline::sim::shape_of(p.kind).symmetry;
      if (sym > 0) {
        EXPECT_LT(pc::angle_distance(d->angle, p.angle, sym), 1.5 * kPi / 180) << "case " << c;
      }
    }
  }
}
