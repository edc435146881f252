// The error vocabulary (see validation.hpp): structured errors, faithful numbers, escaped text.
#include "pickline/common/validation.hpp"

#include <fmt/format.h>

#include <cmath>

namespace pickline {

namespace {

std::string bound_text(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return fmt::format("{:g}", value == 0.0 ? 0.0 : value);
}

std::string unit_suffix(std::string_view unit) { return unit.empty() ? std::string() : fmt::format(" {}", unit); }

}  // namespace

bool Range::contains(double value) const noexcept {
  if (!std::isfinite(value)) return false;
  const bool above = lo_open ? value > lo : value >= lo;
  const bool below = hi_open ? value < hi : value <= hi;
  return above && below;
}

std::string Range::text() const {
  return fmt::format("{}{}, {}{}", lo_open ? '(' : '[', bound_text(lo), bound_text(hi), hi_open ? ')' : ']');
}

std::string format_value(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  if (value == 0.0) return "0";  // -0 reads as a minus sign the user never typed
  return fmt::format("{}", value);
}

std::string escape_text(std::string_view text, std::size_t max_chars) {
  std::string out;
  std::size_t n = 0;
  for (char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    const bool continuation = (c & 0xC0) == 0x80;  // of a UTF-8 character already counted
    if (n >= max_chars && !continuation) {
      out += "...";
      break;
    }
    switch (c) {
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20 || c == 0x7f)
          out += fmt::format("\\x{:02x}", c);
        else
          out.push_back(ch);
    }
    if (!continuation) ++n;  // characters, not bytes
  }
  return out;
}

Validation Validation::invalid(const FieldName& name, std::string value_text, std::string rule_text,
                               std::string range_text) {
  Validation v;
  v.field = std::string(name.field);
  v.label = std::string(name.label);
  v.unit = std::string(name.unit);
  v.range = std::move(range_text);
  v.value = std::move(value_text);
  v.rule = std::move(rule_text);
  v.render();
  return v;
}

void Validation::render() {
  if (rule.empty()) return;
  // "--vmax (/motion/max_velocity): F (...)", "--vmax (/motion/max_velocity)",
  // "/motion/max_velocity: F (...)" or "/motion/max_velocity".
  std::string subject = option.empty() ? field : fmt::format("{} ({})", option, field);
  if (!label.empty()) subject += ": " + label;
  message = fmt::format("{} must be {}", subject, rule);
  if (!value.empty()) message += ", got " + value;
}

Validation with_prefix(const char* prefix, Validation v) {
  if (v.ok()) return v;
  v.field.insert(0, prefix);
  if (v.rule.empty())
    v.message.insert(0, prefix);
  else
    v.render();
  return v;
}

Validation with_option(Validation v, std::string_view option) {
  if (v.ok() || option.empty()) return v;
  v.option = std::string(option);
  if (v.rule.empty())
    v.message = fmt::format("{}: {}", option, v.message);
  else
    v.render();
  return v;
}

Validation check_range(const FieldName& name, double value, const Range& range) {
  if (range.contains(value)) return Validation::valid();
  const std::string r = range.text();
  return Validation::invalid(name, format_value(value),
                             fmt::format("a finite number in {}{}", r, unit_suffix(name.unit)), r);
}

Validation check_range(const char* field, double value, double lo, double hi, const char* unit) {
  return check_range(FieldName{field, {}, unit}, value, Range{lo, hi, false, false});
}

Validation check_range_open_low(const char* field, double value, double lo, double hi, const char* unit) {
  return check_range(FieldName{field, {}, unit}, value, Range{lo, hi, true, false});
}

}  // namespace pickline
