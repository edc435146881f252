// pickline-robot-sim: executed moves against independent expectations. The S-curve closed forms
// are written out in robot_sim_harness.h (not the planner's code); the feedback is decoded with the
// core codec and, for the documented offsets, read raw from the bytes.
#include <gtest/gtest.h>

#include "pickline/link/dobot_status.hpp"
#include "robot_sim_harness.h"

using namespace pickline;
using namespace pickline::testing;

namespace {

// Default cell (resources/default_cell.json): level and vertical F 450 mm/s, a 1000 mm/s^2, J 15000 mm/s^3.
constexpr double kF = 450.0, kA = 1000.0, kJ = 15000.0;

double dist3(const link::Double6& p, const std::array<double, 4>& q) {
  return std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
}

}  // namespace

TEST(Motion, MovLFollowsTheClosedFormSCurveAndEndsOnTheTarget) {
  SimSession s({"--time-scale", "4"});
  FeedbackReader fb(s.sim.port("feedback_port"));
  ASSERT_EQ(s.dash("EnableRobot()").error_id, 0);
  // Home (-150, 200, 0) -> (150, 200, 0), cell frame: L = 300 mm > R3 = 232.5 mm (part III).
  ASSERT_EQ(s.move("MovL(150,200,0,0,User=1)").error_id, 0);
  ASSERT_EQ(s.sync().error_id, 0);
  fb.readFor(0.1);
  ASSERT_TRUE(fb.faults.empty());
  const auto seq = queuedMoves(s.sim);
  ASSERT_EQ(seq.size(), 1u);
  const auto m = loggedMove(s.sim, seq[0]);
  ASSERT_TRUE(m);
  const double T = restToRestTime(300.0, kF, kA, kJ);
  EXPECT_NEAR(T, 300.0 / kF + kF / kA + kA / kJ, 1e-12);  // part III by hand: 1.18333 s
  EXPECT_NEAR(m->duration, T, 1e-9);
  EXPECT_GE(m->end - m->start, T - 1e-9);
  EXPECT_LE(m->end - m->start, T + 0.001 + 1e-9) << "ends at the first 1 ms step after the profile";
  // The final feedback pose is the target in the base frame (yaw 90 deg): (200, -150, -200, -90).
  const auto& last = fb.packets.back().packet;
  const auto target = cellToBase(150.0, 200.0, 0.0, 0.0);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(last.tool_vector_actual[i], target[i], 1e-6) << i;
  const auto start = cellToBase(-150.0, 200.0, 0.0, 0.0);
  std::size_t inMove = 0;
  for (const auto& tp : fb.packets) {
    const auto& p = tp.packet;
    // FK of QActual = ToolVectorActual.
    const auto fk = baseForward(p.q_actual[0], p.q_actual[1], p.q_actual[2], p.q_actual[3]);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(fk[i], p.tool_vector_actual[i], 1e-6);
    EXPECT_NEAR(std::remainder(fk[3] - p.tool_vector_actual[3], 360.0), 0.0, 1e-6);
    const double speed = std::sqrt(p.tcp_speed_actual[0] * p.tcp_speed_actual[0] + p.tcp_speed_actual[1] * p.tcp_speed_actual[1] +
                                   p.tcp_speed_actual[2] * p.tcp_speed_actual[2]);
    EXPECT_LE(speed, kF * (1.0 + 1e-9));
    const double local = static_cast<double>(p.time_stamp) / 1000.0 - m->start;
    if (local < 0.0 || local > T) continue;
    ++inMove;
    const auto st = restToRestState(local, 300.0, kF, kA, kJ);
    EXPECT_NEAR(dist3(p.tool_vector_actual, start), st[0], 1e-6) << "t = " << local;
    EXPECT_NEAR(speed, st[1], 1e-6) << "t = " << local;
    // On the straight line: y_b = -x_cell changes, x_b = y_cell = 200 stays.
    EXPECT_NEAR(p.tool_vector_actual[0], 200.0, 1e-6);
    EXPECT_NEAR(p.tool_vector_actual[2], -200.0, 1e-6);
  }
  EXPECT_GE(inMove, static_cast<std::size_t>(T / 0.008) - 2) << "every 8 ms packet of the move was seen";
}

