// The 1440-byte feedback packet: offsets typed in from the spec's table (README-EN.md section 4),
// a packet built byte by byte at those offsets, both byte orders, the identity of
// encode(decode(bytes)), and the stream decoder on split, coalesced and corrupted streams.
#include "pickline/link/dobot_feedback.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <random>

#include "property_env.hpp"

namespace pickline::link {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Rows of the spec's table: name, first byte, size in bytes ("Byte position value" column).
struct SpecRow {
  const char* name;
  std::size_t first;
  std::size_t size;
};
constexpr SpecRow kSpec[] = {
    {"MessageSize", 0, 2},
    {"Reserved", 2, 6},
    {"DigitalInputs", 8, 8},
    {"DigitalOutputs", 16, 8},
    {"RobotMode", 24, 8},
    {"TimeStamp", 32, 8},
    {"Reserved", 40, 8},
    {"TestValue", 48, 8},
    {"Reserved", 56, 8},
    {"SpeedScaling", 64, 8},
    {"LinearMomentumNorm", 72, 8},
    {"VMain", 80, 8},
    {"VRobot", 88, 8},
    {"IRobot", 96, 8},
    {"Reserved", 104, 8},
    {"Reserved", 112, 8},
    {"ToolAcceleroMeter", 120, 24},
    {"ElbowPosition", 144, 24},
    {"ElbowVelocity", 168, 24},
    {"QTarget", 192, 48},
    {"QDTarget", 240, 48},
    {"QDDTarget", 288, 48},
    {"ITarget", 336, 48},
    {"MTarget", 384, 48},
    {"QActual", 432, 48},
    {"QDActual", 480, 48},
    {"IActual", 528, 48},
    {"ActualTCPForce", 576, 48},
    {"ToolVectorActual", 624, 48},
    {"TCPSpeedActual", 672, 48},
    {"TCPForce", 720, 48},
    {"ToolVectorTarget", 768, 48},
    {"TCPSpeedTarget", 816, 48},
    {"MotorTemperatures", 864, 48},
    {"JointModes", 912, 48},
    {"VActual", 960, 48},
    {"HandType", 1008, 4},
    {"User", 1012, 1},
    {"Tool", 1013, 1},
    {"RunQueuedCmd", 1014, 1},
    {"PauseCmdFlag", 1015, 1},
    {"VelocityRatio", 1016, 1},
    {"AccelerationRatio", 1017, 1},
    {"JerkRatio", 1018, 1},
    {"XYZVelocityRatio", 1019, 1},
    {"RVelocityRatio", 1020, 1},
    {"XYZAccelerationRatio", 1021, 1},
    {"RAccelerationRatio", 1022, 1},
    {"XYZJerkRatio", 1023, 1},
    {"RJerkRatio", 1024, 1},
    {"BrakeStatus", 1025, 1},
    {"EnableStatus", 1026, 1},
    {"DragStatus", 1027, 1},
    {"RunningStatus", 1028, 1},
    {"ErrorStatus", 1029, 1},
    {"JogStatusCR", 1030, 1},
    {"CRRobotType", 1031, 1},
    {"DragButtonSignal", 1032, 1},
    {"EnableButtonSignal", 1033, 1},
    {"RecordButtonSignal", 1034, 1},
    {"ReappearButtonSignal", 1035, 1},
    {"JawButtonSignal", 1036, 1},
    {"SixForceOnline", 1037, 1},
    {"Reserve2", 1038, 82},
    {"MActual", 1120, 48},
    {"Load", 1168, 8},
    {"CenterX", 1176, 8},
    {"CenterY", 1184, 8},
    {"CenterZ", 1192, 8},
    {"User", 1200, 48},
    {"Tool", 1248, 48},
    {"TraceIndex", 1296, 8},
    {"SixForceValue", 1304, 48},
    {"TargetQuaternion", 1352, 32},
    {"ActualQuaternion", 1384, 32},
    {"Reserve3", 1416, 24},
};

TEST(DobotFeedback, LayoutMatchesTheSpecTable) {
  const auto layout = feedback_layout();
  ASSERT_EQ(layout.size(), std::size(kSpec));
  std::size_t next = 0;
  for (std::size_t i = 0; i < layout.size(); ++i) {
    EXPECT_EQ(layout[i].name, kSpec[i].name) << i;
    EXPECT_EQ(layout[i].offset, kSpec[i].first) << kSpec[i].name;
    EXPECT_EQ(layout[i].size, kSpec[i].size) << kSpec[i].name;
    EXPECT_EQ(layout[i].offset, next) << "gap or overlap before " << kSpec[i].name;
    next = layout[i].offset + layout[i].size;
  }
  EXPECT_EQ(next, 1440u);
}

// Test-side writers (independent of the codec): little- or big-endian at an offset.
void put(std::vector<std::uint8_t>& b, std::size_t off, std::uint64_t v, int bytes, bool little) {
  for (int i = 0; i < bytes; ++i) {
    const int shift = 8 * (little ? i : bytes - 1 - i);
    b[off + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> shift);
  }
}
void put_double(std::vector<std::uint8_t>& b, std::size_t off, double v, bool little) {
  put(b, off, std::bit_cast<std::uint64_t>(v), 8, little);
}

std::vector<std::uint8_t> hand_built_packet(bool little) {
  std::vector<std::uint8_t> b(1440, 0);
  put(b, 0, 1440, 2, little);
  put(b, 8, 0b1010, 8, little);  // DI 2 and DI 4 high
  put(b, 16, 0x1, 8, little);    // DO 1 high
  put(b, 24, 9, 8, little);      // RobotMode 9: alarm
  put(b, 48, 0x0123456789ABCDEFULL, 8, little);
  put_double(b, 64, 0.75, little);  // SpeedScaling
  const double q[4] = {10.0, -20.0, -35.5, 90.0};
  for (int i = 0; i < 4; ++i) put_double(b, 432 + 8 * static_cast<std::size_t>(i), q[i], little);
  const double pose[4] = {250.0, -125.0, -40.0, 45.0};
  for (int i = 0; i < 4; ++i) put_double(b, 624 + 8 * static_cast<std::size_t>(i), pose[i], little);
  put_double(b, 672, 30.0, little);   // TCPSpeedActual vx
  put_double(b, 680, 40.0, little);   // vy  -> |v| = 50 mm/s
  put_double(b, 768, 300.0, little);  // ToolVectorTarget x
  b[1008] = 1;                        // HandType LorR = right-handed
  b[1014] = 1;                        // RunQueuedCmd
  b[1029] = 1;                        // ErrorStatus
  put_double(b, 1168, 0.4, little);   // Load
  put_double(b, 1408, -0.5, little);  // ActualQuaternion qz
  return b;
}

void expect_hand_built(const FeedbackPacket& p) {
  EXPECT_EQ(p.message_size, 1440);
  EXPECT_EQ(p.digital_inputs, 0b1010u);
  EXPECT_EQ(p.digital_outputs, 1u);
  EXPECT_EQ(p.robot_mode, 9u);
  EXPECT_EQ(p.test_value, kFeedbackTestValue);
  EXPECT_EQ(p.speed_scaling, 0.75);
  EXPECT_EQ(p.q_actual[0], 10.0);
  EXPECT_EQ(p.q_actual[2], -35.5);
  EXPECT_EQ(p.tool_vector_actual[1], -125.0);
  EXPECT_EQ(p.tcp_speed_actual[1], 40.0);
  EXPECT_EQ(p.tool_vector_target[0], 300.0);
  EXPECT_EQ(p.hand_type[0], 1);
  EXPECT_EQ(p.run_queued_cmd, 1);
  EXPECT_EQ(p.error_status, 1);
  EXPECT_EQ(p.load, 0.4);
  EXPECT_EQ(p.actual_quaternion[3], -0.5);
}

TEST(DobotFeedback, DecodesAHandBuiltPacketInBothByteOrders) {
  for (const bool little : {true, false}) {
    const auto b = hand_built_packet(little);
    const auto p = decode_feedback(std::span<const std::uint8_t, 1440>(b.data(), 1440),
                                   little ? ByteOrder::Little : ByteOrder::Big);
    expect_hand_built(p);
    const RobotState s = to_robot_state(p);
    EXPECT_EQ(s.condition, RobotCondition::Alarm);
    EXPECT_NEAR(s.joints.q[0], 10.0 * kPi / 180.0, 1e-15);
    EXPECT_EQ(s.joints.q[2], -35.5);  // SCARA J3 in mm
    EXPECT_NEAR(s.tool.r, kPi / 4, 1e-15);
    EXPECT_DOUBLE_EQ(s.tcp_speed, 50.0);
    EXPECT_TRUE(s.queue_running);
  }
}

TEST(DobotFeedback, EncodeDecodeIsTheIdentityOnEveryByte) {
  std::mt19937_64 rng(testing::property_seed());
  for (std::size_t k = 0; k < testing::property_cases(200); ++k) {
    std::vector<std::uint8_t> b(1440);
    for (auto& x : b) x = static_cast<std::uint8_t>(rng());
    for (const ByteOrder order : {ByteOrder::Little, ByteOrder::Big}) {
      const auto p = decode_feedback(std::span<const std::uint8_t, 1440>(b.data(), 1440), order);
      std::vector<std::uint8_t> back(1440, 0xAA);
      encode_feedback(p, std::span<std::uint8_t, 1440>(back.data(), 1440), order);
      ASSERT_EQ(back, b);
    }
  }
}

TEST(DobotFeedback, RobotStateRoundTrip) {
  RobotState s;
  s.mode = 7;
  s.condition = RobotCondition::Running;
  s.digital_inputs = 5;
  s.digital_outputs = 2;
  s.joints.q = {0.5, -1.0, -100.0, 2.0};
  s.joints_target.q = {0.6, -1.1, -90.0, 2.1};
  s.tool = {200.0, 100.0, -20.0, 0.25};
  s.tool_target = {210.0, 110.0, -30.0, 0.5};
  s.tool_speed = {3.0, 4.0, 12.0, 0.1};
  s.tcp_speed = 13.0;
  s.speed_scaling = 1.0;
  s.queue_running = true;
  const RobotState back = to_robot_state(decode_feedback(std::span<const std::uint8_t, 1440>(
      reinterpret_cast<const std::uint8_t*>(encode_feedback(from_robot_state(s)).data()), 1440)));
  EXPECT_EQ(back.mode, 7);
  EXPECT_EQ(back.condition, RobotCondition::Running);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(back.joints.q[static_cast<std::size_t>(i)], s.joints.q[static_cast<std::size_t>(i)], 1e-14);
  EXPECT_NEAR(back.tool.r, 0.25, 1e-15);
  EXPECT_DOUBLE_EQ(back.tcp_speed, 13.0);
}

std::string packet_bytes(std::uint64_t mode, double x) {
  FeedbackPacket p;
  p.robot_mode = mode;
  p.tool_vector_actual[0] = x;
  return encode_feedback(p);
}

TEST(FeedbackStream, SplitAtEveryBytePosition) {
  const std::string stream = packet_bytes(5, 1.0) + packet_bytes(7, 2.0);
  for (std::size_t cut = 0; cut <= stream.size(); ++cut) {
    FeedbackStreamDecoder d;
    DecodeBatch<FeedbackPacket> out;
    d.feed(std::string_view(stream).substr(0, cut), out);
    d.feed(std::string_view(stream).substr(cut), out);
    ASSERT_EQ(out.messages.size(), 2u) << cut;
    EXPECT_EQ(out.messages[0].robot_mode, 5u);
    EXPECT_EQ(out.messages[1].tool_vector_actual[0], 2.0);
    EXPECT_TRUE(out.faults.empty());
    EXPECT_EQ(d.pending(), 0u);
  }
}

TEST(FeedbackStream, CoalescedAndInSmallPieces) {
  std::string stream;
  for (int i = 0; i < 10; ++i) stream += packet_bytes(5, i);
  FeedbackStreamDecoder d;
  DecodeBatch<FeedbackPacket> out;
  d.feed(stream.substr(0, 3 * 1440 + 17), out);  // three and a bit
  EXPECT_EQ(out.messages.size(), 3u);
  for (std::size_t pos = 3 * 1440 + 17; pos < stream.size(); pos += 100)
    d.feed(std::string_view(stream).substr(pos, 100), out);
  ASSERT_EQ(out.messages.size(), 10u);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(out.messages[static_cast<std::size_t>(i)].tool_vector_actual[0], i);
  EXPECT_EQ(d.stats().messages, 10u);
  EXPECT_EQ(d.stats().bytes, stream.size());
}

TEST(FeedbackStream, ResynchronisesAfterGarbageAndABadPacket) {
  std::string bad = packet_bytes(5, 9.0);
  bad[50] = '\x00';  // TestValue damaged
  const std::string garbage = "hello, controller";
  const std::string stream = garbage + packet_bytes(5, 1.0) + bad + packet_bytes(7, 2.0);
  FeedbackStreamDecoder d;
  DecodeBatch<FeedbackPacket> out;
  for (std::size_t pos = 0; pos < stream.size(); pos += 333)
    d.feed(std::string_view(stream).substr(pos, 333), out);
  ASSERT_EQ(out.messages.size(), 2u);
  EXPECT_EQ(out.messages[0].tool_vector_actual[0], 1.0);
  EXPECT_EQ(out.messages[1].robot_mode, 7u);
  ASSERT_EQ(out.faults.size(), 2u);
  EXPECT_EQ(out.faults[0].kind, FaultKind::Resync);
  EXPECT_EQ(out.faults[0].dropped, garbage.size());
  EXPECT_EQ(out.faults[1].dropped, 1440u);
  EXPECT_EQ(d.stats().dropped_bytes, garbage.size() + 1440);
}

TEST(FeedbackStream, GarbageNeverGrowsTheBuffer) {
  std::mt19937 rng(7);
  std::string noise(1 << 20, '\0');
  for (auto& c : noise) c = static_cast<char>(rng());
  FeedbackStreamDecoder d;
  DecodeBatch<FeedbackPacket> out;
  for (std::size_t pos = 0; pos < noise.size(); pos += 4096) {
    d.feed(std::string_view(noise).substr(pos, 4096), out);
    ASSERT_LE(d.pending(), 1440u);
  }
  EXPECT_TRUE(out.messages.empty());
  d.feed(packet_bytes(5, 3.0), out);
  d.feed(packet_bytes(5, 4.0), out);
  ASSERT_GE(out.messages.size(), 1u);
  EXPECT_EQ(out.messages.back().tool_vector_actual[0], 4.0);
  EXPECT_EQ(d.stats().dropped_bytes + d.pending() + 1440 * out.messages.size(), d.stats().bytes);
}

TEST(FeedbackStream, BigEndianAndNoTestValueCheck) {
  FeedbackDecoderConfig cfg;
  cfg.byte_order = ByteOrder::Big;
  cfg.check_test_value = false;
  FeedbackPacket p;
  p.test_value = 0;  // a controller that leaves it empty
  p.robot_mode = 5;
  FeedbackStreamDecoder d(cfg);
  DecodeBatch<FeedbackPacket> out;
  d.feed(encode_feedback(p, ByteOrder::Big), out);
  ASSERT_EQ(out.messages.size(), 1u);
  EXPECT_EQ(out.messages[0].robot_mode, 5u);
  // The default config refuses it (TestValue 0).
  FeedbackStreamDecoder strict;
  DecodeBatch<FeedbackPacket> none;
  strict.feed(encode_feedback(p), none);
  EXPECT_TRUE(none.messages.empty());
}

}  // namespace
}  // namespace pickline::link
