// Validation of the S-curve inputs: every field named, every range stated.
#include "pickline/motion/scurve.hpp"

#include <fmt/format.h>

#include <cmath>

namespace pickline::motion {

namespace {
bool in_range(double v, double lo, double hi) noexcept { return v >= lo && v <= hi; }  // false for NaN


// The fields of an S-curve input: member name, the symbol and name a user knows, unit.
constexpr FieldName kMaxVelocity{"max_velocity", "F (max velocity)", "mm/s"};
constexpr FieldName kMaxAcceleration{"max_acceleration", "a_max (max acceleration)", "mm/s^2"};
constexpr FieldName kMaxJerk{"max_jerk", "J_max (max jerk)", "mm/s^3"};
constexpr FieldName kDistance{"distance", "L (distance)", "mm"};
constexpr FieldName kStartVelocity{"start_velocity", "v_s (start velocity)", "mm/s"};
constexpr FieldName kEndVelocity{"end_velocity", "v_e (end velocity)", "mm/s"};
constexpr FieldName kSamplePeriod{"sample_period", "T_s (sample period)", "s"};

// v_s, v_e in [0, F]: the range is given with its meaning.
Validation check_velocity(const FieldName& name, double value, double f) {
  const Range r{0.0, f, false, false};
  if (r.contains(value)) return Validation::valid();
  return Validation::invalid(name, format_value(value), fmt::format("a finite number in {} mm/s (0 to F)", r.text()),
                             r.text());
}

}  // namespace

Validation MotionLimits::validate() const {
  // Fast path: plain comparisons (NaN fails them); messages are built only for a bad field.
  if (in_range(max_velocity, kMinLimit, kMaxVelocityLimit) &&
      in_range(max_acceleration, kMinLimit, kMaxAccelerationLimit) && in_range(max_jerk, kMinLimit, kMaxJerkLimit))
    return Validation::valid();
  if (auto v = check_range(kMaxVelocity, max_velocity, {kMinLimit, kMaxVelocityLimit}); !v.ok()) return v;
  if (auto v = check_range(kMaxAcceleration, max_acceleration, {kMinLimit, kMaxAccelerationLimit}); !v.ok())
    return v;
  if (auto v = check_range(kMaxJerk, max_jerk, {kMinLimit, kMaxJerkLimit}); !v.ok()) return v;
  return Validation::valid();
}

Validation ScurveInput::validate() const {
  if (auto v = limits.validate(); !v.ok()) return v;
  if (in_range(distance, 0.0, kMaxDistance) && in_range(start_velocity, 0.0, limits.max_velocity) &&
      in_range(end_velocity, 0.0, limits.max_velocity))
    return Validation::valid();
  if (auto v = check_range(kDistance, distance, {0.0, kMaxDistance}); !v.ok()) return v;
  if (auto v = check_velocity(kStartVelocity, start_velocity, limits.max_velocity); !v.ok()) return v;
  if (auto v = check_velocity(kEndVelocity, end_velocity, limits.max_velocity); !v.ok()) return v;
  return Validation::valid();
}

Validation validate_sampling(double duration, double period) {
  if (!(std::isfinite(period) && period > 0.0 && period <= 1.0e3)) return check_range(kSamplePeriod, period, {0.0, 1.0e3, true, false});
  if (!(std::isfinite(duration) && duration >= 0.0))
    return Validation::invalid(FieldName{"duration", "profile duration", "s"}, format_value(duration),
                               "a finite number >= 0 s");
  const double count = std::floor(duration / period) + 2.0;
  if (count > static_cast<double>(kMaxSamples))
    return Validation::invalid(kSamplePeriod, format_value(period),
                               fmt::format("at least {:g} s for a {:g} s profile (at most {} samples)",
                                           duration / static_cast<double>(kMaxSamples - 2), duration, kMaxSamples));
  return Validation::valid();
}

}  // namespace pickline::motion
