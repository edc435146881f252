#include "vision_common.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "command_registry.hpp"
#include "csv_table.hpp"
#include "pickline/camera/calibration_json.hpp"
#include "pickline/camera/frames.hpp"
#include "pickline/camera/workpiece_geometry.hpp"
#include "pickline/cell/cell_json.hpp"

namespace pickline::cli {

CellWithCalibration load_cell_with_calibration(const std::string& path) {
  CellWithCalibration out;
  if (path.empty()) {
    out.cell = cell::default_cell();
    return out;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError{fmt::format("--cell: cannot read cell file '{}'", path)};
  std::stringstream ss;
  ss << in.rdbuf();
  // The cell reader itself reads /camera/calibration (with its JSON pointers in the errors).
  const auto loaded = cell::parse_cell_json(ss.str());
  if (!loaded.ok()) throw UsageError{fmt::format("--cell: {}: {}", path, loaded.error.message)};
  out.cell = loaded.cell;
  out.calibration = loaded.cell.camera.calibration;
  return out;
}

camera::Calibration load_calibration_option(const std::string& path) {
  const auto r = camera::load_calibration_file(path);
  if (!r.ok()) throw UsageError{"--calib: " + r.error.message};
  return r.calibration;
}

camera::BoardPose parse_board_pose(const std::string& text, const std::string& option) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto d = parse_double(item);
    if (!d || !std::isfinite(*d))
      throw UsageError{fmt::format("{}: '{}' is not a number (expected X,Y,ANGLE_DEG in mm, mm, deg)", option, item)};
    v.push_back(*d);
  }
  if (v.size() != 3)
    throw UsageError{fmt::format("{}: expected X,Y,ANGLE_DEG (belt frame, mm, mm, deg), got '{}'", option, text)};
  if (std::abs(v[2]) > 180.0) throw UsageError{fmt::format("{}: angle must be in [-180, 180] deg, got {}", option, v[2])};
  return {v[0], v[1], v[2] * std::numbers::pi / 180.0};
}

nlohmann::ordered_json detection_json(const camera::Detection& d, const cell::Cell* cell, bool contour) {
  // Rounded through decimal text so that the JSON prints the short decimal (320.018, not
  // 320.01800000000003); q is 10^-k.
  auto round_to = [](double v, double q) {
    const int digits = static_cast<int>(std::lround(-std::log10(q)));
    const double r = std::stod(fmt::format("{:.{}f}", v, digits));
    return r == 0.0 ? 0.0 : r;
  };
  nlohmann::ordered_json j;
  j["kind"] = std::string(camera::kind_name(d.kind));
  j["shape"] = std::string(camera::to_string(d.shape));
  j["partial"] = d.partial;
  j["confidence"] = round_to(d.confidence, 0.001);
  if (d.calibrated) {
    j["x_mm"] = round_to(d.position.x, 0.001);
    j["y_mm"] = round_to(d.position.y, 0.001);
    j["angle_deg"] = round_to(d.angle * 180.0 / std::numbers::pi, 0.01);
    j["area_mm2"] = round_to(d.area_mm2, 0.01);
    j["length_mm"] = round_to(d.length_mm, 0.01);
    j["width_mm"] = round_to(d.width_mm, 0.01);
    if (cell != nullptr) {
      const auto c = camera::belt_to_cell(cell->conveyor, d.position);
      j["x_cell_mm"] = round_to(c.x, 0.001);
      j["y_cell_mm"] = round_to(c.y, 0.001);
    }
  } else {
    j["angle_deg"] = round_to(d.angle_px * 180.0 / std::numbers::pi, 0.01);
  }
  j["x_px"] = round_to(d.centroid_px.u, 0.001);
  j["y_px"] = round_to(d.centroid_px.v, 0.001);
  j["area_px"] = round_to(d.area_px, 0.1);
  if (contour) {
    nlohmann::ordered_json pts = nlohmann::ordered_json::array();
    for (const auto& p : d.contour) pts.push_back({round_to(p.u, 0.01), round_to(p.v, 0.01)});
    j["contour_px"] = pts;
  }
  return j;
}

}  // namespace pickline::cli
