// Fuzz-style contract test of every numeric option of every pickline-cli command, on the real
// binary (issue 8, section 8). For each option, generated bad values (empty, spaces, 1e400, nan,
// inf, hex, octal, huge, negative, trailing garbage, a newline inside, a subnormal, ...) must give
// exit 2 and exactly one "error:" line that names the option. Values that may be valid for some
// options (-5, -0) may also succeed; then the run must not crash, must print finite numbers only
// (no null where a number is promised), and "-0" must behave exactly like "0".
// A seeded random part (PICKLINE_SEED, PICKLINE_CASES) then draws wild but well-formed values for
// every option at once: never a crash, never exit 0 with a null or non-finite number.
// PICKLINE_CASES / PICKLINE_CASES_SCALE also set how many bad values each option gets (all by default).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "property_env.hpp"

namespace pickline {
namespace {

using testing::run_cli;

enum class Kind { Real, Integer, Point, List };

struct Option {
  std::string name;
  Kind kind;
};

struct Command {
  std::string name;                                          // e.g. "profile", "simulate --table4"
  std::vector<std::pair<std::string, std::string>> base;     // a valid, quick invocation
  std::vector<Option> options;                               // every numeric option
};

const std::vector<Command>& commands() {
  static const std::vector<Command> list = {
      {"profile",
       {{"--distance", "300"}, {"--vmax", "450"}, {"--amax", "1000"}, {"--jmax", "15000"}},
       {{"--distance", Kind::Real}, {"--vmax", Kind::Real}, {"--amax", Kind::Real}, {"--jmax", Kind::Real},
        {"--vs", Kind::Real}, {"--ve", Kind::Real}, {"--ts", Kind::Real}}},
      {"predict",
       {{"--effector", "20,-300"}, {"--workpiece", "-500,300"}},
       {{"--effector", Kind::Point}, {"--workpiece", Kind::Point}, {"--base", Kind::Point}, {"--vc", Kind::Real},
        {"--vmax", Kind::Real}, {"--amax", Kind::Real}, {"--jmax", Kind::Real}, {"--vmax-z", Kind::Real},
        {"--amax-z", Kind::Real}, {"--jmax-z", Kind::Real}, {"--lup", Kind::Real}, {"--ldown", Kind::Real},
        {"--radius", Kind::Real}, {"--r-min", Kind::Real}, {"--r-max", Kind::Real}, {"--x-min", Kind::Real},
        {"--x-max", Kind::Real}}},
      {"compare", {}, {{"--repeats", Kind::Integer}}},
      {"simulate",
       {{"--count", "5"}},
       {{"--count", Kind::Integer}, {"--seed", Kind::Integer}, {"--rate", Kind::Real}, {"--burst-size", Kind::Integer},
        {"--burst-spacing", Kind::Real}}},
      {"simulate --table4", {{"--count", "2"}}, {{"--count", Kind::Integer}, {"--seed", Kind::Integer}}},
      {"sweep",
       {{"--count", "5"}, {"--F", "400"}, {"--amax", "1000"}, {"--jmax", "20000"}, {"--vc", "100"}, {"--threads", "1"}},
       {{"--count", Kind::Integer}, {"--seed", Kind::Integer}, {"--rate", Kind::Real}, {"--burst-size", Kind::Integer},
        {"--burst-spacing", Kind::Real}, {"--threads", Kind::Integer}, {"--F", Kind::List}, {"--amax", Kind::List},
        {"--jmax", Kind::List}, {"--vc", Kind::List}}},
      {"optimize",
       {{"--target-rate", "5"}, {"--policy", "fifo"}, {"--count", "5"}, {"--levels", "1"}, {"--rate-step", "1"},
        {"--max-rate", "10"}, {"--threads", "1"}},
       {{"--target-rate", Kind::Real}, {"--count", Kind::Integer}, {"--seed", Kind::Integer},
        {"--levels", Kind::Integer}, {"--rate-step", Kind::Real}, {"--max-rate", Kind::Real},
        {"--tolerance", Kind::Real}, {"--max-evaluations", Kind::Integer}, {"--threads", Kind::Integer},
        {"--burst-size", Kind::Integer}, {"--burst-spacing", Kind::Real}, {"--range-F", Kind::List},
        {"--range-amax", Kind::List}, {"--range-jmax", Kind::List}}},
  };
  return list;
}

// Values no numeric option may accept.
const std::vector<std::string>& always_bad() {
  static const std::vector<std::string> values = {
      "",      " ",     " 5",    "5 ",     "1e400", "-1e400", "nan",    "inf", "-inf", "0x10", "0X1F", "010",
      "5abc",  "abc",   "5\n3",  "\n",     "1e-320", "1e300", "-1e300", "1e",  "--",   "99999999999999999999999999",
      "\t7",
  };
  return values;
}

// Values some options accept (a negative coordinate, -0 = 0 for reals); the rest must refuse them.
const std::vector<std::string>& maybe_bad() {
  static const std::vector<std::string> values = {"-5", "-1", "-0", "0"};
  return values;
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out.push_back(c);
    }
  }
  return out + "'";
}

