// Step 1 of the prediction: the critical points A..F of the paper's Figure 7 on the workpiece's
// future path and the intervals between them (each in one area stretch, one S-curve part and
// one side of the foot point G of Appendix 1).
#include <algorithm>
#include <cmath>

#include "result_assembly.hpp"
#include "pickline/pick/critical_points.hpp"

namespace pickline::pick {

std::string_view to_string(CriticalKind kind) noexcept {
  switch (kind) {
    case CriticalKind::AreaEntry: return "entry";
    case CriticalKind::AreaExit: return "exit";
    case CriticalKind::CircleR2: return "R2";
    case CriticalKind::CircleR3: return "R3";
    case CriticalKind::Closest: return "G";
  }
  return "?";
}

std::string_view to_string(TrajectoryCase c) noexcept {
  switch (c) {
    case TrajectoryCase::None: return "none";
    case TrajectoryCase::Alpha: return "alpha";
    case TrajectoryCase::Beta: return "beta";
    case TrajectoryCase::Gamma: return "gamma";
  }
  return "?";
}

CriticalPoints find_critical_points(const PredictionInput& input) noexcept {
  return detail::find_critical_points(input, detail::DoorModel(input));
}

CriticalPoints detail::find_critical_points(const PredictionInput& input, const DoorModel& m) noexcept {
  CriticalPoints cp;
  cp.R2 = m.level.r2;
  cp.R3 = m.level.r3;
  cp.R2_radius = m.h_of_s(m.level.r2);
  cp.R3_radius = m.h_of_s(m.level.r3);
  cp.closest_x = m.xe;
  cp.closest_distance = m.dy;

  const AreaStretches all = area_stretches(input.area, m.yd);
  for (const AreaStretch& st : all) {
    if (st.x_end < m.xd) continue;  // already passed
    cp.stretches.items[cp.stretches.count++] = {std::max(st.x_begin, m.xd), st.x_end};
  }
  cp.workpiece_passed = !all.empty() && cp.stretches.empty();
  if (cp.stretches.empty()) return cp;

  // Candidate split points: circle crossings and G, kept when strictly inside a stretch.
  struct Cand {
    double x;
    CriticalKind kind;
  };
  std::array<Cand, kMaxCriticalPoints> pts{};
  std::size_t n = 0;
  auto add = [&](double x, CriticalKind kind) {
    if (n < pts.size()) pts[n++] = {x, kind};
  };
  auto inside = [&](double x) {
    for (const AreaStretch& st : cp.stretches)
      if (x > st.x_begin && x < st.x_end) return true;
    return false;
  };
  for (const AreaStretch& st : cp.stretches) {
    add(st.x_begin, CriticalKind::AreaEntry);
    add(st.x_end, CriticalKind::AreaExit);
  }
  auto add_circle = [&](double radius, CriticalKind kind) {
    if (!(radius > m.dy)) return;
    const double w = std::sqrt(radius * radius - m.dy * m.dy);
    if (inside(m.xe - w)) add(m.xe - w, kind);
    if (inside(m.xe + w)) add(m.xe + w, kind);
  };
  add_circle(cp.R2_radius, CriticalKind::CircleR2);
  if (m.level.has_part2) add_circle(cp.R3_radius, CriticalKind::CircleR3);
  if (inside(m.xe)) add(m.xe, CriticalKind::Closest);
  std::stable_sort(pts.begin(), pts.begin() + static_cast<std::ptrdiff_t>(n),
                   [](const Cand& l, const Cand& r) { return l.x < r.x; });

  char next = 'A';
  for (std::size_t i = 0; i < n; ++i) {
    CriticalPoint& p = cp.points[cp.point_count++];
    p.kind = pts[i].kind;
    p.x = pts[i].x;
    p.y = m.yd;
    p.time = m.time_at(p.x);
    p.distance = m.dist(p.x);
    if (p.kind == CriticalKind::Closest) {
      p.label = 'G';
    } else {
      if (next == 'G') ++next;
      p.label = next++;
    }
  }

  // Intervals between consecutive points inside the same stretch (not across a gap).
  int lowest_part = 4;
  for (std::size_t i = 0; i + 1 < cp.point_count; ++i) {
    const CriticalPoint& p = cp.points[i];
    const CriticalPoint& q = cp.points[i + 1];
    if (p.kind == CriticalKind::AreaExit) continue;  // gap between stretches
    std::size_t stretch = 0;
    for (std::size_t k = 0; k < cp.stretches.count; ++k)
      if (p.x >= cp.stretches.items[k].x_begin && q.x <= cp.stretches.items[k].x_end) stretch = k;
    PickInterval& iv = cp.intervals[cp.interval_count++];
    iv.x_begin = p.x;
    iv.x_end = q.x;
    iv.t_begin = p.time;
    iv.t_end = q.time;
    iv.distance_begin = p.distance;
    iv.distance_end = q.distance;
    const double mid = 0.5 * (p.x + q.x);
    iv.part = m.level.part(m.s_of_h(m.dist(mid)));
    iv.approaching = mid < m.xe;
    iv.stretch = stretch;
    iv.from = p.label;
    iv.to = q.label;
    lowest_part = std::min(lowest_part, static_cast<int>(iv.part));
  }
  if (cp.interval_count == 0 && cp.point_count > 0) {
    // Zero-length stretch (the path touches the area in one point): one degenerate interval.
    const CriticalPoint& p = cp.points[0];
    PickInterval& iv = cp.intervals[cp.interval_count++];
    iv.x_begin = iv.x_end = p.x;
    iv.t_begin = iv.t_end = p.time;
    iv.distance_begin = iv.distance_end = p.distance;
    iv.part = m.level.part(m.s_of_h(p.distance));
    iv.approaching = p.x < m.xe;
    iv.from = iv.to = p.label;
    lowest_part = static_cast<int>(iv.part);
  }
  if (lowest_part == static_cast<int>(motion::Part::I)) cp.trajectory_case = TrajectoryCase::Alpha;
  else if (lowest_part == static_cast<int>(motion::Part::II)) cp.trajectory_case = TrajectoryCase::Beta;
  else if (lowest_part == static_cast<int>(motion::Part::III)) cp.trajectory_case = TrajectoryCase::Gamma;
  return cp;
}

int interval_index_at(const CriticalPoints& points, double x) noexcept {
  for (std::size_t i = 0; i < points.interval_count; ++i) {
    const PickInterval& iv = points.intervals[i];
    if (x >= iv.x_begin && x <= iv.x_end) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace pickline::pick
