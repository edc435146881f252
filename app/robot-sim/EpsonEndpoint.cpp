#include "EpsonEndpoint.h"

#include <algorithm>
#include <cstdlib>

#include "pickline/link/dobot_text.hpp"

namespace pickline::robotsim {

int EpsonEndpoint::errorCode() const {
  if (!m_robot.alarmActive()) return 0;
  const auto& a = m_robot.alarms();
  int id = 0;
  if (!a.controller.empty()) id = a.controller.back();
  for (const auto& s : a.servos)
    if (!s.empty()) id = s.back();
  return std::clamp(std::abs(id), 1, 9999);
}

link::EpsonStatus EpsonEndpoint::status() const {
  link::EpsonStatus s;
  s.error = m_robot.alarmActive();
  s.estop = m_robot.estopLatched();
  s.paused = m_robot.paused() && !s.error;
  s.running = !s.error && !s.paused && (m_programRunning || m_robot.busy()) && m_robot.enabled();
  s.ready = m_robot.enabled() && !s.error && !s.running && !s.paused;
  s.auto_mode = true;  // Remote Ethernet control needs AUTO mode
  s.error_code = errorCode();
  return s;
}

std::string EpsonEndpoint::handleLine(std::string_view line, double t) {
  const link::EpsonRequestParse parsed = link::parse_request_line(line);
  auto error = [&](const std::string& cmd, int code) {
    link::EpsonReply r;
    r.ok = false;
    r.command = cmd;
    r.error_code = code;
    m_log.write(t, "epson", {{"text", std::string(line)}, {"error", code}});
    return link::encode_reply(r);
  };
  auto ok = [&](const std::string& cmd, std::vector<std::string> fields = {}) {
    link::EpsonReply r;
    r.command = cmd;
    r.fields = std::move(fields);
    m_log.write(t, "epson", {{"text", std::string(line)}, {"error", 0}});
    return link::encode_reply(r);
  };
  if (!parsed.request) return error(parsed.command, parsed.error_code);
  const link::EpsonRequest& req = *parsed.request;
  const auto command = link::epson_command_from_name(req.command);
  if (!command) return error(req.command, 11);
  const std::string name(link::command_name(*command));
  const std::size_t n = req.params.size();
  if (*command == link::EpsonCommand::Login) {
    if (n > 1) return error(name, 14);
    if (!m_password.empty() && (n == 0 || req.params[0] != m_password)) return error(name, 13);
    m_loggedIn = true;
    return ok(name);
  }
  if (!m_loggedIn) return error(name, 11);
  switch (*command) {
    case link::EpsonCommand::Logout:
      if (n != 0) return error(name, 14);
      m_loggedIn = false;
      return ok(name);
    case link::EpsonCommand::GetStatus:
      if (n != 0) return error(name, 14);
      return ok(name, link::format_status_fields(status()));
    case link::EpsonCommand::GetErrMsg: {
      if (n != 1) return error(name, 14);
      const auto code = link::parse_int(req.params[0]);
      if (!code || *code < 0 || *code > 9999) return error(name, 15);
      if (*code == 0) return ok(name, {"No error"});
      if (*code == errorCode()) return ok(name, {m_robot.alarmText().empty() ? "alarm" : m_robot.alarmText()});
      return ok(name, {"Unknown error code " + std::to_string(*code)});
    }
    case link::EpsonCommand::Start: {
      if (n != 1) return error(name, 14);
      const auto program = link::parse_int(req.params[0]);
      if (!program || *program < 0 || *program > 63) return error(name, 15);
      if (!status().ready) return error(name, 20);
      m_programRunning = true;
      m_program = *program;
      return ok(name);
    }
    case link::EpsonCommand::Stop:
      if (n != 0) return error(name, 14);
      m_programRunning = false;
      m_robot.stopAndClear(t, "Epson Stop");
      return ok(name);
    case link::EpsonCommand::Pause:
      if (n != 0) return error(name, 14);
      if (!m_robot.enabled() || m_robot.alarmActive()) return error(name, 20);
      m_robot.setPaused(true, t, "Epson Pause");
      return ok(name);
    case link::EpsonCommand::Continue:
      if (n != 0) return error(name, 14);
      if (!m_robot.paused()) return error(name, 20);
      m_robot.setPaused(false, t, "Epson Continue");
      return ok(name);
    case link::EpsonCommand::Reset:
      if (n != 0) return error(name, 14);
      m_programRunning = false;
      m_robot.clearErrors(t, "Epson Reset");
      return ok(name);
    case link::EpsonCommand::SetMotorsOn:
    case link::EpsonCommand::SetMotorsOff: {
      if (n != 1) return error(name, 14);
      const auto robot = link::parse_int(req.params[0]);
      if (!robot || *robot != 1) return error(name, 15);
      const bool on = *command == link::EpsonCommand::SetMotorsOn;
      if (on && m_robot.alarmActive()) return error(name, 20);
      m_robot.setEnabled(on, t, on ? "Epson SetMotorsOn" : "Epson SetMotorsOff");
      return ok(name);
    }
    case link::EpsonCommand::GetCurRobot:
      if (n != 0) return error(name, 14);
      return ok(name, {"1"});
    default:
      // Known Remote Ethernet commands the simulator does not implement (Home, GetIO, SetIO,
      // Execute, Abort, GetVariable, SetVariable, SetCurRobot).
      return error(name, 11);
  }
}

}  // namespace pickline::robotsim
