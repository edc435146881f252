// camera::check_cell_calibration: a calibration against the cell it goes into. The cell's camera is
// 1280 x 1024 px (the Basler acA1300-30gm of the paper's cell, camera_model.hpp); expectations are
// written out by hand.
#include <gtest/gtest.h>

#include "pickline/camera/cell_calibration.hpp"
#include "pickline/cell/cell.hpp"

namespace pc = pickline::camera;

namespace {

pc::Calibration calibrationOfSize(int width, int height) {
  pc::Calibration c;
  c.image_width = width;
  c.image_height = height;
  c.homography = {0.2, 0.0, -128.0, 0.0, 0.2, -102.4, 0.0, 0.0, 1.0};
  return c;
}

}  // namespace

TEST(CellCalibrationCheck, TheCellCameraSizeIsAccepted) {
  EXPECT_TRUE(pc::check_cell_calibration(pickline::cell::Cell{}, calibrationOfSize(1280, 1024)).ok());
}

TEST(CellCalibrationCheck, AnotherWidthNamesTheWidthAndBothSizes) {
  const auto v = pc::check_cell_calibration(pickline::cell::Cell{}, calibrationOfSize(1600, 1200));
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.field, "/camera/calibration/image_width");
  EXPECT_EQ(v.unit, "px");
  EXPECT_EQ(v.value, "1600");
  EXPECT_EQ(v.message,
            "/camera/calibration/image_width: calibration image width must be 1280 px, the cell camera's width "
            "(calibration 1600 x 1200 px, cell camera 1280 x 1024 px), got 1600");
}

TEST(CellCalibrationCheck, OnlyTheHeightDifferentNamesTheHeight) {
  const auto v = pc::check_cell_calibration(pickline::cell::Cell{}, calibrationOfSize(1280, 960));
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.field, "/camera/calibration/image_height");
  EXPECT_EQ(v.value, "960");
  EXPECT_NE(v.message.find("must be 1024 px"), std::string::npos) << v.message;
  EXPECT_NE(v.message.find("calibration 1280 x 960 px, cell camera 1280 x 1024 px"), std::string::npos) << v.message;
}

TEST(CellCalibrationCheck, TheCalibrationsOwnFieldsAreCheckedAsCellMembers) {
  auto c = calibrationOfSize(1280, 1024);
  c.homography = {1.0, 2.0, 0.0, 2.0, 4.0, 0.0, 0.0, 0.0, 1.0};  // rows 1 and 2 dependent: det 0
  const auto v = pc::check_cell_calibration(pickline::cell::Cell{}, c);
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.field, "/camera/calibration/homography");
  EXPECT_NE(v.message.find("/camera/calibration/homography"), std::string::npos) << v.message;
}
