// The feedback stream: packets are cut at 1440-byte boundaries whose header checks out
// (MessageSize == 1440, TestValue as configured); other bytes are skipped and reported once per
// run as a Resync fault. The template loop is in the header (it is the benchmarked hot path).
#include <fmt/format.h>

#include <cmath>

#include "pickline/link/dobot_feedback.hpp"

namespace pickline::link {

namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

}  // namespace

FeedbackStreamDecoder::FeedbackStreamDecoder(FeedbackDecoderConfig config) : config_(config) {
  pending_.reserve(kFeedbackPacketSize);
}

void FeedbackStreamDecoder::reset() {
  pending_.clear();
  stats_ = {};
  resync_run_ = 0;
  resync_excerpt_.clear();
}

bool FeedbackStreamDecoder::header_ok(const std::uint8_t* p, std::size_t available) const noexcept {
  // A prefix that cannot yet be ruled out counts as ok (more bytes decide).
  if (available >= 2) {
    const std::uint16_t size = config_.byte_order == ByteOrder::Little
                                   ? static_cast<std::uint16_t>(p[0] | (p[1] << 8))
                                   : static_cast<std::uint16_t>((p[0] << 8) | p[1]);
    if (size != kFeedbackPacketSize) return false;
  }
  if (config_.check_test_value && available >= 56) {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) {
      const std::uint64_t b = p[48 + i];
      v |= config_.byte_order == ByteOrder::Little ? (b << (8 * i)) : (b << (8 * (7 - i)));
    }
    if (v != config_.test_value) return false;
  }
  return true;
}

void FeedbackStreamDecoder::flush_resync(std::vector<StreamFault>& faults) {
  if (resync_run_ == 0) return;
  StreamFault f;
  f.kind = FaultKind::Resync;
  f.dropped = resync_run_;
  f.reason =
      fmt::format("skipped {} byte(s) that start no feedback packet (MessageSize must be {}{})", resync_run_,
                  kFeedbackPacketSize,
                  config_.check_test_value ? fmt::format(", TestValue 0x{:016X}", config_.test_value) : "");
  f.excerpt = printable_excerpt(resync_excerpt_);
  ++stats_.faults;
  stats_.dropped_bytes += resync_run_;
  faults.push_back(std::move(f));
  resync_run_ = 0;
  resync_excerpt_.clear();
}

void FeedbackStreamDecoder::feed(std::string_view bytes, DecodeBatch<FeedbackPacket>& out) {
  process(
      bytes, [&out](const FeedbackPacket& p) { out.messages.push_back(p); }, out.faults);
}

RobotState to_robot_state(const FeedbackPacket& p, ArmKind arm) noexcept {
  RobotState s;
  s.mode = static_cast<std::int64_t>(p.robot_mode);
  s.condition = condition_of_mode(s.mode);
  s.digital_inputs = p.digital_inputs;
  s.digital_outputs = p.digital_outputs;
  s.joints = joints_from_wire({p.q_actual[0], p.q_actual[1], p.q_actual[2], p.q_actual[3]}, arm);
  s.joints_target = joints_from_wire({p.q_target[0], p.q_target[1], p.q_target[2], p.q_target[3]}, arm);
  s.tool = CartesianPose{p.tool_vector_actual[0], p.tool_vector_actual[1], p.tool_vector_actual[2],
                         p.tool_vector_actual[3] / kDegPerRad};
  s.tool_target = CartesianPose{p.tool_vector_target[0], p.tool_vector_target[1], p.tool_vector_target[2],
                                p.tool_vector_target[3] / kDegPerRad};
  s.tool_speed = {p.tcp_speed_actual[0], p.tcp_speed_actual[1], p.tcp_speed_actual[2],
                  p.tcp_speed_actual[3] / kDegPerRad};
  s.tcp_speed = std::sqrt(p.tcp_speed_actual[0] * p.tcp_speed_actual[0] +
                          p.tcp_speed_actual[1] * p.tcp_speed_actual[1] +
                          p.tcp_speed_actual[2] * p.tcp_speed_actual[2]);
  s.speed_scaling = p.speed_scaling;
  s.queue_running = p.run_queued_cmd != 0;
  s.error_status = p.error_status != 0;
  return s;
}

FeedbackPacket from_robot_state(const RobotState& s, ArmKind arm) noexcept {
  FeedbackPacket p;
  p.robot_mode = static_cast<std::uint64_t>(s.mode);
  p.digital_inputs = s.digital_inputs;
  p.digital_outputs = s.digital_outputs;
  const auto q = joints_to_wire(s.joints, arm);
  const auto qt = joints_to_wire(s.joints_target, arm);
  for (std::size_t i = 0; i < 4; ++i) {
    p.q_actual[i] = q[i];
    p.q_target[i] = qt[i];
  }
  p.tool_vector_actual = {s.tool.x, s.tool.y, s.tool.z, s.tool.r * kDegPerRad, 0.0, 0.0};
  p.tool_vector_target = {
      s.tool_target.x, s.tool_target.y, s.tool_target.z, s.tool_target.r * kDegPerRad, 0.0, 0.0};
  p.tcp_speed_actual = {
      s.tool_speed[0], s.tool_speed[1], s.tool_speed[2], s.tool_speed[3] * kDegPerRad, 0.0, 0.0};
  p.speed_scaling = s.speed_scaling;
  p.run_queued_cmd = s.queue_running ? 1 : 0;
  p.error_status = s.error_status ? 1 : 0;
  return p;
}

}  // namespace pickline::link
