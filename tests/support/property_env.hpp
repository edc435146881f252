#pragma once
// Seed and case count of the seeded random property tests, read from the environment by this one
// parser (ctest passes none: the defaults of each test apply), so CI can run millions:
//   PICKLINE_SEED        the seed, a decimal integer in [0, 2^64 - 1]
//   PICKLINE_CASES       the case count of every property test, a decimal integer >= 1
//   PICKLINE_CASES_SCALE when PICKLINE_CASES is not set: each test's default count times this
//                        factor (a decimal number in (0, 1000]), at least 1 case; the sanitizer
//                        run of scripts/test.sh uses 0.05 to keep its wall time modest
// Junk ("abc", "", "-1", "1e3", "0" cases) is refused loudly: std::invalid_argument with a message
// naming the variable, which fails the test that asked (never a silent 0 or the default).
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace pickline::testing {

namespace detail {

inline std::uint64_t env_integer(const char* name, const char* text) {
  const std::string s(text);
  bool digits = !s.empty() && s.size() <= 20;
  for (char c : s) digits = digits && c >= '0' && c <= '9';
  if (!digits)
    throw std::invalid_argument(std::string(name) + "='" + s +
                                "' is not a decimal integer (digits only, e.g. " + name + "=1000)");
  errno = 0;
  const unsigned long long v = std::strtoull(s.c_str(), nullptr, 10);
  if (errno == ERANGE) throw std::invalid_argument(std::string(name) + "='" + s + "' is larger than 2^64 - 1");
  return static_cast<std::uint64_t>(v);
}

inline double env_scale(const char* name, const char* text) {
  const std::string s(text);
  char* end = nullptr;
  errno = 0;
  const double v = s.empty() ? 0.0 : std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || !(v > 0.0 && v <= 1000.0))
    throw std::invalid_argument(std::string(name) + "='" + s + "' is not a decimal number in (0, 1000]");
  return v;
}

}  // namespace detail

//! PICKLINE_SEED, or `fallback` when it is not set.
inline std::uint64_t property_seed(std::uint64_t fallback = 20261212) {
  if (const char* s = std::getenv("PICKLINE_SEED")) return detail::env_integer("PICKLINE_SEED", s);
  return fallback;
}

//! PICKLINE_CASES (>= 1); else `fallback` scaled by PICKLINE_CASES_SCALE (at least 1); else `fallback`.
inline std::size_t property_cases(std::size_t fallback) {
  if (const char* s = std::getenv("PICKLINE_CASES")) {
    const std::uint64_t n = detail::env_integer("PICKLINE_CASES", s);
    if (n == 0) throw std::invalid_argument("PICKLINE_CASES=0 would run no case: use a count >= 1");
    return static_cast<std::size_t>(n);
  }
  if (const char* s = std::getenv("PICKLINE_CASES_SCALE")) {
    const double scaled = std::round(static_cast<double>(fallback) * detail::env_scale("PICKLINE_CASES_SCALE", s));
    return scaled < 1.0 ? std::size_t{1} : static_cast<std::size_t>(scaled);
  }
  return fallback;
}

}  // namespace pickline::testing
