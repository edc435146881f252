// The comparison study (paper section "Analysis of simulation", Table 2, Figures 11 and 12):
// every method over every set x place point x workpiece, with the exhaustive method as the
// optimum and a median wall-clock time per prediction.
#include "pickline/pick/comparison_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

namespace pickline::pick {

namespace {

double median_solve_ns(const PredictionInput& in, Method method, int repeats, PredictionResult& out) {
  std::vector<double> ns;
  ns.reserve(static_cast<std::size_t>(repeats));
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    PredictionResult r = predict(in, method);
    const auto t1 = std::chrono::steady_clock::now();
    ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
    if (i == 0) out = std::move(r);
  }
  std::nth_element(ns.begin(), ns.begin() + static_cast<std::ptrdiff_t>(ns.size() / 2), ns.end());
  return ns[ns.size() / 2];
}

bool same_pick(const PredictionResult& a, const PredictionResult& b) {
  if (a.reachable != b.reachable) return false;
  return !a.reachable || std::abs(a.pick_time - b.pick_time) <= 1e-6;
}

}  // namespace

path::ArchHeights comparison_arch(const ComparisonSet& set, const ComparisonOptions& options) noexcept {
  return {options.start_height.value_or(kDefaultArchFraction * set.up_height),
          options.end_height.value_or(kDefaultArchFraction * set.down_height)};
}

Validation validate_comparison_options(const ComparisonLayout& layout, const ComparisonOptions& options) {
  if (options.timing_repeats < 1)
    return Validation::invalid("timing_repeats",
                               fmt::format("timing_repeats must be at least 1, got {}", options.timing_repeats));
  if (options.door != path::DoorKind::Sequential && options.door != path::DoorKind::Blended)
    return Validation::invalid("door", "door must be sequential or blended");
  if (options.door != path::DoorKind::Blended) return Validation::valid();
  for (const ComparisonSet& set : layout.sets) {
    const struct {
      const char* field;
      const std::optional<double>& value;
      double top;
      const char* top_name;
    } checks[] = {{"start_height", options.start_height, set.up_height, "L_up"},
                  {"end_height", options.end_height, set.down_height, "L_down"}};
    for (const auto& c : checks)
      if (c.value && !(std::isfinite(*c.value) && *c.value > 0.0 && *c.value <= c.top))
        return Validation::invalid(
            c.field, fmt::format("{} must be in (0, {}] mm (the top height {} of set {}), got {}", c.field,
                                 format_value(c.top), c.top_name, set.name, format_value(*c.value)));
  }
  return Validation::valid();
}

ComparisonReport run_comparison(const ComparisonLayout& layout, const ComparisonOptions& options) {
  ComparisonReport report;
  const int repeats = std::max(options.timing_repeats, 1);
  const std::size_t n_cases = layout.place_points.size() * layout.workpieces.size();
  for (std::size_t si = 0; si < layout.sets.size(); ++si) {
    const ComparisonSet& set = layout.sets[si];
    const std::size_t first = report.cases.size();
    for (std::size_t pi = 0; pi < layout.place_points.size(); ++pi) {
      for (std::size_t wi = 0; wi < layout.workpieces.size(); ++wi) {
        PredictionInput in;
        in.effector = layout.place_points[pi];
        in.workpiece = layout.workpieces[wi];
        in.conveyor_velocity = set.conveyor_velocity;
        in.up_height = set.up_height;
        in.down_height = set.down_height;
        in.blend_radius = layout.blend_radius;
        in.limits = set.limits;
        in.area = layout.area;
        in.door = options.door;
        in.arch = comparison_arch(set, options);
        const PredictionResult reference = predict(in, Method::Exhaustive);
        for (Method method : options.methods) {
          ComparisonCase c;
          c.set = set.name;
          c.set_index = si;
          c.place_index = pi;
          c.workpiece_index = wi;
          c.case_index = pi * layout.workpieces.size() + wi;
          c.method = method;
          c.input = in;
          c.solve_ns = median_solve_ns(in, method, repeats, c.result);
          c.matches_reference = same_pick(c.result, reference);
          report.cases.push_back(std::move(c));
        }
      }
    }
    for (Method method : options.methods) {
      ComparisonSummary s;
      s.set = set.name;
      s.method = method;
      s.door = options.door;
      double sum_t = 0.0, sum_pick = 0.0, sum_ns = 0.0;
      for (std::size_t i = first; i < report.cases.size(); ++i) {
        const ComparisonCase& c = report.cases[i];
        if (c.method != method) continue;
        ++s.cases;
        sum_ns += c.solve_ns;
        if (c.matches_reference) ++s.matches_reference;
        if (!c.result.reachable) continue;
        ++s.reachable;
        sum_t += c.result.t_total;
        sum_pick += c.result.pick_time;
        // Reference of the same case: the exhaustive run is recomputed cheaply here.
        const PredictionResult ref = predict(c.input, Method::Exhaustive);
        if (ref.reachable && c.result.pick_time > ref.pick_time + 1e-6) ++s.later_than_reference;
      }
      if (s.reachable > 0) {
        s.mean_t_total = sum_t / static_cast<double>(s.reachable);
        s.mean_pick_time = sum_pick / static_cast<double>(s.reachable);
      }
      if (s.cases > 0) s.mean_solve_ns = sum_ns / static_cast<double>(s.cases);
      (void)n_cases;
      report.summaries.push_back(s);
    }
  }
  return report;
}

}  // namespace pickline::pick
