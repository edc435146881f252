// pickline-robot-sim: alarms and RobotMode 9, emergency stop, pause (mode 10), and every fault
// mode (drop, down, stall, refuse, latency, split and coalesced writes), observed from outside.
#include <gtest/gtest.h>

#include "pickline/link/dobot_status.hpp"
#include "robot_sim_harness.h"

using namespace pickline;
using namespace pickline::testing;

namespace {

// Two packets in a row with the same pose and zero speed: the arm stands still.
bool standsStill(const FeedbackReader& fb, std::size_t from) {
  for (std::size_t i = from + 1; i < fb.packets.size(); ++i) {
    const auto& a = fb.packets[i - 1].packet;
    const auto& b = fb.packets[i].packet;
    for (int k = 0; k < 4; ++k)
      if (a.tool_vector_actual[k] != b.tool_vector_actual[k] || b.tcp_speed_actual[k] != 0.0) return false;
  }
  return fb.packets.size() > from + 1;
}

std::size_t firstWithMode(const FeedbackReader& fb, std::uint64_t mode) {
  for (std::size_t i = 0; i < fb.packets.size(); ++i)
    if (fb.packets[i].packet.robot_mode == mode) return i;
  return fb.packets.size();
}

}  // namespace

TEST(Alarm, RaisesModeNineStopsTheArmAndClearsTheQueue) {
  SimSession s({"--time-scale", "4"});
  FeedbackReader fb(s.sim.port("feedback_port"));
  ASSERT_EQ(s.dash("EnableRobot()").error_id, 0);
  ASSERT_EQ(s.dash("SpeedL(10)").error_id, 0);  // a slow move: 300 mm at 45 mm/s
  ASSERT_EQ(s.move("MovL(150,200,0,0,User=1)").error_id, 0);
  ASSERT_EQ(s.move("MovL(-150,200,0,0,User=1)").error_id, 0);
  s.motion.send("Sync()");
  // Two sockets: make sure the Sync is in the queue before the alarm is raised.
  ASSERT_TRUE(s.sim.waitLog([](const json& j) { return j.value("text", "") == "Sync()" && j.value("pending", false); }));
  ASSERT_TRUE(fb.readUntil([](const link::FeedbackPacket& p) { return p.robot_mode == 7 && p.tcp_speed_actual[1] != 0.0; }, 5.0));
  ASSERT_EQ(s.dash("SimFault(alarm,-2)").error_id, 0);
  EXPECT_EQ(s.dash("RobotMode()").values, "9");
  EXPECT_EQ(s.dash("GetErrorID()").values, "[[-2],[],[],[],[],[],[]]");
  // The pending Sync fails: the queue was cleared.
  EXPECT_EQ(s.motion.nextReply(5000).error_id, -1);
  ASSERT_TRUE(fb.readUntil([](const link::FeedbackPacket& p) { return p.robot_mode == 9; }, 2.0));
  fb.readFor(0.2);
  EXPECT_TRUE(standsStill(fb, firstWithMode(fb, 9))) << "the arm stopped at once";
  EXPECT_EQ(fb.packets.back().packet.error_status, 1);
  // Nothing moves while the alarm is active.
  EXPECT_EQ(s.move("MovL(0,300,0,0,User=1)").error_id, -1);
  EXPECT_EQ(s.dash("EnableRobot()").error_id, -1);
  EXPECT_EQ(s.dash("DO(1,1)").error_id, -1);
  // The log has the alarm with its text, the aborted move and the dropped command.
  const auto alarms = s.sim.events("alarm");
  ASSERT_FALSE(alarms.empty());
  EXPECT_EQ(alarms[0].at("id").get<int>(), -2);
  EXPECT_EQ(alarms[0].at("text").get<std::string>(), "collision detected");
  bool aborted = false;
  for (const auto& e : s.sim.events("move_end")) aborted = aborted || e.at("aborted").get<bool>();
  EXPECT_TRUE(aborted);
  EXPECT_FALSE(s.sim.events("queue_cleared").empty());
  // ClearError: back to enabled, the alarm list is empty, moves are accepted again.
  ASSERT_EQ(s.dash("ClearError()").error_id, 0);
  EXPECT_EQ(s.dash("RobotMode()").values, "5");
  EXPECT_EQ(s.dash("GetErrorID()").values, "[[],[],[],[],[],[],[]]");
  EXPECT_EQ(s.move("MovL(0,300,0,0,User=1)").error_id, 0);
}

