#pragma once
// GoogleTest expectations on a run of the real pickline-cli binary (cli_runner.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "cli_runner.hpp"

namespace pickline::testing {

//! The CLI's usage-error contract: exit 2, nothing on stdout, exactly one stderr line that starts
//! with "error:" and contains `names` (the option, field or range the message must name).
inline void expect_usage_error(const std::string& args, const std::string& names) {
  const auto r = run_cli(args);
  EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
  EXPECT_EQ(r.err.rfind("error:", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(names), std::string::npos) << args << " -> " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

}  // namespace pickline::testing
