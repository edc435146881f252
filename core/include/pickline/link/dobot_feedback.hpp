#pragma once
//! \file The Dobot real-time feedback packet (port 30004 every 8 ms; 30005 every 200 ms; 30006
//! configurable): 1440 bytes with the fixed layout of spec section 4. FeedbackPacket holds every
//! field of the table in wire units (as the controller sends them: mm, degrees, mm/s, ...);
//! to_robot_state() turns one into core units.
//!
//! Byte order: the spec does not state it; Dobot's clients decode the packet with the host's
//! native order (numpy dtype / memcpy on x86 and ARM: little-endian). Little is the default and
//! FeedbackDecoderConfig::byte_order makes it configurable. Framing: a packet is accepted when
//! MessageSize (offset 0) is 1440 and, by default, TestValue (offset 48) is 0x0123456789ABCDEF,
//! the value Dobot's clients check before using a packet. Anything else is skipped byte by byte
//! until a valid header is found (a Resync fault reports the bytes skipped).

#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "pickline/link/codec_types.hpp"
#include "pickline/link/dobot_commands.hpp"
#include "pickline/link/dobot_status.hpp"

namespace pickline::link {

//! Size of one feedback packet [bytes].
inline constexpr std::size_t kFeedbackPacketSize = 1440;
//! TestValue of a valid packet (offset 48), as checked by Dobot's clients.
inline constexpr std::uint64_t kFeedbackTestValue = 0x0123456789ABCDEFULL;

using Double3 = std::array<double, 3>;  //!< three doubles
using Double4 = std::array<double, 4>;  //!< four doubles
using Double6 = std::array<double, 6>;  //!< six doubles

//! Every field of the 1440-byte packet, named after the spec's table (offset in brackets).
//! Units as on the wire: positions mm and degrees, speeds mm/s and deg/s, currents A, voltages V,
//! temperatures degC. "CR" marks fields the spec lists for the CR series only.
struct FeedbackPacket {
  std::uint16_t message_size{kFeedbackPacketSize};  //!< [0] total length [bytes]
  std::array<std::uint16_t, 3> reserved0{};         //!< [2] reserved
  std::uint64_t digital_inputs{0};                  //!< [8] DI bits, bit 0 = DI 1
  std::uint64_t digital_outputs{0};                 //!< [16] DO bits, bit 0 = DO 1
  std::uint64_t robot_mode{4};                      //!< [24] RobotMode
  std::uint64_t time_stamp{0};                      //!< [32] time stamp [ms] (CR)
  std::uint64_t reserved1{0};                       //!< [40] reserved (clients: run_time)
  std::uint64_t test_value{kFeedbackTestValue};     //!< [48] test standard value
  double reserved2{0.0};                            //!< [56] reserved (clients: safety_mode)
  double speed_scaling{0.0};                        //!< [64] speed scaling of the trajectory limiter
  double linear_momentum_norm{0.0};                 //!< [72] (CR)
  double v_main{0.0};                               //!< [80] masterboard main voltage [V] (CR)
  double v_robot{0.0};                              //!< [88] robot voltage [V] (CR)
  double i_robot{0.0};                              //!< [96] robot current [A] (CR)
  double reserved3{0.0};                            //!< [104] reserved (clients: program_state)
  double reserved4{0.0};                            //!< [112] reserved (clients: safety_status)
  Double3 tool_accelerometer{};                     //!< [120] tool x, y, z accelerometer (CR)
  Double3 elbow_position{};                         //!< [144] (CR)
  Double3 elbow_velocity{};                         //!< [168] (CR)
  Double6 q_target{};                               //!< [192] target joint positions [deg; J3 mm on a SCARA]
  Double6 qd_target{};                              //!< [240] target joint velocities
  Double6 qdd_target{};                             //!< [288] target joint accelerations
  Double6 i_target{};                               //!< [336] target joint currents
  Double6 m_target{};                               //!< [384] target joint torques
  Double6 q_actual{};                               //!< [432] actual joint positions [deg; J3 mm on a SCARA]
  Double6 qd_actual{};                              //!< [480] actual joint velocities
  Double6 i_actual{};                               //!< [528] actual joint currents
  Double6 actual_tcp_force{};                       //!< [576] TCP sensor value (clients: i_control)
  Double6 tool_vector_actual{};                     //!< [624] actual tool pose x,y,z [mm], r [deg] (4-axis)
  Double6 tcp_speed_actual{};                       //!< [672] actual tool speed [mm/s, deg/s]
  Double6 tcp_force{};                              //!< [720] TCP force from joint currents
  Double6 tool_vector_target{};                     //!< [768] target tool pose
  Double6 tcp_speed_target{};                       //!< [816] target tool speed
  Double6 motor_temperatures{};                     //!< [864] [degC] (CR)
  Double6 joint_modes{};                            //!< [912] 8 position, 10 torque (CR)
  Double6 v_actual{};                               //!< [960] joint voltages [V] (CR)
  std::array<std::uint8_t, 4> hand_type{};          //!< [1008] LorR, UorD, ForN, Config6 (M1 Pro: LorR only)
  std::uint8_t user{0};                             //!< [1012] user frame (CR)
  std::uint8_t tool{0};                             //!< [1013] tool frame (CR)
  std::uint8_t run_queued_cmd{0};                   //!< [1014] queue running flag (CR)
  std::uint8_t pause_cmd_flag{0};                   //!< [1015] queue pause flag (CR)
  std::uint8_t velocity_ratio{0};                   //!< [1016] joint velocity ratio [%] (CR)
  std::uint8_t acceleration_ratio{0};               //!< [1017] joint acceleration ratio [%] (CR)
  std::uint8_t jerk_ratio{0};                       //!< [1018] joint jerk ratio [%] (CR)
  std::uint8_t xyz_velocity_ratio{0};               //!< [1019] Cartesian velocity ratio [%] (CR)
  std::uint8_t r_velocity_ratio{0};                 //!< [1020] (CR)
  std::uint8_t xyz_acceleration_ratio{0};           //!< [1021] (CR)
  std::uint8_t r_acceleration_ratio{0};             //!< [1022] (CR)
  std::uint8_t xyz_jerk_ratio{0};                   //!< [1023] (CR)
  std::uint8_t r_jerk_ratio{0};                     //!< [1024] (CR)
  std::uint8_t brake_status{0};                     //!< [1025] brake bits (CR)
  std::uint8_t enable_status{0};                    //!< [1026] (CR)
  std::uint8_t drag_status{0};                      //!< [1027] (CR)
  std::uint8_t running_status{0};                   //!< [1028] (CR)
  std::uint8_t error_status{0};                     //!< [1029] alarm status (CR)
  std::uint8_t jog_status{0};                       //!< [1030] (CR)
  std::uint8_t robot_type{0};                       //!< [1031] 1 MG400, 2 M1Pro, 3 CR3, ... (CR)
  std::uint8_t drag_button_signal{0};               //!< [1032] (CR)
  std::uint8_t enable_button_signal{0};             //!< [1033] (CR)
  std::uint8_t record_button_signal{0};             //!< [1034] (CR)
  std::uint8_t reappear_button_signal{0};           //!< [1035] (CR)
  std::uint8_t jaw_button_signal{0};                //!< [1036] (CR)
  std::uint8_t six_force_online{0};                 //!< [1037] (CR)
  std::array<std::uint8_t, 82> reserve2{};          //!< [1038] reserved
  Double6 m_actual{};                               //!< [1120] actual torques (CR)
  double load{0.0};                                 //!< [1168] payload [kg]
  double center_x{0.0};                             //!< [1176] payload eccentricity x [mm]
  double center_y{0.0};                             //!< [1184] [mm]
  double center_z{0.0};                             //!< [1192] [mm]
  Double6 user_frame{};                             //!< [1200] user coordinate (CR)
  Double6 tool_frame{};                             //!< [1248] tool coordinate (CR)
  double trace_index{0.0};                          //!< [1296] trace playback index (CR; clients: int64)
  Double6 six_force_value{};                        //!< [1304] six-axis force raw values (CR)
  Double4 target_quaternion{};                      //!< [1352] qw, qx, qy, qz (CR)
  Double4 actual_quaternion{};                      //!< [1384] qw, qx, qy, qz (CR)
  std::array<std::uint8_t, 24> reserve3{};          //!< [1416] reserved
  bool operator==(const FeedbackPacket&) const = default;
};

//! One row of the layout table (for documentation, tests and tools).
struct FeedbackField {
  std::string_view name;  //!< spec name, e.g. "QActual"
  std::size_t offset;     //!< first byte [bytes]
  std::size_t size;       //!< bytes
};
//! The layout, in offset order, covering all 1440 bytes without gaps.
[[nodiscard]] std::span<const FeedbackField> feedback_layout() noexcept;

//! Decodes exactly kFeedbackPacketSize bytes (no header check).
[[nodiscard]] FeedbackPacket decode_feedback(std::span<const std::uint8_t, kFeedbackPacketSize> bytes,
                                             ByteOrder order = ByteOrder::Little) noexcept;
//! Encodes `packet` into exactly kFeedbackPacketSize bytes (server side).
void encode_feedback(const FeedbackPacket& packet, std::span<std::uint8_t, kFeedbackPacketSize> bytes,
                     ByteOrder order = ByteOrder::Little) noexcept;
//! The packet as a 1440-byte string.
[[nodiscard]] std::string encode_feedback(const FeedbackPacket& packet, ByteOrder order = ByteOrder::Little);

//! Framing rules of the feedback stream.
struct FeedbackDecoderConfig {
  ByteOrder byte_order{ByteOrder::Little};       //!< order of every multi-byte field
  bool check_test_value{true};                   //!< require TestValue == test_value
  std::uint64_t test_value{kFeedbackTestValue};  //!< expected TestValue
  bool operator==(const FeedbackDecoderConfig&) const = default;
};

//! Splits the feedback byte stream into packets (client side). Holds at most one incomplete
//! packet plus a header's worth of bytes.
class FeedbackStreamDecoder {
 public:
  explicit FeedbackStreamDecoder(FeedbackDecoderConfig config = {});
  //! Consumes `bytes`; complete packets and resync faults are appended to `out`.
  void feed(std::string_view bytes, DecodeBatch<FeedbackPacket>& out);
  //! Same, calling `on_packet(const FeedbackPacket&)` without collecting (the fast path).
  template <class OnPacket>
  void feed_each(std::string_view bytes, OnPacket&& on_packet, std::vector<StreamFault>& faults);
  [[nodiscard]] std::size_t pending() const noexcept { return pending_.size(); }
  [[nodiscard]] const StreamStats& stats() const noexcept { return stats_; }
  [[nodiscard]] const FeedbackDecoderConfig& config() const noexcept { return config_; }
  void reset();

