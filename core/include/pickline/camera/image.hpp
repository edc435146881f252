#pragma once
//! \file Plain image buffers shared by acquisition, vision and the GUI (no OpenCV, no Qt).
//! Row-major, 8 bits per channel; RGB8 is R, G, B per pixel (GenICam's RGB8 / "RGB8Packed").

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "pickline/common/validation.hpp"

namespace pickline::camera {

//! Pixel formats an Image can hold. The vision pipeline processes Mono8 and Rgb8; Mono16 exists so
//! that frames of a 16-bit camera can be carried and refused with a clear error.
enum class PixelFormat {
  Mono8,   //!< one 8-bit grey value per pixel
  Rgb8,    //!< three 8-bit values R, G, B per pixel
  Mono16,  //!< one 16-bit grey value per pixel, little endian (not processed by the pipeline)
};

//! "Mono8", "RGB8", "Mono16" (GenICam names).
[[nodiscard]] std::string_view to_string(PixelFormat format) noexcept;
//! Inverse of to_string (also accepts "mono8", "rgb8", "mono16"); nullopt if unknown.
[[nodiscard]] std::optional<PixelFormat> pixel_format_from_string(std::string_view name) noexcept;
//! Bytes per pixel: 1, 3, 2.
[[nodiscard]] int bytes_per_pixel(PixelFormat format) noexcept;

//! A read-only view of pixels owned elsewhere (an Aravis buffer, a cv::Mat, a QImage, an Image).
struct ImageView {
  const std::uint8_t* data{nullptr};      //!< first byte of row 0
  int width{0};                           //!< [px]
  int height{0};                          //!< [px]
  std::size_t stride{0};                  //!< bytes from one row to the next, >= width * bytes_per_pixel
  PixelFormat format{PixelFormat::Mono8};  //!< layout of a pixel

  //! Checks pointer, size and stride; the message names the offending field and its range.
  [[nodiscard]] Validation validate() const;
  [[nodiscard]] bool empty() const noexcept { return data == nullptr || width <= 0 || height <= 0; }
};

//! A writable view (the renderer fills camera buffers in place).
struct MutableImageView {
  std::uint8_t* data{nullptr};            //!< first byte of row 0
  int width{0};                           //!< [px]
  int height{0};                          //!< [px]
  std::size_t stride{0};                  //!< bytes per row
  PixelFormat format{PixelFormat::Mono8};  //!< layout of a pixel

  [[nodiscard]] ImageView view() const noexcept { return {data, width, height, stride, format}; }
};

//! An owned, tightly packed image (stride = width * bytes_per_pixel).
struct Image {
  int width{0};                           //!< [px]
  int height{0};                          //!< [px]
  PixelFormat format{PixelFormat::Mono8};  //!< layout of a pixel
  std::vector<std::uint8_t> data;         //!< width * height * bytes_per_pixel bytes

  //! A zero-filled image of this size and format.
  [[nodiscard]] static Image zeros(int width, int height, PixelFormat format);
  [[nodiscard]] std::size_t stride() const noexcept {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(bytes_per_pixel(format));
  }
  [[nodiscard]] ImageView view() const noexcept { return {data.data(), width, height, stride(), format}; }
  [[nodiscard]] MutableImageView mutable_view() noexcept {
    return {data.data(), width, height, stride(), format};
  }
  [[nodiscard]] bool empty() const noexcept { return width <= 0 || height <= 0 || data.empty(); }
  bool operator==(const Image&) const = default;
};

//! A tightly packed copy of a view (an empty Image for an invalid view).
[[nodiscard]] Image copy_image(const ImageView& view);

}  // namespace pickline::camera
