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
//   predict ... --door sequential|blended [--start-height H --end-height H]: the door-path model
//     (default: the cell's /heights/door) and the pick move's arch heights (default: the cell's
//     /heights/pick_arch), each in (0, top height] (start: the pick move's rise above E, end: its
//     descent onto the workpiece); blended only.
//   predict ... --path-samples FILE.csv: writes t,x,y,z,speed of the whole door path (E -> pick
//     point) at the cell's T_s (/strategy/sample_period) and at its end: cell frame, z relative
//     to the pick surface (conveyor surface_z), speed = 3D speed [mm/s]. An unreachable workpiece
//     has no door path: the file then holds the header only ("path_samples" in the JSON says so).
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
#include <utility>
#include <vector>

#include "cli_output.hpp"
#include "command_registry.hpp"
#include "csv_table.hpp"
#include "option_values.hpp"
#include "pickline/cell/cell.hpp"
#include "pickline/cell/cell_fields.hpp"
#include "pickline/cell/cell_json.hpp"
#include "pickline/cell/pick_problem.hpp"
#include "pickline/kinematics/scara.hpp"
#include "pickline/path/blended_door_path.hpp"
#include "pickline/path/door_path.hpp"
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
  std::optional<std::string> door, start_height, end_height, path_samples;
};

// The cell of --cell, or the built-in default cell when none is given.
cell::Cell cell_option(const std::optional<std::string>& file_option) {
  if (!file_option) return cell::default_cell();
  const std::string& file = *file_option;
  if (file.empty()) throw UsageError{"--cell: the file name is empty"};
  cell::CellLoadResult loaded = cell::load_cell_file(file);
  // The message names the file and the pointer (cell_json.hpp).
  if (!loaded.ok()) throw UsageError{"--cell: " + loaded.error.message};
  return std::move(loaded.cell);
}

// E as X,Y or X,Y,Z [mm], cell frame (each number read by the strict parser); Z defaults to the
// first place point's z (where the simulation's robot starts).
struct EffectorValue {
  double x{0.0};
  double y{0.0};
  std::optional<double> z;
};
EffectorValue effector_value(const std::string& text) {
  const auto first = text.find(',');
  const auto second = first == std::string::npos ? std::string::npos : text.find(',', first + 1);
  if (second == std::string::npos) {
    const XY p = point_option("--effector", text);
    return {p.x, p.y, std::nullopt};
  }
  if (text.find(',', second + 1) != std::string::npos)
    throw UsageError{fmt::format("--effector: expected X,Y or X,Y,Z in mm, got {}", quote_value(text))};
  const std::string_view parts[3] = {std::string_view(text).substr(0, first),
                                     std::string_view(text).substr(first + 1, second - first - 1),
                                     std::string_view(text).substr(second + 1)};
  double v[3]{};
  for (int i = 0; i < 3; ++i) {
    const RealParse r = parse_real(parts[i]);
    if (!r.value)
      throw UsageError{fmt::format("--effector: {} of {} {}", "XYZ"[i], quote_value(text), r.problem)};
    v[i] = *r.value;
  }
  return {v[0], v[1], v[2]};
}

