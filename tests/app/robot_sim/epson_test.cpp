// pickline-robot-sim: the Epson RC+ Remote Ethernet endpoint: error codes, login, status of the
// shared robot, split and coalesced lines, one client at a time, the silence timeout, disconnect.
#include <gtest/gtest.h>

#include "pickline/link/epson_remote.hpp"
#include "robot_sim_harness.h"

using namespace pickline;
using namespace pickline::testing;

namespace {

class EpsonClient {
 public:
  explicit EpsonClient(int port) { c.connectTo(port); }
  //! Sends a request line and returns the reply line (without CR LF).
  std::string ask(const std::string& line) {
    c.send(line + "\r\n");
    return next();
  }
  std::string next(int timeoutMs = 3000) {
    const auto t0 = Clock::now();
    while (buffer.find("\r\n") == std::string::npos) {
      if (secondsSince(t0) * 1000.0 > timeoutMs || c.closed) return "<none>";
      buffer += c.receive(20);
    }
    const auto end = buffer.find("\r\n");
    std::string line = buffer.substr(0, end);
    buffer.erase(0, end + 2);
    return line;
  }
  link::EpsonStatus status() {
    const auto reply = link::parse_reply_line(ask("$GetStatus"));
    EXPECT_TRUE(reply.ok());
    const auto st = link::parse_status_reply(*reply.value);
    EXPECT_TRUE(st.ok()) << st.error;
    return st.value.value_or(link::EpsonStatus{});
  }
  TcpClient c;
  std::string buffer;
};

}  // namespace

TEST(Epson, LoginErrorCodesAndTheStatusOfTheSharedRobot) {
  SimSession s({"--time-scale", "10", "--epson-password", "secret"});
  EpsonClient e(s.sim.port("epson_port"));
  EXPECT_EQ(e.ask("$GetStatus"), "!GetStatus,11") << "not logged in";
  EXPECT_EQ(e.ask("$Login,wrong"), "!Login,13");
  EXPECT_EQ(e.ask("$Login"), "!Login,13");
  EXPECT_EQ(e.ask("$Login,secret"), "#Login");
  EXPECT_EQ(e.ask("GetStatus"), "!GetStatus,10") << "no $";
  EXPECT_EQ(e.ask("$"), "!,12") << "empty command";
  EXPECT_EQ(e.ask("$Bogus"), "!Bogus,11");
  EXPECT_EQ(e.ask("$Home"), "!Home,11") << "known but not implemented";
  EXPECT_EQ(e.ask("$Start"), "!Start,14");
  EXPECT_EQ(e.ask("$Start,abc"), "!Start,15");
  EXPECT_EQ(e.ask("$GetStatus,1"), "!GetStatus,14");
  EXPECT_EQ(e.ask("$GetErrMsg,x"), "!GetErrMsg,15");
  // Disabled robot: not ready, nothing running (phase "reset"), AUTO mode; Start is refused (20).
  link::EpsonStatus st = e.status();
  EXPECT_FALSE(st.ready);
  EXPECT_FALSE(st.running);
  EXPECT_TRUE(st.auto_mode);
  EXPECT_EQ(st.error_code, 0);
  EXPECT_EQ(link::phase_of(st), link::EpsonPhase::Reset);
  EXPECT_EQ(e.ask("$Start,1"), "!Start,20");
  // Enabled over the Dobot dashboard: the same robot is ready.
  ASSERT_EQ(s.dash("EnableRobot()").error_id, 0);
  st = e.status();
  EXPECT_TRUE(st.ready);
  EXPECT_EQ(link::phase_of(st), link::EpsonPhase::Ready);
  EXPECT_EQ(e.ask("$Start,1"), "#Start");
  EXPECT_TRUE(e.status().running);
  EXPECT_EQ(e.ask("$Pause"), "#Pause");
  EXPECT_TRUE(e.status().paused);
  EXPECT_EQ(s.dash("RobotMode()").values, "10") << "Epson Pause pauses the Dobot queue";
  EXPECT_EQ(e.ask("$Continue"), "#Continue");
  EXPECT_EQ(e.ask("$Continue"), "!Continue,20") << "not paused";
  EXPECT_EQ(e.ask("$Stop"), "#Stop");
  EXPECT_TRUE(e.status().ready);
  // An alarm: Error flag, its code, its text.
  ASSERT_EQ(s.dash("SimFault(alarm,-2)").error_id, 0);
  st = e.status();
  EXPECT_TRUE(st.error);
  EXPECT_FALSE(st.ready);
  EXPECT_EQ(st.error_code, 2);
  EXPECT_EQ(e.ask("$GetErrMsg,2"), "#GetErrMsg,collision detected");
  EXPECT_EQ(e.ask("$GetErrMsg,0"), "#GetErrMsg,No error");
  EXPECT_EQ(e.ask("$Reset"), "#Reset");
  EXPECT_FALSE(e.status().error);
  EXPECT_EQ(s.dash("RobotMode()").values, "5") << "Epson Reset clears the alarm";
  // Emergency stop: the EStop flag until Reset.
  ASSERT_EQ(s.dash("EmergencyStop()").error_id, 0);
  st = e.status();
  EXPECT_TRUE(st.estop);
  EXPECT_TRUE(st.error);
  EXPECT_EQ(st.error_code, 1000);
  EXPECT_EQ(e.ask("$SetMotorsOn,1"), "!SetMotorsOn,20");
  EXPECT_EQ(e.ask("$Reset"), "#Reset");
  EXPECT_FALSE(e.status().estop);
  EXPECT_EQ(e.ask("$SetMotorsOn,2"), "!SetMotorsOn,15");
  EXPECT_EQ(e.ask("$SetMotorsOn,1"), "#SetMotorsOn");
  EXPECT_EQ(s.dash("RobotMode()").values, "5");
  EXPECT_EQ(e.ask("$GetCurRobot"), "#GetCurRobot,1");
  EXPECT_EQ(e.ask("$Logout"), "#Logout");
  EXPECT_EQ(e.ask("$GetStatus"), "!GetStatus,11");
}

