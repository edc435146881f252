// The detector (detector.hpp): input checks, the working image, then steps 1-4.
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>

#include "detector_internal.hpp"
#include "opencv_image.hpp"

namespace pickline::vision {

Validation DetectorConfig::validate() const {
  if (auto v = check_range("threshold_sigma", threshold_sigma, 1.0, 100.0, "(-)"); !v.ok()) return v;
  if (auto v = check_range("min_contrast", min_contrast, 1.0, 255.0, "DN"); !v.ok()) return v;
  if (auto v = check_range("min_area_mm2", min_area_mm2, 0.0, 1e6, "mm^2"); !v.ok()) return v;
  if (auto v = check_range("min_area_fraction", min_area_fraction, 0.0, 1.0, "(-)"); !v.ok()) return v;
  if (background_cells < 8 || background_cells > 512)
    return Validation::invalid("background_cells",
                               fmt::format("background_cells must be in [8, 512], got {}", background_cells));
  if (background_degree < 0 || background_degree > 4)
    return Validation::invalid("background_degree",
                               fmt::format("background_degree must be in [0, 4], got {}", background_degree));
  if (auto v = check_range_open_low("size_sigma", size_sigma, 0.0, 2.0, "(-)"); !v.ok()) return v;
  if (auto v = check_range("min_confidence", min_confidence, 0.0, 1.0, "(-)"); !v.ok()) return v;
  if (auto v = check_range_open_low("ambiguity_ratio", ambiguity_ratio, 0.0, 1.0, "(-)"); !v.ok()) return v;
  if (edge_margin < 0 || edge_margin > 100)
    return Validation::invalid("edge_margin", fmt::format("edge_margin must be in [0, 100] px, got {}", edge_margin));
  return Validation::valid();
}

struct Detector::Private {
  DetectorConfig config;
  Validation error;
  std::optional<camera::Calibration> calibration;
  std::optional<camera::PixelMapping> mapping;
};

Detector::Detector(DetectorConfig config, std::optional<camera::Calibration> calibration)
    : d_(std::make_unique<Private>()) {
  d_->config = config;
  d_->error = config.validate();
  if (d_->error.ok() && calibration) {
    if (auto v = calibration->validate(); !v.ok()) d_->error = with_prefix("calibration.", v);
  }
  d_->calibration = std::move(calibration);
  if (d_->error.ok() && d_->calibration) d_->mapping.emplace(*d_->calibration);
}

Detector::~Detector() = default;
Detector::Detector(Detector&&) noexcept = default;
Detector& Detector::operator=(Detector&&) noexcept = default;

const Validation& Detector::config_error() const noexcept { return d_->error; }
const std::optional<camera::Calibration>& Detector::calibration() const noexcept { return d_->calibration; }

DetectResult Detector::detect(const camera::ImageView& image) const {
  const auto t0 = std::chrono::steady_clock::now();
  DetectResult r;
  r.width = image.width;
  r.height = image.height;
  if (!d_->error.ok()) {
    r.error = d_->error;
    return r;
  }
  if (auto v = image.validate(); !v.ok()) {
    r.error = with_prefix("image.", v);
    return r;
  }
  if (image.format != camera::PixelFormat::Mono8 && image.format != camera::PixelFormat::Rgb8) {
    r.error = Validation::invalid("image.format", fmt::format("unsupported pixel format {}: the detector takes Mono8 or RGB8",
                                                              camera::to_string(image.format)));
    return r;
  }
  if (d_->calibration && (image.width != d_->calibration->image_width || image.height != d_->calibration->image_height)) {
    r.error = Validation::invalid("image.size",
                                  fmt::format("image is {} x {} px but the calibration was made for {} x {} px",
                                              image.width, image.height, d_->calibration->image_width,
                                              d_->calibration->image_height));
    return r;
  }
  try {
    const cv::Mat full = detail::as_mat(image);
    // Working resolution for finding blobs: about 640 px across; measuring is at full resolution.
    const int scale = std::max(1, std::min(image.width, image.height) / 480);
    cv::Mat work;
    if (scale > 1)
      cv::resize(full, work, cv::Size(image.width / scale, image.height / scale), 0, 0, cv::INTER_AREA);
    else
      work = full;
    const auto model = detail::fit_background(work, d_->config.background_cells, d_->config.background_degree);
    const cv::Mat background = model.render(work.size());

    double min_area_full_px = d_->config.min_area_fraction * image.width * image.height;
    if (d_->mapping) {
      const auto J = d_->mapping->belt_jacobian({0.5 * image.width, 0.5 * image.height});
      const double det = std::abs(J[0] * J[3] - J[1] * J[2]);
      if (det > 0) min_area_full_px = d_->config.min_area_mm2 / det;
    }
    const auto seg = detail::segment(work, background, d_->config, min_area_full_px / (scale * scale));
    r.noise_sigma = seg.noise_sigma;
    r.threshold = seg.threshold;
    const bool color = image.format == camera::PixelFormat::Rgb8;
    for (const auto& blob : seg.blobs) {
      const auto m = detail::measure_blob(full, blob, scale, model, seg, d_->config);
      if (!m.valid || m.area < min_area_full_px) continue;
      camera::Detection det;
      detail::classify(m, color, d_->mapping, d_->config, det);
      r.detections.push_back(std::move(det));
    }
  } catch (const cv::Exception& e) {
    r.detections.clear();
    r.error = Validation::invalid("image", fmt::format("image processing failed: {}", e.what()));
  }
  std::sort(r.detections.begin(), r.detections.end(), [](const camera::Detection& a, const camera::Detection& b) {
    return a.centroid_px.u < b.centroid_px.u || (a.centroid_px.u == b.centroid_px.u && a.centroid_px.v < b.centroid_px.v);
  });
  r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace pickline::vision
