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
#include <memory>
#include <optional>
#include <string>

#include "cli_output.hpp"
#include "command_registry.hpp"
#include "csv_table.hpp"
#include "option_values.hpp"
#include "pickline/cell/cell.hpp"
#include "pickline/cell/cell_json.hpp"
#include "pickline/kinematics/scara.hpp"
#include "predict_common.hpp"

namespace pickline::cli {
namespace {

using pick::Method;
using pick::PredictionInput;
using pick::PredictionResult;

pick::Point2 point_value(std::string_view option, const std::string& text) {
  const XY p = point_option(option, text);
  return {p.x, p.y};
}

Method method_option(const std::string& option, const std::string& text) {
  const auto m = pick::method_from_string(text);
  if (!m)
    throw UsageError{fmt::format("{}: unknown method {} (proposed, ni or exhaustive)", option, quote_value(text))};
  return *m;
}

// Option texts as typed (nullopt: not given), converted by the strict parser of option_values.hpp.
struct PredictOptions {
  std::optional<std::string> effector, workpiece, vc, method;
  std::optional<std::string> vmax, amax, jmax, vmax_z, amax_z, jmax_z, lup, ldown, radius;
  std::optional<std::string> base, r_min, r_max, x_min, x_max;
  std::optional<std::string> cell;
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
cell::Cell cell_option(const std::optional<std::string>& file_option) {
  if (!file_option) return cell::default_cell();
  const std::string& file = *file_option;
  if (file.empty()) throw UsageError{"--cell: the file name is empty"};
  cell::CellLoadResult loaded = cell::load_cell_file(file);
  if (!loaded.ok())
    throw UsageError{fmt::format("--cell: {}{}{}", loaded.error.field, loaded.error.field.empty() ? "" : ": ",
                                 loaded.error.message)};
  return std::move(loaded.cell);
}

void run_predict(const PredictOptions& o) {
  // Every value is parsed before the cell is read, so a bad flag is reported as such.
  const pick::Point2 effector = point_value("--effector", *o.effector);
  const pick::Point2 workpiece = point_value("--workpiece", *o.workpiece);
  const Method method = method_option("--method", o.method.value_or("proposed"));
  auto real = [](const char* option, const std::optional<std::string>& text) -> std::optional<double> {
    if (!text) return std::nullopt;
    return real_option(option, *text);
  };
  const auto vc = real("--vc", o.vc);
  const auto vmax = real("--vmax", o.vmax), amax = real("--amax", o.amax), jmax = real("--jmax", o.jmax);
  const auto vmax_z = real("--vmax-z", o.vmax_z), amax_z = real("--amax-z", o.amax_z),
             jmax_z = real("--jmax-z", o.jmax_z);
  const auto lup = real("--lup", o.lup), ldown = real("--ldown", o.ldown), radius = real("--radius", o.radius);
  const auto r_min = real("--r-min", o.r_min), r_max = real("--r-max", o.r_max);
  const auto x_min = real("--x-min", o.x_min), x_max = real("--x-max", o.x_max);
  std::optional<pick::Point2> base;
  if (o.base) base = point_value("--base", *o.base);

  PredictionInput in = input_from_cell(cell_option(o.cell));
  in.effector = effector;
  in.workpiece = workpiece;
  if (vc) in.conveyor_velocity = *vc;
  if (vmax) in.limits.level.max_velocity = *vmax;
  if (amax) in.limits.level.max_acceleration = *amax;
  if (jmax) in.limits.level.max_jerk = *jmax;
  if (vmax_z || amax_z || jmax_z) {
    motion::MotionLimits v = in.limits.level;
    if (vmax_z) v.max_velocity = *vmax_z;
    if (amax_z) v.max_acceleration = *amax_z;
    if (jmax_z) v.max_jerk = *jmax_z;
    in.limits.vertical = v;
  }
  if (lup) in.up_height = *lup;
  if (ldown) in.down_height = *ldown;
  if (radius) in.blend_radius = *radius;
  if (base) in.area.base = *base;
  if (r_min) in.area.r_min = *r_min;
  if (r_max) in.area.r_max = *r_max;
  if (x_min) in.area.x_min = *x_min;
  if (x_max) in.area.x_max = *x_max;
  const PredictionResult r = pick::predict(in, method);
  if (r.status == pick::PredictionStatus::InvalidInput)
    throw UsageError{predict_option_for_field(r.error.field) + ": " + r.error.message};
  write_stdout(checked_dump(prediction_json(in, r)) + "\n");
}

// ---- predict-batch -------------------------------------------------------------------------

constexpr std::array<const char*, 16> kColumns = {"xe",   "ye",    "xd",     "yd",     "vc",    "vmax",
                                                  "amax", "jmax",  "lup",    "ldown",  "base_x", "base_y",
                                                  "r_min", "r_max", "x_min", "x_max"};

void run_predict_batch(const std::string& in_path, const std::string& out_path) {
  const CsvTable table = read_csv_file(in_path, "--in");
  const std::string source = "--in " + quote_value(in_path);
  std::array<std::size_t, kColumns.size()> col{};
  for (std::size_t k = 0; k < kColumns.size(); ++k) {
    const auto c = table.column(kColumns[k]);
    if (!c)
      throw UsageError{fmt::format(
          "{}: required column '{}' is missing (need xe,ye,xd,yd,vc,vmax,amax,jmax,lup,ldown,base_x,base_y,"
          "r_min,r_max,x_min,x_max)",
          source, kColumns[k])};
    col[k] = *c;
  }
  const auto method_col = table.column("method");
  const auto radius_col = table.column("radius");
  refuse_output_columns(table, {"reachable", "t_total", "t_up", "t_level", "t_down", "x_pick", "y_pick", "part",
                                "interval", "iterations", "error"},
                        source);

  std::string out;
  std::string line;
  for (std::size_t i = 0; i < table.header.size(); ++i) {
    if (i) line.push_back(',');
    append_csv_field(line, table.header[i]);
  }
  line += ",reachable,t_total,t_up,t_level,t_down,x_pick,y_pick,part,interval,iterations,error\n";
  out += line;

  for (std::size_t ri = 0; ri < table.rows.size(); ++ri) {
    const auto& row = table.rows[ri];
    line.clear();
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i) line.push_back(',');
      append_csv_field(line, row[i]);
    }
    auto field = [&](std::size_t c) { return std::string_view(row[c]); };
    std::array<double, kColumns.size()> v{};
    std::string error;
    for (std::size_t k = 0; k < kColumns.size() && error.empty(); ++k) {
      const RealParse x = csv_real(field(col[k]));
      if (!x.value) error = fmt::format("{}: {} {}", kColumns[k], quote_value(field(col[k])), x.problem);
      else v[k] = *x.value;
    }
    Method method = Method::Proposed;
    if (error.empty() && method_col && !field(*method_col).empty()) {
      const auto m = pick::method_from_string(field(*method_col));
      if (!m) error = fmt::format("method: unknown method {} (proposed, ni or exhaustive)", quote_value(field(*method_col)));
      else method = *m;
    }
    PredictionInput in;
    if (error.empty() && radius_col && !field(*radius_col).empty()) {
      const RealParse x = csv_real(field(*radius_col));
      if (!x.value) error = fmt::format("radius: {} {}", quote_value(field(*radius_col)), x.problem);
      else in.blend_radius = *x.value;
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
      const std::string where = fmt::format("row {} ", ri + 1);
      line += fmt::format(",true,{},{},{},{},{},{},{},{},{},", finite_text(r.t_total, where + "t_total"),
                          finite_text(r.t_up, where + "t_up"), finite_text(r.t_level, where + "t_level"),
                          finite_text(r.t_down, where + "t_down"), finite_text(r.pick_point.x, where + "x_pick"),
                          finite_text(r.pick_point.y, where + "y_pick"), motion::to_string(r.part), r.interval,
                          r.iterations);
    }
    line.push_back('\n');
    out += line;
  }