// The options that set a value of the cell (they override the cell's; an error names the option
// and the cell's JSON pointer). --lup, --ldown, --r-min and --r-max set the prediction problem
// instead: the pick move's heights and the workspace radii are derived, not cell values.
struct CellOption {
  const char* option;
  std::optional<std::string> PredictOptions::*text;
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

// --path-samples: the door path that executes the prediction, in the cell frame (from E, cell
// frame, to the pick point), sampled at the cell's T_s and at its end; z relative to the pick
// surface. Returns the number of rows written (0 for an unreachable workpiece: header only).
std::size_t write_path_samples(const cell::Cell& c, const cell::CellPoint& e, const PredictionInput& in,
                               const PredictionResult& r, const std::string& file) {
  std::string out = "t,x,y,z,speed\n";
  std::size_t rows = 0;
  if (r.reachable) {
    const cell::CellPoint pick = cell::pick_point_in_cell(c, r);
    const double period = c.strategy.sample_period;
    const double surface = c.conveyor.surface_z;
    auto row = [&](double t, double x, double y, double z, double speed) {
      out += fmt::format("{},{},{},{},{}\n", finite_text(t, "a sample time", 12), finite_text(x, "a sample x", 12),
                         finite_text(y, "a sample y", 12), finite_text(z - surface, "a sample z", 12),
                         finite_text(speed, "a sample speed", 12));
      ++rows;
    };
    auto too_many = [&](double duration) {
      return UsageError{fmt::format("--path-samples: the door path lasts {} s: at /strategy/sample_period = {} s "
                                    "that is more samples than the limit of {}",
                                    format_value(duration), format_value(period), motion::kMaxSamples)};
    };
    if (in.door == path::DoorKind::Blended) {
      path::BlendedDoorInput b;
      b.start = {e.x, e.y, e.z};
      b.target_x = pick.x;
      b.target_y = pick.y;
      b.up_height = in.up_height;
      b.down_height = in.down_height;
      b.arch = in.arch;
      b.limits = in.limits;
      const path::BlendedDoorResult plan = path::plan_blended_door_path(b);
      if (!plan.ok()) throw UsageError{"--path-samples: " + plan.error.message};
      const auto samples = plan.path.sample(period);
      if (samples.empty()) throw too_many(plan.path.times.t_total);
      for (const auto& s : samples) row(s.t, s.x, s.y, s.z, s.speed);
    } else {
      const path::DoorPathResult plan = path::plan_door_path(path::door_move_input(
          {e.x, e.y, e.z}, pick.x, pick.y, in.up_height, in.down_height, in.blend_radius, in.limits));
      if (!plan.ok()) throw UsageError{"--path-samples: " + plan.error.message};
      const auto samples = plan.path.sample(period);
      if (samples.empty()) throw too_many(plan.path.times.t_total);
      for (const auto& s : samples) row(s.t, s.x, s.y, s.z, s.speed);
    }
  }
  write_output(out, file, "--path-samples");
  return rows;
}

void run_predict(const PredictOptions& o) {
  // Every flag is parsed before the cell is read, so a bad flag is reported as such.
  const EffectorValue e = effector_value(*o.effector);
  const pick::Point2 d = point_value("--workpiece", *o.workpiece);
  const Method method = method_option("--method", o.method.value_or("proposed"));
  auto real = [](const char* option, const std::optional<std::string>& text) -> std::optional<double> {
    if (!text) return std::nullopt;
    return real_option(option, *text);
  };
  std::array<std::optional<double>, kCellOptions.size()> cell_values;
  for (std::size_t i = 0; i < kCellOptions.size(); ++i)
    cell_values[i] = real(kCellOptions[i].option, o.*kCellOptions[i].text);
  std::optional<pick::Point2> base;
  if (o.base) base = point_value("--base", *o.base);
  const auto x_min = real("--x-min", o.x_min), x_max = real("--x-max", o.x_max);
  const auto lup = real("--lup", o.lup), ldown = real("--ldown", o.ldown);
  const auto r_min = real("--r-min", o.r_min), r_max = real("--r-max", o.r_max);
  std::optional<path::DoorKind> door;
  if (o.door) {
    door = path::door_kind_from_string(*o.door);
    if (!door) throw UsageError{fmt::format("--door: unknown door model {} (sequential or blended)", quote_value(*o.door))};
  }
  const auto start_height = real("--start-height", o.start_height);
  const auto end_height = real("--end-height", o.end_height);
  const std::string samples_path = o.path_samples ? path_option("--path-samples", o.path_samples) : std::string();

  cell::Cell c = cell_option(o.cell);
  if (door) c.heights.door = *door;
  if ((start_height || end_height) && c.heights.door != path::DoorKind::Blended)
    throw UsageError{fmt::format("{}: arch heights need the blended door (--door blended, or a cell with "
                                 "/heights/door \"blended\"); the door is sequential",
                                 start_height ? "--start-height" : "--end-height")};
  std::vector<std::pair<std::string, std::string>> given;  // pointer -> option
  for (std::size_t i = 0; i < kCellOptions.size(); ++i) {
    const CellOption& f = kCellOptions[i];
    if (!cell_values[i]) continue;
    if (std::string_view(f.pointer).starts_with("/heights/vertical_limits") && !c.heights.vertical_limits)
      c.heights.vertical_limits = c.motion;  // the unset vertical limits follow the level ones
    cell::find_cell_field(f.pointer)->set(c, 0, *cell_values[i]);
    given.emplace_back(f.pointer, f.option);
  }
  if (base) {
    c.robot.base.x = base->x;
    c.robot.base.y = base->y;
    given.emplace_back("/robot/base/x", "--base");
    given.emplace_back("/robot/base/y", "--base");
  }
  if (x_min) {
    c.pick_window.x_min = *x_min;
    given.emplace_back("/pick_window/x_min", "--x-min");
  }
  if (x_max) {
    c.pick_window.x_max = *x_max;
    given.emplace_back("/pick_window/x_max", "--x-max");
  }
  const cell::EffectorState effector{{e.x, e.y, e.z.value_or(c.output.place_points.front().z)}, std::nullopt};
  const cell::WorkpieceState workpiece{{d.x, d.y, c.conveyor.surface_z}};

  // --r-min / --r-max replace the arm (below): the level move's start is then checked by the
  // prediction against the given circle, not against the cell's arm here.
  const bool own_annulus = r_min.has_value() || r_max.has_value();
  if (Validation v = cell::validate_pick_problem(c, effector, workpiece);
      !v.ok() && !(own_annulus && v.field == "effector")) {
    std::string option = v.field == "effector" || v.field.starts_with("effector.") ? "--effector"
                         : v.field == "workpiece" || v.field.starts_with("workpiece.") ? "--workpiece"
                                                                                        : "";
    for (const auto& [pointer, opt] : given)
      if (v.field == pointer) option = opt;
    // A cell rule broken by a combination (--base moving the place points out of reach): every
    // given flag is named, the cell's pointer stays in the message.
    if (option.empty() && !given.empty()) {
      for (const auto& [pointer, opt] : given)
        if (option.find(opt) == std::string::npos) option += (option.empty() ? "" : ", ") + opt;
      if (o.cell) option += ", --cell";
    }
    if (option.empty() && o.cell) option = "--cell";
    throw UsageError{with_option(std::move(v), option).message};
  }
  PredictionInput in = cell::prediction_input(c, effector, workpiece);
  if (lup) in.up_height = *lup;
  if (ldown) in.down_height = *ldown;
  if (r_min) in.area.r_min = *r_min;
  if (r_max) in.area.r_max = *r_max;
  // A workspace annulus given by hand replaces the cell's arm: the level-move rule then checks the
  // given inner circle only (the arm's q2 limits would put the cell's circle back).
  if (own_annulus) in.arm.reset();
  if (in.door == path::DoorKind::Blended) {
    // The arch heights of the pick move: (0, top height] above E (start) and the workpiece (end).
    // The cell's are clamped to the move's rise (cell::pick_move_arch); a flag must fit.
    auto arch_flag = [](const char* option, double value, double top, const char* what) {
      if (!(value > 0.0 && value <= top))
        throw UsageError{fmt::format("{}: the {} must be in (0, {}] mm (the pick move's top height {}), got {}",
                                     option, what, format_value(top),
                                     std::string_view(option) == "--start-height" ? "above E" : "above the belt",
                                     format_value(value))};
      return value;
    };
    if (start_height) in.arch.start_height = arch_flag("--start-height", *start_height, in.up_height, "start height");
    if (end_height) in.arch.end_height = arch_flag("--end-height", *end_height, in.down_height, "end height");
    in.arch.start_height = std::min(in.arch.start_height, in.up_height);  // --lup below the cell's arch
    in.arch.end_height = std::min(in.arch.end_height, in.down_height);
  }
  const PredictionResult r = pick::predict(in, method);
  if (r.status == pick::PredictionStatus::InvalidInput)
    throw UsageError{with_option(r.error, predict_option_for_field(r.error.field)).message};
  nlohmann::json j = prediction_json(in, r, &c);
  j["door"] = path::to_string(in.door);
  if (in.door == path::DoorKind::Blended)
    j["arch"] = {{"start_height", in.arch.start_height}, {"end_height", in.arch.end_height}};
  if (o.path_samples) {
    const std::size_t rows = write_path_samples(c, effector.position, in, r, samples_path);
    j["path_samples"] = {{"file", samples_path}, {"samples", rows}, {"period", c.strategy.sample_period}};
  }
  write_stdout(checked_dump(j) + "\n");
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
  add_text_option(cmd, "--effector", o->effector,
                  "effector position E as X,Y or X,Y,Z [mm], cell frame (Z default: the first place point's z)")
      ->required();
  add_text_option(cmd, "--workpiece", o->workpiece, "current workpiece position D as X,Y [mm], cell frame")->required();
  add_text_option(cmd, "--vc", o->vc, "conveyor speed v_c [mm/s], sets /conveyor/speed (default: the cell's, 100 in the built-in cell)");
  add_text_option(cmd, "--method", o->method, "proposed | ni | exhaustive (default proposed)");
  add_text_option(cmd, "--vmax", o->vmax, "level command velocity F [mm/s] (default: the cell's)");
  add_text_option(cmd, "--amax", o->amax, "level max acceleration [mm/s^2] (default: the cell's)");
  add_text_option(cmd, "--jmax", o->jmax, "level max jerk [mm/s^3] (default: the cell's)");
  add_text_option(cmd, "--vmax-z", o->vmax_z, "vertical command velocity [mm/s] (default: level)");
  add_text_option(cmd, "--amax-z", o->amax_z, "vertical max acceleration [mm/s^2] (default: level)");
  add_text_option(cmd, "--jmax-z", o->jmax_z, "vertical max jerk [mm/s^3] (default: level)");
  add_text_option(cmd, "--lup", o->lup, "up height of the pick move [mm] (default: from the cell, L_down + surface_z - z of E)");
  add_text_option(cmd, "--ldown", o->ldown, "down height of the pick move [mm] (default: the cell's L_down)");
  add_text_option(cmd, "--radius", o->radius, "corner arc radius r [mm] (default: the cell's)");
  add_text_option(cmd, "--base", o->base, "robot base X,Y [mm], cell frame (default: the cell's)");
  add_text_option(cmd, "--r-min", o->r_min,
                  "inner workspace radius [mm] (default: from the cell's arm and joint limits; given, it "
                  "replaces the arm's q1/q2 check of the level move)");
  add_text_option(cmd, "--r-max", o->r_max, "outer workspace radius [mm] (default: from the cell's arm and joint limits)");
  add_text_option(cmd, "--x-min", o->x_min, "smaller-x end of the pick window [mm], cell frame (default: the cell's)");
  add_text_option(cmd, "--x-max", o->x_max, "larger-x end of the pick window [mm], cell frame (default: the cell's)");
  add_text_option(cmd, "--cell", o->cell,
                  "cell JSON: limits, heights, arc radius, belt speed, workspace and window from the cell "
                  "(default: the built-in default cell; flags given as well override it)");
  add_text_option(cmd, "--door", o->door,
                  "door-path model: sequential (the paper's eq. (1)) or blended (Jump with arch heights) "
                  "(default: the cell's /heights/door)");
  add_text_option(cmd, "--start-height", o->start_height,
                  "blended door: rise above E before the level motion may begin [mm], in (0, top height] "
                  "(default: the cell's /heights/pick_arch/start_height)");
  add_text_option(cmd, "--end-height", o->end_height,
                  "blended door: height above the workpiece the level motion ends at [mm], in (0, top height] "
                  "(default: the cell's /heights/pick_arch/end_height)");
  add_text_option(cmd, "--path-samples", o->path_samples,
                  "write t,x,y,z,speed of the door path at the cell's T_s to FILE.csv (cell frame, z relative "
                  "to the pick surface)");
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
