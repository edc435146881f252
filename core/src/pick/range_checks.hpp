#pragma once
// Private: the range tests of pickline::check_range / check_range_open_low without building a
// Validation when the value is fine (validation runs before every prediction); the message is
// still made by those functions, the one vocabulary.
#include <cmath>

namespace pickline::pick::detail {

[[nodiscard]] inline bool in_closed(double v, double lo, double hi) noexcept {
  return std::isfinite(v) && v >= lo && v <= hi;
}
[[nodiscard]] inline bool in_open_low(double v, double lo, double hi) noexcept {
  return std::isfinite(v) && v > lo && v <= hi;
}

}  // namespace pickline::pick::detail
