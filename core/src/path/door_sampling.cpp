// Evaluation and sampling of a planned door path at T_s: the three S-curves of eq. (1) run one
// after the other; each gives the arc length travelled on its piece of the path.
#include <algorithm>
#include <cmath>

#include "pickline/path/door_path.hpp"

namespace pickline::path {

PathSample DoorPath::at(double t) const noexcept {
  PathSample out;
  t = std::clamp(t, 0.0, times.t_total);
  out.t = t;
  double s = 0.0;
  double v = 0.0;
  if (t <= times.t_up) {
    if (up_profile.duration > 0.0) {
      const motion::ProfileState st = up_profile.at(t);
      s = st.s;
      v = st.v;
    }
  } else if (t <= times.t_up + times.t_level) {
    s = times.up_length;
    if (level_profile.duration > 0.0) {
      const motion::ProfileState st = level_profile.at(t - times.t_up);
      s += st.s;
      v = st.v;
    }
  } else {
    s = times.up_length + times.level_length;
    if (down_profile.duration > 0.0) {
      const motion::ProfileState st = down_profile.at(t - times.t_up - times.t_level);
      s += st.s;
      v = st.v;
    }
  }
  if (t >= times.t_total) s = length;
  const Point3 q = point_at_length(s);
  out.s = s;
  out.x = q.x;
  out.y = q.y;
  out.z = q.z;
  out.speed = std::abs(v);
  out.segment = segment_at_length(s);
  return out;
}

std::vector<PathSample> DoorPath::sample(double period) const {
  std::vector<PathSample> samples;
  if (!motion::validate_sampling(times.t_total, period).ok()) return samples;
  const auto n = static_cast<std::size_t>(std::floor(times.t_total / period));
  samples.reserve(n + 2);
  for (std::size_t i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) * period;
    if (t > times.t_total) break;
    samples.push_back(at(t));
  }
  if (samples.empty() || samples.back().t < times.t_total) samples.push_back(at(times.t_total));
  return samples;
}

}  // namespace pickline::path
