#pragma once
// The Epson RC+ Remote Ethernet front end of the simulated controller (docs/robot-sim.md,
// section 4, "Epson RC+ Remote Ethernet"): Login / Logout, GetStatus, GetErrMsg, Start / Stop / Pause / Continue / Reset,
// SetMotorsOn / Off, GetCurRobot, on the same robot the Dobot ports drive. Plain C++: one line in,
// one reply line out; SimServer owns the socket (one client at a time, the silence timeout).
#include <string>
#include <string_view>

#include "GroundTruthLog.h"
#include "RobotController.h"
#include "pickline/link/epson_remote.hpp"

namespace pickline::robotsim {

class EpsonEndpoint {
 public:
  EpsonEndpoint(std::string password, RobotController& robot, GroundTruthLog& log)
      : m_password(std::move(password)), m_robot(robot), m_log(log) {}

  //! The reply (with CR LF) to one request line (without its terminator) at simulated time t.
  [[nodiscard]] std::string handleLine(std::string_view line, double t);
  //! A new client: logged out, no program running from its point of view is kept.
  void clientConnected() { m_loggedIn = false; }
  //! The status GetStatus reports now.
  [[nodiscard]] link::EpsonStatus status() const;
  //! The 4-digit error code of the present alarm (0 = none).
  [[nodiscard]] int errorCode() const;

 private:
  std::string m_password;
  RobotController& m_robot;
  GroundTruthLog& m_log;
  bool m_loggedIn{false};
  bool m_programRunning{false};
  int m_program{0};
};

}  // namespace pickline::robotsim
