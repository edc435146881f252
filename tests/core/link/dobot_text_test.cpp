// Dobot text layer: the spec's examples (README-EN.md sections 2, 3 and 5), framing of requests
// and replies split at every byte and coalesced, garbage and oversized input.
#include "pickline/link/dobot_text.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "pickline/link/dobot_commands.hpp"
#include "pickline/link/dobot_status.hpp"

namespace pickline::link {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(DobotText, SpecRequestExample) {
  const auto r = parse_request("MovL(-500,100,200,150,0,90)");
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.value->name, "MovL");
  EXPECT_EQ(r.value->params, (std::vector<std::string>{"-500", "100", "200", "150", "0", "90"}));
}

TEST(DobotText, SpecReplyExamples) {
  const auto ok = parse_reply("0,{},MovL(-500,100,200,150,0,90);");
  ASSERT_TRUE(ok.ok()) << ok.error;
  EXPECT_EQ(ok.value->error_id, 0);
  EXPECT_EQ(ok.value->values, "");
  EXPECT_EQ(ok.value->echo, "MovL(-500,100,200,150,0,90)");
  const auto unknown = parse_reply("-10000,{},Mov(-500,100,200,150,0,90);");
  ASSERT_TRUE(unknown.ok());
  EXPECT_EQ(unknown.value->error_id, -10000);
  EXPECT_EQ(describe_error_id(unknown.value->error_id).kind, DobotErrorKind::UnknownCommand);
}

TEST(DobotText, SpecGetPoseAndGetAngleReplies) {
  // 3.37: 0,{-473.0,-141.0,469.0,-180.0,0.0,90.0},GetPose(); (six values: r = Rz = 90 deg)
  const auto pose =
      parse_pose_reply(*parse_reply("0,{-473.0,-141.0,469.0,-180.0,0.0,90.0},GetPose();").value);
  ASSERT_TRUE(pose.ok()) << pose.error;
  EXPECT_DOUBLE_EQ(pose.value->x, -473.0);
  EXPECT_DOUBLE_EQ(pose.value->y, -141.0);
  EXPECT_DOUBLE_EQ(pose.value->z, 469.0);
  EXPECT_NEAR(pose.value->r, kPi / 2, 1e-15);
  // 4-axis form {x,y,z,r}.
  const auto pose4 = parse_pose_reply(*parse_reply("0,{20,280,-60,200},GetPose();").value);
  ASSERT_TRUE(pose4.ok());
  EXPECT_NEAR(pose4.value->r, 200.0 * kPi / 180.0, 1e-15);
  // 3.36: 0,{0.0,0.0,90.0,0.0,-90.0,0.0},GetAngle(); first four joints.
  const auto reply = *parse_reply("0,{0.0,0.0,90.0,0.0,-90.0,0.0},GetAngle();").value;
  const auto scara = parse_angle_reply(reply, ArmKind::Scara);
  ASSERT_TRUE(scara.ok());
  EXPECT_DOUBLE_EQ(scara.value->q[2], 90.0);  // J3 of a SCARA: mm
  const auto revolute = parse_angle_reply(reply, ArmKind::AllRevolute);
  EXPECT_NEAR(revolute.value->q[2], kPi / 2, 1e-15);
}

TEST(DobotText, SpecGetErrorIdAndDiReplies) {
  // 3.47 (note the controller echoes "GetErrorId": the name case differs from the request).
  const auto reply = parse_reply("0,{[[-2],[],[],[],[],[]]},GetErrorId();");
  ASSERT_TRUE(reply.ok());
  const auto ids = parse_error_id_reply(*reply.value);
  ASSERT_TRUE(ids.ok()) << ids.error;
  EXPECT_EQ(ids.value->controller, std::vector<int>{-2});
  ASSERT_EQ(ids.value->servos.size(), 5u);
  for (const auto& s : ids.value->servos) EXPECT_TRUE(s.empty());
  EXPECT_TRUE(ids.value->any());
  // 3.48: 0,{0},DI(1);
  const auto di = parse_di_reply(*parse_reply("0,{0},DI(1);").value);
  ASSERT_TRUE(di.ok());
  EXPECT_FALSE(*di.value);
  EXPECT_EQ(*parse_robot_mode_reply(*parse_reply("0,{5},RobotMode();").value).value, 5);
}

TEST(DobotText, ReplyWithErrorIsNotAValue) {
  const auto r = parse_pose_reply(*parse_reply("-1,{},GetPose();").value);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.error.find("-1"), std::string::npos);
}

