// Image files: PNG round trip for Mono8 and RGB8 (channel order kept), and clear errors for a
// missing, empty, directory or garbage file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "pickline/vision/image_io.hpp"

namespace pc = pickline::camera;
namespace pv = pickline::vision;

namespace {
std::filesystem::path dir() {
  const auto d = std::filesystem::temp_directory_path() / "pickline-image-io-test";
  std::filesystem::create_directories(d);
  return d;
}
}  // namespace

TEST(ImageIo, RoundTripMonoAndColour) {
  auto mono = pc::Image::zeros(31, 17, pc::PixelFormat::Mono8);
  for (std::size_t i = 0; i < mono.data.size(); ++i) mono.data[i] = static_cast<std::uint8_t>(i * 7);
  ASSERT_TRUE(pv::save_image(dir() / "m.png", mono.view()).ok());
  auto r = pv::load_image(dir() / "m.png");
  ASSERT_TRUE(r.ok()) << r.error.message;
  EXPECT_EQ(r.image, mono);
  auto rgb = pc::Image::zeros(5, 3, pc::PixelFormat::Rgb8);
  rgb.data[0] = 255;  // first pixel pure red: R first in memory
  rgb.data[4] = 200;  // second pixel green
  ASSERT_TRUE(pv::save_image(dir() / "c.png", rgb.view()).ok());
  r = pv::load_image(dir() / "c.png");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.image.format, pc::PixelFormat::Rgb8);
  EXPECT_EQ(r.image, rgb);
}

TEST(ImageIo, BadFilesAreClearErrors) {
  auto r = pv::load_image(dir() / "missing.png");
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.error.message.find("no such file"), std::string::npos);
  { std::ofstream(dir() / "empty.png"); }
  r = pv::load_image(dir() / "empty.png");
  EXPECT_NE(r.error.message.find("empty"), std::string::npos) << r.error.message;
  { std::ofstream(dir() / "garbage.png") << "this is not a PNG"; }
  r = pv::load_image(dir() / "garbage.png");
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.error.message.find("garbage.png"), std::string::npos);
  r = pv::load_image(dir());
  EXPECT_NE(r.error.message.find("directory"), std::string::npos);
  EXPECT_FALSE(pv::save_image(dir() / "x.png", {}).ok());
}
