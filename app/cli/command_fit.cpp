// `pickline-cli fit RECORDING [--cell FILE] [--write-cell OUT.json] [--rest-tolerance MM]
// [--min-moves N]`: planned versus executed motion from a `run --record` recording (issue 10,
// section 4; docs/limit-fit.md).
//
// The Dobot feedback of the recording (link `dobot.feedback`, every packet's TimeStamp and
// ToolVectorActual) is cut into level and vertical moves (core motion/limit_fit.hpp); each move is
// compared with the plan of the cell's limits, and the controller's effective (F, a_max, J_max) are
// fitted per axis. Prints one JSON object. --write-cell writes the cell with the identified level
// limits in /motion (and the vertical ones in /heights/vertical_limits when the cell has that
// member); a limit no move reached keeps the cell's value and is named on stderr.
// Exit 0: fitted; 1: no usable feedback or too few moves for the level fit; 2: usage.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli_output.hpp"
#include "command_registry.hpp"
#include "option_values.hpp"
#include "pickline/cell/cell_json.hpp"
#include "pickline/common/atomic_file.hpp"
#include "pickline/motion/limit_fit.hpp"
#include "pickline/record/feedback_samples.hpp"
#include "pickline/record/recording.hpp"
#include "sim_common.hpp"

namespace pickline::cli {
namespace {

using nlohmann::ordered_json;

struct FitOptions {
  std::string file;
  std::optional<std::string> cell_path;
  std::optional<std::string> write_cell;
  std::optional<std::string> rest_tolerance_text;
  std::optional<std::string> min_moves_text;
};

ordered_json limitJson(const motion::FittedLimit& f, double planned) {
  ordered_json j;
  j["identifiability"] = std::string(motion::to_string(f.identifiability));
  if (f.identifiability == motion::Identifiability::Identified) {
    j["value"] = f.value;
    j["standard_error"] = f.standard_error;
    j["relative_standard_error"] = f.standard_error / f.value;
    j["ratio_to_planned"] = f.value / planned;
  } else {
    j["lower_bound"] = f.lower_bound;  // no "value": no move reached the limit, none is claimed
  }
  j["moves_at_limit"] = f.moves_at_limit;
  return j;
}

struct AxisReport {
  motion::LimitFitResult fit;
  ordered_json json;
};

AxisReport axisReport(const std::vector<motion::MeasuredMove>& moves, const motion::MotionLimits& planned,
                      std::size_t minMoves) {
  AxisReport out;
  motion::LimitFitOptions fo;
  fo.min_moves = minMoves;
  out.fit = motion::fit_limits(moves, fo);
  const motion::LimitFitResult& fit = out.fit;
  ordered_json& j = out.json;
  j["planned"] = {{"max_velocity", planned.max_velocity},
                  {"max_acceleration", planned.max_acceleration},
                  {"max_jerk", planned.max_jerk}};
  j["fit"]["status"] = std::string(motion::to_string(fit.status));
  if (!fit.error.ok()) j["fit"]["error"] = fit.error.message;
  const bool fitted = fit.status == motion::FitStatus::Ok || fit.status == motion::FitStatus::NotConverged;
  if (fitted) {
    j["fit"]["max_velocity"] = limitJson(fit.velocity, planned.max_velocity);
    j["fit"]["max_acceleration"] = limitJson(fit.acceleration, planned.max_acceleration);
    j["fit"]["max_jerk"] = limitJson(fit.jerk, planned.max_jerk);
    j["fit"]["rms_residual_mm"] = fit.rms_residual;
    j["fit"]["max_residual_mm"] = fit.max_residual;
    j["fit"]["iterations"] = fit.iterations;
  }
  j["fit"]["moves_used"] = fit.moves_used;
  j["fit"]["moves_slowed"] = fit.moves_skipped;
  j["fit"]["samples_used"] = fit.samples_used;
  // Per move: planned against measured; the measured duration from the fitted shape when there is one.
  const motion::MotionLimits reference = fitted ? fit.limits : planned;
  ordered_json list = ordered_json::array();
  std::vector<double> diffs, times;
  for (const motion::MeasuredMove& m : moves) {
    const motion::CompareResult c = motion::compare_with_plan(m, planned, reference);
    ordered_json e;
    e["t_start_s"] = c.ok() ? c.comparison.measured_start : m.t_last_rest;
    e["distance_mm"] = m.distance;
    e["peak_speed_mm_s"] = m.peak_speed;
    e["slowed"] = m.slowed;
    if (c.ok()) {
      e["planned_duration_s"] = c.comparison.planned_duration;
      e["measured_duration_s"] = c.comparison.measured_duration;
      e["duration_difference_s"] = c.comparison.duration_difference;
      e["max_velocity_difference_mm_s"] = c.comparison.max_velocity_difference;
      e["rms_residual_mm"] = c.comparison.rms_residual;
      diffs.push_back(c.comparison.duration_difference);
      times.push_back(c.comparison.measured_start);
    } else {
      e["error"] = c.error.message;
    }
    list.push_back(std::move(e));
  }
  ordered_json trend;
  trend["moves"] = diffs.size();
  if (!diffs.empty()) {
    std::vector<double> sorted = diffs;
    std::sort(sorted.begin(), sorted.end());
    double mean = 0.0;
    for (double d : diffs) mean += d;
    mean /= static_cast<double>(diffs.size());
    trend["duration_difference_mean_s"] = mean;
    trend["duration_difference_min_s"] = sorted.front();
    trend["duration_difference_max_s"] = sorted.back();
    // Least-squares slope of the difference over time: a drifting controller shows here.
    double tm = 0.0;
    for (double t : times) tm += t;
    tm /= static_cast<double>(times.size());
    double sxy = 0.0, sxx = 0.0;
    for (std::size_t i = 0; i < diffs.size(); ++i) {
      sxy += (times[i] - tm) * (diffs[i] - mean);
      sxx += (times[i] - tm) * (times[i] - tm);
    }
    trend["duration_difference_slope_s_per_hour"] = sxx > 0.0 ? 3600.0 * sxy / sxx : 0.0;
  }
  j["trend"] = trend;
  j["moves"] = std::move(list);
  return out;
}

// The identified limits replace the cell's (motion::merge_fitted_limits); the others are named on stderr.
motion::MotionLimits merged(const motion::MotionLimits& cell, const motion::LimitFitResult& fit, const char* where) {
  const motion::MergedLimits m = motion::merge_fitted_limits(cell, fit);
  const char* names[3] = {"max_velocity", "max_acceleration", "max_jerk"};
  const double values[3] = {cell.max_velocity, cell.max_acceleration, cell.max_jerk};
  for (int i = 0; i < 3; ++i)
    if (m.kept[static_cast<std::size_t>(i)])
      std::fprintf(stderr, "warning: fit: %s/%s was not reached by any move: the cell's %.9g is kept\n", where, names[i],
                   values[i]);
  return m.limits;
}

const CommandRegistration kFit{[](CLI::App& root) {
  auto o = std::make_shared<FitOptions>();
  auto* cmd = root.add_subcommand("fit", "Planned versus executed moves of a recording; fit the controller's F, a_max, J_max (JSON)");
  cmd->add_option("recording", o->file, "a `run --record` recording (.plrec)")->required();
  add_text_option(cmd, "--cell", o->cell_path, "the planned limits' cell (default: the cell in the recording's header)");
  add_text_option(cmd, "--write-cell", o->write_cell, "write the cell with the fitted limits to this file (atomic)");
  add_text_option(cmd, "--rest-tolerance", o->rest_tolerance_text,
                  "a feedback step shorter than this is rest [mm], in [0, 100] (default 0.001)");
  add_text_option(cmd, "--min-moves", o->min_moves_text, "fewest moves per fit, in [1, 1000000] (default 3)");
  cmd->callback([o] {
    motion::SegmentationOptions so;
    if (o->rest_tolerance_text) so.rest_tolerance = real_option("--rest-tolerance", *o->rest_tolerance_text, 0.0, 100.0, "mm");
    std::size_t minMoves = 3;
    if (o->min_moves_text) minMoves = static_cast<std::size_t>(integer_option("--min-moves", *o->min_moves_text, 1, 1000000));
    const std::string writePath = path_option("--write-cell", o->write_cell);
    record::Recording rec;
    std::string why;
    if (record::read_recording(o->file, rec, &why) != record::ReadStatus::Ok) throw UsageError{"fit: " + why};
    cell::Cell cell;
    std::string cellSource;
    if (o->cell_path) {
      cell = load_cell_option(o->cell_path);
      cellSource = *o->cell_path;
    } else {
      const auto header = nlohmann::json::parse(rec.header_json(), nullptr, false);
      if (!header.is_discarded() && header.is_object() && header.contains("run") && header["run"].contains("cell")) {
        const auto load = cell::parse_cell_json(header["run"]["cell"].dump());
        if (!load.ok()) throw CommandFailure{fmt::format("fit: the cell in '{}' is invalid: {}", o->file, load.error.message)};
        cell = load.cell;
        cellSource = "recording";
      } else {
        cellSource = "default";
      }
    }
    const record::FeedbackStreams fb = record::feedback_streams(rec);
    if (fb.status != record::FeedbackStatus::Ok)
      throw CommandFailure{fmt::format("fit: '{}' holds no Dobot feedback (no link named dobot.feedback)", o->file)};
    const auto& streams = fb.streams;
    std::vector<motion::MeasuredMove> level, vertical;
    std::size_t samples = 0;
    for (const auto& s : streams) {
      samples += s.size();
      const motion::MoveSegmentation seg = motion::segment_moves(s, so);
      if (!seg.ok()) throw CommandFailure{"fit: feedback: " + seg.error.message};
      for (const auto& m : seg.moves) (m.axis == motion::MoveAxis::Level ? level : vertical).push_back(m);
    }
    if (samples == 0) throw CommandFailure{fmt::format("fit: '{}' holds no feedback packets", o->file)};
    const motion::MotionLimits verticalPlanned = cell::vertical_limits(cell);
    AxisReport lv = axisReport(level, cell.motion, minMoves);
    AxisReport vt = axisReport(vertical, verticalPlanned, minMoves);
    ordered_json j;
    j["recording"] = o->file;
    j["recording_end"] = std::string(record::to_string(rec.end));
    j["cell"] = cellSource;
    j["feedback_samples"] = samples;
    j["feedback_streams"] = streams.size();
    j["level"] = std::move(lv.json);
    j["vertical"] = std::move(vt.json);
    const bool levelOk = lv.fit.status == motion::FitStatus::Ok;
    if (!writePath.empty()) {
      if (!levelOk)
        throw CommandFailure{fmt::format("fit: --write-cell: no level fit to write ({})",
                                         lv.fit.error.ok() ? std::string(motion::to_string(lv.fit.status)) : lv.fit.error.message)};
      cell::Cell out = cell;
      out.motion = merged(cell.motion, lv.fit, "/motion");
      if (cell.heights.vertical_limits && vt.fit.status == motion::FitStatus::Ok)
        out.heights.vertical_limits = merged(*cell.heights.vertical_limits, vt.fit, "/heights/vertical_limits");
      if (auto v = out.validate(); !v.ok())
        throw CommandFailure{fmt::format("fit: --write-cell: the cell with the fitted limits is invalid: {}", v.message)};
      write_output(cell::to_json_text(out), writePath, "--write-cell");
      j["cell_written"] = writePath;
    }
    write_stdout(checked_dump(j, 2) + "\n");
    if (!levelOk)
      throw CommandFailure{fmt::format("fit: level moves: {}",
                                       lv.fit.error.ok() ? std::string(motion::to_string(lv.fit.status)) : lv.fit.error.message)};
  });
}};

}  // namespace
}  // namespace pickline::cli