TEST(DobotText, SpecParameterSpellings) {
  // 3.46 has a blank after a comma and a group parameter; 3.28 a blank before '('.
  const auto regs = parse_request("SetHoldRegs(0,3095,2,{6000,300}, U16)");
  ASSERT_TRUE(regs.ok());
  EXPECT_EQ(regs.value->params, (std::vector<std::string>{"0", "3095", "2", "{6000,300}", "U16"}));
  const auto skin = parse_request("SetSafeSkin (1)");
  ASSERT_TRUE(skin.ok());
  EXPECT_EQ(skin.value->name, "SetSafeSkin");
  // 2: the name is case-insensitive.
  EXPECT_EQ(command_from_name("eNabLErobOt"), DobotCommand::EnableRobot);
  EXPECT_EQ(command_from_name("ENABLEROBOT"), DobotCommand::EnableRobot);
  EXPECT_FALSE(command_from_name("Mov").has_value());
}

TEST(DobotText, RejectsMalformedTexts) {
  EXPECT_FALSE(parse_request("MovL 1,2)").ok());
  EXPECT_FALSE(parse_request("(1,2)").ok());
  EXPECT_FALSE(parse_request("Mo-vL(1)").ok());
  EXPECT_FALSE(parse_request("MovL(1,{2)").ok());
  EXPECT_FALSE(parse_reply("0,{},X()").ok());      // no ';'
  EXPECT_FALSE(parse_reply("zero,{},X();").ok());  // id not an integer
  EXPECT_FALSE(parse_reply("0,{1,2,X();").ok());   // unbalanced
  EXPECT_FALSE(parse_reply("0,[],X();").ok());     // no braces
  EXPECT_FALSE(parse_reply("0,{}X();").ok());      // no comma before echo
}

TEST(DobotText, NumberFormatting) {
  EXPECT_EQ(format_number(100.0), "100");
  EXPECT_EQ(format_number(-0.5), "-0.5");
  EXPECT_EQ(format_number(473.0), "473");
  EXPECT_EQ(format_number(0.25), "0.25");
  EXPECT_EQ(format_number(-1e-8), "0");       // rounds to zero, never "-0"
  EXPECT_EQ(format_number(1e7), "10000000");  // never an exponent
  EXPECT_EQ(format_number(12.3456789), "12.345679");
  EXPECT_EQ(parse_number("1e3"), 1000.0);
  EXPECT_EQ(parse_number("+2.5"), 2.5);
  EXPECT_FALSE(parse_number("+-2").has_value());
  EXPECT_FALSE(parse_number("nan").has_value());
  EXPECT_FALSE(parse_number("inf").has_value());
  EXPECT_FALSE(parse_number("0x10").has_value());
  EXPECT_FALSE(parse_number("").has_value());
  EXPECT_FALSE(parse_number("1.5.2").has_value());
  EXPECT_EQ(parse_int("-40001"), -40001);
  EXPECT_FALSE(parse_int("1.0").has_value());
  EXPECT_FALSE(parse_int("99999999999").has_value());
}

const std::string kThreeRequests =
    "EnableRobot()MovL(-500,100,200,150,SpeedL=60)\r\nSetHoldRegs(0,3095,2,{6000,300}, U16)";
const std::vector<std::string> kThreeNames = {"EnableRobot", "MovL", "SetHoldRegs"};

TEST(DobotRequestDecoder, SplitAtEveryBytePosition) {
  for (std::size_t cut = 0; cut <= kThreeRequests.size(); ++cut) {
    DobotRequestDecoder d;
    DecodeBatch<DobotRequest> out;
    d.feed(std::string_view(kThreeRequests).substr(0, cut), out);
    d.feed(std::string_view(kThreeRequests).substr(cut), out);
    ASSERT_EQ(out.messages.size(), 3u) << "cut at " << cut;
    EXPECT_TRUE(out.faults.empty());
    for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(out.messages[i].name, kThreeNames[i]);
    EXPECT_EQ(out.messages[1].text, "MovL(-500,100,200,150,SpeedL=60)");
    EXPECT_EQ(d.pending(), 0u);
  }
}

