// Plain image buffers: pixel-format names, view validation, copies.
#include "pickline/camera/image.hpp"

#include <fmt/format.h>

#include <cstring>

namespace pickline::camera {

std::string_view to_string(PixelFormat format) noexcept {
  switch (format) {
    case PixelFormat::Mono8:
      return "Mono8";
    case PixelFormat::Rgb8:
      return "RGB8";
    case PixelFormat::Mono16:
      return "Mono16";
  }
  return "Mono8";
}

std::optional<PixelFormat> pixel_format_from_string(std::string_view name) noexcept {
  if (name == "Mono8" || name == "mono8") return PixelFormat::Mono8;
  if (name == "RGB8" || name == "rgb8") return PixelFormat::Rgb8;
  if (name == "Mono16" || name == "mono16") return PixelFormat::Mono16;
  return std::nullopt;
}

int bytes_per_pixel(PixelFormat format) noexcept {
  switch (format) {
    case PixelFormat::Mono8:
      return 1;
    case PixelFormat::Rgb8:
      return 3;
    case PixelFormat::Mono16:
      return 2;
  }
  return 1;
}

Validation ImageView::validate() const {
  if (width <= 0 || height <= 0 || width > 100000 || height > 100000)
    return Validation::invalid("size", fmt::format("image size must be in [1, 100000] x [1, 100000] px, got {} x {}",
                                                   width, height));
  if (data == nullptr) return Validation::invalid("data", "image has no pixel data");
  const auto row = static_cast<std::size_t>(width) * static_cast<std::size_t>(bytes_per_pixel(format));
  if (stride < row)
    return Validation::invalid("stride", fmt::format("image stride must be >= {} bytes ({} px x {} bytes), got {}",
                                                     row, width, bytes_per_pixel(format), stride));
  return Validation::valid();
}

Image Image::zeros(int width, int height, PixelFormat format) {
  Image image;
  image.width = width;
  image.height = height;
  image.format = format;
  image.data.assign(image.stride() * static_cast<std::size_t>(height > 0 ? height : 0), 0);
  return image;
}

Image copy_image(const ImageView& view) {
  if (!view.validate().ok()) return {};
  Image image = Image::zeros(view.width, view.height, view.format);
  const std::size_t row = image.stride();
  for (int r = 0; r < view.height; ++r)
    std::memcpy(image.data.data() + row * static_cast<std::size_t>(r),
                view.data + view.stride * static_cast<std::size_t>(r), row);
  return image;
}

}  // namespace pickline::camera
