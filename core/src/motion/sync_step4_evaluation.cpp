// Step 4 of the synchronized axis planner: evaluating an axis profile (state at t, sampling).
#include <algorithm>
#include <cmath>

#include "pickline/motion/synchronized_profile.hpp"

namespace pickline::motion {

AxisSample AxisProfile::at(double t) const noexcept {
  if (!(t > boundaries[0].t)) {  // before the first segment: p0 (resting when rest_before > 0)
    AxisSample s = boundaries[0];
    s.t = std::max(t, 0.0);
    if (t < boundaries[0].t) s.jerk = 0.0;
    return s;
  }
  if (t >= boundaries[7].t) {  // after the last segment: p_T (resting when rest_after > 0)
    AxisSample s = boundaries[7];
    s.t = std::min(t, duration);
    return s;
  }
  int k = 0;
  while (k < 6 && t >= boundaries[k + 1].t) ++k;
  const AxisSample& b = boundaries[k];
  const double dt = t - b.t;
  const double jerk = jerks[k];
  AxisSample s;
  s.t = t;
  s.jerk = jerk;
  s.acceleration = b.acceleration + jerk * dt;
  s.velocity = b.velocity + (b.acceleration + 0.5 * jerk * dt) * dt;
  s.position = b.position + (b.velocity + (0.5 * b.acceleration + jerk * dt * (1.0 / 6.0)) * dt) * dt;
  return s;
}

std::vector<AxisSample> AxisProfile::sample(double period) const {
  std::vector<AxisSample> out;
  if (!validate_sampling(duration, period).ok()) return out;
  const auto n = static_cast<std::size_t>(std::floor(duration / period));
  out.reserve(n + 2);
  for (std::size_t i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) * period;
    if (t > duration) break;
    out.push_back(at(t));
  }
  if (out.empty() || out.back().t < duration) out.push_back(at(duration));
  return out;
}

}  // namespace pickline::motion
