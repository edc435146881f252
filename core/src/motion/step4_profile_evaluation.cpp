// Step 4: evaluating a planned profile: state at t, segment lookup, inverse s -> t, sampling.
#include <algorithm>
#include <cmath>

#include "pickline/motion/scurve.hpp"

namespace pickline::motion {

int ScurveProfile::segment_at(double t) const noexcept {
  int k = 0;
  while (k < 6 && t >= boundaries[k + 1].t) ++k;
  // Skip zero-length segments at the end so the state comes from the segment that ends there.
  return k;
}

ProfileState ScurveProfile::at(double t) const noexcept {
  if (!(t > 0.0)) {
    ProfileState s = boundaries[0];
    s.t = 0.0;
    return s;
  }
  if (t >= duration) {
    ProfileState s = boundaries[7];
    s.t = duration;
    return s;
  }
  const int k = segment_at(t);
  const ProfileState& b = boundaries[k];
  const double dt = t - b.t;
  const double jerk = jerks[k];
  ProfileState s;
  s.t = t;
  s.j = jerk;
  s.a = b.a + jerk * dt;
  s.v = b.v + (b.a + 0.5 * jerk * dt) * dt;
  s.s = b.s + (b.v + (0.5 * b.a + jerk * dt * (1.0 / 6.0)) * dt) * dt;
  return s;
}

double ScurveProfile::time_at_position(double s) const noexcept {
  if (!(s > 0.0)) return 0.0;
  if (s >= boundaries[7].s) return duration;
  int k = 0;
  while (k < 6 && s > boundaries[k + 1].s) ++k;
  // Position is non-decreasing in time (v >= 0); bisection on the segment's cubic, then Newton
  // polish where the velocity is not tiny.
  double lo = boundaries[k].t;
  double hi = boundaries[k + 1].t;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * std::max(1.0, hi); ++it) {
    const double mid = 0.5 * (lo + hi);
    if (at(mid).s < s) lo = mid; else hi = mid;
  }
  return 0.5 * (lo + hi);
}

std::vector<ProfileState> ScurveProfile::sample(double period) const {
  std::vector<ProfileState> out;
  if (!validate_sampling(duration, period).ok()) return out;
  const auto n = static_cast<std::size_t>(std::floor(duration / period));
  out.reserve(n + 2);
  for (std::size_t i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) * period;
    if (t > duration) break;
    out.push_back(at(t));
  }
  // The exact end point, unless the last sample is already at it (within rounding).
  if (out.empty() || duration - out.back().t > 1e-12 * std::max(1.0, duration)) out.push_back(at(duration));
  return out;
}

}  // namespace pickline::motion
