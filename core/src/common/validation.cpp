#include "pickline/common/validation.hpp"

#include <fmt/format.h>

#include <cmath>

namespace pickline {

namespace {
std::string format_value(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return fmt::format("{:g}", value);
}
}  // namespace

Validation with_prefix(const char* prefix, Validation v) {
  if (v.ok()) return v;
  v.field.insert(0, prefix);
  v.message.insert(0, prefix);
  return v;
}

Validation check_range(const char* field, double value, double lo, double hi, const char* unit) {
  if (std::isfinite(value) && value >= lo && value <= hi) return Validation::valid();
  return Validation::invalid(field, fmt::format("{} must be a finite number in [{}, {}] {}, got {}", field,
                                                format_value(lo), format_value(hi), unit,
                                                format_value(value)));
}

Validation check_range_open_low(const char* field, double value, double lo, double hi,
                                const char* unit) {
  if (std::isfinite(value) && value > lo && value <= hi) return Validation::valid();
  return Validation::invalid(field, fmt::format("{} must be a finite number in ({}, {}] {}, got {}", field,
                                                format_value(lo), format_value(hi), unit,
                                                format_value(value)));
}

}  // namespace pickline
