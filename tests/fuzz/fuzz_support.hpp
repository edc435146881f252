#pragma once
// Shared by the libFuzzer harnesses: a property that fails aborts (libFuzzer then saves the input).
#include <cstdio>
#include <cstdlib>

#define PICKLINE_FUZZ_CHECK(cond)                                                            \
  do {                                                                                       \
    if (!(cond)) {                                                                           \
      std::fprintf(stderr, "fuzz property failed: %s (%s:%d)\n", #cond, __FILE__, __LINE__); \
      std::abort();                                                                          \
    }                                                                                        \
  } while (0)
