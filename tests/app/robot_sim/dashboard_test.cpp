// pickline-robot-sim: start line, flags, and every dashboard command's reply format and error ids
// (the real process over loopback TCP; expectations from the spec's format and hand values).
#include <gtest/gtest.h>

#include "pickline/link/dobot_status.hpp"
#include "robot_sim_harness.h"

using namespace pickline;
using namespace pickline::testing;

TEST(RobotSimStart, PrintsOneJsonLineWithTheBoundPorts) {
  SimProcess sim;
  sim.start({"--time-scale", "10"});
  const std::vector<std::string> names{"dashboard_port", "motion_port", "feedback_port",
                                       "epson_port",     "encoder_port", "detections_port"};
  std::vector<int> ports;
  for (const auto& n : names) {
    ASSERT_TRUE(sim.info.contains(n)) << n << " missing in " << sim.startLine;
    const int p = sim.info.at(n).get<int>();
    EXPECT_GT(p, 0);
    EXPECT_LT(p, 65536);
    ports.push_back(p);
  }
  std::sort(ports.begin(), ports.end());
  EXPECT_EQ(std::unique(ports.begin(), ports.end()), ports.end()) << "ports must be distinct";
  for (const auto& n : names) {
    TcpClient c;
    EXPECT_TRUE(c.connectTo(sim.info.at(n).get<int>())) << n;
  }
  EXPECT_EQ(sim.info.at("time_scale").get<double>(), 10.0);
  EXPECT_EQ(sim.info.at("feedback_period_ms").get<int>(), 8);
  // The log starts with the same settings.
  const auto start = sim.events("start");
  ASSERT_EQ(start.size(), 1u);
  EXPECT_EQ(start[0].at("dashboard_port"), sim.info.at("dashboard_port"));
  EXPECT_EQ(sim.stop(), 0);
  const auto summary = sim.events("summary");
  ASSERT_EQ(summary.size(), 1u) << "SIGTERM writes the summary line";
}

TEST(RobotSimStart, TwoSimulatorsRunSideBySide) {
  SimProcess a, b;
  a.start({"--time-scale", "5"});
  b.start({"--time-scale", "5"});
  EXPECT_NE(a.port("dashboard_port"), b.port("dashboard_port"));
  TcpClient da(a.port("dashboard_port")), db(b.port("dashboard_port"));
  EXPECT_EQ(da.request("EnableRobot()").error_id, 0);
  EXPECT_EQ(da.request("RobotMode()").values, "5");
  EXPECT_EQ(db.request("RobotMode()").values, "4") << "the second simulator is a separate controller";
}

TEST(RobotSimFlags, BadFlagsExitTwoWithOneErrorLineNamingTheFlag) {
  struct Case {
    std::vector<std::string> args;
    std::string flag;
  };
  const std::vector<Case> cases{
      {{"--time-scale", "nan"}, "--time-scale"},
      {{"--time-scale", "0"}, "--time-scale"},
      {{"--time-scale", "5000"}, "--time-scale"},
      {{"--dashboard-port", "70000"}, "--dashboard-port"},
      {{"--motion-port", "abc"}, "--motion-port"},
      {{"--feedback-period-ms", "0"}, "--feedback-period-ms"},
      {{"--speed-scale", "-1"}, "--speed-scale"},
      {{"--jerk-scale", "inf"}, "--jerk-scale"},
      {{"--arch", "12=20,-120,20"}, "--arch"},
      {{"--arch", "0=20,-120"}, "--arch"},
      {{"--home", "0,0,0,0"}, "--home"},
      {{"--home", "1,2"}, "--home"},
      {{"--fault", "bogus"}, "--fault"},
      {{"--fault", "drop,nowhere,1"}, "--fault"},
      {{"--vacuum-do", "17"}, "--vacuum-do"},
      {{"--vacuum-di", "0"}, "--vacuum-di"},
      {{"--pick-tolerance", "0"}, "--pick-tolerance"},
      {{"--rate", "-3"}, "--rate"},
      {{"--stream", "steady"}, "--stream"},
      {{"--encoder-bits", "24"}, "--encoder-bits"},
      {{"--cell", "/nonexistent/cell.json"}, "--cell"},
      {{"--listen", "not-an-address"}, "--listen"},
      {{"--no-such-flag"}, "--no-such-flag"},
  };
  for (const auto& c : cases) {
    const SimRun r = runSim(c.args);
    std::string joined;
    for (const auto& a : c.args) joined += a + " ";
    EXPECT_EQ(r.status, 2) << joined << " stderr: " << r.err;
    EXPECT_EQ(r.err.rfind("error:", 0), 0u) << joined << " stderr: " << r.err;
    EXPECT_NE(r.err.find(c.flag), std::string::npos) << joined << " stderr: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << joined << " one line: " << r.err;
    EXPECT_TRUE(r.out.empty()) << joined << " no start line on a usage error";
  }
}

