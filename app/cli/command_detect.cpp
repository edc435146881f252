// `pickline-cli detect`: workpieces in one image (JSON). With --calib (or a cell file holding a
// calibration) positions and sizes in the belt frame [mm]; with --cell also in the cell frame.
#include <fmt/format.h>

#include <memory>
#include <string>

#include "command_registry.hpp"
#include "pickline/vision/detector.hpp"
#include "pickline/vision/image_io.hpp"
#include "vision_common.hpp"

namespace pickline::cli {
namespace {

struct DetectOptions {
  std::string image;
  std::string calib;
  std::string cell;
  bool contours{false};
};

void run_detect(const DetectOptions& o) {
  std::optional<CellWithCalibration> cell;
  if (!o.cell.empty()) cell = load_cell_with_calibration(o.cell);
  std::optional<camera::Calibration> calibration;
  if (!o.calib.empty()) calibration = load_calibration_option(o.calib);
  else if (cell && cell->calibration) calibration = cell->calibration;

  const auto loaded = vision::load_image(o.image);
  if (!loaded.ok()) throw UsageError{"--image: " + loaded.error.message};
  const vision::Detector detector({}, calibration);
  if (!detector.config_error().ok()) throw UsageError{"--calib: " + detector.config_error().message};
  const auto r = detector.detect(loaded.image.view());
  if (!r.ok()) {
    if (r.error.field == "image.size")
      throw UsageError{fmt::format("--image: {}: {} (--calib {})", o.image, r.error.message,
                                   o.calib.empty() ? o.cell : o.calib)};
    throw UsageError{fmt::format("--image: {}: {}", o.image, r.error.message)};
  }
  nlohmann::ordered_json dets = nlohmann::ordered_json::array();
  for (const auto& d : r.detections) dets.push_back(detection_json(d, cell ? &cell->cell : nullptr, o.contours));
  nlohmann::ordered_json j;
  j["detections"] = dets;
  j["frame"] = {{"width", r.width},
                {"height", r.height},
                {"ms", r.ms},
                {"format", std::string(camera::to_string(loaded.image.format))},
                {"calibrated", calibration.has_value()},
                {"angle_frame", calibration ? "belt" : "image"},
                {"noise_sigma", r.noise_sigma},
                {"threshold", r.threshold}};
  fmt::print("{}\n", j.dump(2));
}

const CommandRegistration kDetect{[](CLI::App& root) {
  auto o = std::make_shared<DetectOptions>();
  auto* cmd = root.add_subcommand("detect", "Detect and classify the workpieces in an image (JSON)");
  cmd->add_option("--image", o->image, "image file (PNG, JPEG, BMP, TIFF, PNM)")->required();
  cmd->add_option("--calib", o->calib, "calibration file from `calibrate --out` (positions in mm)");
  cmd->add_option("--cell", o->cell, "cell file: cell-frame positions, and its /camera/calibration when present");
  cmd->add_flag("--contours", o->contours, "add each outline [px]");
  cmd->callback([o] { run_detect(*o); });
}};

}  // namespace
}  // namespace pickline::cli
