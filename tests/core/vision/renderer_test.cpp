// The belt renderer: deterministic, sizes from Table 3 (pixel areas by hand), motion blur of the
// right length, a belt that moves with the encoder, lighting and formats, bad configs.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "pickline/camera/workpiece_geometry.hpp"
#include "pickline/vision/renderer.hpp"

namespace pc = pickline::camera;
namespace pv = pickline::vision;
using K = pickline::sim::WorkpieceKind;

namespace {
pv::RenderConfig flat() {
  pv::RenderConfig c;  // no texture, no noise, no lighting: pure geometry
  c.belt_texture = 0;
  c.noise_sigma = 0;
  c.vignetting = 0;
  c.gradient = 0;
  c.belt_brightness = 20;
  return c;
}
// Sum over the image of (value - belt) / (piece - belt): the piece's area in pixels.
double coverage(const pc::Image& img, double belt, double piece) {
  double s = 0;
  for (auto v : img.data) s += (v - belt) / (piece - belt);
  return s;
}
}  // namespace

TEST(BeltRenderer, DeterministicAndSeeded) {
  pv::RenderConfig c;
  const pv::BeltRenderer a(c), b(c);
  const std::vector<pc::ScenePiece> p{{0, K::RedSquare, {400, 0}, 0.3}};
  EXPECT_EQ(a.render(p, 10, 100, 0.005, 7), b.render(p, 10, 100, 0.005, 7));
  EXPECT_NE(a.render(p, 10, 100, 0.005, 7), a.render(p, 10, 100, 0.005, 8));  // other noise
  c.seed = 2;
  EXPECT_NE(pv::BeltRenderer(c).render(p, 10, 100, 0.005, 7), a.render(p, 10, 100, 0.005, 7));
}

TEST(BeltRenderer, PieceAreasAreTable3Sizes) {
  const pv::BeltRenderer r(flat());
  for (const auto& s : pickline::sim::workpiece_shapes()) {
    if (s.kind == K::PcbCable) continue;  // has darker traces inside
    const auto img = r.render({{0, s.kind, {400, 0}, 0.4}}, 0, 0, 0.005, 0);
    const double y = 0.299 * pv::rendered_color(s.kind)[0] + 0.587 * pv::rendered_color(s.kind)[1] + 0.114 * pv::rendered_color(s.kind)[2];
    // A sheet's brightness varies by +-6 %: measure it at the centre pixel.
    const double piece = img.data[static_cast<std::size_t>(511 * 1280 + 639)];
    EXPECT_NEAR(piece, y, 0.07 * y);
    const double area_px = coverage(img, 20, piece);
    EXPECT_NEAR(area_px * 0.04, pc::workpiece_area(s.kind), 0.01 * pc::workpiece_area(s.kind)) << s.name;
  }
}

TEST(BeltRenderer, MotionBlurHasTheBeltsLengthAndKeepsTheCentroid) {
  const pv::BeltRenderer r(flat());
  // A 20 mm square at 200 mm/s for 10 ms: blurred over 2 mm = 10 px along u only.
  const auto sharp = r.render({{0, K::RedSquare, {400, 0}, 0}}, 0, 0, 0.01, 0);
  const auto blur = r.render({{0, K::RedSquare, {400, 0}, 0}}, 0, 200, 0.01, 0);
  auto extent = [](const pc::Image& img, bool along_u) {
    int lo = 100000, hi = -1;
    for (int v = 0; v < img.height; ++v)
      for (int u = 0; u < img.width; ++u)
        if (img.data[static_cast<std::size_t>(v * img.width + u)] > 22) {
          const int q = along_u ? u : v;
          lo = std::min(lo, q), hi = std::max(hi, q);
        }
    return hi - lo + 1;
  };
  EXPECT_NEAR(extent(blur, true) - extent(sharp, true), 10, 1);
  EXPECT_EQ(extent(blur, false), extent(sharp, false));
  auto centroid_u = [](const pc::Image& img) {
    double s = 0, su = 0;
    for (int v = 0; v < img.height; ++v)
      for (int u = 0; u < img.width; ++u) {
        const double w = img.data[static_cast<std::size_t>(v * img.width + u)] - 20.0;
        s += w, su += w * u;
      }
    return su / s;
  };
  EXPECT_NEAR(centroid_u(blur), centroid_u(sharp), 0.05);
  EXPECT_NEAR(centroid_u(sharp), 639.5, 0.05);  // belt x 400 = image centre
}

TEST(BeltRenderer, TheBeltTextureMovesWithTheBelt) {
  pv::RenderConfig c = flat();
  c.belt_texture = 8;
  c.belt_brightness = 60;
  const pv::BeltRenderer r(c);
  const auto a = r.render({}, 100.0, 0, 0.005, 0);
  const auto b = r.render({}, 100.0 + 40 * 0.2, 0, 0.005, 0);  // 40 px further
  int same = 0, total = 0;
  for (int v = 0; v < 1024; v += 7)
    for (int u = 0; u + 40 < 1280; u += 5, ++total)
      same += a.data[static_cast<std::size_t>(v * 1280 + u)] == b.data[static_cast<std::size_t>(v * 1280 + u + 40)];
  EXPECT_EQ(same, total);
}

TEST(BeltRenderer, LightingFormatsAndBadConfig) {
  pv::RenderConfig c = flat();
  c.vignetting = 0.3;
  c.belt_brightness = 100;
  const auto img = pv::BeltRenderer(c).render({}, 0, 0, 0.005, 0);
  EXPECT_NEAR(img.data[static_cast<std::size_t>(512 * 1280 + 640)], 100, 1);
  EXPECT_NEAR(img.data[0], 70, 1);  // corners lose 30 %
  c.format = pc::PixelFormat::Rgb8;
  const auto rgb = pv::BeltRenderer(c).render({{0, K::BlueTriangle, {400, 0}, 0}}, 0, 0, 0.005, 0);
  ASSERT_EQ(rgb.format, pc::PixelFormat::Rgb8);
  const std::size_t centre = 3u * (511 * 1280 + 639);
  EXPECT_GT(rgb.data[centre + 2], rgb.data[centre]);  // blue above red at the triangle's centre
  c.format = pc::PixelFormat::Mono16;
  const auto deep = pv::BeltRenderer(c).render({}, 0, 0, 0.005, 0);
  ASSERT_EQ(deep.data.size(), 1280u * 1024 * 2);
  c.noise_sigma = -1;
  const pv::BeltRenderer bad(c);
  EXPECT_EQ(bad.config_error().field, "noise_sigma");
  EXPECT_TRUE(bad.render({}, 0, 0, 0.005, 0).empty());
  auto wrong = pc::Image::zeros(10, 10, pc::PixelFormat::Mono8);
  EXPECT_EQ(pv::BeltRenderer(flat()).render({}, 0, 0, 0.005, 0, wrong.mutable_view()).field, "out");
}
