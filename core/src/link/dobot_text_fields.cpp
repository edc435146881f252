// Dobot text layer, field level: request and reply texts, top-level comma splitting, numbers.
// Spec: Dobot-Arm/TCP-IP-Protocol-4AXis README-EN.md, section 2 (message and feedback format).
#include <fmt/format.h>

#include <charconv>
#include <cmath>

#include "pickline/link/dobot_text.hpp"

namespace pickline::link {

namespace {

bool is_blank(char c) noexcept { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

std::string_view trim(std::string_view s) noexcept {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

bool is_name_char(char c) noexcept {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
}

// Index of the bracket that closes the one at `open` ('{' or '['), or npos.
std::size_t matching_close(std::string_view s, std::size_t open) noexcept {
  std::string stack;
  for (std::size_t i = open; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '{' || c == '[' || c == '(') {
      stack.push_back(c == '{' ? '}' : c == '[' ? ']' : ')');
    } else if (c == '}' || c == ']' || c == ')') {
      if (stack.empty() || stack.back() != c) return std::string_view::npos;
      stack.pop_back();
      if (stack.empty()) return i;
    }
  }
  return std::string_view::npos;
}

}  // namespace

std::string encode_request(const DobotRequest& request) {
  std::string out = request.name;
  out.push_back('(');
  for (std::size_t i = 0; i < request.params.size(); ++i) {
    if (i > 0) out.push_back(',');
    out += request.params[i];
  }
  out.push_back(')');
  return out;
}

std::string encode_reply(const DobotReply& reply) {
  return fmt::format("{},{{{}}},{};", reply.error_id, reply.values, reply.echo);
}

std::optional<std::vector<std::string_view>> split_top_level(std::string_view text) {
  std::vector<std::string_view> parts;
  text = trim(text);
  if (text.empty()) return parts;
  std::string stack;
  std::size_t start = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '{' || c == '[' || c == '(') {
      stack.push_back(c == '{' ? '}' : c == '[' ? ']' : ')');
    } else if (c == '}' || c == ']' || c == ')') {
      if (stack.empty() || stack.back() != c) return std::nullopt;
      stack.pop_back();
    } else if (c == ',' && stack.empty()) {
      parts.push_back(trim(text.substr(start, i - start)));
      start = i + 1;
    }
  }
  if (!stack.empty()) return std::nullopt;
  parts.push_back(trim(text.substr(start)));
  return parts;
}

Parsed<DobotRequest> parse_request(std::string_view text) {
  const std::string_view body = trim(text);
  const std::size_t open = body.find('(');
  if (open == std::string_view::npos)
    return Parsed<DobotRequest>::failure(
        fmt::format("request '{}' has no '(' after the command name", printable_excerpt(body)));
  const std::string_view name = trim(body.substr(0, open));
  if (name.empty()) return Parsed<DobotRequest>::failure("request has no command name before '('");
  for (char c : name)
    if (!is_name_char(c))
      return Parsed<DobotRequest>::failure(
          fmt::format("command name '{}' may only hold letters, digits and '_'", printable_excerpt(name)));
  if (body.back() != ')')
    return Parsed<DobotRequest>::failure(
        fmt::format("request '{}' does not end with ')'", printable_excerpt(body)));
  const auto params = split_top_level(body.substr(open + 1, body.size() - open - 2));
  if (!params)
    return Parsed<DobotRequest>::failure(
        fmt::format("request '{}' has unbalanced brackets in its parameters", printable_excerpt(body)));
  DobotRequest r;
  r.name = std::string(name);
  for (auto p : *params) r.params.emplace_back(p);
  r.text = std::string(body);
  return Parsed<DobotRequest>::success(std::move(r));
}

Parsed<DobotReply> parse_reply(std::string_view text) {
  std::string_view body = trim(text);
  if (body.empty() || body.back() != ';')
    return Parsed<DobotReply>::failure(
        fmt::format("reply '{}' does not end with ';'", printable_excerpt(body)));
  body.remove_suffix(1);
  const std::size_t comma = body.find(',');
  if (comma == std::string_view::npos)
    return Parsed<DobotReply>::failure(
        fmt::format("reply '{}' has no ',' after the error id", printable_excerpt(body)));
  const auto id = parse_int(trim(body.substr(0, comma)));
  if (!id)
    return Parsed<DobotReply>::failure(
        fmt::format("reply error id '{}' is not an integer", printable_excerpt(trim(body.substr(0, comma)))));
  std::size_t open = comma + 1;
  while (open < body.size() && is_blank(body[open])) ++open;
  if (open >= body.size() || body[open] != '{')
    return Parsed<DobotReply>::failure(
        fmt::format("reply '{}' has no '{{' after the error id", printable_excerpt(body)));
  const std::size_t close = matching_close(body, open);
  if (close == std::string_view::npos || body[close] != '}')
    return Parsed<DobotReply>::failure(
        fmt::format("reply '{}' has unbalanced braces in its values", printable_excerpt(body)));
  std::size_t rest = close + 1;
  while (rest < body.size() && is_blank(body[rest])) ++rest;
  if (rest >= body.size() || body[rest] != ',')
    return Parsed<DobotReply>::failure(
        fmt::format("reply '{}' has no ',' between the values and the echo", printable_excerpt(body)));
  DobotReply r;
  r.error_id = *id;
  r.values = std::string(trim(body.substr(open + 1, close - open - 1)));
  r.echo = std::string(trim(body.substr(rest + 1)));
  return Parsed<DobotReply>::success(std::move(r));
}

std::string format_number(double value) {
  if (!std::isfinite(value)) return "nan";
  std::string s = fmt::format("{:.6f}", value);
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  if (s == "-0") s = "0";
  return s;
}

std::string format_numbers(const std::vector<double>& values) {
  std::string out;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out.push_back(',');
    out += format_number(values[i]);
  }
  return out;
}

std::optional<double> parse_number(std::string_view text) {
  if (!text.empty() && text.front() == '+') {
    text.remove_prefix(1);
    if (!text.empty() && text.front() == '-') return std::nullopt;
  }
  if (text.empty()) return std::nullopt;
  // from_chars accepts "inf"/"nan" and hex-free general syntax: only digits, sign, '.', 'e'.
  for (char c : text)
    if (!((c >= '0' && c <= '9') || c == '-' || c == '.' || c == 'e' || c == 'E' || c == '+'))
      return std::nullopt;
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc{} || ptr != text.data() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<int> parse_int(std::string_view text) {
  if (!text.empty() && text.front() == '+') {
    text.remove_prefix(1);
    if (!text.empty() && text.front() == '-') return std::nullopt;
  }
  if (text.empty()) return std::nullopt;
  int v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc{} || ptr != text.data() + text.size()) return std::nullopt;
  return v;
}

}  // namespace pickline::link
