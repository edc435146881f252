// The one parser of PICKLINE_SEED / PICKLINE_CASES / PICKLINE_CASES_SCALE (tests/support/
// property_env.hpp): junk is refused loudly, never read as 0 cases or as the default (issue 8,
// section 6: "PICKLINE_CASES=abc" ran 0 cases in one parser and the default in the other).
#include <gtest/gtest.h>

#include <cstdlib>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

#include "../pick/random_cases.hpp"
#include "property_env.hpp"

namespace pickline::testing {
namespace {

// Sets an environment variable for the scope, restoring the previous value.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value) ::setenv(name, value, 1);
    else ::unsetenv(name);
  }
  ~ScopedEnv() {
    if (old_) ::setenv(name_, old_->c_str(), 1);
    else ::unsetenv(name_);
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(PropertyEnv, ValidValuesAndDefaults) {
  ScopedEnv scale("PICKLINE_CASES_SCALE", nullptr);
  {
    ScopedEnv cases("PICKLINE_CASES", nullptr);
    ScopedEnv seed("PICKLINE_SEED", nullptr);
    EXPECT_EQ(property_cases(123), 123u);
    EXPECT_EQ(property_seed(77), 77u);
  }
  ScopedEnv cases("PICKLINE_CASES", "5000");
  ScopedEnv seed("PICKLINE_SEED", "18446744073709551615");
  EXPECT_EQ(property_cases(123), 5000u);
  EXPECT_EQ(property_seed(77), 18446744073709551615u);
  // The prediction tests' reader is the same parser.
  EXPECT_EQ(pick::testing::env_u64("PICKLINE_CASES", 12000), 5000u);
  EXPECT_EQ(pick::testing::env_u64("PICKLINE_SEED", 1), 18446744073709551615u);
}

TEST(PropertyEnv, JunkIsRefusedLoudlyByEveryReader) {
  ScopedEnv scale("PICKLINE_CASES_SCALE", nullptr);
  for (const char* junk : {"abc", "", " 10", "10 ", "-1", "+5", "1e3", "0x10", "12abc", "99999999999999999999999"}) {
    ScopedEnv cases("PICKLINE_CASES", junk);
    const std::string m = message_of([] { (void)property_cases(100); });
    EXPECT_NE(m.find("PICKLINE_CASES"), std::string::npos) << "'" << junk << "' accepted";
    EXPECT_THROW((void)pick::testing::env_u64("PICKLINE_CASES", 12000), std::invalid_argument) << junk;
    ScopedEnv seed("PICKLINE_SEED", junk);
    EXPECT_NE(message_of([] { (void)property_seed(); }).find("PICKLINE_SEED"), std::string::npos) << junk;
  }
  ScopedEnv zero("PICKLINE_CASES", "0");
  EXPECT_NE(message_of([] { (void)property_cases(100); }).find("no case"), std::string::npos);
}

TEST(PropertyEnv, ScaleShrinksEveryDefaultButNeverToZero) {
  ScopedEnv cases("PICKLINE_CASES", nullptr);
  {
    ScopedEnv scale("PICKLINE_CASES_SCALE", "0.05");
    EXPECT_EQ(property_cases(100'000), 5000u);
    EXPECT_EQ(property_cases(10), 1u);  // 0.5 rounds to 1 at least
    EXPECT_EQ(property_cases(1), 1u);
  }
  for (const char* junk : {"abc", "0", "-0.5", "", "nan", "1e9"}) {
    ScopedEnv scale("PICKLINE_CASES_SCALE", junk);
    EXPECT_NE(message_of([] { (void)property_cases(100); }).find("PICKLINE_CASES_SCALE"), std::string::npos) << junk;
  }
  // PICKLINE_CASES wins over the scale.
  ScopedEnv both("PICKLINE_CASES", "42");
  ScopedEnv scale("PICKLINE_CASES_SCALE", "0.05");
  EXPECT_EQ(property_cases(100'000), 42u);
}

}  // namespace
}  // namespace pickline::testing
