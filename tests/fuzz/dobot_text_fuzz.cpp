// libFuzzer: the Dobot text layer, both directions. The input is cut into chunks (sizes from its
// first byte) and fed to the request and the reply decoder; every decoded frame goes through the
// typed parsers. Properties: bounded buffers, every byte accounted for, re-encoding round trips,
// only protocol error ids.
#include <cstdint>
#include <string_view>

#include "fuzz_support.hpp"
#include "pickline/link/dobot_commands.hpp"
#include "pickline/link/dobot_status.hpp"
#include "pickline/link/dobot_text.hpp"

using namespace pickline::link;

namespace {
bool protocol_id(int id) {
  return id == 0 || id == -10000 || id == -20000 || (id <= -30001 && id >= -39999) ||
         (id <= -40001 && id >= -49999);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t chunk = 1 + data[0] % 61;
  const std::string_view in(reinterpret_cast<const char*>(data + 1), size - 1);
  DobotRequestDecoder requests(128);
  DobotReplyDecoder replies(256);
  DecodeBatch<DobotRequest> rq;
  DecodeBatch<DobotReply> rp;
  for (std::size_t pos = 0; pos < in.size(); pos += chunk) {
    requests.feed(in.substr(pos, chunk), rq);
    replies.feed(in.substr(pos, chunk), rp);
    PICKLINE_FUZZ_CHECK(requests.pending() <= 128);
    PICKLINE_FUZZ_CHECK(replies.pending() <= 256);
  }
  PICKLINE_FUZZ_CHECK(requests.stats().bytes == in.size() && replies.stats().bytes == in.size());
  PICKLINE_FUZZ_CHECK(requests.stats().dropped_bytes <= in.size() &&
                      replies.stats().dropped_bytes <= in.size());
  for (const auto& r : rq.messages) {
    const auto again = parse_request(encode_request(r));
    PICKLINE_FUZZ_CHECK(again.ok() && again.value->params == r.params);
    for (const auto port : {DobotPort::Dashboard, DobotPort::Motion}) {
      const auto call = parse_call(r, port);
      PICKLINE_FUZZ_CHECK(protocol_id(call.check.error_id));
      if (call.check.ok()) {
        PICKLINE_FUZZ_CHECK(check_call(call.call).ok());
        const auto text = encode_request(encode_call(call.call));
        const auto back = parse_request(text);
        PICKLINE_FUZZ_CHECK(back.ok() && parse_call(*back.value, port).check.ok());
      }
    }
  }
  for (const auto& r : rp.messages) {
    const auto again = parse_reply(encode_reply(r));
    PICKLINE_FUZZ_CHECK(again.ok() && *again.value == r);
    (void)parse_pose_reply(r);
    (void)parse_angle_reply(r, ArmKind::AllRevolute);
    (void)parse_robot_mode_reply(r);
    (void)parse_di_reply(r);
    const auto ids = parse_error_id_reply(r);
    if (ids.ok()) {
      const auto back = parse_alarm_ids(format_alarm_ids(*ids.value));
      PICKLINE_FUZZ_CHECK(back.ok() && back.value->controller == ids.value->controller);
      (void)DobotAlarmTable().describe_all(*ids.value);
    }
    (void)describe_error_id(r.error_id);
  }
  return 0;
}
