// Tracking pick, step 2: the intercept (from rest to the meeting point at the belt velocity) and
// the earliest meeting with a moving workpiece.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "tracking_internal.hpp"

namespace pickline::path {

namespace {

Validation check_belt(double v_c, const motion::MotionLimits& x) {
  return check_range("belt_velocity", v_c, -x.max_velocity, x.max_velocity, "mm/s (within the x axis' F)");
}

Validation check_time(const char* field, const std::optional<double>& t) {
  if (!t) return Validation::valid();
  return check_range(field, *t, 0.0, 1.0e6, "s");
}

}  // namespace

Validation InterceptInput::validate() const {
  if (auto v = limits.validate(); !v.ok()) return with_prefix("limits.", v);
  if (auto v = check_point("start", start); !v.ok()) return v;
  if (auto v = check_point("meeting", meeting); !v.ok()) return v;
  if (auto v = check_belt(belt_velocity, limits.x); !v.ok()) return v;
  return check_time("meeting_time", meeting_time);
}

TrackingResult plan_intercept(const InterceptInput& input) {
  if (auto v = input.validate(); !v.ok()) {
    TrackingResult r;
    r.error = std::move(v);
    return r;
  }
  return plan_synchronized_move(
      axis_moves(input.start, Velocity3{}, input.meeting, Velocity3{input.belt_velocity, 0.0, 0.0}, input.limits),
      input.meeting_time);
}

EarliestIntercept earliest_intercept(const Point3& start, const WorkpieceTrack& workpiece, double meeting_z,
                                     const TrackingLimits& limits, double horizon, double step) {
  EarliestIntercept out;
  auto invalid = [&](Validation v) {
    out.status = InterceptSearchStatus::InvalidInput;
    out.error = std::move(v);
    return out;
  };
  if (auto v = limits.validate(); !v.ok()) return invalid(with_prefix("limits.", v));
  if (auto v = check_point("start", start); !v.ok()) return invalid(v);
  if (auto v = check_range("workpiece.x", workpiece.x, -kMaxCoordinate, kMaxCoordinate, "mm"); !v.ok()) return invalid(v);
  if (auto v = check_range("workpiece.y", workpiece.y, -kMaxCoordinate, kMaxCoordinate, "mm"); !v.ok()) return invalid(v);
  if (auto v = check_range("meeting_z", meeting_z, -kMaxCoordinate, kMaxCoordinate, "mm"); !v.ok()) return invalid(v);
  if (auto v = check_range("workpiece.belt_velocity", workpiece.belt_velocity, -limits.x.max_velocity,
                           limits.x.max_velocity, "mm/s (within the x axis' F)");
      !v.ok())
    return invalid(v);
  if (auto v = check_range_open_low("horizon", horizon, 0.0, 1.0e6, "s"); !v.ok()) return invalid(v);
  if (auto v = check_range_open_low("step", step, 1e-9, horizon, "s"); !v.ok()) return invalid(v);

  // y and z: rest to rest, reachable at every T >= their minimum.
  const motion::AxisMoveInput y{start.y, 0.0, workpiece.y, 0.0, limits.y};
  const motion::AxisMoveInput z{start.z, 0.0, meeting_z, 0.0, limits.z};
  const double t_yz = std::max(motion::axis_durations(y).minimum(), motion::axis_durations(z).minimum());
  const double v_c = workpiece.belt_velocity;
  // x starts at rest: reachable at T iff T >= its minimum for the meeting point of T.
  auto x_slack = [&](double T) {
    const motion::AxisMoveInput x{start.x, 0.0, workpiece.x + v_c * T, v_c, limits.x};
    return T - motion::axis_durations(x).minimum();
  };
  auto found = [&](double T) {
    out.status = InterceptSearchStatus::Found;
    out.meeting_time = T;
    out.meeting = {workpiece.x + v_c * T, workpiece.y, meeting_z};
    return out;
  };
  double prev = t_yz;
  if (prev > horizon) {
    out.status = InterceptSearchStatus::NoneWithinHorizon;
    return out;
  }
  if (x_slack(prev) >= 0.0) return found(prev);
  for (double T = prev + step; T <= horizon + 0.5 * step; T += step) {
    const double t = std::min(T, horizon);
    if (x_slack(t) >= 0.0) {
      double lo = prev, hi = t;
      for (int it = 0; it < 200 && hi - lo > 1e-12; ++it) {
        const double mid = 0.5 * (lo + hi);
        (x_slack(mid) >= 0.0 ? hi : lo) = mid;
      }
      return found(hi);
    }
    prev = t;
  }
  out.status = InterceptSearchStatus::NoneWithinHorizon;
  return out;
}

}  // namespace pickline::path
