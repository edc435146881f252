// The strict number parser of pickline-cli (see option_values.hpp).
#include "option_values.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <string>

#include "command_registry.hpp"

namespace pickline::cli {

namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

// Reasons shared by both parsers; nullopt when none applies.
std::optional<std::string> common_problem(std::string_view text) {
  if (text.empty()) return "is empty (a number is required)";
  for (char c : text)
    if (c == '\n' || c == '\r') return std::string("contains a line break");
  for (char c : text)
    if (is_space(c)) return std::string("contains spaces");
  std::string_view body = text;
  if (body.front() == '+' || body.front() == '-') body.remove_prefix(1);
  std::string lower;
  for (char c : body) lower.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  if (lower == "nan" || lower.rfind("nan(", 0) == 0 || lower == "inf" || lower == "infinity") return std::string("is not a finite number");
  if (lower.rfind("0x", 0) == 0) return std::string("is hexadecimal (only decimal numbers are accepted)");
  if (lower.size() > 1 && lower[0] == '0' && is_digit(lower[1]))
    return std::string("has a leading zero (octal is not accepted: write the decimal number without it)");
  return std::nullopt;
}

}  // namespace

RealParse parse_real(std::string_view text) {
  if (auto p = common_problem(text)) return {std::nullopt, *p};
  // Grammar: [+-] (digits [. digits*] | . digits) [(e|E) [+-] digits]
  std::size_t i = 0;
  const std::size_t n = text.size();
  if (text[i] == '+' || text[i] == '-') ++i;
  const std::size_t mantissa = i;
  std::size_t digits = 0;
  while (i < n && is_digit(text[i])) ++i, ++digits;
  if (i < n && text[i] == '.') {
    ++i;
    while (i < n && is_digit(text[i])) ++i, ++digits;
  }
  if (digits == 0) return {std::nullopt, "is not a number"};
  if (i < n && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < n && (text[i] == '+' || text[i] == '-')) ++i;
    std::size_t exp_digits = 0;
    while (i < n && is_digit(text[i])) ++i, ++exp_digits;
    if (exp_digits == 0) return {std::nullopt, "is not a number (incomplete exponent)"};
  }
  if (i != n) return {std::nullopt, "is not a number"};

  const bool negative = text.front() == '-';
  const std::string_view digits_text = text.substr(mantissa);  // from_chars takes no sign '+'
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(digits_text.data(), digits_text.data() + digits_text.size(), value);
  if (ec == std::errc::result_out_of_range) {
    // Overflow or underflow: strtod tells which (the text is plain ASCII decimal, the C locale).
    const std::string copy(digits_text);
    const double r = std::strtod(copy.c_str(), nullptr);
    if (std::isinf(r) || std::abs(r) >= DBL_MAX)
      return {std::nullopt, "is out of range (beyond the largest double, about 1.8e308)"};
    return {std::nullopt, "is too small to be represented (magnitude below 2.2e-308; write 0 for zero)"};
  }
  if (ec != std::errc() || ptr != digits_text.data() + digits_text.size()) return {std::nullopt, "is not a number"};
  if (!std::isfinite(value)) return {std::nullopt, "is out of range (beyond the largest double, about 1.8e308)"};
  if (value != 0.0 && std::abs(value) < DBL_MIN)
    return {std::nullopt, "is too small to be represented (magnitude below 2.2e-308; write 0 for zero)"};
  if (value == 0.0) return {0.0, {}};  // "-0" reads as 0
  return {negative ? -value : value, {}};
}

UnsignedParse parse_unsigned(std::string_view text) {
  if (auto p = common_problem(text)) return {std::nullopt, *p};
  if (text.front() == '-') {
    bool digits_only = text.size() > 1;
    for (char c : text.substr(1)) digits_only = digits_only && is_digit(c);
    if (!digits_only) return {std::nullopt, "is not an integer"};
    if (text.find_first_not_of("-0") == std::string_view::npos) return {std::nullopt, "has a sign (write the digits only)"};
    return {std::nullopt, "is negative"};
  }
  if (text.front() == '+') return {std::nullopt, "has a sign (write the digits only)"};
  for (char c : text)
    if (!is_digit(c)) return {std::nullopt, "is not an integer (digits only)"};
  std::uint64_t value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value, 10);
  if (ec == std::errc::result_out_of_range) return {std::nullopt, "is too large (at most 18446744073709551615)"};
  if (ec != std::errc() || ptr != text.data() + text.size()) return {std::nullopt, "is not an integer"};
  return {value, {}};
}

