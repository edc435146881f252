// pickline-cli predict / predict-batch: dynamic prediction of the picking position.
//
//   predict --effector X,Y --workpiece X,Y [--vc V] [--method proposed|ni|exhaustive]
//           [--vmax F --amax A --jmax J] [--vmax-z --amax-z --jmax-z] [--lup L --ldown L]
//           [--radius R] [--base X,Y --r-min R --r-max R --x-min X --x-max X]
//     prints one JSON object: reachable, reason, pick, t_total, t_up, t_level, t_down,
//     level_distance, part, interval, iterations, critical points and intervals. Unreachable is
//     a result (exit 0, "reachable": false); bad input is a usage error (exit 2) naming the option.
//   predict --cell FILE --effector X,Y[,Z] --workpiece X,Y [flags]: the cell supplies limits,
//     heights, arc radius, v_c, the workspace annulus (kinematics::workspace) and the pick window;
//     the problem is the one mapping of cell/pick_problem.hpp (either belt direction, any base
//     pose). Without --cell the built-in default cell is the cell. E, D, --base and the window are
//     cell-frame coordinates; pick, critical points and intervals are printed in the cell frame.
//   predict-batch --in FILE.csv [--out FILE.csv]
//     columns xe,ye,xd,yd,vc,vmax,amax,jmax,lup,ldown,base_x,base_y,r_min,r_max,x_min,x_max in
//     any order, optional method (default proposed) and radius; other columns passed through.
//     Appends reachable,t_total,t_up,t_level,t_down,x_pick,y_pick,part,interval,iterations,error.
//     A bad row gets its reason in error; the run goes on.
#include <fmt/format.h>

#include <array>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "command_registry.hpp"
#include "csv_table.hpp"
#include "pickline/cell/cell.hpp"
#include "pickline/cell/cell_fields.hpp"
#include "pickline/cell/cell_json.hpp"
#include "pickline/cell/pick_problem.hpp"
#include "pickline/kinematics/scara.hpp"
#include "predict_common.hpp"

