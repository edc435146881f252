// libFuzzer: the detection line stream. Properties: bounded buffer, every non-blank line is a
// detection, a header or a counted fault, detections re-format and re-parse to themselves.
#include <cstdint>
#include <string_view>

#include "fuzz_support.hpp"
#include "pickline/link/detections.hpp"

using namespace pickline::link;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t chunk = 1 + data[0] % 67;
  const std::string_view in(reinterpret_cast<const char*>(data + 1), size - 1);
  DetectionStreamDecoder d;
  std::vector<Detection> got;
  std::vector<DetectionFault> faults;
  for (std::size_t pos = 0; pos < in.size(); pos += chunk) {
    d.feed(in.substr(pos, chunk), got, faults);
    PICKLINE_FUZZ_CHECK(d.pending() <= kDetectionMaxLine);
  }
  d.feed("\n", got, faults);
  const auto& st = d.stats();
  PICKLINE_FUZZ_CHECK(st.detections + st.headers + st.malformed == st.lines);
  PICKLINE_FUZZ_CHECK(st.detections == got.size() && st.malformed == faults.size());
  for (const auto& det : got) {
    std::string line = format_detection_line(det);
    line.pop_back();
    const auto again = parse_detection_line(line);
    PICKLINE_FUZZ_CHECK(again.detection && again.detection->id == det.id &&
                        again.detection->kind == det.kind &&
                        again.detection->encoder_count == det.encoder_count);
  }
  for (const auto& f : faults) PICKLINE_FUZZ_CHECK(!f.message.empty());
  return 0;
}