// The command line with `option` set to `value` (replacing its base value, if any).
std::string with_value(const Command& c, const std::string& option, const std::string& value) {
  std::string args = c.name;
  for (const auto& [name, v] : c.base)
    if (name != option) args += " " + name + " " + shell_quote(v);
  return args + " " + option + "=" + shell_quote(value);
}

// The values to try for one option: the component of a point and an item of a list too.
std::vector<std::string> placements(Kind kind, const std::string& v) {
  if (kind == Kind::Point) return {v + ",300", "0," + v};
  if (kind == Kind::List) return {v, "400," + v};
  return {v};
}

// No null and no non-finite number anywhere, except the documented nulls of an unreachable pick.
void expect_finite_json(const nlohmann::json& j, bool nulls_allowed, const std::string& where) {
  if (j.is_null()) {
    EXPECT_TRUE(nulls_allowed) << "null in the output: " << where;
  } else if (j.is_number_float()) {
    EXPECT_TRUE(std::isfinite(j.get<double>())) << where;
  } else if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) expect_finite_json(it.value(), nulls_allowed, where + "/" + it.key());
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) expect_finite_json(j[i], nulls_allowed, where + "/" + std::to_string(i));
  }
}

void expect_clean_success(const testing::CliRun& r, const std::string& args) {
  EXPECT_EQ(r.err, "") << args;
  const auto first = r.out.find_first_not_of(" \n");
  ASSERT_NE(first, std::string::npos) << args << ": no output";
  if (r.out[first] == '{') {
    const auto j = nlohmann::json::parse(r.out, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << args << ": not JSON:\n" << r.out;
    const bool unreachable = j.contains("reachable") && j["reachable"].is_boolean() && !j["reachable"].get<bool>();
    expect_finite_json(j, unreachable, args);
  } else {
    // CSV or text: no "nan", "inf" or "null" token.
    for (const char* token : {"nan", "inf", "null"}) EXPECT_EQ(r.out.find(token), std::string::npos) << args << "\n" << r.out;
  }
}

void expect_usage_error(const testing::CliRun& r, const std::string& option, const std::string& args) {
  EXPECT_EQ(r.status, 2) << args << "\nstderr: " << r.err << "\nstdout: " << r.out.substr(0, 300);
  EXPECT_EQ(r.err.rfind("error:", 0), 0u) << args << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\n" << r.err;
  EXPECT_NE(r.err.find(option), std::string::npos) << args << "\n" << r.err;
  EXPECT_EQ(r.out, "") << args;
}

class OptionFuzz : public ::testing::TestWithParam<std::size_t> {};

TEST_P(OptionFuzz, BadValuesAreUsageErrorsNamingTheOption) {
  const Command& c = commands()[GetParam()];
  // Every bad value on every option by default. A scaled run (the sanitizer block of
  // scripts/test.sh: PICKLINE_CASES_SCALE=0.05) tries at least 4 of them per option, a different
  // 4 on each option, so each value still meets several options (the CLI under ASan starts in
  // about 0.4 s: all of them took 251 s on predict alone).
  const std::vector<std::string>& all_bad = always_bad();
  const std::size_t per_option =
      std::min(all_bad.size(), std::max<std::size_t>(4, pickline::testing::property_cases(all_bad.size())));
  for (std::size_t j = 0; j < c.options.size(); ++j) {
    const Option& o = c.options[j];
    for (std::size_t i = 0; i < per_option; ++i) {
      const std::string& bad = all_bad[(j * per_option + i) % all_bad.size()];
      if (o.kind == Kind::List && bad.find(',') != std::string::npos) continue;
      for (const std::string& v : placements(o.kind, bad)) {
        const std::string args = with_value(c, o.name, v);
        const auto r = run_cli(args);
        ASSERT_LT(r.status, 128) << "crash: " << args << "\n" << r.err;
        ASSERT_GE(r.status, 0) << "killed by a signal: " << args << "\n" << r.err;
        expect_usage_error(r, o.name, args);
      }
    }
    // The values that may be valid run the real command: a scaled run takes 2 of the 4 on each
    // option (a different 2 on the next one), the default run all of them.
    const std::vector<std::string>& all_maybe = maybe_bad();
    const std::size_t maybe_per_option = per_option < all_bad.size() ? 2 : all_maybe.size();
    for (std::size_t m = 0; m < maybe_per_option; ++m) {
      const std::string& maybe = all_maybe[(j + m) % all_maybe.size()];
      for (const std::string& v : placements(o.kind, maybe)) {
        const std::string args = with_value(c, o.name, v);
        const auto r = run_cli(args);
        ASSERT_GE(r.status, 0) << "killed by a signal: " << args << "\n" << r.err;
        ASSERT_LT(r.status, 128) << "crash: " << args << "\n" << r.err;
        if (r.status == 0) {
          expect_clean_success(r, args);
        } else if (r.status == 2) {
          expect_usage_error(r, o.name, args);
        } else {
          EXPECT_EQ(r.status, 1) << args << "\n" << r.err;
        }
        if (maybe == "-0" && o.kind == Kind::Integer) {
          // Integers are digits only: a sign, even on zero, is refused.
          expect_usage_error(r, o.name, args);
        } else if (maybe == "-0") {
          // -0 reads as 0: the same exit status and the same output.
          std::string zero = v;
          zero.replace(zero.find("-0"), 2, "0");
          const auto z = run_cli(with_value(c, o.name, zero));
          EXPECT_EQ(r.status, z.status) << args;
          if (r.status == 0 && z.status == 0) {
            EXPECT_EQ(r.out, z.out) << args;
          }
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(EveryCommand, OptionFuzz, ::testing::Range<std::size_t>(0, 7),
                         [](const ::testing::TestParamInfo<std::size_t>& param) {
                           std::string n = commands()[param.param].name;
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

// Wild but well-formed values for every option of profile and predict at once (log-uniform
// magnitudes over 1e-12 .. 1e12, both signs, zero): never a crash; an accepted input gives finite
// numbers only; a refused one names an option.
TEST(OptionFuzzRandom, WildValuesNeverCrashOrPrintNonFiniteNumbers) {
  std::mt19937_64 rng(pickline::testing::property_seed() + 808);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto wild = [&]() -> std::string {
    const double r = u(rng);
    if (r < 0.05) return "0";
    const double mag = std::pow(10.0, -12.0 + 24.0 * u(rng));
    const double sign = u(rng) < 0.15 ? -1.0 : 1.0;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6g", sign * mag);
    return buf;
  };
  // Plausible values, so that many runs get past validation and reach the planners.
  auto near = [&](double typical) -> std::string {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6g", typical * std::pow(10.0, -3.0 + 6.0 * u(rng)));
    return buf;
  };
  const std::size_t cases = pickline::testing::property_cases(200);
  std::size_t accepted = 0;
  for (std::size_t i = 0; i < cases; ++i) {
    std::string args;
    if (i % 2 == 0) {
      const bool plausible = u(rng) < 0.7;
      auto value = [&](double typical) { return plausible ? near(typical) : wild(); };
      args = "profile --distance " + value(300) + " --vmax " + value(450) + " --amax " + value(1000) + " --jmax " +
             value(15000) + " --vs " + value(50) + " --ve " + value(50);
    } else {
      const bool plausible = u(rng) < 0.7;
      auto value = [&](double typical) { return plausible ? near(typical) : wild(); };
      auto coord = [&](double typical) {
        const std::string v = value(std::abs(typical));
        return typical < 0 && v.front() != '-' ? "-" + v : v;
      };
      args = "predict --effector " + coord(-100) + "," + coord(-300) + " --workpiece " + coord(-500) + "," +
             coord(300) + " --vc " + value(100) + " --vmax " + value(450) + " --amax " + value(1000) + " --jmax " +
             value(15000) + " --lup " + value(80) + " --ldown " + value(80) + " --r-min " + value(150) +
             " --r-max " + value(600) + " --x-min " + coord(-350) + " --x-max " + value(350) + " --method " +
             (i % 3 == 0 ? "proposed" : (i % 3 == 1 ? "ni" : "exhaustive"));
    }
    const auto r = run_cli(args);
    ASSERT_GE(r.status, 0) << "killed by a signal: " << args << "\n" << r.err;
    ASSERT_LT(r.status, 128) << "crash: " << args << "\n" << r.err;
    if (r.status == 0) {
      ++accepted;
      expect_clean_success(r, args);
    } else {
      EXPECT_EQ(r.err.rfind("error:", 0), 0u) << args << "\n" << r.err;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\n" << r.err;
      if (r.status == 2) {
        EXPECT_NE(r.err.find("--"), std::string::npos) << args << "\n" << r.err;
      } else {
        EXPECT_EQ(r.status, 1) << args << "\n" << r.err;
      }
    }
  }
  EXPECT_GT(accepted, cases / 10) << "the generator must reach the planners";
}

}  // namespace
}  // namespace pickline