TEST(DobotRequestDecoder, ByteByByteAndGarbage) {
  DobotRequestDecoder d;
  DecodeBatch<DobotRequest> out;
  const std::string stream = "RobotMode()$%&(x)GetPose()";
  for (char c : stream) d.feed(std::string_view(&c, 1), out);
  ASSERT_EQ(out.messages.size(), 2u);
  EXPECT_EQ(out.messages[0].name, "RobotMode");
  EXPECT_EQ(out.messages[1].name, "GetPose");
  ASSERT_EQ(out.faults.size(), 1u);
  EXPECT_EQ(out.faults[0].kind, FaultKind::Malformed);
  EXPECT_EQ(out.faults[0].dropped, 6u);  // "$%&(x)"
  EXPECT_EQ(d.stats().messages, 2u);
  EXPECT_EQ(d.stats().dropped_bytes, 6u);
}

TEST(DobotRequestDecoder, OversizedRequestIsDroppedAndTheNextParses) {
  DobotRequestDecoder d(64);
  DecodeBatch<DobotRequest> out;
  std::string big = "MovL(" + std::string(500, '1') + ")";
  d.feed(big + "Sync()", out);
  EXPECT_LE(d.pending(), 64u);
  ASSERT_EQ(out.faults.size(), 1u);
  EXPECT_EQ(out.faults[0].kind, FaultKind::Oversized);
  EXPECT_EQ(out.faults[0].dropped, big.size());
  ASSERT_EQ(out.messages.size(), 1u);
  EXPECT_EQ(out.messages[0].name, "Sync");
}

TEST(DobotRequestDecoder, EndlessGarbageStaysBounded) {
  DobotRequestDecoder d(128);
  DecodeBatch<DobotRequest> out;
  const std::string garbage(100000, 'A');  // a name that never ends
  d.feed(garbage, out);
  EXPECT_LE(d.pending(), 128u);
  EXPECT_TRUE(out.messages.empty());
  d.feed(")EnableRobot()", out);
  ASSERT_EQ(out.messages.size(), 1u);
  ASSERT_EQ(out.faults.size(), 1u);
  EXPECT_EQ(out.faults[0].dropped, garbage.size() + 1);
}

const std::string kThreeReplies =
    "0,{},EnableRobot();-20000,{},SpeedFactor();\n0,{[[-2],[],[],[],[],[]]},GetErrorID();";

TEST(DobotReplyDecoder, SplitAtEveryBytePositionAndCoalesced) {
  for (std::size_t cut = 0; cut <= kThreeReplies.size(); ++cut) {
    for (std::size_t cut2 = cut; cut2 <= kThreeReplies.size(); cut2 += 7) {
      DobotReplyDecoder d;
      DecodeBatch<DobotReply> out;
      const std::string_view s(kThreeReplies);
      d.feed(s.substr(0, cut), out);
      d.feed(s.substr(cut, cut2 - cut), out);
      d.feed(s.substr(cut2), out);
      ASSERT_EQ(out.messages.size(), 3u) << cut << "/" << cut2;
      EXPECT_EQ(out.messages[0].error_id, 0);
      EXPECT_EQ(out.messages[1].error_id, -20000);
      EXPECT_EQ(out.messages[2].values, "[[-2],[],[],[],[],[]]");
      EXPECT_TRUE(out.faults.empty());
    }
  }
}

TEST(DobotReplyDecoder, MalformedReplyDoesNotBreakTheNext) {
  DobotReplyDecoder d;
  DecodeBatch<DobotReply> out;
  d.feed("garbage;0,{5},RobotMode();", out);
  ASSERT_EQ(out.messages.size(), 1u);
  EXPECT_EQ(out.messages[0].values, "5");
  ASSERT_EQ(out.faults.size(), 1u);
  EXPECT_EQ(out.faults[0].kind, FaultKind::Malformed);
  EXPECT_EQ(out.faults[0].excerpt, "garbage;");
}

TEST(DobotReplyDecoder, OversizedReplyBounded) {
  DobotReplyDecoder d(256);
  DecodeBatch<DobotReply> out;
  d.feed("0,{" + std::string(100000, '1'), out);
  EXPECT_LE(d.pending(), 256u);
  d.feed("},X();0,{},Sync();", out);
  ASSERT_EQ(out.faults.size(), 1u);
  EXPECT_EQ(out.faults[0].kind, FaultKind::Oversized);
  ASSERT_EQ(out.messages.size(), 1u);
  EXPECT_EQ(out.messages[0].echo, "Sync()");
}

TEST(DobotText, EncodeReplyRoundTrip) {
  DobotReply r{-40002, "1.5,{2,3}", "DO(1,2)"};
  const std::string text = encode_reply(r);
  EXPECT_EQ(text, "-40002,{1.5,{2,3}},DO(1,2);");
  const auto back = parse_reply(text);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(*back.value, r);
}

}  // namespace
}  // namespace pickline::link
