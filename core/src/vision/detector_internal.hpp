#pragma once
// Private to pickline_vision: the steps of the detector (detector.hpp) and what they hand on.
#include <opencv2/core.hpp>

#include <array>
#include <optional>
#include <vector>

#include "pickline/camera/calibration.hpp"
#include "pickline/camera/detection.hpp"
#include "pickline/vision/detector.hpp"

namespace pickline::vision::detail {

// Step 1: the belt's brightness as a smooth polynomial surface per channel, fitted robustly to
// cell means of the working image (pieces are outliers and are trimmed away).
struct BackgroundModel {
  int degree{3};
  int channels{1};
  double width{1.0}, height{1.0};  // working-image size the coordinates are normalised by [px]
  std::vector<std::array<double, 15>> coefficients;  // per channel, terms by degree (see terms())
  // Value of channel c at working-image pixel (u, v).
  [[nodiscard]] double at(int c, double u, double v) const;
  // The model rendered at working resolution (CV_8UC1 / CV_8UC3).
  [[nodiscard]] cv::Mat render(cv::Size size) const;
  // The model over a rectangle of the full-resolution image (scale = full / working), CV_32FC(channels).
  [[nodiscard]] cv::Mat render_full(cv::Rect roi, double scale) const;
};
[[nodiscard]] BackgroundModel fit_background(const cv::Mat& work, int cells_across, int degree);

// Step 2: residual against the model, noise level, threshold, blobs at working resolution.
struct Segmentation {
  cv::Mat residual;  // CV_8UC1, max over channels of |work - background|
  double noise_sigma{0.0};
  double threshold{0.0};
  std::vector<std::vector<cv::Point>> blobs;  // external contours at working resolution
};
[[nodiscard]] Segmentation segment(const cv::Mat& work, const cv::Mat& background, const DetectorConfig& config,
                                   double min_area_work_px);

// Step 3: one blob measured at full resolution.
struct BlobMeasure {
  bool valid{false};
  bool partial{false};
  double area{0.0};           // soft area [px^2]
  double cu{0.0}, cv{0.0};    // centroid [px]
  double mu20{0.0}, mu11{0.0}, mu02{0.0};  // central second moments [px^2]
  std::vector<cv::Point2f> contour;         // full-resolution outline at the 50 % level
  std::vector<cv::Point2f> polygon;         // the outline simplified to within ~1.5 px
  double rect_long{0.0}, rect_short{0.0};   // minimum-area rectangle sides [px]
  double rect_fill{0.0};                    // area / rectangle area
  double circle_fill{0.0};                  // area / enclosing-circle area
  double triangle_fill{0.0};                // area / enclosing-triangle area
  double contrast{0.0};                     // median residual of the blob [DN]
  std::array<double, 3> color{};            // mean R, G, B (mono: grey in all three) [DN]
  std::array<double, 3> background{};       // belt colour under the blob [DN]
};
[[nodiscard]] BlobMeasure measure_blob(const cv::Mat& full, const std::vector<cv::Point>& blob_work, double scale,
                                       const BackgroundModel& model, const Segmentation& seg,
                                       const DetectorConfig& config);

// Step 4: shape class, kind and confidence; angles in the image and the belt frame.
void classify(const BlobMeasure& m, bool color, const std::optional<camera::PixelMapping>& mapping,
              const DetectorConfig& config, camera::Detection& out);

}  // namespace pickline::vision::detail
