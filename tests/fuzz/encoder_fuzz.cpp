// libFuzzer: encoder helpers on arbitrary register words and times. Properties: split/combine
// round trip, the unwrapped count moves by the signed step modulo 2^bits, the speed estimate is
// finite.
#include <cmath>
#include <cstdint>
#include <cstring>

#include "fuzz_support.hpp"
#include "pickline/link/encoder.hpp"

using namespace pickline::link;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  EncoderRegisters layout;
  layout.counter_bits = (data[0] & 1) ? 16 : 32;
  layout.word_order = (data[0] & 2) ? WordOrder::LowFirst : WordOrder::HighFirst;
  const std::uint32_t mask = layout.counter_bits == 16 ? 0xFFFFu : 0xFFFFFFFFu;
  CounterUnwrapper u(layout.counter_bits);
  BeltSpeedEstimator e;
  double t = 0.0;
  std::uint32_t last = 0;
  for (std::size_t pos = 1; pos + 6 <= size; pos += 6) {
    std::uint16_t regs[2];
    std::memcpy(regs, data + pos, 4);
    const std::uint32_t raw = combine_registers(regs, layout);
    const auto words = split_count(raw, layout);
    PICKLINE_FUZZ_CHECK(combine_registers(words, layout) == (raw & mask));
    const std::int64_t before = u.value();
    const bool started = u.started();
    const std::int64_t after = u.update(raw);
    if (started) {
      const std::int64_t modulus = std::int64_t{1} << layout.counter_bits;
      const std::int64_t delta = after - before;
      PICKLINE_FUZZ_CHECK(delta >= -modulus / 2 && delta < modulus / 2);
      PICKLINE_FUZZ_CHECK((((static_cast<std::int64_t>(last) + delta) % modulus) + modulus) % modulus ==
                          static_cast<std::int64_t>(raw & mask));
    }
    last = raw & mask;
    PICKLINE_FUZZ_CHECK(u.unwrap_near(raw, after) == after);
    t += 0.001 * (1 + data[pos + 4]);
    e.add(t, static_cast<double>(after) / (1.0 + data[pos + 5]));
    PICKLINE_FUZZ_CHECK(std::isfinite(e.speed()));
  }
  return 0;
}