TEST(Epson, SplitAndCoalescedLinesAndEveryTerminator) {
  SimSession s({"--time-scale", "10"});
  EpsonClient e(s.sim.port("epson_port"));
  EXPECT_EQ(e.ask("$Login"), "#Login") << "no password set: any login succeeds";
  // Byte by byte.
  for (char ch : std::string("$GetCurRobot\r\n")) {
    e.c.send(std::string(1, ch));
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  EXPECT_EQ(e.next(), "#GetCurRobot,1");
  // Two requests in one write, LF and CR terminators.
  e.c.send("$GetCurRobot\n$GetCurRobot\r");
  EXPECT_EQ(e.next(), "#GetCurRobot,1");
  EXPECT_EQ(e.next(), "#GetCurRobot,1");
  // A CR LF split across writes is one terminator (no empty request in between).
  e.c.send("$GetCurRobot\r");
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  e.c.send("\n$GetCurRobot\r\n");
  EXPECT_EQ(e.next(), "#GetCurRobot,1");
  EXPECT_EQ(e.next(), "#GetCurRobot,1");
  EXPECT_EQ(e.next(300), "<none>");
}

TEST(Epson, OneClientAtATimeAndLoginAgainAfterADisconnect) {
  SimSession s({"--time-scale", "10"});
  auto first = std::make_unique<EpsonClient>(s.sim.port("epson_port"));
  EXPECT_EQ(first->ask("$Login"), "#Login");
  EpsonClient second(s.sim.port("epson_port"));
  EXPECT_TRUE(second.c.waitClosed(2000)) << "the controller takes one client";
  EXPECT_EQ(first->ask("$GetCurRobot"), "#GetCurRobot,1");
  first.reset();  // disconnect
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EpsonClient third(s.sim.port("epson_port"));
  EXPECT_EQ(third.ask("$GetStatus"), "!GetStatus,11") << "a new connection must log in again";
  EXPECT_EQ(third.ask("$Login"), "#Login");
  bool refused = false;
  for (const auto& c : s.sim.events("connection")) refused = refused || (c.at("port") == "epson" && c.at("state") == "refused");
  EXPECT_TRUE(refused);
}

TEST(Epson, ASilentClientIsDroppedAfterTheTimeout) {
  // 2 simulated seconds at K = 10: 0.2 s of wall-clock silence.
  SimSession s({"--time-scale", "10", "--epson-timeout", "2"});
  EpsonClient polling(s.sim.port("epson_port"));
  EXPECT_EQ(polling.ask("$Login"), "#Login");
  // Polling every 50 ms (0.5 simulated s) keeps it for 0.6 s.
  const auto t0 = Clock::now();
  while (secondsSince(t0) < 0.6) {
    ASSERT_EQ(polling.ask("$GetCurRobot"), "#GetCurRobot,1");
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  // Then silence.
  const auto t1 = Clock::now();
  EXPECT_TRUE(polling.c.waitClosed(3000));
  const double silent = secondsSince(t1);
  EXPECT_GT(silent, 0.1);
  EXPECT_LT(silent, 1.0);
  EXPECT_FALSE(s.sim.events("epson_timeout").empty());
}
