// Exponential reconnect backoff: delay(n) = min(initial * factor^n, max).
#include "pickline/link/reconnect_backoff.hpp"

#include <fmt/format.h>

#include <cmath>

namespace pickline::link {

Validation ReconnectBackoff::validate() const {
  if (auto v = check_range("initial_delay", initial_delay, 0.001, 3600.0, "s"); !v.ok()) return v;
  if (auto v = check_range("factor", factor, 1.0, 10.0, ""); !v.ok()) return v;
  if (auto v = check_range("max_delay", max_delay, initial_delay, 3600.0, "s"); !v.ok()) return v;
  if (max_attempts < 0 || max_attempts > 1000000)
    return Validation::invalid("max_attempts",
                               fmt::format("max_attempts must be in [0, 1000000], got {}", max_attempts));
  return Validation::valid();
}

double ReconnectBackoff::delay(int attempt) const noexcept {
  if (attempt < 0) attempt = 0;
  // factor^attempt overflows to inf for large attempts; min() then yields max_delay.
  const double d = initial_delay * std::pow(factor, static_cast<double>(attempt));
  return std::isfinite(d) ? std::min(d, max_delay) : max_delay;
}

bool ReconnectBackoff::exhausted(int attempts_made) const noexcept {
  return !enabled || (max_attempts > 0 && attempts_made >= max_attempts);
}

}  // namespace pickline::link