TEST(Motion, FeedbackEvery8msWithTheDocumentedOffsets) {
  SimSession s({"--time-scale", "1"});
  FeedbackReader fb(s.sim.port("feedback_port"));
  ASSERT_EQ(s.dash("EnableRobot()").error_id, 0);
  ASSERT_EQ(s.dash("SpeedL(37)").error_id, 0);
  fb.readFor(1.0);
  ASSERT_TRUE(fb.faults.empty());
  ASSERT_GT(fb.packets.size(), 100u);
  // Simulated time stamps exactly 8 ms apart; about 125 packets per wall second at K = 1.
  for (std::size_t i = 1; i < fb.packets.size(); ++i)
    EXPECT_EQ(fb.packets[i].packet.time_stamp - fb.packets[i - 1].packet.time_stamp, 8u);
  const double span = fb.packets.back().wall - fb.packets.front().wall;
  const double rate = static_cast<double>(fb.packets.size() - 1) / span;
  EXPECT_GT(rate, 110.0);
  EXPECT_LT(rate, 140.0);
  const auto pose = replyNumbers(s.dash("GetPose()"));
  const auto& raw = fb.packets.back().raw;
  // Offsets of the spec, read from the bytes (little-endian), independent of the codec.
  EXPECT_EQ(rawAt<std::uint16_t>(raw, 0), 1440);
  EXPECT_EQ(rawAt<std::uint64_t>(raw, 24), 5u) << "RobotMode enabled";
  EXPECT_EQ(rawAt<std::uint64_t>(raw, 48), 0x0123456789ABCDEFULL);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(rawAt<double>(raw, 624 + 8 * i), pose[static_cast<std::size_t>(i)], 1e-6) << i;
  EXPECT_EQ(rawAt<double>(raw, 672), 0.0) << "TCPSpeedActual at rest";
  EXPECT_EQ(rawAt<std::uint8_t>(raw, 1019), 37) << "xyz velocity ratio = SpeedL";
  EXPECT_EQ(rawAt<std::uint64_t>(raw, 8), 0u) << "DigitalInputs";
  const auto angles = replyNumbers(s.dash("GetAngle()"));
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(rawAt<double>(raw, 432 + 8 * i), angles[static_cast<std::size_t>(i)], 1e-5) << i;
}

TEST(Motion, SequentialJumpIsTheDoorPathOfEquationOne) {
  SimSession s({"--time-scale", "5"});
  FeedbackReader fb(s.sim.port("feedback_port"));
  ASSERT_EQ(s.dash("EnableRobot()").error_id, 0);
  // Default arch: zLimit = 80 mm above the belt (cell), StartHeight = EndHeight clamped: sequential.
  ASSERT_EQ(s.move("Jump(100,400,0,0,User=1)").error_id, 0);
  ASSERT_EQ(s.sync().error_id, 0);
  fb.readFor(0.1);
  const double L = std::hypot(100.0 + 150.0, 400.0 - 200.0);
  const double T = restToRestTime(80.0, kF, kA, kJ) + restToRestTime(L, kF, kA, kJ) + restToRestTime(80.0, kF, kA, kJ);
  const auto m = loggedMove(s.sim, queuedMoves(s.sim).at(0));
  ASSERT_TRUE(m);
  EXPECT_NEAR(m->duration, T, 1e-9);
  const auto start = cellToBase(-150.0, 200.0, 0.0, 0.0);
  const auto target = cellToBase(100.0, 400.0, 0.0, 0.0);
  double zmax = -1e9;
  for (const auto& tp : fb.packets) {
    const auto& p = tp.packet.tool_vector_actual;
    zmax = std::max(zmax, p[2]);
    const bool atStart = std::hypot(p[0] - start[0], p[1] - start[1]) < 1e-6;
    const bool atTarget = std::hypot(p[0] - target[0], p[1] - target[1]) < 1e-6;
    // Sequential: below the top the tool is over the start or over the target.
    if (p[2] < -120.0 - 1e-6) {
      EXPECT_TRUE(atStart || atTarget) << "z = " << p[2];
    }
  }
  EXPECT_NEAR(zmax, -120.0, 1e-6) << "the top: 80 mm above the belt";
  const auto& last = fb.packets.back().packet.tool_vector_actual;
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(last[i], target[i], 1e-6);
}