std::string quote_value(std::string_view text) {
  constexpr std::size_t kShown = 48;
  std::string out = "'";
  std::size_t shown = 0;
  for (char c : text) {
    if (shown == kShown) {
      out += fmt::format("...' ({} characters)", text.size());
      return out;
    }
    ++shown;
    const auto u = static_cast<unsigned char>(c);
    switch (c) {
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      case '\\': out += "\\\\"; break;
      case '\'': out += "\\'"; break;
      default:
        if (u < 0x20 || u == 0x7f) out += fmt::format("\\x{:02x}", u);
        else out.push_back(c);
    }
  }
  out.push_back('\'');
  return out;
}

double real_option(std::string_view option, std::string_view text) {
  const RealParse r = parse_real(text);
  if (!r.value) throw UsageError{fmt::format("{}: {} {}", option, quote_value(text), r.problem)};
  return *r.value;
}

double real_option(std::string_view option, std::string_view text, double lo, double hi, std::string_view unit) {
  const double v = real_option(option, text);
  if (!(v >= lo && v <= hi))
    throw UsageError{fmt::format("{}: must be a number in [{:g}, {:g}] {}, got {}", option, lo, hi, unit, quote_value(text))};
  return v;
}

std::uint64_t integer_option(std::string_view option, std::string_view text, std::uint64_t lo, std::uint64_t hi) {
  const UnsignedParse r = parse_unsigned(text);
  if (!r.value)
    throw UsageError{fmt::format("{}: {} {}; {} takes an integer in [{}, {}]", option, quote_value(text), r.problem, option,
                                 lo, hi)};
  if (*r.value < lo || *r.value > hi)
    throw UsageError{fmt::format("{}: must be an integer in [{}, {}], got {}", option, lo, hi, quote_value(text))};
  return *r.value;
}

std::vector<double> real_list_option(std::string_view option, std::string_view text, std::size_t max_values) {
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    if (values.size() == max_values)
      throw UsageError{fmt::format("{}: more than {} values (the documented limit per list)", option, max_values)};
    const std::string_view item = text.substr(start, comma == std::string_view::npos ? std::string_view::npos
                                                                                     : comma - start);
    const RealParse r = parse_real(item);
    if (!r.value)
      throw UsageError{fmt::format("{}: value {} of the list {}: {} {}", option, values.size() + 1, quote_value(text),
                                   quote_value(item), r.problem)};
    values.push_back(*r.value);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return values;
}

XY point_option(std::string_view option, std::string_view text) {
  const std::size_t comma = text.find(',');
  if (comma == std::string_view::npos || text.find(',', comma + 1) != std::string_view::npos)
    throw UsageError{fmt::format("{}: expected X,Y in mm (two numbers, one comma), got {}", option, quote_value(text))};
  const RealParse x = parse_real(text.substr(0, comma));
  const RealParse y = parse_real(text.substr(comma + 1));
  if (!x.value)
    throw UsageError{fmt::format("{}: X of {} {}", option, quote_value(text), x.problem)};
  if (!y.value)
    throw UsageError{fmt::format("{}: Y of {} {}", option, quote_value(text), y.problem)};
  return {*x.value, *y.value};
}

std::string path_option(std::string_view option, const std::optional<std::string>& text) {
  if (!text) return {};
  if (text->empty()) throw UsageError{fmt::format("{}: the file name is empty", option)};
  return *text;
}

CLI::Option* add_text_option(CLI::App* cmd, const std::string& name, std::optional<std::string>& target,
                             const std::string& description) {
  auto* opt = cmd->add_option_function<std::string>(
      name, [&target](const std::string& text) { target = text; }, description);
  opt->type_name("VALUE");
  opt->multi_option_policy(CLI::MultiOptionPolicy::Throw);
  return opt;
}

}  // namespace pickline::cli
