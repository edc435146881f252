// Feedback decoding rate (issue 9, section 7: >= 1,000,000 packets/s). Packets are decoded from a
// stream the way a TCP link delivers them: whole packets in one buffer, and reads of 1000 bytes
// that cut packets anywhere. items_per_second is packets per second.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "pickline/link/dobot_feedback.hpp"

using namespace pickline::link;

namespace {

std::string make_stream(int packets) {
  std::string s;
  for (int i = 0; i < packets; ++i) {
    FeedbackPacket p;
    p.robot_mode = 7;
    p.q_actual = {1.0 * i, 2.0, -30.0, 4.0, 0.0, 0.0};
    p.tool_vector_actual = {250.0 + i, -100.0, -20.0, 45.0, 0.0, 0.0};
    p.tcp_speed_actual = {300.0, 400.0, 0.0, 0.0, 0.0, 0.0};
    s += encode_feedback(p);
  }
  return s;
}

void BM_FeedbackDecodeOnePacket(benchmark::State& state) {
  const std::string s = make_stream(1);
  const auto* p = reinterpret_cast<const std::uint8_t*>(s.data());
  for (auto _ : state) {
    auto packet = decode_feedback(std::span<const std::uint8_t, kFeedbackPacketSize>(p, kFeedbackPacketSize));
    benchmark::DoNotOptimize(packet);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FeedbackDecodeOnePacket);

void BM_FeedbackStream(benchmark::State& state) {
  const int packets = 1000;
  const std::string s = make_stream(packets);
  const std::size_t chunk = static_cast<std::size_t>(state.range(0));
  FeedbackStreamDecoder decoder;
  std::vector<StreamFault> faults;
  double checksum = 0.0;
  for (auto _ : state) {
    for (std::size_t pos = 0; pos < s.size(); pos += chunk)
      decoder.feed_each(
          std::string_view(s).substr(pos, chunk),
          [&](const FeedbackPacket& p) { checksum += to_robot_state(p).tcp_speed; }, faults);
  }
  benchmark::DoNotOptimize(checksum);
  if (!faults.empty()) state.SkipWithError("unexpected faults");
  state.SetItemsProcessed(state.iterations() * packets);
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(s.size()));
}
// Whole stream in one buffer; TCP-like reads of 1000 bytes; one packet per read.
BENCHMARK(BM_FeedbackStream)->Arg(1 << 30)->Arg(1000)->Arg(1440);

}  // namespace

BENCHMARK_MAIN();
