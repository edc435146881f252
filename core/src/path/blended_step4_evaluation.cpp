// Step 4 of the blended door path: evaluation at any instant, sampling at T_s, segment ends.
// z comes from the rise until the descent starts (resting at the top in between), then from the
// descent; the horizontal position from the level S-curve shifted to t_h0 (resting before and
// after). Each profile is evaluated exactly (constant jerk per segment).
#include <algorithm>
#include <cmath>

#include "pickline/path/blended_door_path.hpp"

namespace pickline::path {

BlendedSample BlendedDoorPath::at(double t) const noexcept {
  BlendedSample out;
  t = std::clamp(t, 0.0, times.t_total);
  out.t = t;

  // Vertical axis.
  if (t < times.t_descent_start) {
    const motion::ProfileState st = rise.at(std::min(t, rise.duration));
    out.z = p1.z + st.s;
    out.vz = st.v;
    out.az = st.a;
    out.jz = t < rise.duration ? st.j : 0.0;
    out.vertical = t < rise.duration ? VerticalPhase::Rising : VerticalPhase::AtTop;
  } else {
    const motion::ProfileState st = descent.at(t - times.t_descent_start);
    out.z = top_z - st.s;
    out.vz = -st.v;
    out.az = -st.a;
    out.jz = t - times.t_descent_start < descent.duration ? -st.j : 0.0;
    out.vertical = VerticalPhase::Descending;
  }

  // Level (horizontal) motion along P1P4.
  const double tl = t - times.t_level_start;
  if (tl < 0.0) {
    out.level = LevelPhase::Waiting;
  } else if (tl >= level.duration) {
    out.level = LevelPhase::Arrived;
    out.level_s = level_distance;
  } else {
    const motion::ProfileState st = level.at(tl);
    out.level = LevelPhase::Moving;
    out.level_s = st.s;
    out.level_v = st.v;
    out.level_a = st.a;
    out.level_j = st.j;
  }
  out.x = p1.x + out.level_s * direction_x;
  out.y = p1.y + out.level_s * direction_y;
  out.vx = out.level_v * direction_x;
  out.vy = out.level_v * direction_y;
  out.ax = out.level_a * direction_x;
  out.ay = out.level_a * direction_y;
  out.jx = out.level_j * direction_x;
  out.jy = out.level_j * direction_y;
  if (t >= times.t_total) {  // the exact end point, free of the profiles' rounding
    out.x = p4.x;
    out.y = p4.y;
    out.z = p4.z;
  }
  out.speed = std::sqrt(out.vx * out.vx + out.vy * out.vy + out.vz * out.vz);
  return out;
}

std::vector<BlendedSample> BlendedDoorPath::sample(double period) const {
  std::vector<BlendedSample> samples;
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

std::array<double, 24> BlendedDoorPath::segment_ends() const noexcept {
  std::array<double, 24> ends{};
  for (int k = 0; k < 8; ++k) {
    ends[k] = rise.boundaries[k].t;
    ends[8 + k] = times.t_level_start + level.boundaries[k].t;
    ends[16 + k] = times.t_descent_start + descent.boundaries[k].t;
  }
  std::sort(ends.begin(), ends.end());
  return ends;
}

const char* to_string(VerticalPhase phase) noexcept {
  switch (phase) {
    case VerticalPhase::Rising: return "rising";
    case VerticalPhase::AtTop: return "at top";
    case VerticalPhase::Descending: return "descending";
  }
  return "?";
}

const char* to_string(LevelPhase phase) noexcept {
  switch (phase) {
    case LevelPhase::Waiting: return "waiting";
    case LevelPhase::Moving: return "moving";
    case LevelPhase::Arrived: return "arrived";
  }
  return "?";
}

}  // namespace pickline::path
