// The camera calibration as a member of the cell (issue 11, section 3: "the result goes into the
// cell file"): /camera/calibration read and written by the cell reader, strict like the rest,
// checked by Cell::validate with the cell's JSON pointers, and absent from cells without one.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "pickline/cell/cell.hpp"
#include "pickline/cell/cell_json.hpp"

namespace pc = pickline::cell;

namespace {

pickline::camera::Calibration sample() {
  pickline::camera::Calibration c;
  c.image_width = 1280;
  c.image_height = 1024;
  c.pattern = {9, 7, 20.0};
  c.homography = {0.2, 0.0, -40.0, 0.0, 0.2, -30.0, 0.0, 0.0, 1.0};  // board = 0.2 px - (40, 30)
  c.board_pose = {100.0, 50.0, 0.25};
  c.rms_px = 0.05;
  c.rms_mm = 0.01;
  c.lens = pickline::camera::LensModel{1200.0, 1190.0, 640.5, 511.5, {-0.12, 0.01, 1e-4, -2e-4, 0.0}};
  c.views = 3;
  return c;
}

nlohmann::json with_calibration_member(const nlohmann::json& member) {
  auto j = nlohmann::json::parse(pc::default_cell_json());
  j["camera"]["calibration"] = member;
  return j;
}

}  // namespace

TEST(CellCalibration, DefaultCellHasNone) {
  EXPECT_FALSE(pc::default_cell().camera.calibration.has_value());
  const auto j = nlohmann::json::parse(pc::default_cell_json());
  EXPECT_FALSE(j["camera"].contains("calibration"));
}

TEST(CellCalibration, RoundTripKeepsEveryMember) {
  pc::Cell cell = pc::default_cell();
  cell.camera.calibration = sample();
  ASSERT_TRUE(cell.validate().ok()) << cell.validate().message;
  const std::string text = pc::to_json_text(cell);
  // Written where the calibration file keeps it, by hand: the members of sample().
  const auto j = nlohmann::json::parse(text);
  const auto& m = j["camera"]["calibration"];
  EXPECT_EQ(m["image_width"], 1280);
  EXPECT_EQ(m["image_height"], 1024);
  EXPECT_EQ(m["views"], 3);
  EXPECT_DOUBLE_EQ(m["homography"][0].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(m["homography"][5].get<double>(), -30.0);
  EXPECT_DOUBLE_EQ(m["board_pose"]["angle"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(m["lens"]["fx"].get<double>(), 1200.0);
  // The other camera members stay beside it.
  EXPECT_DOUBLE_EQ(j["camera"]["frame_rate"].get<double>(), 30.0);
  const auto back = pc::parse_cell_json(text);
  ASSERT_TRUE(back.ok()) << back.error.message;
  EXPECT_EQ(back.cell, cell);
  EXPECT_EQ(pc::to_json_text(back.cell), text);
}

TEST(CellCalibration, BadMemberIsRefusedWithItsPointer) {
  struct Case {
    nlohmann::json member;
    std::string field;
  };
  auto good = nlohmann::json::parse(pc::to_json_text([] {
    pc::Cell c = pc::default_cell();
    c.camera.calibration = sample();
    return c;
  }()))["camera"]["calibration"];
  auto zero_width = good;
  zero_width["image_width"] = 0;
  auto unknown = good;
  unknown["focal"] = 3;
  auto missing = good;
  missing.erase("homography");
  for (const auto& c : {Case{nlohmann::json(7), "/camera/calibration"}, Case{nlohmann::json::array(), "/camera/calibration"},
                        Case{zero_width, "/camera/calibration/image_width"}, Case{unknown, "/camera/calibration/focal"},
                        Case{missing, "/camera/calibration/homography"}}) {
    const auto r = pc::parse_cell_json(with_calibration_member(c.member).dump());
    ASSERT_FALSE(r.ok()) << c.member.dump();
    EXPECT_EQ(r.error.field, c.field) << r.error.message;
    EXPECT_NE(r.error.message.find(c.field), std::string::npos) << r.error.message;
  }
}

TEST(CellCalibration, ValidateNamesTheCellPointer) {
  pc::Cell cell = pc::default_cell();
  cell.camera.calibration = sample();
  cell.camera.calibration->views = 0;
  auto v = cell.validate();
  EXPECT_EQ(v.field, "/camera/calibration/views");
  EXPECT_NE(v.message.find("/camera/calibration/views"), std::string::npos) << v.message;
  cell.camera.calibration = sample();
  cell.camera.calibration->homography[2] = std::nan("");
  v = cell.validate();
  EXPECT_EQ(v.field, "/camera/calibration/homography/2");
  // save refuses it and writes nothing.
  EXPECT_FALSE(pc::save_cell_file(cell, ::testing::TempDir() + "/bad_calibration_cell.json").ok());
}
