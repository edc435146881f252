// Tracking pick, step 1: a synchronized three-axis move between two states (the intercept and
// the leave are both this), its evaluation and sampling, and the per-axis limits.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "tracking_internal.hpp"

namespace pickline::path {

TrackingLimits TrackingLimits::from_door_limits(const DoorPathLimits& limits, bool hold_norm) {
  TrackingLimits t;
  const double s = hold_norm ? 1.0 / std::sqrt(2.0) : 1.0;
  const motion::MotionLimits& l = limits.level;
  t.x = {l.max_velocity * s, l.max_acceleration * s, l.max_jerk * s};
  t.y = t.x;
  t.z = limits.vertical_limits();
  return t;
}

Validation TrackingLimits::validate() const {
  if (auto v = with_prefix("x.", x.validate()); !v.ok()) return v;
  if (auto v = with_prefix("y.", y.validate()); !v.ok()) return v;
  if (auto v = with_prefix("z.", z.validate()); !v.ok()) return v;
  return Validation::valid();
}

Validation check_point(const char* name, const Point3& p) {
  const std::string fx = std::string(name) + ".x", fy = std::string(name) + ".y", fz = std::string(name) + ".z";
  if (auto v = check_range(fx.c_str(), p.x, -kMaxCoordinate, kMaxCoordinate, "mm"); !v.ok()) return v;
  if (auto v = check_range(fy.c_str(), p.y, -kMaxCoordinate, kMaxCoordinate, "mm"); !v.ok()) return v;
  if (auto v = check_range(fz.c_str(), p.z, -kMaxCoordinate, kMaxCoordinate, "mm"); !v.ok()) return v;
  return Validation::valid();
}

std::array<motion::AxisMoveInput, 3> axis_moves(const Point3& start, const Velocity3& v0, const Point3& target,
                                                const Velocity3& vT, const TrackingLimits& limits) {
  std::array<motion::AxisMoveInput, 3> a{};
  a[0] = {start.x, v0.x, target.x, vT.x, limits.x};
  a[1] = {start.y, v0.y, target.y, vT.y, limits.y};
  a[2] = {start.z, v0.z, target.z, vT.z, limits.z};
  return a;
}

TrackingResult plan_synchronized_move(const std::array<motion::AxisMoveInput, 3>& axes,
                                      std::optional<double> duration) {
  TrackingResult r;
  motion::SyncPlanResult s = motion::plan_synchronized(axes, duration);
  r.status = s.status;
  if (!s.ok()) {
    // Name the axis by its letter: "axes[0]." -> "x.".
    std::string field = s.error.field, message = s.error.message;
    static constexpr const char* kNames[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) {
      const std::string tag = fmt::format("axes[{}]", k);
      if (field.rfind(tag, 0) == 0) field = kNames[k] + field.substr(tag.size());
      if (auto pos = message.find(tag); pos != std::string::npos) message.replace(pos, tag.size(), kNames[k]);
      const std::string word = fmt::format("axis {}", k);
      if (auto pos = message.find(word); pos != std::string::npos) message.replace(pos, word.size(), std::string("axis ") + kNames[k]);
    }
    r.error = Validation::invalid(field, message);
    return r;
  }
  r.move.duration = s.profile.duration;
  r.move.profile = std::move(s.profile);
  return r;
}

TrackingSample TrackingMove::at(double t) const noexcept {
  t = std::clamp(t, 0.0, duration);
  TrackingSample s;
  s.t = t;
  const motion::AxisSample x = profile.axes[0].at(t), y = profile.axes[1].at(t), z = profile.axes[2].at(t);
  s.x = x.position;
  s.y = y.position;
  s.z = z.position;
  s.vx = x.velocity;
  s.vy = y.velocity;
  s.vz = z.velocity;
  s.ax = x.acceleration;
  s.ay = y.acceleration;
  s.az = z.acceleration;
  s.jx = x.jerk;
  s.jy = y.jerk;
  s.jz = z.jerk;
  return s;
}

std::vector<TrackingSample> sample_piece(double duration, double period,
                                         const std::function<TrackingSample(double)>& at) {
  std::vector<TrackingSample> out;
  if (!motion::validate_sampling(duration, period).ok()) return out;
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

std::vector<TrackingSample> TrackingMove::sample(double period) const {
  return sample_piece(duration, period, [this](double t) { return at(t); });
}

}  // namespace pickline::path
