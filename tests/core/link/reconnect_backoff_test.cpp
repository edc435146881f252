// Reconnect backoff: the schedule min(initial * factor^n, max) by hand, the budget, validation.
#include "pickline/link/reconnect_backoff.hpp"

#include <gtest/gtest.h>

namespace pickline::link {
namespace {

TEST(ReconnectBackoff, DefaultSchedule) {
  const ReconnectBackoff b;
  const double expected[] = {0.2, 0.4, 0.8, 1.6, 3.2, 5.0, 5.0};
  for (int n = 0; n < 7; ++n) EXPECT_DOUBLE_EQ(b.delay(n), expected[n]) << n;
  EXPECT_DOUBLE_EQ(b.delay(100000), 5.0);
  EXPECT_FALSE(b.exhausted(1000));
}

TEST(ReconnectBackoff, BudgetAndDisabled) {
  ReconnectBackoff b;
  b.max_attempts = 3;
  EXPECT_FALSE(b.exhausted(2));
  EXPECT_TRUE(b.exhausted(3));
  b.enabled = false;
  EXPECT_TRUE(b.exhausted(0));
}

TEST(ReconnectBackoff, Validation) {
  ReconnectBackoff b;
  EXPECT_TRUE(b.validate().ok());
  b.factor = 0.5;
  EXPECT_EQ(b.validate().field, "factor");
  b.factor = 2.0;
  b.max_delay = 0.1;
  EXPECT_EQ(b.validate().field, "max_delay");
  EXPECT_NE(b.validate().message.find("got 0.1"), std::string::npos);
  b.max_delay = 5.0;
  b.max_attempts = -1;
  EXPECT_EQ(b.validate().field, "max_attempts");
}

}  // namespace
}  // namespace pickline::link
