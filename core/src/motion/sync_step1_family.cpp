// Step 1 of the synchronized axis planner: the two-sided profile family and its admissible
// cruise velocities (docs/tracking-pick.md, section 2).
//
// A profile with cruise velocity v (one parameter) is: change v0 -> v, cruise t_c, change v -> vT.
// Each change by |dv| with a = 0 at both ends takes (paper eqs. (5), (7))
//   |dv| <= a^2/J: 2 sqrt(|dv|/J),   else a/J + |dv|/a
// and covers (v_from + v_to)/2 times that (point symmetry of its velocity). With
//   g(v) = both changes' time,  S(v) = both changes' distance  (no cruise)
// a duration T and the distance d = p_T - p0 fix the cruise: t_c = T - g(v), d = S(v) + v t_c, i.e.
//   T(v) = g(v) + (d - S(v)) / v,   admissible where t_c = (d - S(v))/v >= 0.
// Along an admissible piece T is strictly monotone (docs: dT/dv = -(dh/dv)/v with
// dh/dv = (T - g) + sum of T_i/4 or a/(2J) > 0): decreasing for v > 0, increasing for v < 0. So the
// pieces are bounded by the roots of S(v) = d (t_c = 0 there), by v = +-F (the velocity limit) and
// by v = 0 (T -> infinity). S is continuous and piecewise smooth (kinks at v0, vT; curvature
// changes at v0 +- a^2/J, vT +- a^2/J); its roots are bracketed on a grid refined between those
// points (32 cells each) and polished by bisection. The grid cannot see a pair of roots closer
// than a cell; such a pair would hide a piece a few 1e-3 F wide (documented; the property test
// compares with a 100,000-point scan).
#include <algorithm>
#include <cmath>

#include "sync_family.hpp"

