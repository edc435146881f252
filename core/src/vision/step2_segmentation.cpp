// Detector step 2: foreground = pixels that differ from the fitted belt by more than
// threshold_sigma robust standard deviations of the frame's own residual (never less than
// min_contrast); small specks removed by an opening; blobs are the external contours.
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "detector_internal.hpp"

namespace pickline::vision::detail {

Segmentation segment(const cv::Mat& work, const cv::Mat& background, const DetectorConfig& config,
                     double min_area_work_px) {
  Segmentation s;
  cv::Mat diff;
  cv::absdiff(work, background, diff);
  if (diff.channels() == 3) {
    std::vector<cv::Mat> ch;
    cv::split(diff, ch);
    cv::max(ch[0], ch[1], s.residual);
    cv::max(s.residual, ch[2], s.residual);
  } else {
    s.residual = diff;
  }
  // Median of the residual from its histogram; for the belt (most pixels) the residual is |noise +
  // texture|, whose median is 0.6745 sigma for a normal spread.
  std::array<int, 256> hist{};
  for (int r = 0; r < s.residual.rows; ++r) {
    const auto* p = s.residual.ptr<std::uint8_t>(r);
    for (int c = 0; c < s.residual.cols; ++c) ++hist[p[c]];
  }
  const long total = static_cast<long>(s.residual.total());
  long acc = 0;
  int median = 0;
  for (; median < 256; ++median) {
    acc += hist[static_cast<std::size_t>(median)];
    if (2 * acc >= total) break;
  }
  s.noise_sigma = std::max(0.5, (median + 0.5) / 0.6745);
  s.threshold = std::max(config.threshold_sigma * s.noise_sigma, config.min_contrast);

  cv::Mat mask;
  cv::threshold(s.residual, mask, s.threshold, 255, cv::THRESH_BINARY);
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  for (auto& c : contours)
    if (cv::contourArea(c) >= min_area_work_px) s.blobs.push_back(std::move(c));
  return s;
}

}  // namespace pickline::vision::detail
