// Remote Ethernet messages: `$Cmd,params` requests, `#Cmd,data` / `!Cmd,NN` replies, the
// command names, the Monitoring role's allow-list, GetStatus flags and the error-code texts
// (resources/link/epson_remote_errors.json, Apache-2.0, compiled in).
#include <fmt/format.h>

#include <array>

#include "pickline/link/dobot_text.hpp"
#include "pickline/link/epson_remote.hpp"
#include "protocol_tables.hpp"

namespace pickline::link {

namespace {

char lower(char c) noexcept { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }
bool iequals(std::string_view a, std::string_view b) noexcept {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (lower(a[i]) != lower(b[i])) return false;
  return true;
}

std::string_view trim(std::string_view s) noexcept {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::vector<std::string> split_commas(std::string_view s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= s.size(); ++i) {
    if (i == s.size() || s[i] == ',') {
      out.emplace_back(s.substr(start, i - start));
      start = i + 1;
    }
  }
  return out;
}

bool is_command_char(char c) noexcept {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
}

constexpr std::array<std::pair<EpsonCommand, std::string_view>, 20> kCommands{{
    {EpsonCommand::Login, "Login"},
    {EpsonCommand::Logout, "Logout"},
    {EpsonCommand::Start, "Start"},
    {EpsonCommand::Stop, "Stop"},
    {EpsonCommand::Pause, "Pause"},
    {EpsonCommand::Continue, "Continue"},
    {EpsonCommand::Reset, "Reset"},
    {EpsonCommand::SetMotorsOn, "SetMotorsOn"},
    {EpsonCommand::SetMotorsOff, "SetMotorsOff"},
    {EpsonCommand::Home, "Home"},
    {EpsonCommand::GetIO, "GetIO"},
    {EpsonCommand::SetIO, "SetIO"},
    {EpsonCommand::GetStatus, "GetStatus"},
    {EpsonCommand::GetErrMsg, "GetErrMsg"},
    {EpsonCommand::GetCurRobot, "GetCurRobot"},
    {EpsonCommand::SetCurRobot, "SetCurRobot"},
    {EpsonCommand::Execute, "Execute"},
    {EpsonCommand::Abort, "Abort"},
    {EpsonCommand::GetVariable, "GetVariable"},
    {EpsonCommand::SetVariable, "SetVariable"},
}};

// Flag members in TestFirst order (first character first).
constexpr std::array<bool EpsonStatus::*, 11> kTestFirst{
    &EpsonStatus::test,   &EpsonStatus::teach,     &EpsonStatus::auto_mode, &EpsonStatus::warning,
    &EpsonStatus::serror, &EpsonStatus::safeguard, &EpsonStatus::estop,     &EpsonStatus::error,
    &EpsonStatus::paused, &EpsonStatus::running,   &EpsonStatus::ready};

bool EpsonStatus::*flag_at(std::size_t i, EpsonFlagOrder order) noexcept {
  return order == EpsonFlagOrder::TestFirst ? kTestFirst[i] : kTestFirst[10 - i];
}

}  // namespace

std::string_view terminator_text(LineTerminator terminator) noexcept {
  switch (terminator) {
    case LineTerminator::CR:
      return "\r";
    case LineTerminator::LF:
      return "\n";
    case LineTerminator::CRLF:
      return "\r\n";
  }
  return "\r\n";
}

std::string encode_request(const EpsonRequest& request, LineTerminator terminator) {
  std::string out = "$" + request.command;
  for (const auto& p : request.params) out += "," + p;
  out += terminator_text(terminator);
  return out;
}

std::string encode_reply(const EpsonReply& reply, LineTerminator terminator) {
  std::string out;
  if (reply.ok) {
    out = "#" + reply.command;
    for (const auto& f : reply.fields) out += "," + f;
  } else {
    out = fmt::format("!{},{:02d}", reply.command, reply.error_code);
  }
  out += terminator_text(terminator);
  return out;
}

EpsonRequestParse parse_request_line(std::string_view line) {
  EpsonRequestParse out;
  line = trim(line);
  const std::size_t comma = line.find(',');
  std::string_view head = line.substr(0, comma);
  if (line.empty() || line.front() != '$') {
    // The reply names what the client seems to have meant (assumption, docs/link-protocols.md).
    std::string guess;
    for (char c : head)
      if (is_command_char(c)) guess.push_back(c);
    out.command = guess;
    out.error_code = 10;
    return out;
  }
  head.remove_prefix(1);
  head = trim(head);
  bool name_ok = !head.empty();
  for (char c : head) name_ok = name_ok && is_command_char(c);
  if (!name_ok) {
    for (char c : head)
      if (is_command_char(c)) out.command.push_back(c);
    out.error_code = 12;
    return out;
  }
  EpsonRequest r;
  r.command = std::string(head);
  if (comma != std::string_view::npos)
    for (auto& p : split_commas(line.substr(comma + 1))) r.params.emplace_back(trim(p));
  out.command = r.command;
  out.request = std::move(r);
  return out;
}

Parsed<EpsonReply> parse_reply_line(std::string_view line) {
  line = trim(line);
  if (line.empty()) return Parsed<EpsonReply>::failure("empty reply line");
  const char lead = line.front();
  if (lead != '#' && lead != '!')
    return Parsed<EpsonReply>::failure(
        fmt::format("reply '{}' must start with '#' (success) or '!' (error)", printable_excerpt(line)));
  auto parts = split_commas(line.substr(1));
  EpsonReply r;
  r.ok = lead == '#';
  r.command = std::string(trim(parts.front()));
  if (r.command.empty())
    return Parsed<EpsonReply>::failure(fmt::format("reply '{}' names no command", printable_excerpt(line)));
  for (char c : r.command)
    if (!is_command_char(c))
      return Parsed<EpsonReply>::failure(fmt::format(
          "reply command '{}' may only hold letters, digits and '_'", printable_excerpt(r.command)));
  if (r.ok) {
    for (std::size_t i = 1; i < parts.size(); ++i) r.fields.push_back(std::move(parts[i]));
    return Parsed<EpsonReply>::success(std::move(r));
  }
  if (parts.size() != 2)
    return Parsed<EpsonReply>::failure(
        fmt::format("error reply '{}' must be !Cmd,NN (one code)", printable_excerpt(line)));
  const auto code = parse_int(trim(parts[1]));
  if (!code || *code < 0 || *code > 99)
    return Parsed<EpsonReply>::failure(
        fmt::format("error reply code '{}' must be a number 0..99", printable_excerpt(parts[1])));
  r.error_code = *code;
  return Parsed<EpsonReply>::success(std::move(r));
}

std::string_view command_name(EpsonCommand command) noexcept {
  for (const auto& [c, n] : kCommands)
    if (c == command) return n;
  return "Unknown";
}

std::optional<EpsonCommand> epson_command_from_name(std::string_view name) noexcept {
  for (const auto& [c, n] : kCommands)
    if (iequals(n, name)) return c;
  return std::nullopt;
}

bool permitted(EpsonRole role, std::string_view command) noexcept {
  if (role == EpsonRole::Operator) return !command.empty();
  // Monitoring: Login, Logout, and "Get" followed by an upper-case letter (GetStatus, GetIO, ...);
  // every other command, known or not, is refused.
  if (command == "Login" || command == "Logout") return true;
  if (command.size() < 4 || command.substr(0, 3) != "Get" || !(command[3] >= 'A' && command[3] <= 'Z'))
    return false;
  for (char c : command)
    if (!is_command_char(c)) return false;
  return true;
}

std::optional<std::string> encode_request_as(EpsonRole role, const EpsonRequest& request,
                                             LineTerminator terminator) {
  if (!permitted(role, request.command)) return std::nullopt;
  for (const auto& p : request.params)
    if (p.find_first_of("\r\n") != std::string::npos) return std::nullopt;  // no smuggled second line
  return encode_request(request, terminator);
}

const char* to_string(EpsonPhase phase) noexcept {
  switch (phase) {
    case EpsonPhase::Reset:
      return "reset";
    case EpsonPhase::Ready:
      return "ready";
    case EpsonPhase::Running:
      return "running";
    case EpsonPhase::Paused:
      return "paused";
    case EpsonPhase::Unknown:
      return "unknown";
  }
  return "unknown";
}

EpsonPhase phase_of(const EpsonStatus& s) noexcept {
  const int bits = (s.ready ? 1 : 0) | (s.running ? 2 : 0) | (s.paused ? 4 : 0);
  switch (bits) {
    case 0:
      return EpsonPhase::Reset;
    case 1:
      return EpsonPhase::Ready;
    case 2:
      return EpsonPhase::Running;
    case 4:
      return EpsonPhase::Paused;
    default:
      return EpsonPhase::Unknown;
  }
}

Parsed<EpsonStatus> parse_status_reply(const EpsonReply& reply, EpsonFlagOrder order) {
  if (!reply.ok)
    return Parsed<EpsonStatus>::failure(fmt::format("GetStatus failed: !{},{:02d} ({})", reply.command,
                                                    reply.error_code, remote_error_text(reply.error_code)));
  if (!iequals(reply.command, "GetStatus"))
    return Parsed<EpsonStatus>::failure(
        fmt::format("reply to {} is not a GetStatus reply", printable_excerpt(reply.command)));
  if (reply.fields.size() != 2)
    return Parsed<EpsonStatus>::failure(fmt::format(
        "GetStatus reply must hold 2 fields (11 flags, 4-digit code), got {}", reply.fields.size()));
  const std::string_view flags = trim(reply.fields[0]);
  const std::string_view code = trim(reply.fields[1]);
  if (flags.size() != 11)
    return Parsed<EpsonStatus>::failure(fmt::format(
        "GetStatus flags must be 11 characters 0/1, got {} ('{}')", flags.size(), printable_excerpt(flags)));
  EpsonStatus s;
  for (std::size_t i = 0; i < 11; ++i) {
    if (flags[i] != '0' && flags[i] != '1')
      return Parsed<EpsonStatus>::failure(fmt::format("GetStatus flag {} must be 0 or 1, got '{}'", i + 1,
                                                      printable_excerpt(flags.substr(i, 1))));
    s.*flag_at(i, order) = flags[i] == '1';
  }
  bool digits = code.size() == 4;
  for (char c : code) digits = digits && c >= '0' && c <= '9';
  if (!digits)
    return Parsed<EpsonStatus>::failure(
        fmt::format("GetStatus error code must be 4 digits, got '{}'", printable_excerpt(code)));
  s.error_code = *parse_int(code);
  return Parsed<EpsonStatus>::success(s);
}

std::vector<std::string> format_status_fields(const EpsonStatus& status, EpsonFlagOrder order) {
  std::string flags(11, '0');
  for (std::size_t i = 0; i < 11; ++i) flags[i] = status.*flag_at(i, order) ? '1' : '0';
  const int code = status.error_code < 0 ? 0 : status.error_code % 10000;
  return {flags, fmt::format("{:04d}", code)};
}

Parsed<std::string> parse_error_message_reply(const EpsonReply& reply) {
  if (!reply.ok)
    return Parsed<std::string>::failure(fmt::format("GetErrMsg failed: !{},{:02d} ({})", reply.command,
                                                    reply.error_code, remote_error_text(reply.error_code)));
  if (!iequals(reply.command, "GetErrMsg"))
    return Parsed<std::string>::failure(
        fmt::format("reply to {} is not a GetErrMsg reply", printable_excerpt(reply.command)));
  std::string text;
  for (std::size_t i = 0; i < reply.fields.size(); ++i) text += (i ? "," : "") + reply.fields[i];
  return Parsed<std::string>::success(std::string(trim(text)));
}

std::string remote_error_text(int code) {
  const auto& table = detail::epson_remote_errors();
  const auto it = table.find(code);
  return it == table.end() ? fmt::format("unknown remote command error {:02d}", code) : it->second;
}

std::vector<int> remote_error_codes() {
  std::vector<int> codes;
  for (const auto& [code, text] : detail::epson_remote_errors()) codes.push_back(code);
  return codes;
}

}  // namespace pickline::link
