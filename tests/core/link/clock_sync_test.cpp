// ClockSync (the controller's clock from time-stamped packets) and BeltTrack (the belt's travel
// against it): packets with a known offset and random transport delays, the sliding window, a
// wrong rate, encoder readings with timing noise, a restarted counter.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pickline/link/clock_sync.hpp"
#include "property_env.hpp"

namespace pl = pickline::link;

namespace {

TEST(ClockSync, OffsetIsTheFastestPacketsAndFollowsTheWindow) {
  // remote = 20 * local + 3, packets sent every 8 ms of remote time, delays 0.05..2 ms of local
  // time; one packet in 50 takes the fastest path (0.05 ms).
  const double rate = 20.0;
  const double offset = 3.0;
  pl::ClockSync c(rate, 256);
  EXPECT_FALSE(c.valid());
  std::mt19937_64 rng(pickline::testing::property_seed());
  std::uniform_real_distribution<double> delay(0.0002, 0.002);
  for (int i = 0; i < 1000; ++i) {
    const double remote = 0.008 * i;
    const double sent_local = (remote - offset) / rate;
    const double d = i % 50 == 0 ? 0.00005 : delay(rng);
    c.add(sent_local + d, remote);
  }
  ASSERT_TRUE(c.valid());
  EXPECT_EQ(c.samples(), 256u);
  // Biased by rate * the fastest delay in the window: 20 * 0.05 ms = 1 ms.
  EXPECT_NEAR(c.offset(), offset - rate * 0.00005, 1e-9);
  EXPECT_NEAR(c.remote_at(1.0), rate * 1.0 + c.offset(), 1e-12);
  EXPECT_NEAR(c.local_at(c.remote_at(1.234)), 1.234, 1e-12);
  EXPECT_NEAR(c.measured_rate(), rate, 0.01 * rate);

  // The window forgets: 300 slow packets later, the fast one has left and the estimate is the
  // fastest of the slow ones (at least 0.2 ms of delay).
  for (int i = 1000; i < 1300; ++i) {
    const double remote = 0.008 * i;
    c.add((remote - offset) / rate + 0.0002 + 1e-4 * (i % 7), remote);
  }
  EXPECT_NEAR(c.offset(), offset - rate * 0.0002, 1e-9);
  c.reset();
  EXPECT_FALSE(c.valid());
  EXPECT_DOUBLE_EQ(c.offset(), 0.0);
}

TEST(ClockSync, MeasuredRateShowsAWrongConfiguredRate) {
  pl::ClockSync c(10.0, 256);  // configured 10, the remote runs 40 times faster
  for (int i = 0; i < 256; ++i) c.add(i * 0.0002, 40.0 * i * 0.0002 + 1.0);
  EXPECT_NEAR(c.measured_rate(), 40.0, 1e-9);
}

TEST(BeltTrack, InterceptAveragesTheReadingNoiseAndTimeAtInvertsIt) {
  // Belt at 100 mm/s, travel 5000 mm at t = 0; readings every 5 ms stamped with +-0.5 ms of
  // uniform error (the poll's midpoint), counts quantised to 0.01 mm.
  pl::BeltTrack b(100.0, 400, 50.0);
  std::mt19937_64 rng(pickline::testing::property_seed() + 1);
  std::uniform_real_distribution<double> jitter(-0.0005, 0.0005);
  for (int i = 0; i < 2000; ++i) {
    const double t = 0.005 * i;
    const double s = std::round((5000.0 + 100.0 * t) * 100.0) / 100.0;
    EXPECT_TRUE(b.add(t + jitter(rng), s));
  }
  EXPECT_EQ(b.samples(), 400u);
  // The mean of 400 uniform errors of 0.05 mm (0.5 ms at 100 mm/s): a few hundredths of a mm.
  EXPECT_NEAR(b.position_at(10.0), 6000.0, 0.01);
  EXPECT_NEAR(b.time_at(6000.0), 10.0, 1e-4);
  EXPECT_NEAR(b.measured_speed(), 100.0, 0.5);
  EXPECT_LT(b.residual_rms(), 0.05);
}

TEST(BeltTrack, BracketedReadingsAreExactWhateverTheDelays) {
  // Belt at 100 mm/s, travel 5000 mm at t = 0. Each count is taken at t_i; its request left up
  // to 20 ms before (a busy server) and its reply came back within 1 ms: the midpoint stamp is
  // 4.75 ms late on average (0.475 mm of belt), the intersection of the intervals is not.
  pl::BeltTrack b(100.0, 400, 50.0);
  pl::BeltTrack mid(100.0, 400, 50.0);
  std::mt19937_64 rng(pickline::testing::property_seed() + 2);
  std::uniform_real_distribution<double> before(0.0, 0.02);
  std::uniform_real_distribution<double> after(0.0, 0.001);
  for (int i = 0; i < 2000; ++i) {
    const double t = 0.005 * i;
    const double s = 5000.0 + 100.0 * t;
    const double lo = t - before(rng);
    const double hi = t + after(rng);
    EXPECT_TRUE(b.add(lo, hi, s));
    mid.add(0.5 * (lo + hi), s);
  }
  EXPECT_EQ(b.samples(), 400u);
  // The bounds: within v * (the smallest delay of 400 uniform ones) of the truth, by hand about
  // 100 * 0.02 / 400 = 0.005 mm below and 100 * 0.001 / 400 = 0.00025 mm above.
  EXPECT_LE(b.bracket_lower(), 5000.0 + 1e-9);
  EXPECT_GE(b.bracket_upper(), 5000.0 - 1e-9);
  EXPECT_LT(b.bracket_upper() - b.bracket_lower(), 0.05);
  EXPECT_NEAR(b.position_at(10.0), 6000.0, 0.025);
  EXPECT_NEAR(b.time_at(6000.0), 10.0, 2.5e-4);
  // The mean of the midpoints is off by the mean asymmetry: (0.5 - 10) / 2 ms * 100 mm/s.
  EXPECT_NEAR(mid.position_at(10.0) - 6000.0, 0.475, 0.05);
  // A swapped interval is taken the right way round; a count from the far past restarts.
  EXPECT_TRUE(b.add(10.001, 10.0, 6000.05));
  EXPECT_FALSE(b.add(10.0, 10.001, 100.0));
  EXPECT_EQ(b.samples(), 1u);
  EXPECT_DOUBLE_EQ(b.bracket_lower(), 100.0 - 100.0 * 10.001);
}

TEST(BeltTrack, AJumpRestartsTheModel) {
  pl::BeltTrack b(100.0, 100, 50.0);
  for (int i = 0; i < 100; ++i) b.add(0.01 * i, 1000.0 + i);
  EXPECT_EQ(b.restarts(), 0u);
  // A restarted counter: travel 0 at t = 1.
  EXPECT_FALSE(b.add(1.0, 0.0));
  EXPECT_EQ(b.restarts(), 1u);
  EXPECT_EQ(b.samples(), 1u);
  EXPECT_NEAR(b.position_at(2.0), 100.0, 1e-9);
}

}  // namespace
