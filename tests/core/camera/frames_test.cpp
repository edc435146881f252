// Camera-side frames: board <-> belt (a mirror, hand values), belt <-> cell for both belt
// directions, the simulated camera's pixel mapping and its exact calibration.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "pickline/camera/calibration.hpp"
#include "pickline/camera/camera_model.hpp"
#include "pickline/camera/frames.hpp"
#include "property_env.hpp"

namespace pc = pickline::camera;
constexpr double kPi = std::numbers::pi;

TEST(Frames, BoardToBeltHandValues) {
  // Board origin at belt (10, 20), its +x along belt +y (90 deg): board +y then points along belt +x.
  const pc::BoardPose pose{10.0, 20.0, kPi / 2};
  const auto a = pc::board_to_belt(pose, {1.0, 0.0});
  EXPECT_NEAR(a.x, 10.0, 1e-12);
  EXPECT_NEAR(a.y, 21.0, 1e-12);
  const auto b = pc::board_to_belt(pose, {0.0, 1.0});
  EXPECT_NEAR(b.x, 11.0, 1e-12);
  EXPECT_NEAR(b.y, 20.0, 1e-12);
  // Angle 0: board x = belt x, board y = belt -y (camera view: y down = belt -y).
  const auto c = pc::board_to_belt({5.0, 5.0, 0.0}, {2.0, 3.0});
  EXPECT_NEAR(c.x, 7.0, 1e-12);
  EXPECT_NEAR(c.y, 2.0, 1e-12);
  EXPECT_NEAR(pc::board_to_belt_angle({0, 0, 0.0}, kPi / 6), -kPi / 6, 1e-12);
}

TEST(Frames, BoardBeltRoundTripAndMirror) {
  std::mt19937_64 rng(pickline::testing::property_seed(11));
  std::uniform_real_distribution<double> u(-500, 500), a(-kPi, kPi);
  const std::size_t n = pickline::testing::property_cases(2000);
  for (std::size_t i = 0; i < n; ++i) {
    const pc::BoardPose pose{u(rng), u(rng), a(rng)};
    const pc::BoardPoint p{u(rng), u(rng)}, q{u(rng), u(rng)};
    const auto back = pc::belt_to_board(pose, pc::board_to_belt(pose, p));
    ASSERT_NEAR(back.x, p.x, 1e-9);
    ASSERT_NEAR(back.y, p.y, 1e-9);
    // Distances are kept, orientation is reversed (det -1).
    const auto bp = pc::board_to_belt(pose, p), bq = pc::board_to_belt(pose, q), bo = pc::board_to_belt(pose, {0, 0});
    ASSERT_NEAR(std::hypot(bp.x - bq.x, bp.y - bq.y), std::hypot(p.x - q.x, p.y - q.y), 1e-9);
    const double cross_board = p.x * q.y - p.y * q.x;
    const double cross_belt = (bp.x - bo.x) * (bq.y - bo.y) - (bp.y - bo.y) * (bq.x - bo.x);
    ASSERT_NEAR(cross_belt, -cross_board, 1e-6 * (1 + std::abs(cross_board)));
  }
}

TEST(Frames, BeltCellBothDirections) {
  pickline::cell::ConveyorIn c;  // entry -1200, centre y 400, +x
  auto p = pc::belt_to_cell(c, {300.0, 25.0});
  EXPECT_DOUBLE_EQ(p.x, -900.0);
  EXPECT_DOUBLE_EQ(p.y, 425.0);
  c.direction = pickline::cell::BeltDirection::NegativeX;
  c.entry_x = 1200.0;
  p = pc::belt_to_cell(c, {300.0, 25.0});
  EXPECT_DOUBLE_EQ(p.x, 900.0);  // downstream is -x
  EXPECT_DOUBLE_EQ(p.y, 375.0);  // right-handed: belt +y is cell -y
  const auto b = pc::cell_to_belt(c, p);
  EXPECT_DOUBLE_EQ(b.x, 300.0);
  EXPECT_DOUBLE_EQ(b.y, 25.0);
  EXPECT_NEAR(pc::belt_to_cell_angle(c, 0.25), 0.25 - kPi, 1e-12);
}

TEST(CameraModel, HandValuesAndRoundTrip) {
  pc::CameraModel m;  // 1280 x 1024, 0.2 mm/px, centre (400, 0)
  auto px = m.to_pixel({400.0, 0.0});
  EXPECT_DOUBLE_EQ(px.u, 639.5);
  EXPECT_DOUBLE_EQ(px.v, 511.5);
  px = m.to_pixel({410.0, 2.0});  // +10 mm along the belt, +2 mm across
  EXPECT_NEAR(px.u, 639.5 + 50.0, 1e-9);
  EXPECT_NEAR(px.v, 511.5 - 10.0, 1e-9);  // belt +y is image up
  m.yaw = 0.3;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-200, 2000);
  for (int i = 0; i < 200; ++i) {
    const pc::PixelPoint p{u(rng), u(rng)};
    const auto back = m.to_pixel(m.to_belt(p));
    ASSERT_NEAR(back.u, p.u, 1e-9);
    ASSERT_NEAR(back.v, p.v, 1e-9);
  }
  EXPECT_FALSE(pc::CameraModel{.width = 5}.validate().ok());
}

TEST(CameraModel, IdealCalibrationMapsLikeTheModel) {
  pc::CameraModel m;
  m.yaw = -0.2;
  m.center = {321.0, -12.0};
  const pc::BoardPose pose{300.0, 60.0, 0.4};
  const auto cal = pc::ideal_calibration(m, {9, 6, 25.0}, pose);
  ASSERT_TRUE(cal.validate().ok()) << cal.validate().message;
  const pc::PixelMapping map(cal);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1279), v(0, 1023);
  for (int i = 0; i < 500; ++i) {
    const pc::PixelPoint p{u(rng), v(rng)};
    const auto a = map.to_belt(p);
    const auto b = m.to_belt(p);
    ASSERT_TRUE(a.has_value());
    ASSERT_NEAR(a->x, b.x, 1e-9);
    ASSERT_NEAR(a->y, b.y, 1e-9);
    const auto back = map.to_pixel(*a);
    ASSERT_NEAR(back->u, p.u, 1e-8);
    ASSERT_NEAR(back->v, p.v, 1e-8);
  }
  // The Jacobian of an affine map is its linear part: |det| = pixel area 0.04 mm^2.
  const auto J = map.belt_jacobian({100, 100});
  EXPECT_NEAR(std::abs(J[0] * J[3] - J[1] * J[2]), 0.04, 1e-9);
}
