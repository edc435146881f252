// Table 3 geometry as the camera side defines it: areas by hand, outlines checked by the shoelace
// formula (an independent area), the local frames (triangle vertex on +x), angle reduction.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "pickline/camera/detection.hpp"
#include "pickline/camera/workpiece_geometry.hpp"

namespace pc = pickline::camera;
using K = pickline::sim::WorkpieceKind;
constexpr double kPi = std::numbers::pi;

namespace {
double shoelace(const std::vector<pc::BeltPoint>& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& q = p[i];
    const auto& r = p[(i + 1) % p.size()];
    a += q.x * r.y - q.y * r.x;
  }
  return 0.5 * a;
}
}  // namespace

TEST(WorkpieceGeometry, Table3Areas) {
  EXPECT_NEAR(pc::workpiece_area(K::WhiteRound), kPi * 35 * 35, 1e-9);
  EXPECT_NEAR(pc::workpiece_area(K::GreenRound), kPi * 10 * 10, 1e-9);
  EXPECT_NEAR(pc::workpiece_area(K::PcbCable), 1200.0, 1e-9);
  EXPECT_NEAR(pc::workpiece_area(K::RedSquare), 400.0, 1e-9);
  EXPECT_NEAR(pc::workpiece_area(K::BlueTriangle), std::sqrt(3.0) / 4 * 35 * 35, 1e-9);
}

TEST(WorkpieceGeometry, OutlinesAreCounterClockwiseWithTheKindsArea) {
  for (const auto& s : pickline::sim::workpiece_shapes()) {
    const auto o = pc::workpiece_outline(s.kind, {100, -20}, 0.7, 720);
    const double a = shoelace(o);
    EXPECT_GT(a, 0) << s.name;
    // Polygons exactly, circles as a 720-gon (area (n/2) r^2 sin(2 pi / n)).
    const double expected = pc::is_round(s.kind) ? 360 * 0.25 * s.length * s.length * std::sin(2 * kPi / 720)
                                                 : pc::workpiece_area(s.kind);
    EXPECT_NEAR(a, expected, 1e-9 * expected) << s.name;
    // Every vertex within the circumradius, at least one on it.
    double rmax = 0;
    for (const auto& p : o) rmax = std::max(rmax, std::hypot(p.x - 100, p.y + 20));
    EXPECT_NEAR(rmax, s.circumradius, 1e-9) << s.name;
  }
  // Triangle: one vertex on local +x; cable: length along local x.
  const auto t = pc::workpiece_outline(K::BlueTriangle, {0, 0}, 0.0);
  EXPECT_NEAR(t[0].x, 35 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(t[0].y, 0.0, 1e-12);
  const auto c = pc::workpiece_outline(K::PcbCable, {0, 0}, kPi / 2);
  double ymax = 0;
  for (const auto& p : c) ymax = std::max(ymax, p.y);
  EXPECT_NEAR(ymax, 50.0, 1e-12);
}

TEST(WorkpieceGeometry, AngleReduction) {
  EXPECT_NEAR(pc::reduce_angle(kPi * 0.75, kPi), -kPi * 0.25, 1e-12);
  EXPECT_NEAR(pc::reduce_angle(-kPi * 0.3, kPi / 2), 0.2 * kPi, 1e-12);
  EXPECT_NEAR(pc::reduce_angle(2 * kPi / 3 + 0.1, 2 * kPi / 3), 0.1, 1e-12);
  EXPECT_EQ(pc::reduce_angle(1.0, 0.0), 0.0);
  EXPECT_NEAR(pc::angle_distance(0.05, kPi / 2 - 0.05, kPi / 2), 0.1, 1e-12);
  EXPECT_EQ(pc::kind_name(std::nullopt), "unknown");
  EXPECT_EQ(pc::kind_name(K::PcbCable), "pcb_cable");
  ASSERT_TRUE(pc::kind_from_name("unknown").has_value());
  EXPECT_FALSE(pc::kind_from_name("unknown")->has_value());
  EXPECT_FALSE(pc::kind_from_name("banana").has_value());
  EXPECT_NEAR(pc::shape_symmetry(pc::Shape::Triangle), 2 * kPi / 3, 1e-15);
}