TEST(Motion, BlendedJumpWithArchHeightsMatchesTheTimeModel) {
  // Arch 2: StartHeight 20, zLimit -120 (base frame = 80 above the belt), EndHeight 20.
  SimSession s({"--time-scale", "5", "--arch", "2=20,-120,20"});
  FeedbackReader fb(s.sim.port("feedback_port"));
  ASSERT_EQ(s.dash("EnableRobot()").error_id, 0);
  ASSERT_EQ(s.move("Jump(100,400,0,0,User=1,Arch=2)").error_id, 0);
  ASSERT_EQ(s.sync().error_id, 0);
  fb.readFor(0.1);
  const double L = std::hypot(250.0, 200.0);
  // docs/blended-door-path.md: T = max(T_up + T_down, t(20) + T_level + t(20)), t(20) the rise's time to 20 mm.
  const double tUp = restToRestTime(80.0, kF, kA, kJ);
  const double t20 = restToRestTimeAt(20.0, 80.0, kF, kA, kJ);
  const double T = std::max(2.0 * tUp, 2.0 * t20 + restToRestTime(L, kF, kA, kJ));
  const auto m = loggedMove(s.sim, queuedMoves(s.sim).at(0));
  ASSERT_TRUE(m);
  EXPECT_NEAR(m->duration, T, 1e-9);
  EXPECT_LT(T, 2.0 * tUp + restToRestTime(L, kF, kA, kJ) - 0.5) << "blending saves time";
  const auto start = cellToBase(-150.0, 200.0, 0.0, 0.0);
  const auto target = cellToBase(100.0, 400.0, 0.0, 0.0);
  bool sawBlend = false;
  for (const auto& tp : fb.packets) {
    const auto& p = tp.packet.tool_vector_actual;
    const bool atStart = std::hypot(p[0] - start[0], p[1] - start[1]) < 1e-9;
    const bool atTarget = std::hypot(p[0] - target[0], p[1] - target[1]) < 1e-9;
    if (!atStart && !atTarget) {
      EXPECT_GE(p[2], -200.0 + 20.0 - 1e-6) << "clearance: the level motion runs at or above 20 mm";
      if (p[2] < -120.0 - 1.0) sawBlend = true;
    }
  }
  EXPECT_TRUE(sawBlend) << "the level motion starts below the top";
}

TEST(Motion, MovJInterpolatesJointsToTheSameEnd) {
  SimSession s({"--time-scale", "5"});
  FeedbackReader fb(s.sim.port("feedback_port"));
  ASSERT_EQ(s.dash("EnableRobot()").error_id, 0);
  const auto q0 = replyNumbers(s.dash("GetAngle()"));
  ASSERT_EQ(s.move("MovJ(100,400,-5,30,User=1)").error_id, 0);
  ASSERT_EQ(s.sync().error_id, 0);
  fb.readFor(0.1);
  const auto q1 = replyNumbers(s.dash("GetAngle()"));
  // FK of the end joints is the target: cell (100, 400, -5, 30 deg) = base (400, -100, -205, -60).
  const auto fk = baseForward(q1[0], q1[1], q1[2], q1[3]);
  EXPECT_NEAR(fk[0], 400.0, 1e-3);
  EXPECT_NEAR(fk[1], -100.0, 1e-3);
  EXPECT_NEAR(fk[2], -205.0, 1e-6);
  EXPECT_NEAR(fk[3], -60.0, 1e-3);
  // Duration: the slowest joint's rest-to-rest time with the cell's joint limits (jerk = a * J/a of the
  // Cartesian model = 15 a).
  const double vmax[4] = {7.3, 12.0, 1100.0, 40.0}, amax[4] = {30.0, 50.0, 12000.0, 200.0};
  double T = 0.0;
  for (int i = 0; i < 4; ++i) {
    double d = q1[static_cast<std::size_t>(i)] - q0[static_cast<std::size_t>(i)];
    if (i != 2) d *= kPi / 180.0;
    if (std::abs(d) > 1e-9) T = std::max(T, restToRestTime(std::abs(d), vmax[i], amax[i], 15.0 * amax[i]));
  }
  const auto m = loggedMove(s.sim, queuedMoves(s.sim).at(0));
  ASSERT_TRUE(m);
  EXPECT_NEAR(m->duration, T, 1e-6);  // q0/q1 from the 6-decimal wire
  // Every joint starts and ends with the others; joint speeds within the limits.
  for (const auto& tp : fb.packets) {
    const auto& p = tp.packet;
    const double local = static_cast<double>(p.time_stamp) / 1000.0 - m->start;
    for (int i = 0; i < 4; ++i) {
      const double lim = i == 2 ? vmax[i] : vmax[i] * 180.0 / kPi;
      EXPECT_LE(std::abs(p.qd_actual[i]), lim * (1.0 + 1e-9)) << i;
      const double d = q1[static_cast<std::size_t>(i)] - q0[static_cast<std::size_t>(i)];
      if (std::abs(d) < 1e-3) continue;
      if (local > 0.0 && local < T) {
        EXPECT_GT(std::abs(p.qd_actual[i]), 0.0) << "joint " << i << " moves all the time";
      }
    }
  }
}

