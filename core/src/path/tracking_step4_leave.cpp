// Tracking pick, step 4: leaving the belt, from (x, v_c) to a target at rest, synchronized.
#include "tracking_internal.hpp"

namespace pickline::path {

Validation LeaveInput::validate() const {
  if (auto v = limits.validate(); !v.ok()) return with_prefix("limits.", v);
  if (auto v = check_point("start", start); !v.ok()) return v;
  if (auto v = check_point("target", target); !v.ok()) return v;
  if (auto v = check_range("belt_velocity", belt_velocity, -limits.x.max_velocity, limits.x.max_velocity,
                           "mm/s (within the x axis' F)");
      !v.ok())
    return v;
  if (duration) return check_range("duration", *duration, 0.0, 1.0e6, "s");
  return Validation::valid();
}

TrackingResult plan_leave(const LeaveInput& input) {
  if (auto v = input.validate(); !v.ok()) {
    TrackingResult r;
    r.error = std::move(v);
    return r;
  }
  return plan_synchronized_move(
      axis_moves(input.start, Velocity3{input.belt_velocity, 0.0, 0.0}, input.target, Velocity3{}, input.limits),
      input.duration);
}

}  // namespace pickline::path