TEST(Alarm, ServoAlarmsAndPriorityOverPause) {
  SimSession s({"--time-scale", "10"});
  ASSERT_EQ(s.dash("EnableRobot()").error_id, 0);
  ASSERT_EQ(s.dash("SimFault(pause)").error_id, 0);
  EXPECT_EQ(s.dash("RobotMode()").values, "10");
  ASSERT_EQ(s.dash("SimFault(alarm,5,2)").error_id, 0);
  EXPECT_EQ(s.dash("RobotMode()").values, "9") << "alarm has priority over pause";
  EXPECT_EQ(s.dash("GetErrorID()").values, "[[],[],[5],[],[],[],[]]") << "servo 2's list";
  ASSERT_EQ(s.dash("ClearError()").error_id, 0);
  EXPECT_EQ(s.dash("RobotMode()").values, "10") << "still paused";
  ASSERT_EQ(s.dash("Continue()").error_id, 0);
  EXPECT_EQ(s.dash("RobotMode()").values, "5");
}

TEST(Alarm, FlagRaisesAnAlarmAtStart) {
  SimSession s({"--time-scale", "10", "--fault", "alarm,17"});
  EXPECT_EQ(s.dash("RobotMode()").values, "9");
  EXPECT_EQ(s.dash("GetErrorID()").values, "[[17],[],[],[],[],[],[]]");
}

TEST(EmergencyStop, StopsAtOnceLatchesAndNeedsClearAndEnable) {
  SimSession s({"--time-scale", "4"});
  FeedbackReader fb(s.sim.port("feedback_port"));
  ASSERT_EQ(s.dash("EnableRobot()").error_id, 0);
  ASSERT_EQ(s.dash("SpeedL(10)").error_id, 0);
  ASSERT_EQ(s.move("MovL(150,200,0,0,User=1)").error_id, 0);
  // Moving from x = -150 to 150 (base y from 150 to -150): wait until 50 mm are done.
  ASSERT_TRUE(fb.readUntil([](const link::FeedbackPacket& p) { return p.tool_vector_actual[1] < 100.0; }, 5.0));
  ASSERT_EQ(s.dash("EmergencyStop()").error_id, 0);
  EXPECT_EQ(s.dash("RobotMode()").values, "9");
  EXPECT_EQ(s.dash("GetErrorID()").values, "[[1000],[],[],[],[],[],[]]") << "the simulator's E-stop alarm";
  ASSERT_TRUE(fb.readUntil([](const link::FeedbackPacket& p) { return p.robot_mode == 9; }, 2.0));
  fb.readFor(0.2);
  EXPECT_TRUE(standsStill(fb, firstWithMode(fb, 9)));
  const auto stopped = replyNumbers(s.dash("GetPose(1,0)"));
  EXPECT_GT(stopped[0], -100.0);
  EXPECT_LT(stopped[0], 150.0 - 1.0) << "stopped part-way";
  EXPECT_EQ(s.dash("EnableRobot()").error_id, -1) << "latched";
  ASSERT_EQ(s.dash("ClearError()").error_id, 0);
  EXPECT_EQ(s.dash("RobotMode()").values, "4") << "drives off after an emergency stop";
  ASSERT_EQ(s.dash("EnableRobot()").error_id, 0);
  EXPECT_EQ(s.dash("RobotMode()").values, "5");
  // The move resumes from where the arm stopped.
  ASSERT_EQ(s.move("MovL(150,200,0,0,User=1)").error_id, 0);
  ASSERT_EQ(s.sync().error_id, 0);
  EXPECT_NEAR(replyNumbers(s.dash("GetPose(1,0)"))[0], 150.0, 1e-6);
}