TEST(Motion, RatiosAndScaleFlagsSetTheProfile) {
  // --speed-scale 0.5: the controller's F is 225 mm/s (a model mismatch against the cell).
  SimSession s({"--time-scale", "8", "--speed-scale", "0.5", "--accel-scale", "0.8"});
  ASSERT_EQ(s.dash("EnableRobot()").error_id, 0);
  ASSERT_EQ(s.dash("SpeedFactor(80)").error_id, 0);
  ASSERT_EQ(s.dash("SpeedL(50)").error_id, 0);
  ASSERT_EQ(s.dash("AccL(50)").error_id, 0);
  ASSERT_EQ(s.move("MovL(150,200,0,0,User=1)").error_id, 0);
  // Per-move keywords replace the ratio.
  ASSERT_EQ(s.move("MovL(-150,200,0,0,User=1,SpeedL=100,AccL=100)").error_id, 0);
  ASSERT_EQ(s.sync().error_id, 0);
  const auto seq = queuedMoves(s.sim);
  ASSERT_EQ(seq.size(), 2u);
  const double F1 = 450.0 * 0.5 * 0.8 * 0.5, A1 = 1000.0 * 0.8 * 0.5;
  EXPECT_NEAR(loggedMove(s.sim, seq[0])->duration, restToRestTime(300.0, F1, A1, kJ), 1e-9);
  const double F2 = 450.0 * 0.5 * 0.8, A2 = 1000.0 * 0.8;
  EXPECT_NEAR(loggedMove(s.sim, seq[1])->duration, restToRestTime(300.0, F2, A2, kJ), 1e-9);
  // The second move starts at the first 1 ms step after the first one ended.
  EXPECT_NEAR(loggedMove(s.sim, seq[1])->start, loggedMove(s.sim, seq[0])->end, 1e-9);
}

TEST(Motion, JointRateLimitsSlowTheMoveDown) {
  // A slow elbow: q2 at most 1 rad/s. The MovL is slowed by exact time scaling, reported in SpeedScaling.
  const std::string cell = writeCell([](json& c) { c["robot"]["joint_max_velocity"][1] = 1.0; });
  SimSession s({"--time-scale", "8", "--cell", cell});
  FeedbackReader fb(s.sim.port("feedback_port"));
  ASSERT_EQ(s.dash("EnableRobot()").error_id, 0);
  // Radial: r from 250 to 500 mm, q2 from 131.6 to 67.4 deg in about a second at full speed.
  ASSERT_EQ(s.move("MovL(-300,400,0,0,User=1)").error_id, 0);
  ASSERT_EQ(s.sync().error_id, 0);
  fb.readFor(0.05);
  const auto m = loggedMove(s.sim, queuedMoves(s.sim).at(0));
  ASSERT_TRUE(m);
  ASSERT_LT(m->speedScaling, 1.0);
  ASSERT_GT(m->speedScaling, 0.05);
  const double sc = m->speedScaling;
  EXPECT_NEAR(m->duration, restToRestTime(250.0, kF * sc, kA * sc * sc, kJ * sc * sc * sc), 1e-9);
  EXPECT_NEAR(m->duration, restToRestTime(250.0, kF, kA, kJ) / sc, 1e-9) << "exact time scaling";
  double peakQ2 = 0.0;
  bool reported = false;
  for (const auto& tp : fb.packets) {
    peakQ2 = std::max(peakQ2, std::abs(tp.packet.qd_actual[1]) * kPi / 180.0);
    if (std::abs(tp.packet.speed_scaling - sc) < 1e-12) reported = true;
  }
  EXPECT_TRUE(reported) << "SpeedScaling (offset 64) carries the slow-down";
  EXPECT_LE(peakQ2, 1.0 * (1.0 + 1e-3));
  EXPECT_GT(peakQ2, 0.9) << "slowed just enough";
}

