// Step 1 of the prediction: the critical points A..F of the paper's Figure 7 on the workpiece's
// future path and the intervals between them (each in one pick stretch, one S-curve part and
// one side of the foot point G of Appendix 1). The pick stretches are the area stretches minus
// the pieces from which the level move to E is blocked (level_move_rule.cpp): the rule's
// closed-form candidate points cut an area stretch into pieces with a constant verdict, and one
// check at each piece's midpoint classifies it.
#include <algorithm>
#include <cmath>

#include "pickline/pick/critical_points.hpp"
#include "result_assembly.hpp"

namespace pickline::pick {

std::string_view to_string(CriticalKind kind) noexcept {
  switch (kind) {
    case CriticalKind::AreaEntry:
      return "entry";
    case CriticalKind::AreaExit:
      return "exit";
    case CriticalKind::CircleR2:
      return "R2";
    case CriticalKind::CircleR3:
      return "R3";
    case CriticalKind::Closest:
      return "G";
    case CriticalKind::LevelMoveClear:
      return "clear";
    case CriticalKind::LevelMoveBlocked:
      return "blocked";
  }
  return "?";
}

std::string_view to_string(TrajectoryCase c) noexcept {
  switch (c) {
    case TrajectoryCase::None:
      return "none";
    case TrajectoryCase::Alpha:
      return "alpha";
    case TrajectoryCase::Beta:
      return "beta";
    case TrajectoryCase::Gamma:
      return "gamma";
  }
  return "?";
}

CriticalPoints find_critical_points(const PredictionInput& input) noexcept {
  const detail::LevelMoveModel level(input.area, input.arm, input.effector);
  return detail::find_critical_points(input, detail::DoorModel(input), &level);
}

namespace {

// Cuts the area stretch `st` (index k) into pick stretches by the level-move rule.
void add_pick_stretches(CriticalPoints& cp, const AreaStretch& st, std::size_t k, double y,
                        const detail::LevelMoveModel* level) noexcept {
  auto push = [&](double a, double b, CriticalKind kb, CriticalKind ke) {
    if (cp.pick_stretch_count < cp.pick_stretches.size())
      cp.pick_stretches[cp.pick_stretch_count++] = {a, b, kb, ke, k};
  };
  const unsigned rules = level ? level->active_rules(y, st.x_begin, st.x_end) : 0u;
  if (rules == 0u) {
    push(st.x_begin, st.x_end, CriticalKind::AreaEntry, CriticalKind::AreaExit);
    return;
  }
  if (st.x_end <= st.x_begin) {  // the path touches the area in one point
    if (level->block({st.x_begin, y}, rules) == LevelMoveBlock::None)
      push(st.x_begin, st.x_end, CriticalKind::AreaEntry, CriticalKind::AreaExit);
    return;
  }
  detail::LevelEvents ev;
  level->events(rules, y, st.x_begin, st.x_end, ev);
  for (std::size_t i = 1; i < ev.count; ++i)
    for (std::size_t j = i; j > 0 && ev.x[j] < ev.x[j - 1]; --j) std::swap(ev.x[j], ev.x[j - 1]);
  bool open = false;
  double open_x = st.x_begin;
  CriticalKind open_kind = CriticalKind::AreaEntry;
  double prev = st.x_begin;
  for (std::size_t i = 0; i <= ev.count; ++i) {
    const double next = i < ev.count ? ev.x[i] : st.x_end;
    if (!(next > prev)) continue;
    const bool clear = level->block({0.5 * (prev + next), y}, rules) == LevelMoveBlock::None;
    if (clear && !open) {
      open = true;
      open_x = prev;
      open_kind = prev == st.x_begin ? CriticalKind::AreaEntry : CriticalKind::LevelMoveClear;
    } else if (!clear && open) {
      push(open_x, prev, open_kind, CriticalKind::LevelMoveBlocked);
      open = false;
    }
    prev = next;
  }
  if (open) push(open_x, st.x_end, open_kind, CriticalKind::AreaExit);
}

char next_label(char c) noexcept {
  if (c == 'Z') return 'a';
  ++c;
  return c == 'G' ? 'H' : c;
}

}  // namespace

CriticalPoints detail::find_critical_points(const PredictionInput& input, const DoorModel& m,
                                            const LevelMoveModel* level) noexcept {
  CriticalPoints cp;
  build_critical_points(cp, input, m, level);
  return cp;
}

CriticalPoints& detail::scratch_points() noexcept {
  thread_local CriticalPoints cp;
  return cp;
}

void detail::build_critical_points(CriticalPoints& cp, const PredictionInput& input, const DoorModel& m,
                                   const LevelMoveModel* level) noexcept {
  cp.point_count = cp.interval_count = cp.pick_stretch_count = 0;
  cp.stretches = {};
  cp.trajectory_case = TrajectoryCase::None;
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
  if (cp.stretches.empty()) return;
  for (std::size_t k = 0; k < cp.stretches.count; ++k)
    add_pick_stretches(cp, cp.stretches.items[k], k, m.yd, level);
  if (cp.pick_stretch_count == 0) return;
  const auto pick_begin = cp.pick_stretches.begin();
  const auto pick_end = cp.pick_stretches.begin() + static_cast<std::ptrdiff_t>(cp.pick_stretch_count);

  // Candidate split points: circle crossings and G, kept when strictly inside a pick stretch.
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
    return std::any_of(pick_begin, pick_end,
                       [&](const PickStretch& st) { return x > st.x_begin && x < st.x_end; });
  };
  for (auto it = pick_begin; it != pick_end; ++it) {
    add(it->x_begin, it->begin);
    add(it->x_end, it->end);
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
  for (std::size_t i = 1; i < n; ++i)  // stable insertion sort: a handful of points, no allocation
    for (std::size_t k = i; k > 0 && pts[k].x < pts[k - 1].x; --k) std::swap(pts[k], pts[k - 1]);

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
      p.label = next;
      next = next_label(next);
    }
  }

  // Intervals between consecutive points inside the same pick stretch (not across a gap).
  int lowest_part = 4;
  for (std::size_t i = 0; i + 1 < cp.point_count; ++i) {
    const CriticalPoint& p = cp.points[i];
    const CriticalPoint& q = cp.points[i + 1];
    if (p.kind == CriticalKind::AreaExit || p.kind == CriticalKind::LevelMoveBlocked) continue;  // a gap
    std::size_t stretch = 0;
    for (std::size_t k = 0; k < cp.pick_stretch_count; ++k)
      if (p.x >= cp.pick_stretches[k].x_begin && q.x <= cp.pick_stretches[k].x_end) stretch = k;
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
  // A zero-length pick stretch (the path touches the area in one point) gives its entry and exit
  // at the same x, in that order (stable sort), hence a degenerate interval above.
  if (lowest_part == static_cast<int>(motion::Part::I))
    cp.trajectory_case = TrajectoryCase::Alpha;
  else if (lowest_part == static_cast<int>(motion::Part::II))
    cp.trajectory_case = TrajectoryCase::Beta;
  else if (lowest_part == static_cast<int>(motion::Part::III))
    cp.trajectory_case = TrajectoryCase::Gamma;
}

int interval_index_at(const CriticalPoints& points, double x) noexcept {
  for (std::size_t i = 0; i < points.interval_count; ++i) {
    const PickInterval& iv = points.intervals[i];
    if (x >= iv.x_begin && x <= iv.x_end) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace pickline::pick
