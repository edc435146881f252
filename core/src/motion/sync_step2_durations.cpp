// Step 2 of the synchronized axis planner: the set of reachable durations of one axis, the
// union of the admissible pieces' duration ranges (step 1), merged and sorted. It always ends
// with an unbounded interval (the piece next to v_c = 0, or the dwell at v_c = 0), so any long
// enough duration is reachable; in between there can be blocked intervals, except for an axis
// that starts or ends at rest: it rests through the gap (step 3), so its set is [T_min, inf).
#include <algorithm>
#include <cmath>
#include <limits>

#include "sync_family.hpp"

namespace pickline::motion {

namespace {
constexpr double kSlack = 1e-12;
double slack(double t) { return kSlack * std::max(1.0, std::isfinite(t) ? std::abs(t) : 1.0); }
}  // namespace

double AxisDurations::minimum() const noexcept {
  return count > 0 ? intervals[0].lo : std::numeric_limits<double>::infinity();
}

bool AxisDurations::contains(double duration) const noexcept {
  for (int i = 0; i < count; ++i)
    if (duration >= intervals[i].lo - slack(intervals[i].lo) && duration <= intervals[i].hi + slack(intervals[i].hi))
      return true;
  return false;
}

double AxisDurations::earliest_from(double duration) const noexcept {
  for (int i = 0; i < count; ++i) {
    if (duration <= intervals[i].hi + slack(intervals[i].hi)) return std::max(duration, intervals[i].lo);
  }
  return std::numeric_limits<double>::infinity();
}

AxisDurations axis_durations(const AxisMoveInput& input) {
  const detail::Family fam(input);
  const detail::PieceSet set = detail::admissible_pieces(fam);
  std::array<DurationInterval, detail::kMaxPieces> raw{};
  int n = 0;
  for (int i = 0; i < set.count; ++i) {
    const detail::Piece& p = set.pieces[i];
    if (p.dwell) {
      raw[n++] = {p.t_at_lo, p.t_at_hi};
      continue;
    }
    const bool positive = p.v_lo >= 0.0;
    const double lo = positive ? p.t_at_hi : p.t_at_lo;
    const double hi = positive ? p.t_at_lo : p.t_at_hi;
    raw[n++] = {std::max(lo, 0.0), hi};
  }
  std::sort(raw.begin(), raw.begin() + n, [](const DurationInterval& x, const DurationInterval& y) { return x.lo < y.lo; });
  std::array<DurationInterval, detail::kMaxPieces> merged{};
  int m = 0;
  for (int i = 0; i < n; ++i) {
    if (m > 0 && raw[i].lo <= merged[m - 1].hi + slack(merged[m - 1].hi)) merged[m - 1].hi = std::max(merged[m - 1].hi, raw[i].hi);
    else merged[m++] = raw[i];
  }
  // An axis that starts or ends at rest fills every gap by resting (step 3).
  if (m > 0 && (input.start_velocity == 0.0 || input.target_velocity == 0.0)) {
    merged[0].hi = merged[m - 1].hi;
    m = 1;
  }
  AxisDurations out;
  // More separate intervals than reported (not seen in practice): keep the first ones and the
  // last (unbounded) one. Dropping intervals only ever hides reachable durations, it never
  // claims an unreachable one.
  for (int i = 0; i < m; ++i) {
    if (out.count < kMaxDurationIntervals - 1 || i == m - 1) out.intervals[out.count++] = merged[i];
  }
  return out;
}

}  // namespace pickline::motion