TEST(Motion, RefusedMovesCarryTheProtocolIdAndAreNeverExecuted) {
  SimSession s({"--time-scale", "10"});
  EXPECT_EQ(s.move("MovL(150,200,0,0,User=1)").error_id, -1) << "not enabled";
  ASSERT_EQ(s.dash("EnableRobot()").error_id, 0);
  const auto before = replyNumbers(s.dash("GetPose()"));
  EXPECT_EQ(s.move("MovL(0,100,0,0,User=1)").error_id, link::parameter_range_error(1)) << "inside the inner circle";
  EXPECT_EQ(s.move("MovL(0,700,0,0,User=1)").error_id, link::parameter_range_error(1)) << "beyond the reach";
  EXPECT_EQ(s.move("MovL(-150,200,300,0,User=1)").error_id, link::parameter_range_error(3)) << "above the Z stroke";
  EXPECT_EQ(s.move("Jump(100,400,90,0,User=1)").error_id, link::parameter_range_error(3)) << "not below zLimit";
  EXPECT_EQ(s.move("MovL(-150,200,0,800,User=1)").error_id, link::parameter_range_error(4)) << "q4 beyond 360 deg";
  EXPECT_EQ(s.move("MovL(150,200,0,0,User=1)").error_id, 0);
  // From (150, 200) the line to (-250, 100) passes 157.6 mm from the base axis, inside r_min = 167.6 mm.
  EXPECT_EQ(s.move("MovL(-250,100,0,0,User=1)").error_id, -1) << "the line passes through the inner circle";
  EXPECT_EQ(s.move("MovL(1,2,3)").error_id, link::kErrorParameterCount);
  EXPECT_EQ(s.move("MovL(a,2,3,4)").error_id, link::parameter_type_error(1));
  EXPECT_EQ(s.move("MovL(1,2,3,4,Foo=1)").error_id, link::parameter_type_error(5));
  EXPECT_EQ(s.move("MovL(1,2,3,4,SpeedL=0)").error_id, link::parameter_range_error(5));
  EXPECT_EQ(s.move("Jump(1,2,3,4,Arch=10)").error_id, link::parameter_range_error(5));
  EXPECT_EQ(s.move("EnableRobot()").error_id, link::kErrorUnknownCommand) << "dashboard command on the motion port";
  ASSERT_EQ(s.sync().error_id, 0);
  // Exactly one move executed (the reachable one), the refusals are logged with their reasons.
  const auto queued = queuedMoves(s.sim);
  ASSERT_EQ(queued.size(), 1u);
  EXPECT_EQ(s.sim.events("move_start").size(), 1u);
  const auto refused = s.sim.events("refused");
  ASSERT_EQ(refused.size(), 7u);
  for (const auto& r : refused) EXPECT_FALSE(r.at("reason").get<std::string>().empty());
  const auto after = replyNumbers(s.dash("GetPose(1,0)"));
  EXPECT_NEAR(after[0], 150.0, 1e-6);
  EXPECT_NEAR(after[1], 200.0, 1e-6);
  (void)before;
}

