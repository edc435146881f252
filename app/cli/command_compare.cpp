// pickline-cli compare [--out DIR] [--layout FILE] [--repeats N]: the comparison study of the
// paper's simulation section over resources/comparison_layout.json. Prints a table in the shape
// of Table 2 (mean picking time by Ni's method and by the proposed one, the shortened time) plus
// the exhaustive optimum and solve times; with --out writes DIR/cases.csv and DIR/summary.csv.
// --door blended [--start-height H --end-height H]: every case with the blended door path (arch
// heights H, default 25 % of each set's heights; each in (0, top height] of every set).
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "cli_limits.hpp"
#include "cli_output.hpp"
#include "command_registry.hpp"
#include "csv_table.hpp"
#include "option_values.hpp"
#include "predict_common.hpp"

namespace pickline::cli {
namespace {

using pick::Method;

struct CompareOptions {
  std::optional<std::string> out;
  std::optional<std::string> layout;
  std::optional<std::string> repeats;
  std::optional<std::string> door, start_height, end_height;
};

void write_file(const std::filesystem::path& path, const std::string& text) {
  write_output(text, path.string(), "--out");
}

std::string num(double v) { return finite_text(v, "a comparison value"); }

void run_compare(const CompareOptions& o) {
  const int repeats = o.repeats ? static_cast<int>(integer_option("--repeats", *o.repeats, 1,
                                                                 limits::kMaxCompareRepeats))
                                : 15;
  if (o.out && o.out->empty()) throw UsageError{"--out: the directory name is empty"};
  pick::ComparisonOptions options;
  if (o.door) {
    const auto door = path::door_kind_from_string(*o.door);
    if (!door) throw UsageError{fmt::format("--door: unknown door model {} (sequential or blended)", quote_value(*o.door))};
    options.door = *door;
  }
  if (o.start_height) options.start_height = real_option("--start-height", *o.start_height);
  if (o.end_height) options.end_height = real_option("--end-height", *o.end_height);
  if ((o.start_height || o.end_height) && options.door != path::DoorKind::Blended)
    throw UsageError{fmt::format("{}: arch heights need --door blended", o.start_height ? "--start-height" : "--end-height")};
  const std::string layout_path = o.layout.value_or(PICKLINE_RESOURCE_DIR "/comparison_layout.json");
  const pick::LayoutLoadResult loaded =
      pick::parse_comparison_layout(read_input_file(layout_path, "--layout", limits::kMaxLayoutBytes));
  if (!loaded.ok()) throw UsageError{"--layout " + quote_value(layout_path) + ": " + loaded.error.message};
  const pick::ComparisonLayout& layout = loaded.layout;
  // The work is cases x methods x repeats predictions: bounded before it starts.
  const std::uint64_t case_count = static_cast<std::uint64_t>(layout.sets.size()) * layout.place_points.size() *
                              layout.workpieces.size();
  if (case_count > limits::kMaxCompareCases)
    throw UsageError{fmt::format("--layout {}: {} sets x {} place points x {} workpieces = {} cases, more than the "
                                 "limit of {}",
                                 quote_value(layout_path), layout.sets.size(), layout.place_points.size(),
                                 layout.workpieces.size(), case_count, limits::kMaxCompareCases)};
  if (case_count * static_cast<std::uint64_t>(repeats) > limits::kMaxComparePredictions)
    throw UsageError{fmt::format("--repeats: {} cases x {} repeats = {} timed predictions per method, more than the "
                                 "limit of {} (use --repeats <= {})",
                                 case_count, repeats, case_count * static_cast<std::uint64_t>(repeats),
                                 limits::kMaxComparePredictions, limits::kMaxComparePredictions / case_count)};
  options.timing_repeats = repeats;
  if (Validation v = pick::validate_comparison_options(layout, options); !v.ok())
    throw UsageError{(v.field == "start_height" ? "--start-height: " : v.field == "end_height" ? "--end-height: " : "") +
                     v.message};
  const pick::ComparisonReport report = pick::run_comparison(layout, options);

  // Table in the shape of the paper's Table 2.
  std::map<std::pair<std::string, Method>, const pick::ComparisonSummary*> by;
  for (const auto& s : report.summaries) by[{s.set, s.method}] = &s;
  std::string table;
  table += fmt::format("Comparison study: {} sets x {} cases ({} place points x {} workpieces), layout {}\n", layout.sets.size(),
        layout.place_points.size() * layout.workpieces.size(), layout.place_points.size(), layout.workpieces.size(),
        layout_path);
  if (options.door == path::DoorKind::Blended)
    table += fmt::format("Door: blended, start height {}, end height {}.\n",
                         options.start_height ? format_value(*options.start_height) + " mm" : "25 % of L_up",
                         options.end_height ? format_value(*options.end_height) + " mm" : "25 % of L_down");
  else
    table += "Door: sequential (eq. (1)).\n";
  table += fmt::format("Mean picking time T_total [s] over reachable cases; shortened = ni - proposed.\n");
  table += fmt::format("{:<7} {:>5} {:>6} {:>7} {:>5} {:>5} | {:>9} {:>9} {:>9} {:>10} | {:>6} {:>6} {:>6} | {:>8} {:>8} {:>8}\n",
             "set", "F", "a_max", "J_max", "v_c", "L", "ni", "proposed", "shortened", "exhaustive", "#p", "#ni",
             "#ex", "ns(p)", "ns(ni)", "ns(ex)");
  for (const auto& set : layout.sets) {
    const auto* p = by.at({set.name, Method::Proposed});
    const auto* n = by.at({set.name, Method::Ni});
    const auto* e = by.at({set.name, Method::Exhaustive});
    table += fmt::format("{:<7} {:>5g} {:>6g} {:>7g} {:>5g} {:>5g} | {:>9.4f} {:>9.4f} {:>9.4f} {:>10.4f} | {:>6} {:>6} {:>6} | "
               "{:>8.0f} {:>8.0f} {:>8.0f}\n",
               set.name, set.limits.level.max_velocity, set.limits.level.max_acceleration, set.limits.level.max_jerk,
               set.conveyor_velocity, set.up_height, n->mean_t_total, p->mean_t_total,
               std::abs(n->mean_t_total - p->mean_t_total) < 5e-7 ? 0.0 : n->mean_t_total - p->mean_t_total,
               e->mean_t_total, p->reachable, n->reachable, e->reachable,
               p->mean_solve_ns, n->mean_solve_ns, e->mean_solve_ns);
  }
  std::size_t p_match = 0, n_match = 0, n_later = 0, total = 0;
  for (const auto& s : report.summaries) {
    if (s.method == Method::Proposed) p_match += s.matches_reference, total += s.cases;
    if (s.method == Method::Ni) n_match += s.matches_reference, n_later += s.later_than_reference;
  }
  table += fmt::format("proposed == exhaustive in {}/{} cases; ni == exhaustive in {}/{} ({} later picks)\n", p_match, total,
        n_match, total, n_later);
  // The mean pick time T (T_total + the wait at an area entry) of the proposed method over all
  // sets' reachable cases: the figure the door models are compared by (docs/prediction.md).
  double sum_pick = 0.0;
  std::size_t n_pick = 0;
  for (const auto& c : report.cases)
    if (c.method == Method::Proposed && c.result.reachable) sum_pick += c.result.pick_time, ++n_pick;
  table += fmt::format("mean pick time (proposed, {} reachable cases): {:.6f} s\n", n_pick,
                       n_pick ? sum_pick / static_cast<double>(n_pick) : 0.0);
  if (!o.out) {
    write_stdout(table);
    return;
  }

  const std::filesystem::path dir(*o.out);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw UsageError{"--out: cannot create directory " + quote_value(*o.out) + (ec ? ": " + ec.message() : "")};
  std::string cases = "set,case,method,reachable,t_total,t_up,t_level,t_down,x_pick,y_pick,part,iterations,solve_ns\n";
  for (const auto& c : report.cases) {
    std::string line;
    append_csv_field(line, c.set);
    const auto& r = c.result;
    if (r.reachable)
      line += fmt::format(",{},{},true,{},{},{},{},{},{},{},{},{}\n", c.case_index, pick::to_string(c.method),
                          num(r.t_total), num(r.t_up), num(r.t_level), num(r.t_down), num(r.pick_point.x),
                          num(r.pick_point.y), motion::to_string(r.part), r.iterations, num(c.solve_ns));
    else
      line += fmt::format(",{},{},false,,,,,,,,{},{}\n", c.case_index, pick::to_string(c.method), r.iterations,
                          num(c.solve_ns));
    cases += line;
  }
  write_file(dir / "cases.csv", cases);
  std::string summary = "set,method,cases,reachable,mean_t_total,mean_solve_ns,mean_pick_time,door\n";
  for (const auto& s : report.summaries) {
    std::string line;
    append_csv_field(line, s.set);
    line += fmt::format(",{},{},{},{},{},{},{}\n", pick::to_string(s.method), s.cases, s.reachable, num(s.mean_t_total),
                        num(s.mean_solve_ns), num(s.mean_pick_time), path::to_string(s.door));
    summary += line;
  }
  write_file(dir / "summary.csv", summary);
  write_stdout(table + fmt::format("wrote {} and {}\n", (dir / "cases.csv").string(), (dir / "summary.csv").string()));
}

const CommandRegistration kCompare{[](CLI::App& root) {
  auto o = std::make_shared<CompareOptions>();
  auto* cmd = root.add_subcommand("compare", "Run the comparison study (proposed vs ni vs exhaustive)");
  add_text_option(cmd, "--out", o->out, "write DIR/cases.csv and DIR/summary.csv");
  add_text_option(cmd, "--layout", o->layout, "layout JSON (default resources/comparison_layout.json)");
  add_text_option(cmd, "--repeats", o->repeats, "timing repetitions per case, 1 to 1000 (default 15)");
  add_text_option(cmd, "--door", o->door, "door-path model of every case: sequential (default) or blended");
  add_text_option(cmd, "--start-height", o->start_height,
                  "blended: start height of every case [mm], in (0, L_up] of every set (default 25 % of L_up)");
  add_text_option(cmd, "--end-height", o->end_height,
                  "blended: end height of every case [mm], in (0, L_down] of every set (default 25 % of L_down)");
  cmd->callback([o] { run_compare(*o); });
}};

}  // namespace
}  // namespace pickline::cli