TEST(RobotSimFlags, APortInUseExitsOneNamingThePort) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(::listen(fd, 1), 0);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  const std::string busy = std::to_string(ntohs(a.sin_port));
  const SimRun r = runSim({"--dashboard-port", "0", "--motion-port", busy, "--feedback-port", "0", "--epson-port", "0",
                           "--encoder-port", "0", "--detections-port", "0"});
  ::close(fd);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("--motion-port"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(busy), std::string::npos) << r.err;
}

TEST(RobotSimFlags, DurationEndsTheRunInSimulatedTime) {
  // 3 simulated seconds at K = 10: about 0.3 s of wall time.
  const auto t0 = Clock::now();
  const SimRun r = runSim({"--dashboard-port", "0", "--motion-port", "0", "--feedback-port", "0", "--epson-port", "0",
                           "--encoder-port", "0", "--detections-port", "0", "--time-scale", "10", "--duration", "3"});
  const double wall = secondsSince(t0);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_LT(wall, 2.5);
  EXPECT_GT(wall, 0.28);
}

class Dashboard : public ::testing::Test {
 protected:
  Dashboard() : s({"--time-scale", "10"}) {}
  SimSession s;
};

TEST_F(Dashboard, ReplyFormatEchoesTheRequest) {
  // Raw text as the spec shows it: "ErrorID,{values},Name(params);".
  s.dashboard.send("RobotMode()");
  (void)s.dashboard.nextReply();
  EXPECT_EQ(s.dashboard.rawReplies, "0,{4},RobotMode();");
  // Case-insensitive names, echo as sent.
  const auto r = s.dash("robotmode()");
  EXPECT_EQ(r.error_id, 0);
  EXPECT_EQ(r.echo, "robotmode()");
}

TEST_F(Dashboard, EnableDisableAndRobotMode) {
  EXPECT_EQ(s.dash("RobotMode()").values, "4");
  EXPECT_EQ(s.dash("EnableRobot()").error_id, 0);
  EXPECT_EQ(s.dash("RobotMode()").values, "5");
  EXPECT_EQ(s.dash("DisableRobot()").error_id, 0);
  EXPECT_EQ(s.dash("RobotMode()").values, "4");
  EXPECT_EQ(s.dash("EnableRobot(0.5)").error_id, 0);
  EXPECT_EQ(s.dash("EnableRobot(1.5,10,-20,30)").error_id, 0);
  EXPECT_EQ(s.dash("EnableRobot(1.6)").error_id, link::parameter_range_error(1));
  EXPECT_EQ(s.dash("EnableRobot(1,2)").error_id, link::kErrorParameterCount);
  EXPECT_EQ(s.dash("EnableRobot(x)").error_id, link::parameter_type_error(1));
}

TEST_F(Dashboard, PoseAndAnglesOfTheHomePose) {
  // Home = the first place point (-150, 200, 0) cell frame, r = 0. Base frame by hand (yaw 90 deg,
  // base at the origin, z 200): (200, 150, -200, -90).
  const auto pose = replyNumbers(s.dash("GetPose()"));
  ASSERT_EQ(pose.size(), 4u);
  EXPECT_NEAR(pose[0], 200.0, 1e-6);
  EXPECT_NEAR(pose[1], 150.0, 1e-6);
  EXPECT_NEAR(pose[2], -200.0, 1e-6);
  EXPECT_NEAR(pose[3], -90.0, 1e-6);
  // User 1 = the cell frame.
  const auto cellPose = replyNumbers(s.dash("GetPose(1,0)"));
  ASSERT_EQ(cellPose.size(), 4u);
  EXPECT_NEAR(cellPose[0], -150.0, 1e-6);
  EXPECT_NEAR(cellPose[1], 200.0, 1e-6);
  EXPECT_NEAR(cellPose[2], 0.0, 1e-6);
  EXPECT_NEAR(cellPose[3], 0.0, 1e-6);
  // Angles: forward kinematics of the reported joints gives the pose (6-decimal wire rounding).
  const auto q = replyNumbers(s.dash("GetAngle()"));
  ASSERT_EQ(q.size(), 4u);
  const auto fk = baseForward(q[0], q[1], q[2], q[3]);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(fk[i], pose[i], 2e-3) << i;
  // Law of cosines by hand: r^2 = 200^2 + 150^2, cos q2 = (r^2 - a1^2 - a2^2) / (2 a1 a2).
  const double c2 = (62500.0 - 325.0 * 325.0 - 275.0 * 275.0) / (2.0 * 325.0 * 275.0);
  EXPECT_NEAR(std::abs(q[1]), std::acos(c2) * 180.0 / kPi, 1e-5);
  EXPECT_NEAR(q[2], -200.0, 1e-6);
}