// Wait(ms) (the Pickline extension of the motion queue) and exact queue timing: each queued item
// starts at the previous one's end in simulated time, not at the next 1 ms step, and a DO runs at
// the end of the move before it. Expected instants: the sums of the logged durations.
TEST(Motion, WaitRestsInTheQueueAndItemsRunBackToBackInExactTime) {
  SimSession s({"--time-scale", "20"});
  EXPECT_EQ(s.move("Wait(10)").error_id, -1) << "not enabled";
  ASSERT_EQ(s.dash("EnableRobot()").error_id, 0);
  EXPECT_EQ(s.move("Wait(-1)").error_id, link::parameter_range_error(1));
  EXPECT_EQ(s.move("Wait(60000.001)").error_id, link::parameter_range_error(1));
  EXPECT_EQ(s.move("Wait()").error_id, link::kErrorParameterCount);
  EXPECT_EQ(s.dash("Wait(10)").error_id, link::kErrorUnknownCommand) << "a motion-port command";
  ASSERT_EQ(s.move("Wait(250.5)").error_id, 0);
  ASSERT_EQ(s.move("MovL(150,200,0,0,User=1)").error_id, 0);
  ASSERT_EQ(s.dash("DO(1,1)").error_id, 0);  // after the MovL's reply: queued behind it
  ASSERT_EQ(s.move("Wait(0.125)").error_id, 0);
  ASSERT_EQ(s.move("MovL(-150,200,0,0,User=1)").error_id, 0);
  ASSERT_EQ(s.sync().error_id, 0);
  const auto seqs = queuedMoves(s.sim);
  ASSERT_EQ(seqs.size(), 4u);
  const auto w1 = loggedMove(s.sim, seqs[0]);
  const auto m1 = loggedMove(s.sim, seqs[1]);
  const auto w2 = loggedMove(s.sim, seqs[2]);
  const auto m2 = loggedMove(s.sim, seqs[3]);
  ASSERT_TRUE(w1 && m1 && w2 && m2);
  EXPECT_NEAR(w1->end - w1->start, 0.2505, 1e-9);
  EXPECT_NEAR(m1->start, w1->end, 1e-9) << "the MovL starts where the rest ends";
  EXPECT_NEAR(m1->end - m1->start, m1->duration, 1e-9);
  EXPECT_GT(m1->duration, 0.5);
  EXPECT_NEAR(w2->start, m1->end, 1e-9);
  EXPECT_NEAR(w2->end - w2->start, 0.000125, 1e-9) << "shorter than one 1 ms step";
  EXPECT_NEAR(m2->start, w2->end, 1e-9);
  EXPECT_NEAR(m2->end, w1->start + 0.2505 + m1->duration + 0.000125 + m2->duration, 1e-9);
  const auto dos = s.sim.events("do");
  ASSERT_EQ(dos.size(), 1u);
  EXPECT_NEAR(dos[0].at("t").get<double>(), m1->end, 1e-9) << "the DO at the end of the move before it";
}

TEST(Motion, BaseFrameTargetsAndSync) {
  SimSession s({"--time-scale", "5"});
  ASSERT_EQ(s.dash("EnableRobot()").error_id, 0);
  // User 0 (base frame): (300, 0, -150, 0) base = cell (0, 300, 50, 90 deg).
  const auto t0 = Clock::now();
  ASSERT_EQ(s.move("MovL(300,0,-150,0)").error_id, 0);
  ASSERT_EQ(s.sync().error_id, 0);
  const double wall = secondsSince(t0);
  const auto cellPose = replyNumbers(s.dash("GetPose(1,0)"));
  EXPECT_NEAR(cellPose[0], 0.0, 1e-6);
  EXPECT_NEAR(cellPose[1], 300.0, 1e-6);
  EXPECT_NEAR(cellPose[2], 50.0, 1e-6);
  EXPECT_NEAR(cellPose[3], 90.0, 1e-6);
  // Sync replied after the move: its duration / K of wall time.
  const auto m = loggedMove(s.sim, queuedMoves(s.sim).at(0));
  EXPECT_GT(wall, m->duration / 5.0 * 0.8);
  // A Sync with an empty queue replies at once; replies keep the request order on the connection.
  s.motion.send("Sync()MovL(-150,200,0,0,User=1)Sync()");
  EXPECT_EQ(s.motion.nextReply().echo, "Sync()");
  EXPECT_EQ(s.motion.nextReply().echo, "MovL(-150,200,0,0,User=1)");
  EXPECT_EQ(s.motion.nextReply(20000).echo, "Sync()");
  EXPECT_EQ(s.dash("RobotMode()").values, "5");
}
