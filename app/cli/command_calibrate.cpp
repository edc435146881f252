// `pickline-cli calibrate`: checkerboard calibration from one image (homography pixel -> board mm)
// or several (lens model first); JSON on stdout, the calibration file with --out, and into a cell
// file's /camera/calibration with --cell (every other member of that file kept as it is).
#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <memory>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "pickline/camera/calibration_json.hpp"
#include "pickline/camera/cell_calibration.hpp"
#include "pickline/cell/cell_json.hpp"
#include "pickline/common/atomic_file.hpp"
#include "pickline/vision/calibrate.hpp"
#include "pickline/vision/image_io.hpp"
#include "vision_common.hpp"

namespace pickline::cli {
namespace {

struct CalibrateOptions {
  std::vector<std::string> images;
  std::string pattern;
  double square{0.0};
  std::string out;
  std::string cell;
  std::string board_pose{"0,0,0"};
  bool corners{false};
};

camera::CheckerboardPattern parse_pattern(const std::string& text, double square) {
  static const std::regex re(R"(^\s*(\d+)\s*[xX]\s*(\d+)\s*$)");
  std::smatch m;
  if (!std::regex_match(text, m, re))
    throw UsageError{fmt::format("--pattern: expected COLSxROWS inner corners (e.g. 9x6), got '{}'", text)};
  camera::CheckerboardPattern p;
  p.cols = std::stoi(m[1].str());
  p.rows = std::stoi(m[2].str());
  p.square = square;
  if (auto v = p.validate(); !v.ok()) {
    const std::string option = v.field == "pattern/square" ? "--square" : "--pattern";
    throw UsageError{option + ": " + v.message};
  }
  return p;
}

// --cell FILE: its JSON and the cell, checked to be a cell file before anything is calibrated.
struct TargetCell {
  nlohmann::ordered_json json;
  cell::Cell cell;
};

TargetCell read_target_cell(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError{fmt::format("--cell: cannot read cell file '{}'", path)};
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const auto loaded = cell::parse_cell_json(text);
  if (!loaded.ok()) throw UsageError{fmt::format("--cell: {}: {}", path, loaded.error.message)};
  return {nlohmann::ordered_json::parse(text), loaded.cell};  // valid JSON: the cell reader accepted it
}

// Puts the calibration at /camera/calibration of the cell file (replacing one that is there),
// keeps every other member (the GUI's /workbench too), checks the result reads back as a cell
// with this calibration, and replaces the file atomically.
void write_into_cell(const std::string& path, nlohmann::ordered_json j, const camera::Calibration& c) {
  j["camera"]["calibration"] = nlohmann::ordered_json::parse(camera::to_json_object_text(c));
  const std::string text = j.dump(2) + "\n";
  const auto back = cell::parse_cell_json(text);
  if (!back.ok() || back.cell.camera.calibration != c)
    throw CommandFailure{fmt::format("--cell: {}: the calibrated cell does not read back: {}", path,
                                     back.ok() ? std::string("the calibration differs") : back.error.message)};
  const WriteResult written = write_file_atomic(path, text);
  if (!written.ok()) throw CommandFailure{fmt::format("--cell: {}: {}", path, written.message)};
}

void run_calibrate(const CalibrateOptions& o) {
  std::optional<TargetCell> target_cell;
  if (!o.cell.empty()) target_cell = read_target_cell(o.cell);
  vision::CalibrationOptions options;
  options.pattern = parse_pattern(o.pattern, o.square);
  options.board_pose = parse_board_pose(o.board_pose, "--board-pose");
  std::vector<camera::Image> images;
  std::vector<vision::CalibrationView> views;
  for (const auto& path : o.images) {
    auto loaded = vision::load_image(path);
    if (!loaded.ok()) throw UsageError{"--image: " + loaded.error.message};
    images.push_back(std::move(loaded.image));
  }
  for (std::size_t i = 0; i < images.size(); ++i) views.push_back({o.images[i], images[i].view()});
  const auto r = vision::calibrate(views, options);
  if (!r.ok()) {
    const bool usage = r.status == vision::CalibrationStatus::InvalidInput ||
                       r.status == vision::CalibrationStatus::InconsistentSize ||
                       r.status == vision::CalibrationStatus::TooFewViews;
    const std::string text = fmt::format("--image: {} ({})", r.error.message, vision::to_string(r.status));
    if (usage) throw UsageError{text};
    throw CommandFailure{text};
  }
  const auto& c = r.calibration;
  // The cell takes only a calibration of its camera's image size (the GUI's "Apply to cell" runs
  // the same check); refused before anything is written.
  if (target_cell)
    if (const auto v = camera::check_cell_calibration(target_cell->cell, c); !v.ok())
      throw UsageError{fmt::format("--cell: {}: {}", o.cell, v.message)};
  if (!o.out.empty()) {
    if (auto v = camera::save_calibration_file(c, o.out); !v.ok()) throw UsageError{"--out: " + v.message};
  }
  if (target_cell) write_into_cell(o.cell, std::move(target_cell->json), c);
  nlohmann::ordered_json j;
  j["status"] = "ok";
  j["views"] = c.views;
  j["image"] = {{"width", c.image_width}, {"height", c.image_height}};
  j["pattern"] = {{"cols", c.pattern.cols}, {"rows", c.pattern.rows}, {"square_mm", c.pattern.square}};
  j["homography"] = c.homography;
  if (c.lens) {
    j["lens"] = {{"fx", c.lens->fx}, {"fy", c.lens->fy}, {"cx", c.lens->cx}, {"cy", c.lens->cy},
                 {"distortion", c.lens->distortion}};
  } else {
    j["lens"] = nullptr;
  }
  j["board_pose"] = {{"x_mm", c.board_pose.x}, {"y_mm", c.board_pose.y},
                     {"angle_deg", c.board_pose.angle * 180.0 / 3.14159265358979323846}};
  j["rms_px"] = c.rms_px;
  j["rms_mm"] = c.rms_mm;
  nlohmann::ordered_json per_view = nlohmann::ordered_json::array();
  for (const auto& v : r.views) {
    nlohmann::ordered_json pv;
    pv["image"] = v.name;
    pv["corners"] = v.corners.size();
    pv["rms_px"] = v.rms_px;
    if (o.corners) {
      nlohmann::ordered_json pts = nlohmann::ordered_json::array();
      for (const auto& p : v.corners) pts.push_back({p.u, p.v});
      pv["corners_px"] = pts;
    }
    per_view.push_back(pv);
  }
  j["per_view"] = per_view;
  if (!o.out.empty()) j["out"] = o.out;
  if (!o.cell.empty()) j["cell"] = o.cell;
  fmt::print("{}\n", j.dump(2));
}

const CommandRegistration kCalibrate{[](CLI::App& root) {
  auto o = std::make_shared<CalibrateOptions>();
  auto* cmd = root.add_subcommand("calibrate", "Camera calibration from checkerboard images (JSON; --out writes the file)");
  cmd->add_option("--image", o->images,
                  "checkerboard image; repeat for several views (the first is the reference view on the belt)")
      ->required();
  cmd->add_option("--pattern", o->pattern, "inner corners as COLSxROWS, e.g. 9x6")->required();
  cmd->add_option("--square", o->square, "square size [mm]")->required();
  cmd->add_option("--out", o->out, "write the calibration file (JSON) here");
  cmd->add_option("--cell", o->cell,
                  "write the calibration into this cell file's /camera/calibration (the rest of the file is kept)");
  cmd->add_option("--board-pose", o->board_pose,
                  "where the reference board lies on the belt: X,Y,ANGLE_DEG (belt frame; default 0,0,0)");
  cmd->add_flag("--corners", o->corners, "also print the corners found in each view [px]");
  cmd->callback([o] { run_calibrate(*o); });
}};

}  // namespace
}  // namespace pickline::cli
