// Encoder helpers: register words -> count in both word orders, wrap-around of 16- and 32-bit
// counters against an independently accumulated true position, and the belt speed estimate
// against a belt whose motion is known in closed form.
#include "pickline/link/encoder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "property_env.hpp"

namespace pickline::link {
namespace {

TEST(EncoderRegisters, WordOrders) {
  EncoderRegisters high;
  const std::uint16_t regs[2] = {0x1234, 0x5678};
  EXPECT_EQ(combine_registers(regs, high), 0x12345678u);
  EncoderRegisters low;
  low.word_order = WordOrder::LowFirst;
  EXPECT_EQ(combine_registers(regs, low), 0x56781234u);
  EXPECT_EQ(split_count(0x12345678u, high), (std::array<std::uint16_t, 2>{0x1234, 0x5678}));
  EXPECT_EQ(split_count(0x12345678u, low), (std::array<std::uint16_t, 2>{0x5678, 0x1234}));
  EncoderRegisters w16;
  w16.counter_bits = 16;
  EXPECT_EQ(w16.register_count(), 1);
  EXPECT_EQ(combine_registers(regs, w16), 0x1234u);
  EXPECT_EQ(split_count(0xABCD1234u, w16)[0], 0x1234);
}

TEST(EncoderRegisters, Validation) {
  EncoderRegisters r;
  EXPECT_TRUE(r.validate().ok());
  r.address = 65535;
  EXPECT_EQ(r.validate().field, "address");
  EXPECT_NE(r.validate().message.find("[0, 65534]"), std::string::npos);
  r.address = 0;
  r.counter_bits = 24;
  EXPECT_EQ(r.validate().field, "counter_bits");
  r.counter_bits = 16;
  r.address = 65535;
  EXPECT_TRUE(r.validate().ok());
  r.unit_id = 300;
  EXPECT_EQ(r.validate().field, "unit_id");
  EncoderScale s;
  s.counts_per_mm = 0.0;
  EXPECT_EQ(s.validate().field, "counts_per_mm");
  s.counts_per_mm = -20.0;  // a belt counting down
  EXPECT_TRUE(s.validate().ok());
  EXPECT_DOUBLE_EQ(s.to_mm(100), -5.0);
}

TEST(CounterUnwrapper, HandComputedWraps) {
  CounterUnwrapper u(32);
  EXPECT_EQ(u.update(0xFFFFFFF0u), 4294967280LL);
  EXPECT_EQ(u.update(0x00000010u), 4294967280LL + 32);  // forward across 2^32
  EXPECT_EQ(u.wraps(), 1u);
  EXPECT_EQ(u.update(0xFFFFFFFFu), 4294967280LL + 15);  // back again
  EXPECT_EQ(u.wraps(), 2u);
  CounterUnwrapper w(16);
  EXPECT_EQ(w.update(65530), 65530);
  EXPECT_EQ(w.update(4), 65540);
  EXPECT_EQ(w.update(0x12340004u), 65540);  // bits above 16 are ignored
  EXPECT_EQ(w.update(40000),
            65540 + (40000 - 4) - 65536);  // a jump of more than half the range reads backwards
}

TEST(CounterUnwrapper, MatchesTheTruePositionOnRandomWalks) {
  std::mt19937_64 rng(testing::property_seed());
  for (const int bits : {16, 32}) {
    const std::int64_t modulus = std::int64_t{1} << bits;
    const std::int64_t max_step = modulus / 2 - 1;
    for (std::size_t run = 0; run < testing::property_cases(50); ++run) {
      CounterUnwrapper u(bits);
      std::int64_t truth = static_cast<std::int64_t>(rng() % static_cast<std::uint64_t>(modulus));
      std::uniform_int_distribution<std::int64_t> step(-max_step / 3, max_step);
      const std::int64_t start = truth;
      u.update(static_cast<std::uint32_t>(truth % modulus));
      for (int k = 0; k < 500; ++k) {
        truth += step(rng);
        const auto raw = static_cast<std::uint32_t>(((truth % modulus) + modulus) % modulus);
        ASSERT_EQ(u.update(raw), truth) << "bits " << bits;
      }
      // A latched count taken near the current position maps to the same continuous count.
      const std::int64_t latched = truth - 1234;
      EXPECT_EQ(
          u.unwrap_near(static_cast<std::uint32_t>(((latched % modulus) + modulus) % modulus), u.value()),
          latched);
      EXPECT_EQ(u.value() - start, truth - start);
    }
  }
}

TEST(BeltSpeedEstimator, ExactForConstantSpeedWithIrregularSampling) {
  BeltSpeedEstimator e;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> gap(0.005, 0.03);
  double t = 100.0;
  EXPECT_FALSE(e.ready());
  for (int k = 0; k < 200; ++k) {
    e.add(t, 5.0 + 123.25 * (t - 100.0));
    t += gap(rng);
  }
  ASSERT_TRUE(e.ready());
  EXPECT_NEAR(e.speed(), 123.25, 1e-9);
  EXPECT_NEAR(e.position_at(t), 5.0 + 123.25 * (t - 100.0), 1e-8);
  EXPECT_LE(e.samples(), 64u);
}

TEST(BeltSpeedEstimator, WindowForgetsAnOldSpeed) {
  SpeedEstimatorConfig cfg;
  cfg.window = 0.105;
  BeltSpeedEstimator e(cfg);
  double x = 0.0;
  for (int k = 0; k <= 100; ++k) {  // 1 s at 50 mm/s, 10 ms apart
    e.add(0.01 * k, x);
    x += 0.5;
  }
  x -= 0.5;
  for (int k = 1; k <= 30; ++k) {  // then 0.3 s at 200 mm/s
    x += 2.0;
    e.add(1.0 + 0.01 * k, x);
  }
  EXPECT_NEAR(e.speed(), 200.0, 1e-9);  // only the last 0.105 s is in the window
  EXPECT_EQ(e.samples(), 11u);
}

TEST(BeltSpeedEstimator, QuantisedCountsAverageOut) {
  // 100 counts/mm quantisation, 80 mm/s, 2 ms polling over the 0.25 s window.
  BeltSpeedEstimator e;
  for (int k = 0; k < 500; ++k) {
    const double t = 0.002 * k;
    const double counts = std::floor(80.0 * t * 100.0);
    e.add(t, counts / 100.0);
  }
  EXPECT_NEAR(e.speed(), 80.0, 0.05);  // quantisation 0.01 mm over a 0.126 s span (64 samples)
}

TEST(BeltSpeedEstimator, IgnoresOutOfOrderAndNonFinite) {
  BeltSpeedEstimator e;
  EXPECT_TRUE(e.add(1.0, 0.0));
  EXPECT_FALSE(e.add(1.0, 5.0));
  EXPECT_FALSE(e.add(0.5, 5.0));
  EXPECT_FALSE(e.add(std::nan(""), 1.0));
  EXPECT_FALSE(e.ready());
  EXPECT_TRUE(e.add(2.0, 10.0));
  EXPECT_DOUBLE_EQ(e.speed(), 10.0);
}

}  // namespace
}  // namespace pickline::link
