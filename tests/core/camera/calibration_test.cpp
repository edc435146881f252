// Calibration data: the lens model's forward/inverse pair, the homography mapping, validation
// messages, and the strict JSON form (round trip, JSON pointers in errors, the cell-member prefix).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "pickline/camera/calibration.hpp"
#include "pickline/camera/calibration_json.hpp"
#include "property_env.hpp"

namespace pc = pickline::camera;

namespace {
pc::Calibration sample() {
  pc::Calibration c;
  c.image_width = 1280;
  c.image_height = 1024;
  c.pattern = {9, 7, 20.0};
  // board = 0.2 * pixel - (40, 30), a pure scale and shift.
  c.homography = {0.2, 0.0, -40.0, 0.0, 0.2, -30.0, 0.0, 0.0, 1.0};
  c.board_pose = {100.0, 50.0, 0.0};
  c.rms_px = 0.05;
  c.rms_mm = 0.01;
  return c;
}
}  // namespace

TEST(LensModel, UndistortInvertsDistort) {
  std::mt19937_64 rng(pickline::testing::property_seed(3));
  std::uniform_real_distribution<double> k(-0.25, 0.25), p(-0.002, 0.002), px(0, 1280), py(0, 1024);
  const std::size_t n = pickline::testing::property_cases(3000);
  for (std::size_t i = 0; i < n; ++i) {
    pc::LensModel lens{1500.0, 1490.0, 650.0, 500.0, {k(rng), 0.1 * k(rng), p(rng), p(rng), 0.0}};
    const pc::PixelPoint ideal{px(rng), py(rng)};
    const auto d = pc::distort_pixel(lens, ideal);
    const auto back = pc::undistort_pixel(lens, d);
    ASSERT_NEAR(back.u, ideal.u, 1e-6) << i;
    ASSERT_NEAR(back.v, ideal.v, 1e-6) << i;
  }
  // Hand value: k1 only, normalised radius r: x_d = x (1 + k1 r^2).
  pc::LensModel lens{1000.0, 1000.0, 0.0, 0.0, {0.1, 0.0, 0.0, 0.0, 0.0}};
  const auto d = pc::distort_pixel(lens, {500.0, 0.0});  // x = 0.5, r^2 = 0.25
  EXPECT_NEAR(d.u, 1000.0 * 0.5 * 1.025, 1e-9);
  EXPECT_NEAR(d.v, 0.0, 1e-12);
}

TEST(PixelMapping, HomographyAndBoardPose) {
  const pc::PixelMapping m(sample());
  const auto b = m.to_board({200.0, 150.0});
  ASSERT_TRUE(b);
  EXPECT_NEAR(b->x, 0.0, 1e-12);
  EXPECT_NEAR(b->y, 0.0, 1e-12);
  const auto belt = m.to_belt({300.0, 150.0});  // board (20, 0) -> belt (120, 50)
  EXPECT_NEAR(belt->x, 120.0, 1e-12);
  EXPECT_NEAR(belt->y, 50.0, 1e-12);
  const auto J = m.belt_jacobian({640, 512});
  EXPECT_NEAR(J[0], 0.2, 1e-12);
  EXPECT_NEAR(J[3], -0.2, 1e-12);  // image down = belt -y at angle 0
  // A projective homography: a point on the horizon maps to nothing.
  pc::Calibration c = sample();
  c.homography = {1, 0, 0, 0, 1, 0, 0.001, 0, 1};
  EXPECT_FALSE(pc::PixelMapping(c).to_board({-1000.0, 5.0}).has_value());
}

TEST(CalibrationValidate, NamesTheFieldAndRange) {
  auto c = sample();
  EXPECT_TRUE(c.validate().ok());
  c.image_width = 0;
  EXPECT_EQ(c.validate().field, "image_width");
  c = sample();
  c.pattern.rows = 1;
  EXPECT_EQ(c.validate().field, "pattern/rows");
  EXPECT_NE(c.validate().message.find("[2, 200]"), std::string::npos);
  c = sample();
  c.homography[4] = std::nan("");
  EXPECT_EQ(c.validate().field, "homography/4");
  c = sample();
  c.homography = {1, 2, 3, 2, 4, 6, 0, 0, 1};  // rows 1 and 2 dependent
  EXPECT_EQ(c.validate().field, "homography");
  c = sample();
  c.lens = pc::LensModel{};
  c.lens->fx = -1;
  EXPECT_EQ(c.validate().field, "lens/fx");
}

