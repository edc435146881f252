// pickline-cli predict / predict-batch: dynamic prediction of the picking position.
//
//   predict --effector X,Y --workpiece X,Y [--vc V] [--method proposed|ni|exhaustive]
//           [--vmax F --amax A --jmax J] [--vmax-z --amax-z --jmax-z] [--lup L --ldown L]
//           [--radius R] [--base X,Y --r-min R --r-max R --x-min X --x-max X]
//     prints one JSON object: reachable, reason, pick, t_total, t_up, t_level, t_down,
//     level_distance, part, interval, iterations, critical points and intervals. Unreachable is
//     a result (exit 0, "reachable": false); bad input is a usage error (exit 2) naming the option.
//   predict --cell FILE --effector X,Y --workpiece X,Y [flags]: the cell supplies limits, heights,
//     arc radius, v_c, the workspace annulus (kinematics::workspace) and the pick window.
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

#include "command_registry.hpp"
#include "csv_table.hpp"
#include "pickline/cell/cell.hpp"
#include "pickline/cell/cell_json.hpp"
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

// Prediction input from a cell: limits, heights, arc radius, belt speed, workspace annulus around
// the robot base and the pick window. Flags given as well override these values.
PredictionInput input_from_cell(const cell::Cell& c) {
  if (c.conveyor.direction != cell::BeltDirection::PositiveX)
    throw UsageError{"--cell: conveyor.direction must be +x for predict (the prediction assumes the belt moves "
                     "towards +x), got -x"};
  return cell::prediction_input(c, {}, {});
}

// The cell of --cell, or the built-in default cell when none is given.
cell::Cell cell_option(const std::string& file) {
  if (file.empty()) return cell::default_cell();
  cell::CellLoadResult loaded = cell::load_cell_file(file);
  if (!loaded.ok())
    throw UsageError{fmt::format("--cell: {}{}{}", loaded.error.field, loaded.error.field.empty() ? "" : ": ",
                                 loaded.error.message)};
  return std::move(loaded.cell);
}

void run_predict(const PredictOptions& o) {
  PredictionInput in = input_from_cell(cell_option(o.cell));
  in.effector = point_option("--effector", o.effector);
  in.workpiece = point_option("--workpiece", o.workpiece);
  if (!o.vc.empty()) in.conveyor_velocity = number_option("--vc", o.vc);
  const Method method = method_option("--method", o.method);
  if (!o.vmax.empty()) in.limits.level.max_velocity = number_option("--vmax", o.vmax);
  if (!o.amax.empty()) in.limits.level.max_acceleration = number_option("--amax", o.amax);
  if (!o.jmax.empty()) in.limits.level.max_jerk = number_option("--jmax", o.jmax);
  if (!o.vmax_z.empty() || !o.amax_z.empty() || !o.jmax_z.empty()) {
    motion::MotionLimits v = in.limits.level;
    if (!o.vmax_z.empty()) v.max_velocity = number_option("--vmax-z", o.vmax_z);
    if (!o.amax_z.empty()) v.max_acceleration = number_option("--amax-z", o.amax_z);
    if (!o.jmax_z.empty()) v.max_jerk = number_option("--jmax-z", o.jmax_z);
    in.limits.vertical = v;
  }
  if (!o.lup.empty()) in.up_height = number_option("--lup", o.lup);
  if (!o.ldown.empty()) in.down_height = number_option("--ldown", o.ldown);
  if (!o.radius.empty()) in.blend_radius = number_option("--radius", o.radius);
  if (!o.base.empty()) in.area.base = point_option("--base", o.base);
  if (!o.r_min.empty()) in.area.r_min = number_option("--r-min", o.r_min);
  if (!o.r_max.empty()) in.area.r_max = number_option("--r-max", o.r_max);
  if (!o.x_min.empty()) in.area.x_min = number_option("--x-min", o.x_min);
  if (!o.x_max.empty()) in.area.x_max = number_option("--x-max", o.x_max);
  const PredictionResult r = pick::predict(in, method);
  if (r.status == pick::PredictionStatus::InvalidInput)
    throw UsageError{predict_option_for_field(r.error.field) + ": " + r.error.message};
  std::cout << prediction_json(in, r).dump() << '\n';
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
  cmd->add_option("--effector", o->effector, "effector position E as X,Y [mm]")->required();
  cmd->add_option("--workpiece", o->workpiece, "current workpiece position D as X,Y [mm]")->required();
  cmd->add_option("--vc", o->vc, "conveyor velocity v_c along +X [mm/s] (default: the cell's, 100 in the built-in cell)");
  cmd->add_option("--method", o->method, "proposed | ni | exhaustive (default proposed)");
  cmd->add_option("--vmax", o->vmax, "level command velocity F [mm/s] (default: the cell's)");
  cmd->add_option("--amax", o->amax, "level max acceleration [mm/s^2] (default: the cell's)");
  cmd->add_option("--jmax", o->jmax, "level max jerk [mm/s^3] (default: the cell's)");
  cmd->add_option("--vmax-z", o->vmax_z, "vertical command velocity [mm/s] (default: level)");
  cmd->add_option("--amax-z", o->amax_z, "vertical max acceleration [mm/s^2] (default: level)");
  cmd->add_option("--jmax-z", o->jmax_z, "vertical max jerk [mm/s^3] (default: level)");
  cmd->add_option("--lup", o->lup, "up height L_up [mm] (default: the cell's)");
  cmd->add_option("--ldown", o->ldown, "down height L_down [mm] (default: the cell's)");
  cmd->add_option("--radius", o->radius, "corner arc radius r [mm] (default: the cell's)");
  cmd->add_option("--base", o->base, "robot base X,Y [mm] (default: the cell's)");
  cmd->add_option("--r-min", o->r_min, "inner workspace radius [mm] (default: from the cell's arm and joint limits)");
  cmd->add_option("--r-max", o->r_max, "outer workspace radius [mm] (default: from the cell's arm and joint limits)");
  cmd->add_option("--x-min", o->x_min, "upstream end of the pick window [mm] (default: the cell's)");
  cmd->add_option("--x-max", o->x_max, "downstream end of the pick window [mm] (default: the cell's)");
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
