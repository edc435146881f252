// libFuzzer: Epson Remote Ethernet lines. Properties: bounded line buffer, lines never hold a
// terminator, parsers never crash, a Monitoring request is always Login, Logout or Get*, and
// status fields round-trip.
#include <cstdint>
#include <string_view>

#include "fuzz_support.hpp"
#include "pickline/link/epson_remote.hpp"

using namespace pickline::link;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t chunk = 1 + data[0] % 53;
  const std::string_view in(reinterpret_cast<const char*>(data + 1), size - 1);
  LineDecoder d(200);
  DecodeBatch<std::string> out;
  for (std::size_t pos = 0; pos < in.size(); pos += chunk) {
    d.feed(in.substr(pos, chunk), out);
    PICKLINE_FUZZ_CHECK(d.pending() <= 201);
  }
  PICKLINE_FUZZ_CHECK(d.stats().bytes == in.size());
  for (const auto& line : out.messages) {
    PICKLINE_FUZZ_CHECK(line.find_first_of("\r\n") == std::string::npos);
    const auto reply = parse_reply_line(line);
    if (reply.ok()) {
      for (const auto order : {EpsonFlagOrder::TestFirst, EpsonFlagOrder::ReadyFirst}) {
        const auto status = parse_status_reply(*reply.value, order);
        if (status.ok()) {
          const EpsonReply again{true, "GetStatus", format_status_fields(*status.value, order), 0};
          const auto back = parse_status_reply(again, order);
          PICKLINE_FUZZ_CHECK(back.ok() && *back.value == *status.value);
          (void)phase_of(*status.value);
        }
      }
      (void)parse_error_message_reply(*reply.value);
      (void)remote_error_text(reply.value->error_code);
    }
    const auto request = parse_request_line(line);
    if (request.request) {
      const auto text = encode_request_as(EpsonRole::Monitoring, *request.request);
      if (text) {
        const std::string_view t(*text);
        PICKLINE_FUZZ_CHECK(t.substr(0, 4) == "$Get" || t.substr(0, 6) == "$Login" ||
                            t.substr(0, 7) == "$Logout");
        PICKLINE_FUZZ_CHECK(t.find_first_of("\r\n") == t.size() - 2);
      }
    } else {
      PICKLINE_FUZZ_CHECK(request.error_code == 10 || request.error_code == 12);
    }
  }
  return 0;
}
