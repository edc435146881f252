// Closed loop, measurement: the start and the end of a door move from the controller's tool
// samples. Every sample in a vertical straight piece (the rise P1P5 or the final descent P8P4)
// gives one estimate of the instant, by inverting that piece's rest-to-rest S-curve at the
// sample's height: s(t) is strictly increasing inside the move, so the inverse is unique. The
// median of the estimates is robust against a sample stamped late or a controller that deviates
// at the ends; the spread says how well the samples agree with the planned profile.
#include <algorithm>
#include <cmath>
#include <vector>

#include "pickline/sim/closed_loop.hpp"

namespace pickline::sim {

namespace {

// Time [s] at which `profile` (rest to rest, s increasing) reaches position s (bisection to
// 1e-9 s: the profile is evaluated in closed form).
double time_at(const motion::ScurveProfile& profile, double s) {
  double lo = 0.0;
  double hi = profile.duration;
  for (int i = 0; i < 60 && hi - lo > 1e-10; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (profile.at(mid).s < s)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::optional<MeasuredInstant> finish(std::vector<double>& estimates, double sx, double sy) {
  if (estimates.empty()) return std::nullopt;
  MeasuredInstant m;
  m.samples = estimates.size();
  m.time = median(estimates);
  m.x = sx / static_cast<double>(m.samples);
  m.y = sy / static_cast<double>(m.samples);
  for (double e : estimates) m.spread = std::max(m.spread, std::abs(e - m.time));
  return m;
}

}  // namespace

std::optional<MeasuredInstant> measure_door_start(const path::DoorPath& door, double planned_start,
                                                  std::span<const ToolSample> samples, double window,
                                                  double margin) {
  const motion::ScurveProfile& rise = door.up_profile;
  const double length = door.times.up_length;
  if (!(length > 2.0 * margin) || rise.duration <= 0.0) return std::nullopt;
  const double t_lo = planned_start - window;
  const double t_hi = planned_start + rise.duration + window;
  std::vector<double> estimates;
  double sx = 0.0;
  double sy = 0.0;
  for (std::size_t k = 1; k < samples.size(); ++k) {
    const ToolSample& p = samples[k];
    if (p.t < t_lo || p.t > t_hi) continue;
    // Rising: the previous move's descent passes the same heights in the same plane.
    if (!(p.z > samples[k - 1].z)) continue;
    if (std::hypot(p.x - door.p1.x, p.y - door.p1.y) > 0.5) continue;  // not on the rise
    const double s = p.z - door.p1.z;
    if (s < margin || s > length - margin) continue;
    estimates.push_back(p.t - time_at(rise, s));
    sx += p.x;
    sy += p.y;
  }
  return finish(estimates, sx, sy);
}

std::optional<MeasuredInstant> measure_door_arrival(const path::DoorPath& door, double planned_end,
                                                    std::span<const ToolSample> samples, double window,
                                                    double margin) {
  const motion::ScurveProfile& fall = door.down_profile;
  const double length = door.times.down_length;
  if (!(length > 2.0 * margin) || fall.duration <= 0.0) return std::nullopt;
  const double t_lo = planned_end - fall.duration - window;
  const double t_hi = planned_end + window;
  const double top = door.p8.z;
  std::vector<double> estimates;
  double sx = 0.0;
  double sy = 0.0;
  for (std::size_t k = 1; k < samples.size(); ++k) {
    const ToolSample& p = samples[k];
    if (p.t < t_lo || p.t > t_hi) continue;
    // Falling: the next move's rise passes the same heights in the same plane.
    if (!(p.z < samples[k - 1].z)) continue;
    if (std::hypot(p.x - door.p4.x, p.y - door.p4.y) > 0.5) continue;  // not above the target
    const double s = top - p.z;
    if (s < margin || s > length - margin) continue;
    estimates.push_back(p.t + (fall.duration - time_at(fall, s)));
    sx += p.x;
    sy += p.y;
  }
  return finish(estimates, sx, sy);
}

}  // namespace pickline::sim
