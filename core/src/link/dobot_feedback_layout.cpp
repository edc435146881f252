// The 1440-byte real-time feedback packet (spec section 4): field offsets, decode and encode.
// Each field is read at the offset of the spec's table ("Byte position value"); the table is
// also exported (feedback_layout()) and tests/core/link/dobot_feedback_test.cpp checks it against
// the spec's rows typed in by hand.
#include <bit>
#include <cstring>

#include "pickline/link/dobot_feedback.hpp"

namespace pickline::link {

namespace {

constexpr std::uint16_t bswap16(std::uint16_t v) noexcept {
  return static_cast<std::uint16_t>((v >> 8) | (v << 8));
}
constexpr std::uint64_t bswap64(std::uint64_t v) noexcept {
  v = ((v & 0x00FF00FF00FF00FFULL) << 8) | ((v >> 8) & 0x00FF00FF00FF00FFULL);
  v = ((v & 0x0000FFFF0000FFFFULL) << 16) | ((v >> 16) & 0x0000FFFF0000FFFFULL);
  return (v << 32) | (v >> 32);
}

class Reader {
 public:
  Reader(const std::uint8_t* p, ByteOrder order) noexcept
      : p_(p), swap_((order == ByteOrder::Little) != (std::endian::native == std::endian::little)) {}
  [[nodiscard]] std::uint16_t u16(std::size_t off) const noexcept {
    std::uint16_t v;
    std::memcpy(&v, p_ + off, 2);
    return swap_ ? bswap16(v) : v;
  }
  [[nodiscard]] std::uint64_t u64(std::size_t off) const noexcept {
    std::uint64_t v;
    std::memcpy(&v, p_ + off, 8);
    return swap_ ? bswap64(v) : v;
  }
  [[nodiscard]] double f64(std::size_t off) const noexcept { return std::bit_cast<double>(u64(off)); }
  template <std::size_t N>
  void f64s(std::size_t off, std::array<double, N>& out) const noexcept {
    if (!swap_) {
      std::memcpy(out.data(), p_ + off, 8 * N);
    } else {
      for (std::size_t i = 0; i < N; ++i) out[i] = f64(off + 8 * i);
    }
  }
  template <std::size_t N>
  void bytes(std::size_t off, std::array<std::uint8_t, N>& out) const noexcept {
    std::memcpy(out.data(), p_ + off, N);
  }
  [[nodiscard]] std::uint8_t u8(std::size_t off) const noexcept { return p_[off]; }

 private:
  const std::uint8_t* p_;
  bool swap_;
};

class Writer {
 public:
  Writer(std::uint8_t* p, ByteOrder order) noexcept
      : p_(p), swap_((order == ByteOrder::Little) != (std::endian::native == std::endian::little)) {}
  void u16(std::size_t off, std::uint16_t v) noexcept {
    if (swap_) v = bswap16(v);
    std::memcpy(p_ + off, &v, 2);
  }
  void u64(std::size_t off, std::uint64_t v) noexcept {
    if (swap_) v = bswap64(v);
    std::memcpy(p_ + off, &v, 8);
  }
  void f64(std::size_t off, double v) noexcept { u64(off, std::bit_cast<std::uint64_t>(v)); }
  template <std::size_t N>
  void f64s(std::size_t off, const std::array<double, N>& v) noexcept {
    for (std::size_t i = 0; i < N; ++i) f64(off + 8 * i, v[i]);
  }
  template <std::size_t N>
  void bytes(std::size_t off, const std::array<std::uint8_t, N>& v) noexcept {
    std::memcpy(p_ + off, v.data(), N);
  }
  void u8(std::size_t off, std::uint8_t v) noexcept { p_[off] = v; }