TEST_F(Dashboard, ErrorIdsOfTheSpec) {
  EXPECT_EQ(s.dash("Mov(1,2,3,4)").error_id, link::kErrorUnknownCommand);
  EXPECT_EQ(s.dash("MovL(1,2,3,4)").error_id, link::kErrorUnknownCommand) << "a motion command on the dashboard";
  EXPECT_EQ(s.dash("SpeedFactor()").error_id, link::kErrorParameterCount);
  EXPECT_EQ(s.dash("SpeedFactor(80.5)").error_id, link::parameter_type_error(1));
  EXPECT_EQ(s.dash("SpeedFactor(101)").error_id, link::parameter_range_error(1));
  EXPECT_EQ(s.dash("SpeedFactor(80)").error_id, 0);
  EXPECT_EQ(s.dash("SpeedL(0)").error_id, link::parameter_range_error(1));
  EXPECT_EQ(s.dash("AccL(50)").error_id, 0);
  EXPECT_EQ(s.dash("SpeedJ(100)").error_id, 0);
  EXPECT_EQ(s.dash("AccJ(1)").error_id, 0);
  EXPECT_EQ(s.dash("Arch(10)").error_id, link::parameter_range_error(1));
  EXPECT_EQ(s.dash("Arch(3)").error_id, 0);
  EXPECT_EQ(s.dash("CP(50)").error_id, 0);
  EXPECT_EQ(s.dash("DO(1,2)").error_id, link::parameter_range_error(2));
  EXPECT_EQ(s.dash("DO(17,1)").error_id, link::parameter_range_error(1));
  EXPECT_EQ(s.dash("DO(1)").error_id, link::kErrorParameterCount);
  EXPECT_EQ(s.dash("DI(33)").error_id, link::parameter_range_error(1));
  EXPECT_EQ(s.dash("DI(1)").values, "0");
  EXPECT_EQ(s.dash("GetPose(1)").error_id, link::kErrorParameterCount);
  EXPECT_EQ(s.dash("ClearError(1)").error_id, link::kErrorParameterCount);
  EXPECT_EQ(s.dash("DO(1,1)").error_id, -1) << "DO is queued: not while disabled";
  EXPECT_EQ(s.dash("Continue()").error_id, 0);
  EXPECT_EQ(s.dash("ResetRobot()").error_id, 0);
  EXPECT_EQ(s.dash("GetErrorID()").values, "[[],[],[],[],[],[],[]]");
}

TEST_F(Dashboard, SimulatorOnlyCommands) {
  const auto t1 = replyNumbers(s.dash("SimTime()"));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto t2 = replyNumbers(s.dash("SimTime()"));
  ASSERT_EQ(t1.size(), 1u);
  ASSERT_EQ(t2.size(), 1u);
  // K = 10: 0.1 s of wall time is about 1 s of simulated time.
  EXPECT_GT(t2[0] - t1[0], 0.9);
  EXPECT_LT(t2[0] - t1[0], 3.0);
  EXPECT_EQ(s.dash("SimTime(1)").error_id, link::kErrorParameterCount);
  EXPECT_EQ(s.dash("SimFault()").error_id, link::kErrorParameterCount);
  EXPECT_EQ(s.dash("SimFault(bogus)").error_id, link::parameter_range_error(1));
  EXPECT_EQ(s.dash("SimFault(stall,x)").error_id, link::parameter_type_error(2));
  EXPECT_EQ(s.dash("SimFault(stall,-1)").error_id, link::parameter_range_error(2));
  EXPECT_EQ(s.dash("SimFault(drop,nowhere,1)").error_id, link::parameter_range_error(2));
  EXPECT_EQ(s.dash("SimFault(latency,10,20)").error_id, link::parameter_range_error(3));
  EXPECT_EQ(s.dash("SimFault(clear)").error_id, 0);
  // Not on the motion port: a real controller does not know them.
  EXPECT_EQ(s.move("SimTime()").error_id, link::kErrorUnknownCommand);
}

TEST_F(Dashboard, EveryCommandIsLogged) {
  (void)s.dash("EnableRobot()");
  (void)s.dash("SpeedFactor(101)");
  ASSERT_TRUE(s.sim.waitLog([](const json& j) {
    return j.value("event", "") == "command" && j.value("text", "") == "SpeedFactor(101)";
  }));
  bool found = false;
  for (const auto& j : s.sim.events("command"))
    if (j.at("text") == "SpeedFactor(101)") {
      found = true;
      EXPECT_EQ(j.at("error_id").get<int>(), -40001);
      EXPECT_EQ(j.at("reply").get<std::string>(), "-40001,{},SpeedFactor(101);");
      EXPECT_EQ(j.at("port"), "dashboard");
    }
  EXPECT_TRUE(found);
}
