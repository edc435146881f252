// Image files through OpenCV's imgcodecs (image_io.hpp).
#include "pickline/vision/image_io.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <fmt/format.h>

#include <system_error>

#include "opencv_image.hpp"

namespace pickline::vision {

ImageLoadResult load_image(const std::filesystem::path& path) {
  ImageLoadResult r;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    r.error = Validation::invalid("image", fmt::format("cannot read image '{}': no such file", path.string()));
    return r;
  }
  if (std::filesystem::is_directory(path, ec)) {
    r.error = Validation::invalid("image", fmt::format("cannot read image '{}': it is a directory", path.string()));
    return r;
  }
  if (std::filesystem::file_size(path, ec) == 0) {
    r.error = Validation::invalid("image", fmt::format("cannot read image '{}': the file is empty", path.string()));
    return r;
  }
  cv::Mat m;
  try {
    m = cv::imread(path.string(), cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
  } catch (const cv::Exception& e) {
    r.error = Validation::invalid("image", fmt::format("cannot read image '{}': {}", path.string(), e.what()));
    return r;
  }
  if (m.empty()) {
    r.error = Validation::invalid(
        "image", fmt::format("cannot read image '{}': not an image format OpenCV can decode (PNG, JPEG, BMP, TIFF, PNM, ...)",
                             path.string()));
    return r;
  }
  if (m.depth() != CV_8U) {
    // 16-bit (or float) files: scale to 8 bits with the depth's full range.
    const double scale = m.depth() == CV_16U ? 1.0 / 257.0 : (m.depth() == CV_32F || m.depth() == CV_64F ? 255.0 : 1.0);
    cv::Mat m8;
    m.convertTo(m8, CV_8U, scale);
    m = m8;
  }
  cv::Mat out;
  camera::PixelFormat format = camera::PixelFormat::Mono8;
  switch (m.channels()) {
    case 1:
      out = m;
      break;
    case 3:
      cv::cvtColor(m, out, cv::COLOR_BGR2RGB);
      format = camera::PixelFormat::Rgb8;
      break;
    case 4:
      cv::cvtColor(m, out, cv::COLOR_BGRA2RGB);
      format = camera::PixelFormat::Rgb8;
      break;
    default:
      r.error = Validation::invalid("image", fmt::format("cannot use image '{}': {} channels (supported: 1, 3, 4)",
                                                         path.string(), m.channels()));
      return r;
  }
  if (!out.isContinuous()) out = out.clone();
  r.image = camera::copy_image({out.data, out.cols, out.rows, out.step[0], format});
  return r;
}

Validation save_image(const std::filesystem::path& path, const camera::ImageView& image) {
  if (auto v = image.validate(); !v.ok()) return v;
  cv::Mat m = detail::as_mat(image);
  cv::Mat bgr;
  if (image.format == camera::PixelFormat::Rgb8) {
    cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
    m = bgr;
  }
  try {
    if (!cv::imwrite(path.string(), m))
      return Validation::invalid("image", fmt::format("cannot write image '{}'", path.string()));
  } catch (const cv::Exception& e) {
    return Validation::invalid("image", fmt::format("cannot write image '{}': {}", path.string(), e.what()));
  }
  return Validation::valid();
}

}  // namespace pickline::vision
