#pragma once
//! \file Reading and writing image files (OpenCV's imgcodecs behind a plain interface). Grey files
//! load as Mono8, colour files as RGB8 (an alpha channel is dropped, 16-bit files are scaled to 8).

#include <filesystem>

#include "pickline/camera/image.hpp"
#include "pickline/common/validation.hpp"

namespace pickline::vision {

//! Result of load_image().
struct ImageLoadResult {
  camera::Image image;  //!< the pixels when ok()
  Validation error;     //!< field "image" and a message naming the file when not ok
  [[nodiscard]] bool ok() const noexcept { return error.ok(); }
};

//! Loads a PNG, JPEG, BMP, TIFF, PGM/PPM, ... file. A missing, empty or unreadable file is an
//! error naming the path.
[[nodiscard]] ImageLoadResult load_image(const std::filesystem::path& path);
//! Writes Mono8 or RGB8 pixels (the format follows the extension, e.g. .png). Mono16 is written as
//! a 16-bit PNG/TIFF.
[[nodiscard]] Validation save_image(const std::filesystem::path& path, const camera::ImageView& image);

}  // namespace pickline::vision
