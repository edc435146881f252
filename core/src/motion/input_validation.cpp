// Validation of the S-curve inputs: every field named, every range stated.
#include "pickline/motion/scurve.hpp"

#include <fmt/format.h>

#include <cmath>

namespace pickline::motion {

namespace {
bool in_range(double v, double lo, double hi) noexcept { return v >= lo && v <= hi; }  // false for NaN
}  // namespace

Validation MotionLimits::validate() const {
  // Fast path: plain comparisons (NaN fails them); messages are built only for a bad field.
  if (in_range(max_velocity, kMinLimit, kMaxVelocityLimit) &&
      in_range(max_acceleration, kMinLimit, kMaxAccelerationLimit) && in_range(max_jerk, kMinLimit, kMaxJerkLimit))
    return Validation::valid();
  if (auto v = check_range("max_velocity (F)", max_velocity, kMinLimit, kMaxVelocityLimit, "mm/s"); !v.ok())
    return v;
  if (auto v = check_range("max_acceleration (a_max)", max_acceleration, kMinLimit, kMaxAccelerationLimit,
                           "mm/s^2");
      !v.ok())
    return v;
  if (auto v = check_range("max_jerk (J_max)", max_jerk, kMinLimit, kMaxJerkLimit, "mm/s^3"); !v.ok())
    return v;
  return Validation::valid();
}

Validation ScurveInput::validate() const {
  if (auto v = limits.validate(); !v.ok()) return v;
  if (in_range(distance, 0.0, kMaxDistance) && in_range(start_velocity, 0.0, limits.max_velocity) &&
      in_range(end_velocity, 0.0, limits.max_velocity))
    return Validation::valid();
  if (auto v = check_range("distance (L)", distance, 0.0, kMaxDistance, "mm"); !v.ok()) return v;
  if (auto v = check_range("start_velocity (v_s)", start_velocity, 0.0, limits.max_velocity, "mm/s (0 to F)");
      !v.ok())
    return v;
  if (auto v = check_range("end_velocity (v_e)", end_velocity, 0.0, limits.max_velocity, "mm/s (0 to F)");
      !v.ok())
    return v;
  return Validation::valid();
}

Validation validate_sampling(double duration, double period) {
  if (auto v = check_range_open_low("sample_period (T_s)", period, 0.0, kMaxSamplePeriod, "s"); !v.ok()) return v;
  if (!(std::isfinite(duration) && duration >= 0.0))
    return Validation::invalid("duration", fmt::format("duration must be finite and >= 0 s, got {}", duration));
  const double count = std::floor(duration / period) + 2.0;
  if (count > static_cast<double>(kMaxSamples))
    return Validation::invalid(
        "sample_period (T_s)",
        fmt::format("sample_period (T_s) must be at least {:g} s for a {:g} s profile (at most {} samples), got {:g}",
                    duration / static_cast<double>(kMaxSamples - 2), duration, kMaxSamples, period));
  return Validation::valid();
}

}  // namespace pickline::motion
