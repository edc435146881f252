// libFuzzer: the feedback stream. Half of the inputs are used raw; the other half are written
// into valid packets (header kept) so that the decode path is reached. Properties: bounded
// buffer, exact byte accounting, decoded packets carry a valid header, encode(decode(b)) == b.
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "pickline/link/dobot_feedback.hpp"

using namespace pickline::link;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const bool structured = (data[0] & 1) != 0;
  const ByteOrder order = (data[0] & 2) ? ByteOrder::Big : ByteOrder::Little;
  const std::size_t chunk = 1 + data[1] * 7;
  std::string stream;
  if (structured) {
    const std::string packet = encode_feedback(FeedbackPacket{}, order);
    for (std::size_t pos = 2; pos < size; pos += 1440 - 56) {
      std::string p = packet;
      const std::size_t n = std::min<std::size_t>(1440 - 56, size - pos);
      std::memcpy(p.data() + 56, data + pos, n);
      stream += p;
      if (data[pos] == 0xFF)
        stream += std::string(reinterpret_cast<const char*>(data + pos), n % 97);  // junk
    }
  } else {
    stream.assign(reinterpret_cast<const char*>(data + 2), size - 2);
  }
  FeedbackDecoderConfig cfg;
  cfg.byte_order = order;
  cfg.check_test_value = (data[0] & 4) == 0;
  FeedbackStreamDecoder d(cfg);
  std::size_t packets = 0;
  std::vector<StreamFault> faults;
  for (std::size_t pos = 0; pos < stream.size(); pos += chunk) {
    d.feed_each(
        std::string_view(stream).substr(pos, chunk),
        [&](const FeedbackPacket& p) {
          ++packets;
          PICKLINE_FUZZ_CHECK(p.message_size == kFeedbackPacketSize);
          if (cfg.check_test_value) PICKLINE_FUZZ_CHECK(p.test_value == kFeedbackTestValue);
          const std::string bytes = encode_feedback(p, order);
          const auto again =
              decode_feedback(std::span<const std::uint8_t, kFeedbackPacketSize>(
                                  reinterpret_cast<const std::uint8_t*>(bytes.data()), kFeedbackPacketSize),
                              order);
          PICKLINE_FUZZ_CHECK(std::memcmp(&again.q_actual, &p.q_actual, sizeof p.q_actual) == 0);
          (void)to_robot_state(p);
        },
        faults);
    PICKLINE_FUZZ_CHECK(d.pending() <= kFeedbackPacketSize);
  }
  PICKLINE_FUZZ_CHECK(d.stats().bytes == stream.size());
  PICKLINE_FUZZ_CHECK(d.stats().messages == packets);
  PICKLINE_FUZZ_CHECK(d.stats().dropped_bytes + packets * kFeedbackPacketSize <= stream.size());
  if (size - 2 >= kFeedbackPacketSize) {
    const auto p = decode_feedback(
        std::span<const std::uint8_t, kFeedbackPacketSize>(data + 2, kFeedbackPacketSize), order);
    std::vector<std::uint8_t> back(kFeedbackPacketSize);
    encode_feedback(p, std::span<std::uint8_t, kFeedbackPacketSize>(back.data(), kFeedbackPacketSize), order);
    PICKLINE_FUZZ_CHECK(std::memcmp(back.data(), data + 2, kFeedbackPacketSize) == 0);
  }
  return 0;
}
