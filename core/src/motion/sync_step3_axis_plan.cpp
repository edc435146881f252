// Step 3 of the synchronized axis planner: input validation, the cruise velocity for a given
// duration (bisection: T is strictly monotone on each admissible piece), the seven segments and
// their boundary states (exact integration of constant jerk).
//
// When several pieces reach the duration (a long duration can be reached by a slow cruise or by
// a reversal), the profile with the fewest velocity sign changes along v0 -> v_c -> vT and then
// the smallest cruise speed |v_c| is taken: the gentlest motion.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "sync_family.hpp"

namespace pickline::motion {

Validation AxisMoveInput::validate() const {
  if (auto v = limits.validate(); !v.ok()) return with_prefix("limits.", v);
  if (auto v = check_range("start_position", start_position, -kMaxAxisPosition, kMaxAxisPosition, "mm"); !v.ok())
    return v;
  if (auto v = check_range("target_position", target_position, -kMaxAxisPosition, kMaxAxisPosition, "mm"); !v.ok())
    return v;
  if (auto v = check_range("start_velocity", start_velocity, -limits.max_velocity, limits.max_velocity,
                           "mm/s (-F to F)");
      !v.ok())
    return v;
  if (auto v = check_range("target_velocity", target_velocity, -limits.max_velocity, limits.max_velocity,
                           "mm/s (-F to F)");
      !v.ok())
    return v;
  return Validation::valid();
}

namespace {

double slack(double t) { return 1e-12 * std::max(1.0, t); }

int sign_changes(double a, double b, double c) {
  int n = 0;
  double last = 0.0;
  for (double v : {a, b, c}) {
    if (v == 0.0) continue;
    if (last != 0.0 && (v > 0.0) != (last > 0.0)) ++n;
    last = v;
  }
  return n;
}

// Cruise velocity on piece p giving duration T (T inside the piece's range).
double solve_on_piece(const detail::Family& fam, const detail::Piece& p, double T) {
  if (p.dwell) return 0.0;
  if (p.v_lo == p.v_hi) return p.v_lo;
  const bool positive = p.v_lo >= 0.0;
  // Ends: the piece's own end values (exact for the minimum-time profile).
  const double t_small_end = positive ? p.t_at_hi : p.t_at_lo;  // the shorter duration
  const double v_small_end = positive ? p.v_hi : p.v_lo;
  if (std::abs(T - t_small_end) <= slack(T) && v_small_end != 0.0) return v_small_end;
  const double t_long_end = positive ? p.t_at_lo : p.t_at_hi;
  const double v_long_end = positive ? p.v_lo : p.v_hi;
  if (std::abs(T - t_long_end) <= slack(T) && v_long_end != 0.0) return v_long_end;
  double lo = p.v_lo, hi = p.v_hi;
  for (int it = 0; it < 300; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (!(mid > lo && mid < hi)) break;
    const double tm = fam.duration(mid);
    // v > 0: T decreases with v; v < 0: T increases with v.
    const bool go_up = positive ? tm > T : tm < T;
    (go_up ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

struct SideSegments {
  double jerk_time, hold_time, sign;
};

SideSegments side_segments(double v_from, double v_to, const MotionLimits& l) {
  const double dv = std::abs(v_to - v_from);
  if (dv <= 0.0) return {0.0, 0.0, 0.0};
  const double a = l.max_acceleration, j = l.max_jerk;
  const double sign = v_to > v_from ? 1.0 : -1.0;
  if (dv * j > a * a) return {a / j, std::max(dv / a - a / j, 0.0), sign};
  return {std::min(std::sqrt(dv / j), a / j), 0.0, sign};
}

AxisSample advance(const AxisSample& s0, double jerk, double dt) {
  AxisSample s;
  s.t = s0.t + dt;
  s.jerk = jerk;
  s.acceleration = s0.acceleration + jerk * dt;
  s.velocity = s0.velocity + (s0.acceleration + 0.5 * jerk * dt) * dt;
  s.position = s0.position + (s0.velocity + (0.5 * s0.acceleration + jerk * dt * (1.0 / 6.0)) * dt) * dt;
  return s;
}

AxisProfile build_profile(const AxisMoveInput& in, double v_c, double T, double rest_before, double rest_after) {
  AxisProfile p;
  p.input = in;
  p.cruise_velocity = v_c;
  p.rest_before = rest_before;
  p.rest_after = rest_after;
  const MotionLimits& l = in.limits;
  const SideSegments s1 = side_segments(in.start_velocity, v_c, l);
  const SideSegments s2 = side_segments(v_c, in.target_velocity, l);
  const double sides = 2.0 * s1.jerk_time + s1.hold_time + 2.0 * s2.jerk_time + s2.hold_time;
  const double cruise = std::max(T - sides, 0.0);
  const double j = l.max_jerk;
  p.durations = {s1.jerk_time, s1.hold_time, s1.jerk_time, cruise, s2.jerk_time, s2.hold_time, s2.jerk_time};
  p.jerks = {s1.sign * j, 0.0, -s1.sign * j, 0.0, s2.sign * j, 0.0, -s2.sign * j};
  p.boundaries[0] = AxisSample{rest_before, in.start_position, in.start_velocity, 0.0, p.jerks[0]};
  for (int k = 0; k < 7; ++k) {
    p.boundaries[k + 1] = advance(p.boundaries[k], p.jerks[k], p.durations[k]);
    p.boundaries[k].jerk = p.jerks[k];
    // a is exactly 0 after each side by construction: drop the rounding residue.
    if (k == 2 || k == 3 || k == 6) p.boundaries[k + 1].acceleration = 0.0;
  }
  p.boundaries[7].jerk = 0.0;
  p.duration = p.boundaries[7].t + rest_after;
  return p;
}

}  // namespace

namespace detail {
// Shared with step 5: the profile of a valid input for a duration the axis can take.
AxisProfile plan_axis_for(const AxisMoveInput& in, const PieceSet& set, double T) {
  const Family fam(in);
  double best_v = 0.0;
  int best_changes = 4;
  double best_speed = std::numeric_limits<double>::infinity();
  bool found = false;
  // The longest duration of the family below T (used to rest through a blocked gap).
  double below = -1.0;
  int below_piece = -1;
  for (int i = 0; i < set.count; ++i) {
    const Piece& p = set.pieces[i];
    const bool positive = p.v_lo >= 0.0;
    const double t_min = p.dwell ? p.t_at_lo : (positive ? p.t_at_hi : p.t_at_lo);
    const double t_max = p.dwell ? p.t_at_hi : (positive ? p.t_at_lo : p.t_at_hi);
    if (t_max < T && t_max > below) {
      below = t_max;
      below_piece = i;
    }
    if (T < t_min - slack(t_min) || T > t_max + slack(t_max)) continue;
    const double v = solve_on_piece(fam, p, std::clamp(T, t_min, t_max));
    const int changes = sign_changes(in.start_velocity, v, in.target_velocity);
    if (!found || changes < best_changes || (changes == best_changes && std::abs(v) < best_speed)) {
      best_v = v;
      best_changes = changes;
      best_speed = std::abs(v);
      found = true;
    }
  }
  if (!found && below_piece >= 0 && (in.start_velocity == 0.0 || in.target_velocity == 0.0)) {
    // T lies in a gap of the family: run the profile of the longest duration below it and rest
    // for the difference (at the start if v0 = 0, else at the end).
    const double v = solve_on_piece(fam, set.pieces[below_piece], below);
    const double rest = T - below;
    return in.start_velocity == 0.0 ? build_profile(in, v, below, rest, 0.0) : build_profile(in, v, below, 0.0, rest);
  }
  return build_profile(in, best_v, T, 0.0, 0.0);
}
}  // namespace detail

AxisPlanResult plan_axis(const AxisMoveInput& input, std::optional<double> duration) {
  AxisPlanResult result;
  if (auto v = input.validate(); !v.ok()) {
    result.status = SyncStatus::InvalidInput;
    result.error = std::move(v);
    return result;
  }
  result.durations = axis_durations(input);
  const AxisDurations& ds = result.durations;
  double T = ds.minimum();
  if (duration) {
    T = *duration;
    if (!(std::isfinite(T) && T >= 0.0)) {
      result.status = SyncStatus::InvalidInput;
      result.error = Validation::invalid("duration", fmt::format("duration must be a finite number >= 0 s, got {}", T));
      return result;
    }
    if (T < ds.minimum() - slack(ds.minimum())) {
      result.status = SyncStatus::BelowMinimumDuration;
      result.error = Validation::invalid(
          "duration", fmt::format("duration must be at least the axis' minimum {:.9g} s (from {:g} mm at {:g} mm/s to "
                                  "{:g} mm at {:g} mm/s), got {:.9g} s",
                                  ds.minimum(), input.start_position, input.start_velocity, input.target_position,
                                  input.target_velocity, T));
      return result;
    }
    if (!ds.contains(T)) {
      double gap_lo = ds.minimum();
      for (int i = 0; i < ds.count; ++i)
        if (ds.intervals[i].hi < T) gap_lo = ds.intervals[i].hi;
      result.status = SyncStatus::DurationBlocked;
      result.error = Validation::invalid(
          "duration", fmt::format("duration {:.9g} s lies in a blocked interval ({:.9g}, {:.9g}) s of this axis: no "
                                  "profile of the family arrives then; the next reachable duration is {:.9g} s",
                                  T, gap_lo, ds.earliest_from(T), ds.earliest_from(T)));
      return result;
    }
  }
  const detail::PieceSet set = detail::admissible_pieces(detail::Family(input));
  result.profile = detail::plan_axis_for(input, set, T);
  result.status = SyncStatus::Ok;
  return result;
}

}  // namespace pickline::motion
