// `pickline-cli tracking-bench`: static pick vs tracking pick side by side (issue 12, section 2;
// docs/tracking-pick.md, section 8). For the cell (default or --cell) and the paper's Table 1
// limit sets (a)-(e) applied to it (F, a_max, J_max, v_c, L_up = L_down), over a grid of cases
// (every place point as the start x workpieces at 3 positions along the belt x 3 lanes across it):
// how many picks each mode finds, the pick position error when the grip happens off by
// +-1, 2, 5, 10, 20 ms, the nominal pick instant, the cycle time (start -> released at the next
// place point), and the joint-limit margins (1 - peak / limit over q1..q3 at 1 ms samples).
// Prints a Markdown table (README) or, with --json, one JSON object.
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "cli_output.hpp"
#include "command_registry.hpp"
#include "option_values.hpp"
#include "sim_common.hpp"
#include "pickline/sim/tracking_pick_planning.hpp"

namespace pickline::cli {
namespace {

struct LimitSet {
  std::string name;
  double F, a, j, v_c, height;
};

// Paper Table 1 (a)-(e) (resources/comparison_layout.json, group table1).
const std::vector<LimitSet> kTable1{{"T1(a)", 450, 1000, 15000, 100, 80}, {"T1(b)", 500, 1250, 20000, 150, 80},
                                    {"T1(c)", 550, 1500, 25000, 200, 60}, {"T1(d)", 600, 1750, 30000, 150, 70},
                                    {"T1(e)", 650, 2000, 35000, 100, 70}};

const std::vector<double> kOffsets{-0.020, -0.010, -0.005, -0.002, -0.001, 0.001, 0.002, 0.005, 0.010, 0.020};

struct ModeStats {
  std::size_t planned{0};
  double sum_pick{0.0}, sum_cycle{0.0};
  std::vector<double> max_error = std::vector<double>(kOffsets.size(), 0.0);
  double min_v_margin{1.0}, min_a_margin{1.0};
};

struct SetStats {
  std::string name;
  std::size_t cases{0}, both{0};
  ModeStats st, tr;
};

void add(ModeStats& m, const sim::PickModeFigures& f, bool both) {
  if (!f.planned) return;
  ++m.planned;
  m.min_v_margin = std::min(m.min_v_margin, f.velocity_margin);
  m.min_a_margin = std::min(m.min_a_margin, f.acceleration_margin);
  if (!both) return;
  m.sum_pick += f.pick_time;
  m.sum_cycle += f.cycle_time;
  for (std::size_t k = 0; k < f.position_error.size(); ++k) m.max_error[k] = std::max(m.max_error[k], f.position_error[k]);
}

SetStats run_set(const std::string& name, const cell::Cell& cell, bool hold_norm) {
  SetStats s;
  s.name = name;
  const double c = cell.conveyor.center_y, w = cell.conveyor.belt_width;
  const cell::BeltFrame frame = cell::belt_frame(cell.conveyor);
  // Along the belt: 150, 300 and 0 mm upstream of the window's upstream end (belt frame).
  const cell::AxisInterval window = frame.x_range_to_belt(cell.pick_window.x_min, cell.pick_window.x_max);
  for (std::size_t p = 0; p < cell.output.place_points.size(); ++p)
    for (double up : {300.0, 150.0, 0.0})
      for (double lane : {-0.3, 0.0, 0.3}) {
        const cell::CellPoint d{frame.x_to_cell(window.lo - up), c + lane * w, cell.conveyor.surface_z};
        const sim::PickModeComparison r = sim::compare_pick_modes(cell, p, d, kOffsets, hold_norm);
        ++s.cases;
        const bool both = r.static_pick.planned && r.tracking.planned;
        s.both += both ? 1 : 0;
        add(s.st, r.static_pick, both);
        add(s.tr, r.tracking, both);
      }
  return s;
}

nlohmann::ordered_json mode_json(const ModeStats& m, std::size_t both) {
  nlohmann::ordered_json j;
  j["planned"] = m.planned;
  j["mean_pick_time_s"] = both ? m.sum_pick / static_cast<double>(both) : 0.0;
  j["mean_cycle_time_s"] = both ? m.sum_cycle / static_cast<double>(both) : 0.0;
  nlohmann::ordered_json e = nlohmann::ordered_json::object();
  for (std::size_t k = 0; k < kOffsets.size(); ++k) e[fmt::format("{:+g}ms", kOffsets[k] * 1e3)] = m.max_error[k];
  j["max_position_error_mm"] = e;
  j["min_velocity_margin"] = m.min_v_margin;
  j["min_acceleration_margin"] = m.min_a_margin;
  return j;
}

struct BenchOptions {
  std::optional<std::string> cell;
  bool json{false};
  bool per_axis{false};
};

void run_bench(const BenchOptions& o) {
  const cell::Cell base = load_cell_option(o.cell);
  std::vector<SetStats> sets;
  sets.push_back(run_set(o.cell ? "cell" : "default cell", base, !o.per_axis));
  for (const LimitSet& l : kTable1) {
    cell::Cell c = base;
    c.motion = {l.F, l.a, l.j};
    c.heights.vertical_limits.reset();
    c.conveyor.speed = l.v_c;
    c.heights.up_height = c.heights.down_height = l.height;
    c.heights.arc_radius = std::min(c.heights.arc_radius, l.height);
    if (auto v = c.validate(); !v.ok()) throw UsageError{fmt::format("{} on this cell: {}", l.name, v.message)};
    sets.push_back(run_set(l.name, c, !o.per_axis));
  }
  if (o.json) {
    nlohmann::ordered_json j;
    j["hold_norm"] = !o.per_axis;
    j["offsets_ms"] = nlohmann::ordered_json::array();
    for (double d : kOffsets) j["offsets_ms"].push_back(d * 1e3);
    for (const SetStats& s : sets) {
      nlohmann::ordered_json e;
      e["set"] = s.name;
      e["cases"] = s.cases;
      e["both_planned"] = s.both;
      e["static"] = mode_json(s.st, s.both);
      e["tracking"] = mode_json(s.tr, s.both);
      j["sets"].push_back(e);
    }
    write_stdout(j.dump(2) + "\n");
    return;
  }
  std::string out = fmt::format(
      "tracking limits: {}\n\n"
      "| set | cases | planned static / tracking | pick error static @ 1/2/5/10/20 ms [mm] | pick error tracking, max over +-20 ms [mm] "
      "| mean pick instant static / tracking [s] | mean cycle static / tracking [s] (ratio) | min joint margin v, a static "
      "| min joint margin v, a tracking |\n|---|---|---|---|---|---|---|---|---|\n",
      o.per_axis ? "per axis = level limits (horizontal vector up to sqrt(2) x)"
                 : "per axis = level / sqrt(2) (horizontal vector within the level limits)");
  for (const SetStats& s : sets) {
    // Static error by |offset| (max of the two signs), tracking: max over all offsets.
    std::string st;
    double tr = 0.0;
    for (double a : {0.001, 0.002, 0.005, 0.010, 0.020}) {
      double e = 0.0;
      for (std::size_t k = 0; k < kOffsets.size(); ++k)
        if (std::abs(std::abs(kOffsets[k]) - a) < 1e-12) e = std::max(e, s.st.max_error[k]);
      st += fmt::format("{}{:.2f}", st.empty() ? "" : " / ", e);
    }
    for (double e : s.tr.max_error) tr = std::max(tr, e);
    const double n = static_cast<double>(std::max<std::size_t>(s.both, 1));
    fmt::format_to(std::back_inserter(out),
                   "| {} | {} | {} / {} | {} | {:.1e} | {:.3f} / {:.3f} | {:.3f} / {:.3f} ({:.3f}) | {:.2f}, {:.2f} | {:.2f}, {:.2f} |\n",
                   s.name, s.cases, s.st.planned, s.tr.planned, st, tr, s.st.sum_pick / n, s.tr.sum_pick / n,
                   s.st.sum_cycle / n, s.tr.sum_cycle / n, s.st.sum_cycle > 0 ? s.tr.sum_cycle / s.st.sum_cycle : 0.0,
                   s.st.min_v_margin, s.st.min_a_margin, s.tr.min_v_margin, s.tr.min_a_margin);
  }
  write_stdout(out);
}

const CommandRegistration kTrackingBench{[](CLI::App& root) {
  auto o = std::make_shared<BenchOptions>();
  auto* cmd = root.add_subcommand("tracking-bench",
                                  "Static vs tracking pick: position error under a grip timing error, cycle time, "
                                  "joint-limit margin (the cell and the paper's Table 1 limit sets)");
  add_text_option(cmd, "--cell", o->cell, "cell file (default: the built-in default cell)");
  cmd->add_flag("--json", o->json, "print one JSON object instead of the Markdown table");
  cmd->add_flag("--per-axis", o->per_axis,
                "tracking x/y limits = the level limits per axis (default: level / sqrt(2), the horizontal vector "
                "within the level limits)");
  cmd->callback([o] { run_bench(*o); });
}};

}  // namespace
}  // namespace pickline::cli
