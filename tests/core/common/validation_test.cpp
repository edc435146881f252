// The one error vocabulary (common/validation.hpp): structured errors, faithful values, escaped
// text, the command-line option named next to the field.
#include "pickline/common/validation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace pickline {
namespace {

TEST(Validation, ValuesAreWrittenAsGiven) {
  EXPECT_EQ(format_value(-50.0), "-50");
  EXPECT_EQ(format_value(-0.0), "0");  // no minus sign the user never typed
  EXPECT_EQ(format_value(0.1), "0.1");
  EXPECT_EQ(format_value(450.0000001), "450.0000001");  // {:g} would say 450
  EXPECT_EQ(format_value(1e-320), "1e-320");
  EXPECT_EQ(format_value(std::nan("")), "NaN");
  EXPECT_EQ(format_value(-std::numeric_limits<double>::infinity()), "-inf");
}

TEST(Validation, RangeErrorsCarryEveryPart) {
  const Validation v = check_range(FieldName{"/motion/max_velocity", "F (level max velocity)", "mm/s"}, -50.0,
                                   Range{1e-6, 1e7});
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.field, "/motion/max_velocity");
  EXPECT_EQ(v.label, "F (level max velocity)");
  EXPECT_EQ(v.unit, "mm/s");
  EXPECT_EQ(v.range, "[1e-06, 1e+07]");
  EXPECT_EQ(v.value, "-50");
  EXPECT_EQ(v.message,
            "/motion/max_velocity: F (level max velocity) must be a finite number in [1e-06, 1e+07] mm/s, got -50");
  // The flag the value came from is named next to the pointer.
  const Validation o = with_option(v, "--vmax");
  EXPECT_EQ(o.option, "--vmax");
  EXPECT_EQ(o.field, "/motion/max_velocity");
  EXPECT_EQ(o.message, "--vmax (/motion/max_velocity): F (level max velocity) must be a finite number in "
                       "[1e-06, 1e+07] mm/s, got -50");
  // Nested structs put their prefix before the field.
  const Validation p = with_prefix("limits.", check_range("max_jerk", 0.0, 1e-6, 1e13, "mm/s^3"));
  EXPECT_EQ(p.field, "limits.max_jerk");
  EXPECT_EQ(p.message, "limits.max_jerk must be a finite number in [1e-06, 1e+13] mm/s^3, got 0");
  // Open bounds.
  EXPECT_EQ(check_range_open_low("x", 0.0, 0.0, 5.0, "mm").range, "(0, 5]");
  EXPECT_TRUE(check_range_open_low("x", 5.0, 0.0, 5.0, "mm").ok());
  EXPECT_FALSE(check_range("x", std::nan(""), 0.0, 5.0, "mm").ok());
  EXPECT_FALSE((Range{0.0, 1.0, false, true}.contains(1.0)));
}

TEST(Validation, FreeTextGetsTheOptionInFront) {
  const Validation v = with_option(Validation::invalid("/pick_window", "the pick area is empty"), "--x-min");
  EXPECT_EQ(v.message, "--x-min: the pick area is empty");
  EXPECT_TRUE(with_option(Validation::valid(), "--x").ok());
}

TEST(Validation, EchoedTextIsOneBoundedLine) {
  EXPECT_EQ(escape_text("a\nb\tc\x01"), "a\\nb\\tc\\x01");
  EXPECT_EQ(escape_text(std::string(100, 'x'), 10), "xxxxxxxxxx...");
  // Characters, not bytes: a two-byte UTF-8 letter counts once.
  EXPECT_EQ(escape_text("\xc3\xa9\xc3\xa9\xc3\xa9", 2), "\xc3\xa9\xc3\xa9...");
}

}  // namespace
}  // namespace pickline