TEST(Pause, ModeTenHoldsTheQueueUntilContinue) {
  SimSession s({"--time-scale", "5"});
  ASSERT_EQ(s.dash("EnableRobot()").error_id, 0);
  ASSERT_EQ(s.move("MovL(150,200,0,0,User=1)").error_id, 0);
  ASSERT_EQ(s.move("MovL(-150,200,0,0,User=1)").error_id, 0);
  ASSERT_EQ(s.dash("SimFault(pause)").error_id, 0);
  EXPECT_EQ(s.dash("RobotMode()").values, "10");
  // The first move completes, the second waits.
  ASSERT_TRUE(s.sim.waitLog([](const json& j) { return j.value("event", "") == "move_end"; }, 5.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(s.sim.events("move_start").size(), 1u);
  EXPECT_NEAR(replyNumbers(s.dash("GetPose(1,0)"))[0], 150.0, 1e-6);
  EXPECT_EQ(s.dash("RobotMode()").values, "10");
  ASSERT_EQ(s.dash("Continue()").error_id, 0);
  ASSERT_EQ(s.sync().error_id, 0);
  EXPECT_EQ(s.sim.events("move_start").size(), 2u);
  EXPECT_NEAR(replyNumbers(s.dash("GetPose(1,0)"))[0], -150.0, 1e-6);
}

TEST(Faults, DropClosesTheConnectionsOfOnePort) {
  SimSession s({"--time-scale", "5", "--fault", "drop,feedback,1"});
  FeedbackReader fb(s.sim.port("feedback_port"));
  // Scheduled from the flag: the feedback connection closes after 1 simulated second (0.2 s wall).
  const auto t0 = Clock::now();
  EXPECT_TRUE(fb.client().waitClosed(3000));
  EXPECT_LT(secondsSince(t0), 1.0);
  // Now from the dashboard: the motion connection, at once. The dashboard stays.
  ASSERT_EQ(s.dash("SimFault(drop,motion,0)").error_id, 0);
  EXPECT_TRUE(s.motion.waitClosed(2000));
  EXPECT_EQ(s.dash("RobotMode()").error_id, 0);
  // The ports still listen: reconnecting works.
  TcpClient motion2(s.sim.port("motion_port"));
  EXPECT_EQ(motion2.request("Sync()").error_id, 0);
  FeedbackReader fb2(s.sim.port("feedback_port"));
  fb2.readFor(0.1);
  EXPECT_FALSE(fb2.packets.empty());
  bool logged = false;
  for (const auto& c : s.sim.events("connection")) logged = logged || c.at("state") == "dropped";
  EXPECT_TRUE(logged);
}

TEST(Faults, DownRefusesConnectionsForAWhile) {
  SimSession s({"--time-scale", "10"});
  ASSERT_EQ(s.dash("SimFault(down,motion,3)").error_id, 0);  // 3 simulated seconds = 0.3 s wall
  EXPECT_TRUE(s.motion.waitClosed(2000));
  TcpClient probe;
  EXPECT_FALSE(probe.connectTo(s.sim.port("motion_port"))) << "not listening";
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  EXPECT_TRUE(probe.connectTo(s.sim.port("motion_port"))) << "listening again on the same port";
  EXPECT_EQ(probe.request("Sync()").error_id, 0);
}

TEST(Faults, StallStopsTheFeedbackButKeepsTheConnection) {
  SimSession s({"--time-scale", "5"});
  FeedbackReader fb(s.sim.port("feedback_port"));
  fb.readFor(0.1);
  ASSERT_FALSE(fb.packets.empty());
  ASSERT_EQ(s.dash("SimFault(stall,2)").error_id, 0);  // 0.4 s wall
  const std::size_t before = fb.packets.size();
  fb.readFor(0.05);  // packets already on the way
  const std::size_t settled = fb.packets.size();
  fb.readFor(0.25);
  EXPECT_EQ(fb.packets.size(), settled) << "no packet while stalled";
  EXPECT_FALSE(fb.client().closed);
  fb.readFor(0.4);
  ASSERT_GT(fb.packets.size(), settled) << "the stream resumes";
  // Simulated time went on: a gap of about 2 s in the time stamps.
  std::uint64_t gap = 0;
  for (std::size_t i = std::max<std::size_t>(before, 1); i < fb.packets.size(); ++i)
    gap = std::max(gap, fb.packets[i].packet.time_stamp - fb.packets[i - 1].packet.time_stamp);
  EXPECT_GE(gap, 1900u);
  EXPECT_LE(gap, 2100u);
}

TEST(Faults, RefuseAnswersEveryCommandWithTheGivenId) {
  SimSession s({"--time-scale", "10"});
  ASSERT_EQ(s.dash("SimFault(refuse,2,-7)").error_id, 0);  // 0.2 s wall
  EXPECT_EQ(s.dash("RobotMode()").error_id, -7);
  EXPECT_EQ(s.dash("EnableRobot()").error_id, -7);
  EXPECT_EQ(s.move("MovL(150,200,0,0,User=1)").error_id, -7);
  EXPECT_EQ(s.dash("SimTime()").error_id, 0) << "simulator commands still work";
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  EXPECT_EQ(s.dash("RobotMode()").values, "4") << "EnableRobot had no effect";
  EXPECT_EQ(s.dash("EnableRobot()").error_id, 0);
}

TEST(Faults, LatencyDelaysRepliesAndFeedback) {
  SimSession s({"--time-scale", "2"});
  ASSERT_EQ(s.dash("SimFault(latency,400,100)").error_id, 0);  // 300..500 simulated ms = 150..250 ms wall
  for (int i = 0; i < 3; ++i) {
    const auto t0 = Clock::now();
    EXPECT_EQ(s.dash("RobotMode()").error_id, 0);
    const double rtt = secondsSince(t0);
    EXPECT_GT(rtt, 0.14);
    EXPECT_LT(rtt, 0.6);
  }
  FeedbackReader fb(s.sim.port("feedback_port"));
  fb.readFor(0.6);
  ASSERT_GT(fb.packets.size(), 20u);
  // The order is kept: time stamps strictly 8 ms apart.
  for (std::size_t i = 1; i < fb.packets.size(); ++i)
    EXPECT_EQ(fb.packets[i].packet.time_stamp - fb.packets[i - 1].packet.time_stamp, 8u);
  ASSERT_EQ(s.dash("SimFault(clear)").error_id, 0);
  const auto t0 = Clock::now();
  EXPECT_EQ(s.dash("RobotMode()").error_id, 0);
  EXPECT_LT(secondsSince(t0), 0.1);
}

TEST(Faults, SplitWritesArriveInSmallPiecesAndStillDecode) {
  SimSession s({"--time-scale", "1", "--fault", "split,100"});
  FeedbackReader fb(s.sim.port("feedback_port"));
  fb.readFor(0.5);
  ASSERT_TRUE(fb.faults.empty());
  ASSERT_GT(fb.packets.size(), 5u);
  for (std::size_t n : fb.chunks) EXPECT_LE(n, 1440u);
  std::size_t small = 0;
  for (std::size_t n : fb.chunks) small += n <= 100 ? 1 : 0;
  EXPECT_GT(small, fb.chunks.size() / 2) << "most reads hold one piece of at most 100 bytes";
  for (std::size_t i = 1; i < fb.packets.size(); ++i)
    EXPECT_EQ(fb.packets[i].packet.time_stamp - fb.packets[i - 1].packet.time_stamp, 8u);
  // Replies are split too and still decode.
  EXPECT_EQ(s.dash("GetErrorID()").values, "[[],[],[],[],[],[],[]]");
}

TEST(Faults, CoalescedFeedbackComesInGroups) {
  SimSession s({"--time-scale", "1", "--fault", "coalesce,4"});
  FeedbackReader fb(s.sim.port("feedback_port"));
  fb.readFor(0.8);
  ASSERT_TRUE(fb.faults.empty());
  ASSERT_GT(fb.packets.size(), 40u);
  std::size_t multiples = 0;
  for (std::size_t n : fb.chunks) multiples += (n % (4 * 1440) == 0) ? 1 : 0;
  EXPECT_GE(multiples * 10, fb.chunks.size() * 9) << "reads hold whole groups of 4 packets";
  // A group's packets arrive together, 32 ms of simulated time apart from the next group.
  std::size_t together = 0;
  for (std::size_t i = 1; i < fb.packets.size(); ++i) {
    EXPECT_EQ(fb.packets[i].packet.time_stamp - fb.packets[i - 1].packet.time_stamp, 8u);
    together += fb.packets[i].wall == fb.packets[i - 1].wall ? 1 : 0;
  }
  EXPECT_GE(together * 4, (fb.packets.size() - 1) * 3 * 9 / 10);
}
