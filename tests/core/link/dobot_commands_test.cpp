// Typed Dobot calls: the error ids of spec section 6 for each kind of bad request, the ranges of
// sections 3 and 5, unit conversion (degrees on the wire) and encode/parse round trips.
#include "pickline/link/dobot_commands.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pickline/link/dobot_status.hpp"
#include "property_env.hpp"

namespace pickline::link {
namespace {

constexpr double kPi = 3.14159265358979323846;

int error_of(std::string_view text, DobotPort port = DobotPort::Dashboard, const DobotRules& rules = {}) {
  const auto r = parse_request(text);
  EXPECT_TRUE(r.ok()) << text << ": " << r.error;
  return parse_call(*r.value, port, rules).check.error_id;
}

TEST(DobotCommands, ErrorIdsOfTheSpec) {
  EXPECT_EQ(error_of("Mov(-500,100,200,150)"), -10000);  // section 2.2 example
  EXPECT_EQ(error_of("EnableRobot()"), 0);
  EXPECT_EQ(error_of("EnableRobot(1,2)"), -20000);  // 0, 1 or 4 parameters
  EXPECT_EQ(error_of("SpeedFactor()"), -20000);
  EXPECT_EQ(error_of("SpeedFactor(fast)"), -30001);
  EXPECT_EQ(error_of("SpeedFactor(80.5)"), -30001);  // int parameter
  EXPECT_EQ(error_of("SpeedFactor(80)"), 0);
  EXPECT_EQ(error_of("SpeedFactor(0)"), -40001);
  EXPECT_EQ(error_of("SpeedFactor(101)"), -40001);
  EXPECT_EQ(error_of("AccL(50)"), 0);
  EXPECT_EQ(error_of("SpeedJ(100)"), 0);
  EXPECT_EQ(error_of("CP(0)"), -40001);
  EXPECT_EQ(error_of("Arch(9)"), 0);
  EXPECT_EQ(error_of("Arch(10)"), -40001);
  EXPECT_EQ(error_of("DO(1,1)"), 0);        // 3.10 example
  EXPECT_EQ(error_of("DO(17,1)"), -40001);  // 1..16 or 100..1000
  EXPECT_EQ(error_of("DO(100,1)"), 0);
  EXPECT_EQ(error_of("DO(1,2)"), -40002);
  EXPECT_EQ(error_of("DO(1,x)"), -30002);
  EXPECT_EQ(error_of("DI(32)"), 0);
  EXPECT_EQ(error_of("DI(33)"), -40001);
  EXPECT_EQ(error_of("GetPose()"), 0);
  EXPECT_EQ(error_of("GetPose(1,10)"), -40002);
  EXPECT_EQ(error_of("GetPose(1)"), -20000);
  EXPECT_EQ(error_of("RobotMode(1)"), -20000);
  EXPECT_EQ(error_of("EnableRobot(1.2)"), 0);  // M1 Pro: 0..1.5 kg
  EXPECT_EQ(error_of("EnableRobot(2)"), -40001);
  EXPECT_EQ(error_of("EnableRobot(0.5,0,0,600)"), -40004);  // centerZ in [-500, 500]
  DobotRules mg400;
  mg400.max_load = 0.5;
  EXPECT_EQ(error_of("EnableRobot(1.2)", DobotPort::Dashboard, mg400), -40001);
}

TEST(DobotCommands, MotionCommandErrorIds) {
  const auto m = DobotPort::Motion;
  EXPECT_EQ(error_of("MovL(-500,100,200,150)", m), 0);
  EXPECT_EQ(error_of("MovL(-500,100,200,150,SpeedL=60)", m), 0);  // 5.2 example (4-axis form)
  EXPECT_EQ(error_of("MovJ(-500,100,200,150,AccJ=50)", m), 0);    // 5.1 example
  EXPECT_EQ(error_of("MovL(1,2,3)", m), -20000);
  EXPECT_EQ(error_of("MovL(1,2,3,4,5,6)", m), -20000);  // 6 coordinates are the CR form
  EXPECT_EQ(error_of("MovL(1,2,x,4)", m), -30003);
  EXPECT_EQ(error_of("MovL(1,2,3,4,SpeedL=101)", m), -40005);
  EXPECT_EQ(error_of("MovL(1,2,3,4,User=1,SpeedJ=50)", m), -30006);  // SpeedJ is not a MovL option
  EXPECT_EQ(error_of("MovL(1,2,3,4,SpeedL=1,SpeedL=2)", m), -30006);
  EXPECT_EQ(error_of("MovL(1,2,3,4,SpeedL)", m), -20000);  // a fifth bare value is a fifth coordinate
  EXPECT_EQ(error_of("MovL(1e7,2,3,4)", m), -40001);
  EXPECT_EQ(error_of("Jump(1,2,3,4,Arch=3,SpeedL=80)", m), 0);
  EXPECT_EQ(error_of("Jump(1,2,3,4,CP=3)", m), -30005);
  EXPECT_EQ(error_of("JointMovJ(0,0,-90,0)", m), 0);
  EXPECT_EQ(error_of("Sync()", m), 0);
  // A command of the other port is unknown there.
  EXPECT_EQ(error_of("MovL(1,2,3,4)", DobotPort::Dashboard), -10000);
  EXPECT_EQ(error_of("EnableRobot()", m), -10000);
}

TEST(DobotCommands, ParsedMotionInCoreUnits) {
  const auto r = parse_request("movl(-500,100.5,200,90,SpeedL=60,user=1)");
  const auto p = parse_call(*r.value, DobotPort::Motion);
  ASSERT_TRUE(p.check.ok()) << p.check.message;
  EXPECT_EQ(p.call.command, DobotCommand::MovL);
  EXPECT_DOUBLE_EQ(p.call.target.x, -500.0);
  EXPECT_DOUBLE_EQ(p.call.target.y, 100.5);
  EXPECT_NEAR(p.call.target.r, kPi / 2, 1e-15);
  EXPECT_EQ(p.call.options.speed, 60);
  EXPECT_EQ(p.call.options.user, 1);
  EXPECT_FALSE(p.call.options.acc.has_value());
}

TEST(DobotCommands, EncodedTextsAsTheSpecWritesThem) {
  DobotCall c;
  c.command = DobotCommand::MovL;
  c.target = {-500.0, 100.0, 200.0, 150.0 * kPi / 180.0};
  c.options.speed = 60;
  EXPECT_EQ(encode_request(encode_call(c)), "MovL(-500,100,200,150,SpeedL=60)");
  c.command = DobotCommand::Jump;
  c.options = {};
  c.options.arch = 1;
  EXPECT_EQ(encode_request(encode_call(c)), "Jump(-500,100,200,150,Arch=1)");
  DobotCall d;
  d.command = DobotCommand::DO;
  d.index = 1;
  d.status = true;
  EXPECT_EQ(encode_request(encode_call(d)), "DO(1,1)");
  DobotCall e;
  e.command = DobotCommand::EnableRobot;
  EXPECT_EQ(encode_request(encode_call(e)), "EnableRobot()");
  e.payload = EnablePayload{0.5, std::array<double, 3>{0.1, 0.2, -3.0}};
  EXPECT_EQ(encode_request(encode_call(e)), "EnableRobot(0.5,0.1,0.2,-3)");
  DobotCall j;
  j.command = DobotCommand::JointMovJ;
  j.joints.q = {kPi / 2, -kPi / 4, -120.0, kPi};
  EXPECT_EQ(encode_request(encode_call(j)), "JointMovJ(90,-45,-120,180)");
  DobotCall s;
  s.command = DobotCommand::SpeedFactor;
  s.ratio = 80;
  EXPECT_EQ(encode_request(encode_call(s)), "SpeedFactor(80)");
}

TEST(DobotCommands, CheckCallRefusesBeforeSending) {
  DobotCall c;
  c.command = DobotCommand::SpeedL;
  c.ratio = 0;
  const auto check = check_call(c);
  EXPECT_EQ(check.error_id, -40001);
  EXPECT_NE(check.message.find("[1, 100]"), std::string::npos);
  EXPECT_NE(check.message.find("got 0"), std::string::npos);
  DobotCall m;
  m.command = DobotCommand::MovL;
  m.target.x = std::nan("");
  EXPECT_EQ(check_call(m).error_id, -40001);
  m.target.x = 0.0;
  m.options.arch = 2;  // Arch is a Jump option only
  EXPECT_LT(check_call(m).error_id, -30000);
}

// Wait(ms), the timed rest of the motion queue (a Pickline extension, docs/link-protocols.md):
// one number of milliseconds in [0, 60000], motion port only.
TEST(DobotCommands, WaitIsAMotionPortRestOfZeroToSixtySeconds) {
  const auto parse = [](const std::string& text, DobotPort port) {
    const auto request = parse_request(text);
    EXPECT_TRUE(request.ok()) << text;
    return parse_call(*request.value, port);
  };
  const auto ok = parse("Wait(250.125)", DobotPort::Motion);
  ASSERT_TRUE(ok.check.ok()) << ok.check.message;
  EXPECT_EQ(ok.call.command, DobotCommand::Wait);
  EXPECT_DOUBLE_EQ(ok.call.wait_ms, 250.125);
  EXPECT_EQ(command_port(DobotCommand::Wait), DobotPort::Motion);
  EXPECT_FALSE(is_motion(DobotCommand::Wait));  // not a move: no target, no pose
  EXPECT_TRUE(parse("wait(0)", DobotPort::Motion).check.ok());
  EXPECT_TRUE(parse("Wait(60000)", DobotPort::Motion).check.ok());
  EXPECT_EQ(parse("Wait(60000.5)", DobotPort::Motion).check.error_id, -40001);
  EXPECT_EQ(parse("Wait(-1)", DobotPort::Motion).check.error_id, -40001);
  EXPECT_NE(parse("Wait(-1)", DobotPort::Motion).check.message.find("[0, 60000] ms, got -1"), std::string::npos);
  EXPECT_EQ(parse("Wait()", DobotPort::Motion).check.error_id, -20000);
  EXPECT_EQ(parse("Wait(1,2)", DobotPort::Motion).check.error_id, -20000);
  EXPECT_EQ(parse("Wait(abc)", DobotPort::Motion).check.error_id, -30001);
  EXPECT_EQ(parse("Wait(10)", DobotPort::Dashboard).check.error_id, -10000);
  DobotCall c;
  c.command = DobotCommand::Wait;
  c.wait_ms = 12.5;
  EXPECT_EQ(encode_request(encode_call(c)), "Wait(12.5)");
  c.wait_ms = std::nan("");
  EXPECT_EQ(check_call(c).error_id, -40001);
}

// Round trip over random valid calls of every command: encode -> text -> parse gives the call
// back (coordinates to the 6 decimals written on the wire).
TEST(DobotCommands, RandomRoundTrips) {
  std::mt19937_64 rng(testing::property_seed());
  const std::size_t cases = testing::property_cases(3000);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(kDobotCommandCount) - 1);
  std::uniform_real_distribution<double> coord(-900.0, 900.0);
  std::uniform_real_distribution<double> angle(-2 * kPi, 2 * kPi);
  std::uniform_int_distribution<int> ratio(1, 100);
  std::uniform_int_distribution<int> index09(0, 9);
  std::bernoulli_distribution coin(0.5);
  for (std::size_t k = 0; k < cases; ++k) {
    DobotCall c;
    c.command = static_cast<DobotCommand>(pick(rng));
    switch (c.command) {
      case DobotCommand::SpeedFactor:
      case DobotCommand::SpeedL:
      case DobotCommand::AccL:
      case DobotCommand::SpeedJ:
      case DobotCommand::AccJ:
      case DobotCommand::CP:
        c.ratio = ratio(rng);
        break;
      case DobotCommand::Arch:
        c.index = index09(rng);
        break;
      case DobotCommand::DO:
        c.index = coin(rng) ? 1 + index09(rng) : 100 + 9 * index09(rng);
        c.status = coin(rng);
        break;
      case DobotCommand::DI:
        c.index = 1 + index09(rng);
        break;
      case DobotCommand::EnableRobot:
        if (coin(rng)) c.payload = EnablePayload{1.5 * (index09(rng) / 9.0), std::nullopt};
        break;
      case DobotCommand::GetPose:
        if (coin(rng)) c.user_tool = std::array<int, 2>{index09(rng), index09(rng)};
        break;
      case DobotCommand::MovJ:
      case DobotCommand::MovL:
      case DobotCommand::Jump:
        c.target = {coord(rng), coord(rng), coord(rng), angle(rng)};
        if (coin(rng)) c.options.speed = ratio(rng);
        if (coin(rng)) c.options.acc = ratio(rng);
        if (coin(rng)) c.options.user = index09(rng);
        if (c.command == DobotCommand::Jump && coin(rng)) c.options.arch = index09(rng);
        if (c.command != DobotCommand::Jump && coin(rng)) c.options.cp = ratio(rng);
        break;
      case DobotCommand::JointMovJ:
        c.joints.q = {angle(rng), angle(rng), coord(rng) / 5.0, angle(rng)};
        if (coin(rng)) c.options.speed = ratio(rng);
        break;
      case DobotCommand::Wait:
        c.wait_ms = std::abs(coord(rng)) * 60.0;  // 0 .. 54000 ms
        break;
      default:
        break;
    }
    ASSERT_TRUE(check_call(c).ok()) << check_call(c).message;
    const std::string text = encode_request(encode_call(c));
    const auto request = parse_request(text);
    ASSERT_TRUE(request.ok()) << text;
    const auto back = parse_call(*request.value, command_port(c.command));
    ASSERT_TRUE(back.check.ok()) << text << ": " << back.check.message;
    DobotCall expected = c;
    // Wire precision: 1e-6 mm or 1e-6 deg.
    const double tol_mm = 5.1e-7;
    const double tol_rad = 5.1e-7 * kPi / 180.0;
    EXPECT_NEAR(back.call.target.x, c.target.x, tol_mm) << text;
    EXPECT_NEAR(back.call.target.y, c.target.y, tol_mm) << text;
    EXPECT_NEAR(back.call.target.z, c.target.z, tol_mm) << text;
    EXPECT_NEAR(back.call.target.r, c.target.r, tol_rad) << text;
    for (int i = 0; i < 4; ++i)
      EXPECT_NEAR(back.call.joints.q[static_cast<std::size_t>(i)], c.joints.q[static_cast<std::size_t>(i)],
                  i == 2 ? tol_mm : tol_rad)
          << text;
    if (c.payload) {
      ASSERT_TRUE(back.call.payload.has_value());
      EXPECT_NEAR(back.call.payload->load, c.payload->load, 5.1e-7);
    }
    EXPECT_NEAR(back.call.wait_ms, c.wait_ms, 5.1e-7) << text;
    expected.wait_ms = back.call.wait_ms;
    expected.target = back.call.target;
    expected.joints = back.call.joints;
    expected.payload = back.call.payload;
    EXPECT_EQ(back.call, expected) << text;
  }
}

}  // namespace
}  // namespace pickline::link