 private:
  std::uint8_t* p_;
  bool swap_;
};

constexpr FeedbackField kLayout[] = {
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

// The byte-sized status fields 1012..1037 in order, as members.
constexpr std::uint8_t FeedbackPacket::*kFlags[] = {
    &FeedbackPacket::user,
    &FeedbackPacket::tool,
    &FeedbackPacket::run_queued_cmd,
    &FeedbackPacket::pause_cmd_flag,
    &FeedbackPacket::velocity_ratio,
    &FeedbackPacket::acceleration_ratio,
    &FeedbackPacket::jerk_ratio,
    &FeedbackPacket::xyz_velocity_ratio,
    &FeedbackPacket::r_velocity_ratio,
    &FeedbackPacket::xyz_acceleration_ratio,
    &FeedbackPacket::r_acceleration_ratio,
    &FeedbackPacket::xyz_jerk_ratio,
    &FeedbackPacket::r_jerk_ratio,
    &FeedbackPacket::brake_status,
    &FeedbackPacket::enable_status,
    &FeedbackPacket::drag_status,
    &FeedbackPacket::running_status,
    &FeedbackPacket::error_status,
    &FeedbackPacket::jog_status,
    &FeedbackPacket::robot_type,
    &FeedbackPacket::drag_button_signal,
    &FeedbackPacket::enable_button_signal,
    &FeedbackPacket::record_button_signal,
    &FeedbackPacket::reappear_button_signal,
    &FeedbackPacket::jaw_button_signal,
    &FeedbackPacket::six_force_online,
};
static_assert(std::size(kFlags) == 1038 - 1012);

// Six-double blocks from 192 to 1007 in order.
constexpr Double6 FeedbackPacket::*kBlocks[] = {
    &FeedbackPacket::q_target,           &FeedbackPacket::qd_target,
    &FeedbackPacket::qdd_target,         &FeedbackPacket::i_target,
    &FeedbackPacket::m_target,           &FeedbackPacket::q_actual,
    &FeedbackPacket::qd_actual,          &FeedbackPacket::i_actual,
    &FeedbackPacket::actual_tcp_force,   &FeedbackPacket::tool_vector_actual,
    &FeedbackPacket::tcp_speed_actual,   &FeedbackPacket::tcp_force,
    &FeedbackPacket::tool_vector_target, &FeedbackPacket::tcp_speed_target,
    &FeedbackPacket::motor_temperatures, &FeedbackPacket::joint_modes,
    &FeedbackPacket::v_actual,
};
static_assert(192 + 48 * std::size(kBlocks) == 1008);

}  // namespace

std::span<const FeedbackField> feedback_layout() noexcept { return kLayout; }

FeedbackPacket decode_feedback(std::span<const std::uint8_t, kFeedbackPacketSize> bytes,
                               ByteOrder order) noexcept {
  const Reader r(bytes.data(), order);
  FeedbackPacket p;
  p.message_size = r.u16(0);
  for (std::size_t i = 0; i < 3; ++i) p.reserved0[i] = r.u16(2 + 2 * i);
  p.digital_inputs = r.u64(8);
  p.digital_outputs = r.u64(16);
  p.robot_mode = r.u64(24);
  p.time_stamp = r.u64(32);
  p.reserved1 = r.u64(40);
  p.test_value = r.u64(48);
  p.reserved2 = r.f64(56);
  p.speed_scaling = r.f64(64);
  p.linear_momentum_norm = r.f64(72);
  p.v_main = r.f64(80);
  p.v_robot = r.f64(88);
  p.i_robot = r.f64(96);
  p.reserved3 = r.f64(104);
  p.reserved4 = r.f64(112);
  r.f64s(120, p.tool_accelerometer);
  r.f64s(144, p.elbow_position);
  r.f64s(168, p.elbow_velocity);
  for (std::size_t i = 0; i < std::size(kBlocks); ++i) r.f64s(192 + 48 * i, p.*kBlocks[i]);
  r.bytes(1008, p.hand_type);
  for (std::size_t i = 0; i < std::size(kFlags); ++i) p.*kFlags[i] = r.u8(1012 + i);
  r.bytes(1038, p.reserve2);
  r.f64s(1120, p.m_actual);
  p.load = r.f64(1168);
  p.center_x = r.f64(1176);
  p.center_y = r.f64(1184);
  p.center_z = r.f64(1192);
  r.f64s(1200, p.user_frame);
  r.f64s(1248, p.tool_frame);
  p.trace_index = r.f64(1296);
  r.f64s(1304, p.six_force_value);
  r.f64s(1352, p.target_quaternion);
  r.f64s(1384, p.actual_quaternion);
  r.bytes(1416, p.reserve3);
  return p;
}

void encode_feedback(const FeedbackPacket& p, std::span<std::uint8_t, kFeedbackPacketSize> bytes,
                     ByteOrder order) noexcept {
  Writer w(bytes.data(), order);
  w.u16(0, p.message_size);
  for (std::size_t i = 0; i < 3; ++i) w.u16(2 + 2 * i, p.reserved0[i]);
  w.u64(8, p.digital_inputs);
  w.u64(16, p.digital_outputs);
  w.u64(24, p.robot_mode);
  w.u64(32, p.time_stamp);
  w.u64(40, p.reserved1);
  w.u64(48, p.test_value);
  w.f64(56, p.reserved2);
  w.f64(64, p.speed_scaling);
  w.f64(72, p.linear_momentum_norm);
  w.f64(80, p.v_main);
  w.f64(88, p.v_robot);
  w.f64(96, p.i_robot);
  w.f64(104, p.reserved3);
  w.f64(112, p.reserved4);
  w.f64s(120, p.tool_accelerometer);
  w.f64s(144, p.elbow_position);
  w.f64s(168, p.elbow_velocity);
  for (std::size_t i = 0; i < std::size(kBlocks); ++i) w.f64s(192 + 48 * i, p.*kBlocks[i]);
  w.bytes(1008, p.hand_type);
  for (std::size_t i = 0; i < std::size(kFlags); ++i) w.u8(1012 + i, p.*kFlags[i]);
  w.bytes(1038, p.reserve2);
  w.f64s(1120, p.m_actual);
  w.f64(1168, p.load);
  w.f64(1176, p.center_x);
  w.f64(1184, p.center_y);
  w.f64(1192, p.center_z);
  w.f64s(1200, p.user_frame);
  w.f64s(1248, p.tool_frame);
  w.f64(1296, p.trace_index);
  w.f64s(1304, p.six_force_value);
  w.f64s(1352, p.target_quaternion);
  w.f64s(1384, p.actual_quaternion);
  w.bytes(1416, p.reserve3);
}

std::string encode_feedback(const FeedbackPacket& packet, ByteOrder order) {
  std::string out(kFeedbackPacketSize, '\0');
  encode_feedback(packet,
                  std::span<std::uint8_t, kFeedbackPacketSize>(reinterpret_cast<std::uint8_t*>(out.data()),
                                                               kFeedbackPacketSize),
                  order);
  return out;
}

}  // namespace pickline::link
