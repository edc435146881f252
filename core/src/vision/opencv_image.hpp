#pragma once
// Private to pickline_vision: wrapping plain image views as cv::Mat headers (no copy).
#include <opencv2/core.hpp>

#include "pickline/camera/image.hpp"

namespace pickline::vision::detail {

inline int cv_type(camera::PixelFormat format) {
  switch (format) {
    case camera::PixelFormat::Mono8:
      return CV_8UC1;
    case camera::PixelFormat::Rgb8:
      return CV_8UC3;
    case camera::PixelFormat::Mono16:
      return CV_16UC1;
  }
  return CV_8UC1;
}

// A read-only header on the view's pixels (callers never write through it).
inline cv::Mat as_mat(const camera::ImageView& v) {
  return cv::Mat(v.height, v.width, cv_type(v.format), const_cast<std::uint8_t*>(v.data), v.stride);
}

inline cv::Mat as_mat(const camera::MutableImageView& v) {
  return cv::Mat(v.height, v.width, cv_type(v.format), v.data, v.stride);
}

}  // namespace pickline::vision::detail
