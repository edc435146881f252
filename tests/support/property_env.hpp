#pragma once
// Seed and case count of the seeded random property tests: PICKLINE_SEED and PICKLINE_CASES
// from the environment (ctest passes none: the defaults below), so CI can run millions.
#include <cstdint>
#include <cstdlib>
#include <string>

namespace pickline::testing {

inline std::uint64_t property_seed(std::uint64_t fallback = 20261212) {
  if (const char* s = std::getenv("PICKLINE_SEED")) return std::strtoull(s, nullptr, 10);
  return fallback;
}

inline std::size_t property_cases(std::size_t fallback) {
  if (const char* s = std::getenv("PICKLINE_CASES")) return static_cast<std::size_t>(std::strtoull(s, nullptr, 10));
  return fallback;
}

}  // namespace pickline::testing
