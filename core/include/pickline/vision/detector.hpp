#pragma once
//! \file Workpiece detection and classification in one frame (docs/vision.md, "Detection").
//! One path for every image: a robust smooth model of the belt's brightness (lighting and belt
//! colour) is fitted to the frame itself, pixels that differ from it by more than a multiple of
//! the frame's own noise level are foreground, each blob is measured at full resolution (sub-pixel
//! centroid from the 50 % edge, outline, shape features, mean colour) and classified: colour
//! frames by colour and shape, mono frames by shape and size (size needs a calibration). No
//! threshold depends on a particular belt texture or on the camera simulator.

#include <memory>
#include <optional>
#include <vector>

#include "pickline/camera/calibration.hpp"
#include "pickline/camera/detection.hpp"
#include "pickline/camera/image.hpp"
#include "pickline/common/validation.hpp"

namespace pickline::vision {

//! Detector settings (defaults are the documented ones; none is tuned to one belt).
struct DetectorConfig {
  double threshold_sigma{6.0};   //!< foreground threshold in robust standard deviations of the residual [-], in [1, 100]
  double min_contrast{12.0};     //!< the threshold is never below this [DN], in [1, 255]
  double min_area_mm2{80.0};     //!< smaller blobs are ignored (with a calibration) [mm^2], in [0, 1e6]
  double min_area_fraction{2e-4};  //!< without a calibration: blobs below this share of the image are ignored [-], in [0, 1]
  int background_cells{48};      //!< cells across the width for the background model, in [8, 512]
  int background_degree{3};      //!< degree of the background polynomial, in [0, 4]
  double size_sigma{0.10};       //!< spread of ln(area / expected area) accepted for a kind [-], in (0, 2]
  double min_confidence{0.35};   //!< below this the kind is "unknown" [-], in [0, 1]
  double ambiguity_ratio{0.8};   //!< second-best / best score at or above this: "unknown" [-], in (0, 1]
  int edge_margin{1};            //!< a blob this close to the frame edge is partial [px], in [0, 100]

  [[nodiscard]] Validation validate() const;
};

//! Result of one detect() call.
struct DetectResult {
  Validation error;   //!< bad input (unsupported format, size against the calibration, ...), else empty
  int width{0};       //!< frame width [px]
  int height{0};      //!< frame height [px]
  double ms{0.0};     //!< processing time of this call [ms]
  double noise_sigma{0.0};  //!< robust standard deviation of the belt residual [DN]
  double threshold{0.0};    //!< foreground threshold used [DN]
  std::vector<camera::Detection> detections;  //!< left to right, top to bottom by centroid
  [[nodiscard]] bool ok() const noexcept { return error.ok(); }
};

class Detector {
 public:
  //! With a calibration the detections carry belt positions and sizes, and the frame must have the
  //! calibration's size.
  explicit Detector(DetectorConfig config = {}, std::optional<camera::Calibration> calibration = std::nullopt);
  ~Detector();
  Detector(Detector&&) noexcept;
  Detector& operator=(Detector&&) noexcept;

  [[nodiscard]] const Validation& config_error() const noexcept;
  [[nodiscard]] const std::optional<camera::Calibration>& calibration() const noexcept;
  //! Detects and classifies the workpieces in a Mono8 or RGB8 frame. Never throws.
  [[nodiscard]] DetectResult detect(const camera::ImageView& image) const;

 private:
  struct Private;
  std::unique_ptr<Private> d_;
};

}  // namespace pickline::vision