TEST(CalibrationJson, RoundTripIsExact) {
  auto c = sample();
  c.lens = pc::LensModel{1234.5678901234, 1233.1, 641.25, 510.75, {-0.1234567890123, 0.01, 1e-4, -2e-4, 0.001}};
  c.homography = {0.19999803887066026, -3.355726877146665e-07, -47.9018851843229, -1.2039576957930376e-06,
                  0.200000239250085, -37.3351323821416, -1.7139404110744712e-08, 9.097146182010138e-09, 1.0};
  c.board_pose = {320.0, 65.0, -0.7};
  const auto text = pc::to_json_text(c);
  const auto r = pc::parse_calibration_json(text);
  ASSERT_TRUE(r.ok()) << r.error.message;
  EXPECT_EQ(r.calibration, c);
  EXPECT_EQ(pc::to_json_text(r.calibration), text);
  // The inner object alone, as a cell member.
  const auto inner = pc::parse_calibration_object_json(pc::to_json_object_text(c), "/camera/calibration");
  ASSERT_TRUE(inner.ok()) << inner.error.message;
  EXPECT_EQ(inner.calibration, c);
}

TEST(CalibrationJson, ErrorsNameTheJsonPointer) {
  const std::string good = pc::to_json_text(sample());
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  struct Case {
    std::string text, pointer;
  };
  const std::vector<Case> cases{
      {replace("\"views\": 1", "\"views\": 1, \"view\": 2"), "/calibration/view"},
      {replace("\"rms_mm\": 0.01,", ""), "/calibration/rms_mm"},
      {replace("\"cols\": 9", "\"cols\": \"9\""), "/calibration/pattern/cols"},
      {replace("\"cols\": 9", "\"cols\": 9.5"), "/calibration/pattern/cols"},
      {replace("\"square\": 20.0", "\"square\": -20.0"), "/calibration/pattern/square"},
      {replace("-30.0", "\"x\""), "/calibration/homography/5"},
      {replace("\"version\": 1", "\"version\": 2"), "/version"},
      {replace("pickline-camera-calibration", "pickline-cell"), "/format"},
      {replace("\"angle\": 0.0", "\"angle\": 4.0"), "/calibration/board_pose/angle"},
      {"{ not json", "/"},
  };
  for (const auto& c : cases) {
    const auto r = pc::parse_calibration_json(c.text);
    ASSERT_FALSE(r.ok()) << c.pointer;
    EXPECT_EQ(r.error.field, c.pointer) << r.error.message;
    EXPECT_NE(r.error.message.find(c.pointer == "/" ? "JSON" : c.pointer), std::string::npos) << r.error.message;
  }
  const auto member = pc::parse_calibration_object_json("{\"image_width\": 10}", "/camera/calibration");
  ASSERT_FALSE(member.ok());
  EXPECT_EQ(member.error.field.rfind("/camera/calibration/", 0), 0u) << member.error.field;
}

TEST(CalibrationJson, FilesSaveLoadAndMissingFile) {
  const auto dir = std::filesystem::temp_directory_path() / "pickline-calibration-test";
  std::filesystem::create_directories(dir);
  const auto path = dir / "cal.json";
  ASSERT_TRUE(pc::save_calibration_file(sample(), path).ok());
  const auto r = pc::load_calibration_file(path);
  ASSERT_TRUE(r.ok()) << r.error.message;
  EXPECT_EQ(r.calibration, sample());
  const auto missing = pc::load_calibration_file(dir / "nope.json");
  EXPECT_FALSE(missing.ok());
  EXPECT_NE(missing.error.message.find("nope.json"), std::string::npos);
  auto bad = sample();
  bad.views = 0;
  EXPECT_EQ(pc::save_calibration_file(bad, dir / "bad.json").field, "views");
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.json"));
}
