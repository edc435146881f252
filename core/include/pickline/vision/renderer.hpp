#pragma once
//! \file Renders belt-camera frames: a textured belt moving under fixed lighting (vignetting and a
//! gradient), the paper's five workpiece kinds with their Table 3 sizes, motion blur from the belt
//! speed over the exposure, sensor noise; or a checkerboard lying on the belt for calibration.
//! The camera simulator serves these frames over GigE Vision; the vision benchmark renders the same
//! frames in process. Deterministic: the same config, scene and frame index give the same pixels.

#include <cstdint>
#include <memory>
#include <vector>

#include "pickline/camera/calibration.hpp"
#include "pickline/camera/camera_model.hpp"
#include "pickline/camera/image.hpp"
#include "pickline/camera/scene.hpp"
#include "pickline/common/validation.hpp"

namespace pickline::vision {

//! The look of the simulated scene and sensor.
struct RenderConfig {
  camera::CameraModel camera;                         //!< size, pixel size, pose over the belt, fps
  camera::PixelFormat format{camera::PixelFormat::Mono8};  //!< output format (Mono16 for tests)
  std::uint64_t seed{1};           //!< belt texture, piece shading and noise
  double noise_sigma{2.0};         //!< sensor noise, standard deviation [DN], in [0, 50]
  double vignetting{0.30};         //!< brightness lost at the image corners [-], in [0, 0.9]
  double gradient{0.10};           //!< brightness change from the left to the right edge [-], in [-0.9, 0.9]
  double belt_brightness{30.0};    //!< mean grey of the belt [DN], in [0, 255]
  double belt_texture{6.0};        //!< amplitude of the belt's texture [DN], in [0, 100]
  double gain{1.0};                //!< overall gain [-], in (0, 10]

  [[nodiscard]] Validation validate() const;
};

//! A checkerboard lying still on the belt.
struct CheckerboardScene {
  camera::CheckerboardPattern pattern;  //!< inner corners and square size
  camera::BoardPose pose;               //!< where it lies (board frame, frames.hpp)
  double margin{10.0};                  //!< white border around the outer squares [mm], in [0, 1000]
};

class BeltRenderer {
 public:
  //! An invalid config makes every render return that error (config_error()).
  explicit BeltRenderer(RenderConfig config);
  ~BeltRenderer();
  BeltRenderer(const BeltRenderer&) = delete;
  BeltRenderer& operator=(const BeltRenderer&) = delete;

  [[nodiscard]] const Validation& config_error() const noexcept;
  [[nodiscard]] const RenderConfig& config() const noexcept;

  //! Renders the pieces (belt positions at mid-exposure) on the belt that has travelled
  //! `belt_travel` [mm], blurred over `exposure` [s] at `belt_speed` [mm/s], into `out` (size and
  //! format of the config). `frame_index` selects the noise.
  [[nodiscard]] Validation render(const std::vector<camera::ScenePiece>& pieces, double belt_travel, double belt_speed,
                                  double exposure, std::uint64_t frame_index, camera::MutableImageView out) const;
  //! Same into a new image.
  [[nodiscard]] camera::Image render(const std::vector<camera::ScenePiece>& pieces, double belt_travel,
                                     double belt_speed, double exposure, std::uint64_t frame_index) const;
  //! A checkerboard frame (no motion).
  [[nodiscard]] Validation render_checkerboard(const CheckerboardScene& board, std::uint64_t frame_index,
                                               camera::MutableImageView out) const;
  [[nodiscard]] camera::Image render_checkerboard(const CheckerboardScene& board, std::uint64_t frame_index) const;

 private:
  struct Private;
  std::unique_ptr<Private> d_;
};

//! The RGB albedo of each kind as rendered (for docs and tests): white, green, amber, red, blue.
[[nodiscard]] std::array<std::uint8_t, 3> rendered_color(sim::WorkpieceKind kind) noexcept;

}  // namespace pickline::vision