namespace pickline::cli {
namespace {

using pick::Method;
using pick::PredictionInput;
using pick::PredictionResult;

double number_option(const std::string& option, const std::string& text) {
  const auto v = parse_double(text);
  if (!v) throw UsageError{fmt::format("{}: '{}' is not a number", option, text)};
  return *v;
}

pick::Point2 point_option(const std::string& option, const std::string& text) {
  const auto comma = text.find(',');
  if (comma == std::string::npos)
    throw UsageError{fmt::format("{}: expected X,Y in mm, got '{}'", option, text)};
  const auto x = parse_double(std::string_view(text).substr(0, comma));
  const auto y = parse_double(std::string_view(text).substr(comma + 1));
  if (!x || !y) throw UsageError{fmt::format("{}: expected X,Y in mm, got '{}'", option, text)};
  return {*x, *y};
}

Method method_option(const std::string& option, const std::string& text) {
  const auto m = pick::method_from_string(text);
  if (!m) throw UsageError{fmt::format("{}: unknown method '{}' (proposed, ni or exhaustive)", option, text)};
  return *m;
}

struct PredictOptions {
  std::string effector, workpiece, vc, method{"proposed"};
  std::string vmax, amax, jmax, vmax_z, amax_z, jmax_z, lup, ldown, radius;
  std::string base, r_min, r_max, x_min, x_max;
  std::string cell;
};

// The cell of --cell, or the built-in default cell when none is given.
cell::Cell cell_option(const std::string& file) {
  if (file.empty()) return cell::default_cell();
  cell::CellLoadResult loaded = cell::load_cell_file(file);
  // The message names the file and the pointer (cell_json.hpp).
  if (!loaded.ok()) throw UsageError{"--cell: " + loaded.error.message};
  return std::move(loaded.cell);
}

// E as X,Y or X,Y,Z [mm], cell frame; Z defaults to the first place point's z (where the
// simulation's robot starts).
cell::CellPoint effector_option(const std::string& text, const cell::Cell& c) {
  const auto first = text.find(',');
  const auto second = first == std::string::npos ? std::string::npos : text.find(',', first + 1);
  if (second == std::string::npos) {
    const pick::Point2 p = point_option("--effector", text);
    return {p.x, p.y, c.output.place_points.front().z};
  }
  const auto x = parse_double(std::string_view(text).substr(0, first));
  const auto y = parse_double(std::string_view(text).substr(first + 1, second - first - 1));
  const auto z = parse_double(std::string_view(text).substr(second + 1));
  if (!x || !y || !z) throw UsageError{fmt::format("--effector: expected X,Y or X,Y,Z in mm, got '{}'", text)};
  return {*x, *y, *z};
}

// The options that set a value of the cell (they override the cell's; an error names the option
// and the cell's JSON pointer). --lup, --ldown, --r-min and --r-max set the prediction problem
// instead: the pick move's heights and the workspace radii are derived, not cell values.
struct CellOption {
  const char* option;
  std::string PredictOptions::*text;
  const char* pointer;
};
constexpr std::array<CellOption, 8> kCellOptions{{
    {"--vc", &PredictOptions::vc, "/conveyor/speed"},
    {"--vmax", &PredictOptions::vmax, "/motion/max_velocity"},
    {"--amax", &PredictOptions::amax, "/motion/max_acceleration"},
    {"--jmax", &PredictOptions::jmax, "/motion/max_jerk"},
    {"--vmax-z", &PredictOptions::vmax_z, "/heights/vertical_limits/max_velocity"},
    {"--amax-z", &PredictOptions::amax_z, "/heights/vertical_limits/max_acceleration"},
    {"--jmax-z", &PredictOptions::jmax_z, "/heights/vertical_limits/max_jerk"},
    {"--radius", &PredictOptions::radius, "/heights/arc_radius"},
}};

void run_predict(const PredictOptions& o) {
  cell::Cell c = cell_option(o.cell);
  const Method method = method_option("--method", o.method);
  std::vector<std::pair<std::string, std::string>> given;  // pointer -> option
  for (const CellOption& f : kCellOptions) {
    const std::string& text = o.*f.text;
    if (text.empty()) continue;
    const double v = number_option(f.option, text);
    if (std::string_view(f.pointer).starts_with("/heights/vertical_limits") && !c.heights.vertical_limits)
      c.heights.vertical_limits = c.motion;  // the unset vertical limits follow the level ones
    cell::find_cell_field(f.pointer)->set(c, 0, v);
    given.emplace_back(f.pointer, f.option);
  }
  if (!o.base.empty()) {
    const pick::Point2 b = point_option("--base", o.base);
    c.robot.base.x = b.x;
    c.robot.base.y = b.y;
    given.emplace_back("/robot/base/x", "--base");
    given.emplace_back("/robot/base/y", "--base");
  }
  if (!o.x_min.empty()) {
    c.pick_window.x_min = number_option("--x-min", o.x_min);
    given.emplace_back("/pick_window/x_min", "--x-min");
  }
  if (!o.x_max.empty()) {
    c.pick_window.x_max = number_option("--x-max", o.x_max);
    given.emplace_back("/pick_window/x_max", "--x-max");
  }
  const cell::EffectorState effector{effector_option(o.effector, c)};
  const pick::Point2 d = point_option("--workpiece", o.workpiece);
  const cell::WorkpieceState workpiece{{d.x, d.y, c.conveyor.surface_z}};

  if (Validation v = cell::validate_pick_problem(c, effector, workpiece); !v.ok()) {
    std::string option = v.field.starts_with("effector.")    ? "--effector"
                         : v.field.starts_with("workpiece.") ? "--workpiece"
                                                             : "";
    for (const auto& [pointer, opt] : given)
      if (v.field == pointer) option = opt;
    if (option.empty() && !o.cell.empty()) option = "--cell";
    throw UsageError{with_option(std::move(v), option).message};
  }
  PredictionInput in = cell::prediction_input(c, effector, workpiece);
  if (!o.lup.empty()) in.up_height = number_option("--lup", o.lup);
  if (!o.ldown.empty()) in.down_height = number_option("--ldown", o.ldown);
  if (!o.r_min.empty()) in.area.r_min = number_option("--r-min", o.r_min);
  if (!o.r_max.empty()) in.area.r_max = number_option("--r-max", o.r_max);
  const PredictionResult r = pick::predict(in, method);
  if (r.status == pick::PredictionStatus::InvalidInput)
    throw UsageError{with_option(r.error, predict_option_for_field(r.error.field)).message};
  std::cout << prediction_json(in, r, &c).dump() << '\n';
}

// ---- predict-batch -------------------------------------------------------------------------

constexpr std::array<const char*, 16> kColumns = {"xe",   "ye",    "xd",     "yd",     "vc",    "vmax",
                                                  "amax", "jmax",  "lup",    "ldown",  "base_x", "base_y",
                                                  "r_min", "r_max", "x_min", "x_max"};

std::string number_text(double v) { return fmt::format("{}", v); }

void run_predict_batch(const std::string& in_path, const std::string& out_path) {
  const CsvTable table = read_csv_file(in_path, "--in");
  std::array<std::size_t, kColumns.size()> col{};
  for (std::size_t k = 0; k < kColumns.size(); ++k) {
    const auto c = table.column(kColumns[k]);
    if (!c)
      throw UsageError{fmt::format(
          "--in: required column '{}' is missing (need xe,ye,xd,yd,vc,vmax,amax,jmax,lup,ldown,base_x,base_y,"
          "r_min,r_max,x_min,x_max)",
          kColumns[k])};
    col[k] = *c;
  }
  const auto method_col = table.column("method");
  const auto radius_col = table.column("radius");

  std::string out;
  std::string line;
  for (std::size_t i = 0; i < table.header.size(); ++i) {
    if (i) line.push_back(',');
    append_csv_field(line, table.header[i]);
  }
  line += table.header.empty() ? "" : ",";
  line += "reachable,t_total,t_up,t_level,t_down,x_pick,y_pick,part,interval,iterations,error\n";
  out += line;

  for (const auto& row : table.rows) {
    line.clear();
    for (std::size_t i = 0; i < table.header.size(); ++i) {
      if (i) line.push_back(',');
      if (i < row.size()) append_csv_field(line, row[i]);
    }
    auto field = [&](std::size_t c) { return c < row.size() ? std::string_view(row[c]) : std::string_view(); };
    std::array<double, kColumns.size()> v{};
    std::string error;
    for (std::size_t k = 0; k < kColumns.size() && error.empty(); ++k) {
      const auto x = parse_double(field(col[k]));
      if (!x) error = fmt::format("{}: '{}' is not a number", kColumns[k], field(col[k]));
      else v[k] = *x;
    }
    Method method = Method::Proposed;
    if (error.empty() && method_col && !field(*method_col).empty()) {
      const auto m = pick::method_from_string(field(*method_col));
      if (!m) error = fmt::format("method: unknown method '{}' (proposed, ni or exhaustive)", field(*method_col));
      else method = *m;
    }
    PredictionInput in;
    if (error.empty() && radius_col && !field(*radius_col).empty()) {
      const auto x = parse_double(field(*radius_col));
      if (!x) error = fmt::format("radius: '{}' is not a number", field(*radius_col));
      else in.blend_radius = *x;
    }
    PredictionResult r;
    if (error.empty()) {
      in.effector = {v[0], v[1]};
      in.workpiece = {v[2], v[3]};
      in.conveyor_velocity = v[4];
      in.limits.level = {v[5], v[6], v[7]};
      in.up_height = v[8];
      in.down_height = v[9];
      in.area.base = {v[10], v[11]};
      in.area.r_min = v[12];
      in.area.r_max = v[13];
      in.area.x_min = v[14];
      in.area.x_max = v[15];
      r = pick::predict(in, method);
      if (r.status == pick::PredictionStatus::InvalidInput)
        error = predict_column_for_field(r.error.field) + ": " + r.error.message;
    }
    if (!error.empty()) {
      line += ",,,,,,,,,,,";
      append_csv_field(line, error);
    } else if (!r.reachable) {
      line += fmt::format(",false,,,,,,,,{},{},", r.interval, r.iterations);
      append_csv_field(line, r.reason());
    } else {
      line += fmt::format(",true,{},{},{},{},{},{},{},{},{},", number_text(r.t_total), number_text(r.t_up),
                          number_text(r.t_level), number_text(r.t_down), number_text(r.pick_point.x),
                          number_text(r.pick_point.y), motion::to_string(r.part), r.interval, r.iterations);
    }
    line.push_back('\n');
    out += line;
  }

  write_output(out, out_path, "--out");
}

const CommandRegistration kPredict{[](CLI::App& root) {
  auto o = std::make_shared<PredictOptions>();
  auto* cmd = root.add_subcommand("predict", "Predict where and when the robot picks a moving workpiece (JSON)");
  cmd->add_option("--effector", o->effector,
                  "effector position E as X,Y or X,Y,Z [mm], cell frame (Z default: the first place point's z)")
      ->required();
  cmd->add_option("--workpiece", o->workpiece, "current workpiece position D as X,Y [mm], cell frame")->required();
  cmd->add_option("--vc", o->vc, "conveyor speed v_c [mm/s], sets /conveyor/speed (default: the cell's, 100 in the built-in cell)");
  cmd->add_option("--method", o->method, "proposed | ni | exhaustive (default proposed)");
  cmd->add_option("--vmax", o->vmax, "level command velocity F [mm/s] (default: the cell's)");
  cmd->add_option("--amax", o->amax, "level max acceleration [mm/s^2] (default: the cell's)");
  cmd->add_option("--jmax", o->jmax, "level max jerk [mm/s^3] (default: the cell's)");
  cmd->add_option("--vmax-z", o->vmax_z, "vertical command velocity [mm/s] (default: level)");
  cmd->add_option("--amax-z", o->amax_z, "vertical max acceleration [mm/s^2] (default: level)");
  cmd->add_option("--jmax-z", o->jmax_z, "vertical max jerk [mm/s^3] (default: level)");
  cmd->add_option("--lup", o->lup, "up height of the pick move [mm] (default: from the cell, L_down + surface_z - z of E)");
  cmd->add_option("--ldown", o->ldown, "down height of the pick move [mm] (default: the cell's L_down)");
  cmd->add_option("--radius", o->radius, "corner arc radius r [mm] (default: the cell's)");
  cmd->add_option("--base", o->base, "robot base X,Y [mm], cell frame (default: the cell's)");
  cmd->add_option("--r-min", o->r_min, "inner workspace radius [mm] (default: from the cell's arm and joint limits)");
  cmd->add_option("--r-max", o->r_max, "outer workspace radius [mm] (default: from the cell's arm and joint limits)");
  cmd->add_option("--x-min", o->x_min, "smaller-x end of the pick window [mm], cell frame (default: the cell's)");
  cmd->add_option("--x-max", o->x_max, "larger-x end of the pick window [mm], cell frame (default: the cell's)");
  cmd->add_option("--cell", o->cell,
                  "cell JSON: limits, heights, arc radius, belt speed, workspace and window from the cell "
                  "(default: the built-in default cell; flags given as well override it)");
  cmd->callback([o] { run_predict(*o); });

  auto in = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto* batch = root.add_subcommand("predict-batch", "Predict the pick for every row of a CSV file");
  batch->add_option("--in", *in, "input CSV (xe,ye,xd,yd,vc,vmax,amax,jmax,lup,ldown,base_x,base_y,r_min,r_max,"
                                 "x_min,x_max[,method][,radius])")
      ->required();
  batch->add_option("--out", *out, "output CSV (default: standard output)");
  batch->callback([in, out] { run_predict_batch(*in, *out); });
}};

}  // namespace
}  // namespace pickline::cli