 private:
  // True when the bytes at p (available of them) can still start a packet.
  bool header_ok(const std::uint8_t* p, std::size_t available) const noexcept;
  FeedbackDecoderConfig config_;
  std::vector<std::uint8_t> pending_;
  StreamStats stats_;
  std::size_t resync_run_{0};
  std::string resync_excerpt_;
  // (The callback is not called "emit": Qt defines that word as an empty macro.)
  template <class OnPacket>
  void process(std::string_view bytes, OnPacket&& deliver, std::vector<StreamFault>& faults);
  void flush_resync(std::vector<StreamFault>& faults);
};

//! The robot's state from one packet, in core units (mm, rad, s).
struct RobotState {
  std::int64_t mode{0};                                  //!< RobotMode value
  RobotCondition condition{RobotCondition::Unknown};     //!< what the mode means
  std::uint64_t digital_inputs{0};                       //!< DI bits, bit 0 = DI 1
  std::uint64_t digital_outputs{0};                      //!< DO bits, bit 0 = DO 1
  JointPose joints;                                      //!< q_actual: q1, q2 [rad], q3 [mm], q4 [rad]
  JointPose joints_target;                               //!< q_target
  CartesianPose tool;                                    //!< tool_vector_actual (base frame)
  CartesianPose tool_target;                             //!< tool_vector_target
  std::array<double, 4> tool_speed{0.0, 0.0, 0.0, 0.0};  //!< vx, vy, vz [mm/s], wr [rad/s]
  double tcp_speed{0.0};                                 //!< |(vx, vy, vz)| [mm/s]
  double speed_scaling{0.0};                             //!< speed scaling of the trajectory limiter [-]
  bool queue_running{false};  //!< run_queued_cmd != 0 (CR field; 0 on 4-axis controllers)
  bool error_status{false};   //!< error_status != 0 (CR field)
  bool operator==(const RobotState&) const = default;
};
//! The packet in core units (4-axis: pose index 3 is r; J3 per `arm`).
[[nodiscard]] RobotState to_robot_state(const FeedbackPacket& packet, ArmKind arm = ArmKind::Scara) noexcept;
//! Server side: a packet carrying `state` (the fields RobotState has; the rest default).
[[nodiscard]] FeedbackPacket from_robot_state(const RobotState& state, ArmKind arm = ArmKind::Scara) noexcept;

// ---- implementation of the template members ----

template <class OnPacket>
void FeedbackStreamDecoder::feed_each(std::string_view bytes, OnPacket&& on_packet,
                                      std::vector<StreamFault>& faults) {
  process(bytes, on_packet, faults);
}

template <class OnPacket>
void FeedbackStreamDecoder::process(std::string_view bytes, OnPacket&& deliver,
                                    std::vector<StreamFault>& faults) {
  stats_.bytes += bytes.size();
  const auto* in = reinterpret_cast<const std::uint8_t*>(bytes.data());
  std::size_t n = bytes.size();
  // Fast path: nothing pending, whole aligned packets straight from the input.
  while (pending_.empty() && resync_run_ == 0 && n >= kFeedbackPacketSize && header_ok(in, n)) {
    deliver(decode_feedback(std::span<const std::uint8_t, kFeedbackPacketSize>(in, kFeedbackPacketSize),
                            config_.byte_order));
    ++stats_.messages;
    in += kFeedbackPacketSize;
    n -= kFeedbackPacketSize;
  }
  while (n > 0 || !pending_.empty()) {
    // Top up the pending buffer to one packet.
    const std::size_t want = kFeedbackPacketSize - std::min(pending_.size(), kFeedbackPacketSize);
    const std::size_t take = std::min(want, n);
    pending_.insert(pending_.end(), in, in + take);
    in += take;
    n -= take;
    // Skip bytes that cannot start a packet.
    std::size_t skip = 0;
    while (skip < pending_.size() && !header_ok(pending_.data() + skip, pending_.size() - skip)) ++skip;
    if (skip > 0) {
      if (resync_excerpt_.size() < 64)
        resync_excerpt_.append(reinterpret_cast<const char*>(pending_.data()),
                               std::min<std::size_t>(skip, 64 - resync_excerpt_.size()));
      resync_run_ += skip;
      pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(skip));
    }
    if (pending_.size() < kFeedbackPacketSize) {
      if (n == 0) break;  // wait for more bytes
      continue;
    }
    flush_resync(faults);
    deliver(decode_feedback(
        std::span<const std::uint8_t, kFeedbackPacketSize>(pending_.data(), kFeedbackPacketSize),
        config_.byte_order));
    ++stats_.messages;
    pending_.clear();
    while (n >= kFeedbackPacketSize && header_ok(in, n)) {
      deliver(decode_feedback(std::span<const std::uint8_t, kFeedbackPacketSize>(in, kFeedbackPacketSize),
                              config_.byte_order));
      ++stats_.messages;
      in += kFeedbackPacketSize;
      n -= kFeedbackPacketSize;
    }
  }
}

}  // namespace pickline::link