namespace pickline::motion::detail {

Family::Family(const AxisMoveInput& in) noexcept
    : v0(in.start_velocity),
      vT(in.target_velocity),
      d(in.target_position - in.start_position),
      f(in.limits.max_velocity),
      a(in.limits.max_acceleration),
      j(in.limits.max_jerk),
      a_over_j(in.limits.max_acceleration / in.limits.max_jerk),
      inv_a(1.0 / in.limits.max_acceleration),
      inv_j(1.0 / in.limits.max_jerk),
      threshold(in.limits.max_acceleration * in.limits.max_acceleration / in.limits.max_jerk) {}

VelocityChange Family::change(double v_from, double v_to) const noexcept {
  const double dv = std::abs(v_to - v_from);
  if (dv <= 0.0) return {0.0, 0.0};
  const double t = dv <= threshold ? 2.0 * std::sqrt(dv * inv_j) : a_over_j + dv * inv_a;
  return {t, 0.5 * (v_from + v_to) * t};
}

double Family::sides_time(double v) const noexcept { return change(v0, v).time + change(v, vT).time; }

double Family::sides_distance(double v) const noexcept {
  return change(v0, v).distance + change(v, vT).distance;
}

double Family::duration(double v) const noexcept {
  const VelocityChange c1 = change(v0, v), c2 = change(v, vT);
  return c1.time + c2.time + (d - c1.distance - c2.distance) / v;
}

namespace {

constexpr int kCellsPerSpan = 32;
constexpr int kMaxRoots = 32;

// Bisection for a root of r = S - d between lo and hi with r(lo) r(hi) < 0.
double bisect_root(const Family& fam, double lo, double hi, double r_lo) {
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    const double r = fam.sides_distance(mid) - fam.d;
    if ((r < 0.0) == (r_lo < 0.0)) {
      lo = mid;
      r_lo = r;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace

PieceSet admissible_pieces(const Family& fam) {
  // Grid nodes: +-F, 0, v0, vT and the triangular/trapezoidal switches, each span cut in cells.
  std::array<double, 11> nodes{-fam.f,
                               fam.f,
                               0.0,
                               fam.v0,
                               fam.vT,
                               fam.v0 - fam.threshold,
                               fam.v0 + fam.threshold,
                               fam.vT - fam.threshold,
                               fam.vT + fam.threshold,
                               0.5 * (fam.v0 + fam.vT),
                               fam.v0 / 3.0};
  for (double& n : nodes) n = std::clamp(n, -fam.f, fam.f);
  std::sort(nodes.begin(), nodes.end());

  std::array<double, kMaxRoots> roots{};
  int n_roots = 0;
  auto add_root = [&](double v) {
    if (n_roots < kMaxRoots && (n_roots == 0 || v > roots[n_roots - 1])) roots[n_roots++] = v;
  };
  double prev_v = nodes[0];
  double prev_r = fam.sides_distance(prev_v) - fam.d;
  if (prev_r == 0.0) add_root(prev_v);
  for (std::size_t k = 1; k < nodes.size(); ++k) {
    if (!(nodes[k] > nodes[k - 1])) continue;
    for (int c = 1; c <= kCellsPerSpan; ++c) {
      const double v = c == kCellsPerSpan ? nodes[k]
                                          : nodes[k - 1] + (nodes[k] - nodes[k - 1]) * (static_cast<double>(c) / kCellsPerSpan);
      const double r = fam.sides_distance(v) - fam.d;
      if (r == 0.0) add_root(v);
      else if (prev_r != 0.0 && (r < 0.0) != (prev_r < 0.0)) add_root(bisect_root(fam, prev_v, v, prev_r));
      prev_v = v;
      prev_r = r;
    }
  }

  // Is S(0) = d (within rounding)? Then v_c = 0 is a rest of any length: durations [g(0), inf).
  const double g0 = fam.sides_time(0.0);
  const double scale = std::abs(fam.d) + std::abs(fam.change(fam.v0, 0.0).distance) +
                       std::abs(fam.change(0.0, fam.vT).distance) + 1e-9;
  const bool dwell = std::abs(fam.sides_distance(0.0) - fam.d) <= 1e-12 * scale;

  PieceSet set;
  auto is_root = [&](double v) {
    for (int i = 0; i < n_roots; ++i)
      if (roots[i] == v) return true;
    return false;
  };
  // Duration at a piece end: a root (no cruise) -> g; v = 0 -> infinity (or g(0) with a dwell,
  // which then covers everything above); v = +-F -> T(+-F).
  auto end_duration = [&](double v) {
    if (v == 0.0) return dwell ? g0 : std::numeric_limits<double>::infinity();
    if (is_root(v)) return fam.sides_time(v);
    return fam.duration(v);
  };
  auto add_side = [&](double lo_end, double hi_end, bool positive) {
    // Boundaries: the roots strictly inside (lo_end, hi_end), plus the two ends.
    std::array<double, kMaxRoots + 2> b{};
    int n = 0;
    b[n++] = lo_end;
    for (int i = 0; i < n_roots; ++i)
      if (roots[i] > lo_end && roots[i] < hi_end) b[n++] = roots[i];
    b[n++] = hi_end;
    for (int i = 0; i + 1 < n && set.count < kMaxPieces; ++i) {
      const double lo = b[i], hi = b[i + 1];
      if (!(hi > lo)) continue;
      const double mid = 0.5 * (lo + hi);
      const double r = fam.sides_distance(mid) - fam.d;
      const bool admissible = positive ? r < 0.0 : r > 0.0;
      if (!admissible) continue;
      Piece p{lo, hi, end_duration(lo), end_duration(hi), false};
      // T decreases with v for v > 0 and increases for v < 0: lo/hi durations swap roles.
      const double t_min = positive ? p.t_at_hi : p.t_at_lo;
      const double t_max = positive ? p.t_at_lo : p.t_at_hi;
      if (!(t_max >= t_min)) continue;  // only next to a dwell, which covers it
      set.pieces[set.count++] = p;
    }
  };
  add_side(-fam.f, 0.0, false);
  add_side(0.0, fam.f, true);
  // Every root is itself admissible (t_c = 0): a single point of durations g(root). Needed where
  // S touches d without crossing (both neighbours inadmissible), harmless elsewhere.
  for (int i = 0; i < n_roots && set.count < kMaxPieces; ++i) {
    if (roots[i] == 0.0) continue;  // the dwell below
    const double t = fam.sides_time(roots[i]);
    set.pieces[set.count++] = Piece{roots[i], roots[i], t, t, false};
  }
  if (dwell && set.count < kMaxPieces) set.pieces[set.count++] = Piece{0.0, 0.0, g0, std::numeric_limits<double>::infinity(), true};
  return set;
}

}  // namespace pickline::motion::detail