  write_output(out, out_path, "--out");
}

const CommandRegistration kPredict{[](CLI::App& root) {
  auto o = std::make_shared<PredictOptions>();
  auto* cmd = root.add_subcommand("predict", "Predict where and when the robot picks a moving workpiece (JSON)");
  add_text_option(cmd, "--effector", o->effector, "effector position E as X,Y [mm]")->required();
  add_text_option(cmd, "--workpiece", o->workpiece, "current workpiece position D as X,Y [mm]")->required();
  add_text_option(cmd, "--vc", o->vc, "conveyor velocity v_c along +X [mm/s] (default: the cell's, 100 in the built-in cell)");
  add_text_option(cmd, "--method", o->method, "proposed | ni | exhaustive (default proposed)");
  add_text_option(cmd, "--vmax", o->vmax, "level command velocity F [mm/s] (default: the cell's)");
  add_text_option(cmd, "--amax", o->amax, "level max acceleration [mm/s^2] (default: the cell's)");
  add_text_option(cmd, "--jmax", o->jmax, "level max jerk [mm/s^3] (default: the cell's)");
  add_text_option(cmd, "--vmax-z", o->vmax_z, "vertical command velocity [mm/s] (default: level)");
  add_text_option(cmd, "--amax-z", o->amax_z, "vertical max acceleration [mm/s^2] (default: level)");
  add_text_option(cmd, "--jmax-z", o->jmax_z, "vertical max jerk [mm/s^3] (default: level)");
  add_text_option(cmd, "--lup", o->lup, "up height L_up [mm] (default: the cell's)");
  add_text_option(cmd, "--ldown", o->ldown, "down height L_down [mm] (default: the cell's)");
  add_text_option(cmd, "--radius", o->radius, "corner arc radius r [mm] (default: the cell's)");
  add_text_option(cmd, "--base", o->base, "robot base X,Y [mm] (default: the cell's)");
  add_text_option(cmd, "--r-min", o->r_min, "inner workspace radius [mm] (default: from the cell's arm and joint limits)");
  add_text_option(cmd, "--r-max", o->r_max, "outer workspace radius [mm] (default: from the cell's arm and joint limits)");
  add_text_option(cmd, "--x-min", o->x_min, "upstream end of the pick window [mm] (default: the cell's)");
  add_text_option(cmd, "--x-max", o->x_max, "downstream end of the pick window [mm] (default: the cell's)");
  add_text_option(cmd, "--cell", o->cell,
                  "cell JSON: limits, heights, arc radius, belt speed, workspace and window from the cell "
                  "(default: the built-in default cell; flags given as well override it)");
  cmd->callback([o] { run_predict(*o); });

  auto in = std::make_shared<std::optional<std::string>>();
  auto out = std::make_shared<std::optional<std::string>>();
  auto* batch = root.add_subcommand("predict-batch", "Predict the pick for every row of a CSV file");
  add_text_option(batch, "--in", *in, "input CSV (xe,ye,xd,yd,vc,vmax,amax,jmax,lup,ldown,base_x,base_y,r_min,r_max,"
                                 "x_min,x_max[,method][,radius])")
      ->required();
  add_text_option(batch, "--out", *out, "output CSV (default: standard output)");
  batch->callback([in, out] { run_predict_batch(in->value_or(""), path_option("--out", *out)); });
}};

}  // namespace
}  // namespace pickline::cli
