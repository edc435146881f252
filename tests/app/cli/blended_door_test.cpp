// The blended door path on the command line (issue 12, section 1), on the real binary:
// predict --door / --start-height / --end-height / --path-samples and compare --door blended,
// their errors, and the limits and clearances of the written path samples at 1 ms.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_runner.hpp"

namespace pickline {
namespace {

using testing::csv_rows;
using testing::read_file;
using testing::run_cli;
using testing::temp_dir;

// The built-in default cell: Table 1 (a) limits (F 450, a_max 1000, J_max 15000, vertical = level),
// L_up = L_down = 80 mm, belt surface z = 0, place points at z = 0, T_s = 1 ms.
constexpr double kF = 450.0, kA = 1000.0, kJ = 15000.0;
// A workpiece already in the pick window (-350..350): the robot chases it, no wait at the entry.
const std::string kState = "predict --effector -150,200 --workpiece -300,400";

void expect_usage_error(const std::string& args, const std::vector<std::string>& parts) {
  const auto r = run_cli(args);
  EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
  EXPECT_EQ(r.err.rfind("error:", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  for (const std::string& p : parts) EXPECT_NE(r.err.find(p), std::string::npos) << args << ": " << r.err;
}

nlohmann::json run_json(const std::string& args) {
  const auto r = run_cli(args);
  EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
  return r.status == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
}

TEST(CliBlendedDoor, PredictWithTheBlendedDoorIsEarlier) {
  const auto seq = run_json(kState);
  const auto bl = run_json(kState + " --door blended");
  ASSERT_TRUE(seq.at("reachable").get<bool>());
  ASSERT_TRUE(bl.at("reachable").get<bool>());
  EXPECT_EQ(seq.at("door"), "sequential");
  EXPECT_EQ(bl.at("door"), "blended");
  EXPECT_EQ(bl.at("arch").at("start_height").get<double>(), 20.0);  // the cell's default pick arch
  EXPECT_EQ(bl.at("arch").at("end_height").get<double>(), 20.0);
  EXPECT_FALSE(seq.at("at_entry").get<bool>());
  EXPECT_LT(bl.at("t_total").get<double>(), seq.at("t_total").get<double>() - 0.5);
  EXPECT_LT(bl.at("pick_time").get<double>(), seq.at("pick_time").get<double>() - 0.5);
  // Start = end = top height: the sequential door (no arcs in the default cell), exactly.
  const auto top = run_json(kState + " --door blended --start-height 80 --end-height 80");
  for (const char* k : {"pick_time", "t_total", "x_pick", "y_pick", "wait_time"})
    EXPECT_EQ(top.at(k).get<double>(), seq.at(k).get<double>()) << k;
  // Other arch heights move the pick.
  const auto low = run_json(kState + " --door blended --start-height 5 --end-height 5");
  EXPECT_LT(low.at("pick_time").get<double>(), bl.at("pick_time").get<double>());
}

TEST(CliBlendedDoor, FlagErrorsNameTheFlagTheRangeAndTheValue) {
  expect_usage_error(kState + " --door arched", {"--door", "arched", "sequential or blended"});
  expect_usage_error(kState + " --door blended --start-height 0", {"--start-height", "(0, 80]", "got 0"});
  expect_usage_error(kState + " --door blended --start-height 80.5", {"--start-height", "(0, 80]", "got 80.5"});
  expect_usage_error(kState + " --door blended --end-height -3", {"--end-height", "(0, 80]", "got -3"});
  expect_usage_error(kState + " --door blended --end-height abc", {"--end-height", "abc"});
  expect_usage_error(kState + " --door blended --start-height nan", {"--start-height"});
  // --ldown lowers the top of the end height.
  expect_usage_error(kState + " --door blended --ldown 50 --end-height 60", {"--end-height", "(0, 50]", "got 60"});
  // Arch heights without the blended door would do nothing: refused.
  expect_usage_error(kState + " --start-height 20", {"--start-height", "blended"});
  expect_usage_error(kState + " --end-height 20", {"--end-height", "blended"});
  expect_usage_error(kState + " --door blended --path-samples ''", {"--path-samples"});
  expect_usage_error("compare --door blended --start-height 70", {"--start-height", "(0, 60]", "T1(c)", "70"});
  expect_usage_error("compare --door blended --end-height 0", {"--end-height", "(0, 80]", "T1(a)", "got 0"});
  expect_usage_error("compare --start-height 10", {"--start-height", "--door blended"});
  expect_usage_error("compare --door zigzag", {"--door", "sequential or blended"});
}

struct Sample {
  double t, x, y, z, speed;
};

std::vector<Sample> read_samples(const std::filesystem::path& file) {
  const auto rows = csv_rows(read_file(file));
  EXPECT_FALSE(rows.empty());
  if (rows.empty()) return {};
  EXPECT_EQ(rows[0], (std::vector<std::string>{"t", "x", "y", "z", "speed"}));
  std::vector<Sample> out;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].size(), 5u);
    out.push_back({std::stod(rows[i][0]), std::stod(rows[i][1]), std::stod(rows[i][2]), std::stod(rows[i][3]),
                   std::stod(rows[i][4])});
  }
  return out;
}

// Limits by finite differences of the 1 ms samples (a difference quotient is a mean of the
// derivative over its stencil, so it is bounded by the limit; slack for the printed digits):
// horizontal and vertical speed, acceleration and jerk; the speed column against a central
// difference. Returns the largest horizontal speed seen.
double expect_limits(const std::vector<Sample>& s, double T) {
  double peak = 0.0;
  for (std::size_t i = 0; i + 1 < s.size(); ++i) {
    const double dt = s[i + 1].t - s[i].t;
    if (i + 2 < s.size()) {
      EXPECT_NEAR(dt, T, 1e-9) << i;
    }
    EXPECT_GT(dt, 0.0);
    const double vh = std::hypot(s[i + 1].x - s[i].x, s[i + 1].y - s[i].y) / dt;
    const double vz = std::abs(s[i + 1].z - s[i].z) / dt;
    peak = std::max(peak, vh);
    EXPECT_LE(vh, kF * (1 + 1e-6)) << "t=" << s[i].t;
    EXPECT_LE(vz, kF * (1 + 1e-6)) << "t=" << s[i].t;
  }
  for (std::size_t i = 1; i + 2 < s.size(); ++i) {  // the last interval is shorter than T
    const double T2 = T * T;
    const double ax = (s[i + 1].x - 2 * s[i].x + s[i - 1].x) / T2, ay = (s[i + 1].y - 2 * s[i].y + s[i - 1].y) / T2;
    const double az = (s[i + 1].z - 2 * s[i].z + s[i - 1].z) / T2;
    EXPECT_LE(std::hypot(ax, ay), kA * (1 + 1e-5) + 1e-2) << "t=" << s[i].t;
    EXPECT_LE(std::abs(az), kA * (1 + 1e-5) + 1e-2) << "t=" << s[i].t;
    const double vc = std::sqrt(std::pow(s[i + 1].x - s[i - 1].x, 2) + std::pow(s[i + 1].y - s[i - 1].y, 2) +
                                std::pow(s[i + 1].z - s[i - 1].z, 2)) /
                      (2 * T);
    EXPECT_NEAR(s[i].speed, vc, 2.5) << "t=" << s[i].t;  // |error| <= a_3d T + print slack
    if (i + 3 < s.size()) {
      const double T3 = T2 * T;
      const double jx = (s[i + 2].x - 3 * s[i + 1].x + 3 * s[i].x - s[i - 1].x) / T3;
      const double jy = (s[i + 2].y - 3 * s[i + 1].y + 3 * s[i].y - s[i - 1].y) / T3;
      const double jz = (s[i + 2].z - 3 * s[i + 1].z + 3 * s[i].z - s[i - 1].z) / T3;
      EXPECT_LE(std::hypot(jx, jy), kJ * (1 + 1e-3) + 20.0) << "t=" << s[i].t;
      EXPECT_LE(std::abs(jz), kJ * (1 + 1e-3) + 20.0) << "t=" << s[i].t;
    }
  }
  return peak;
}

// z >= the start height and z >= the end height whenever the tool is horizontally away from both
// E and the pick point (it has left E and is not yet over the pick point).
std::size_t expect_clearance(const std::vector<Sample>& s, double ex, double ey, double px, double py, double h_s,
                             double h_e) {
  std::size_t away = 0;
  for (const Sample& p : s) {
    const bool left_e = std::hypot(p.x - ex, p.y - ey) > 1e-6;
    const bool off_pick = std::hypot(p.x - px, p.y - py) > 1e-6;
    if (left_e && off_pick) {
      EXPECT_GE(p.z, h_s - 1e-9) << "t=" << p.t;
      EXPECT_GE(p.z, h_e - 1e-9) << "t=" << p.t;
    }
    away += left_e && off_pick;
  }
  return away;
}

TEST(CliBlendedDoor, PathSamplesHoldLimitsAndClearances) {
  for (const std::string arch : {"", " --start-height 12 --end-height 30", " --start-height 80 --end-height 80"}) {
    const auto file = temp_dir() / "blended_samples.csv";
    const auto j = run_json(kState + " --door blended --path-samples '" + file.string() + "'" + arch);
    ASSERT_TRUE(j.at("reachable").get<bool>());
    const double h_s = j.at("arch").at("start_height").get<double>(), h_e = j.at("arch").at("end_height").get<double>();
    const auto s = read_samples(file);
    ASSERT_GT(s.size(), 100u);
    EXPECT_EQ(j.at("path_samples").at("samples").get<std::size_t>(), s.size());
    EXPECT_EQ(j.at("path_samples").at("period").get<double>(), 0.001);
    // From E (z relative to the belt surface = 0) to the pick point, in t_total.
    EXPECT_EQ(s.front().t, 0.0);
    EXPECT_NEAR(s.front().x, -150.0, 1e-9);
    EXPECT_NEAR(s.front().y, 200.0, 1e-9);
    EXPECT_NEAR(s.front().z, 0.0, 1e-9);
    EXPECT_NEAR(s.back().t, j.at("t_total").get<double>(), 1e-9);
    EXPECT_NEAR(s.back().x, j.at("x_pick").get<double>(), 1e-9);
    EXPECT_NEAR(s.back().y, j.at("y_pick").get<double>(), 1e-9);
    EXPECT_NEAR(s.back().z, 0.0, 1e-9);
    EXPECT_EQ(s.front().speed, 0.0);
    EXPECT_NEAR(s.back().speed, 0.0, 1e-9);
    const double top = std::max_element(s.begin(), s.end(), [](auto& a, auto& b) { return a.z < b.z; })->z;
    EXPECT_NEAR(top, 80.0, 1e-9);  // the top is reached, never passed
    const double peak = expect_limits(s, 0.001);
    EXPECT_GT(peak, 0.5 * kF);  // a ~200 mm level move: close to F, not at it
    EXPECT_GT(expect_clearance(s, -150.0, 200.0, j.at("x_pick").get<double>(), j.at("y_pick").get<double>(), h_s, h_e),
              s.size() / 3);
  }
  // The sequential door: z = 80 mm whenever the tool is away from both points.
  const auto file = temp_dir() / "sequential_samples.csv";
  const auto j = run_json(kState + " --path-samples '" + file.string() + "'");
  const auto s = read_samples(file);
  EXPECT_NEAR(s.back().t, j.at("t_total").get<double>(), 1e-9);
  expect_limits(s, 0.001);
  expect_clearance(s, -150.0, 200.0, j.at("x_pick").get<double>(), j.at("y_pick").get<double>(), 80.0, 80.0);
  // Unreachable: no door path, the file holds the header only.
  const auto none = temp_dir() / "none.csv";
  const auto u = run_json("predict --effector 20,200 --workpiece 380,400 --door blended --path-samples '" +
                          none.string() + "'");
  EXPECT_FALSE(u.at("reachable").get<bool>());
  EXPECT_EQ(u.at("path_samples").at("samples").get<std::size_t>(), 0u);
  EXPECT_EQ(read_file(none), "t,x,y,z,speed\n");
}

double mean_pick_time(const std::string& out) {
  const std::string key = "mean pick time (proposed, ";
  const auto at = out.find(key);
  EXPECT_NE(at, std::string::npos) << out;
  if (at == std::string::npos) return 0.0;
  return std::stod(out.substr(out.find("): ", at) + 3));
}

TEST(CliBlendedDoor, CompareRunsTheStudyWithTheBlendedModel) {
  const auto seq = run_cli("compare --repeats 1");
  const auto bl = run_cli("compare --repeats 1 --door blended");
  ASSERT_EQ(seq.status, 0) << seq.err;
  ASSERT_EQ(bl.status, 0) << bl.err;
  EXPECT_NE(seq.out.find("Door: sequential"), std::string::npos) << seq.out;
  EXPECT_NE(bl.out.find("Door: blended, start height 25 % of L_up, end height 25 % of L_down"), std::string::npos)
      << bl.out;
  EXPECT_NE(bl.out.find("proposed == exhaustive in 468/468"), std::string::npos) << bl.out;
  const double a = mean_pick_time(seq.out), b = mean_pick_time(bl.out);
  EXPECT_GT(a, 1.0);
  EXPECT_LT(b, a);
  const auto given = run_cli("compare --repeats 1 --door blended --start-height 10 --end-height 10");
  ASSERT_EQ(given.status, 0) << given.err;
  EXPECT_NE(given.out.find("start height 10 mm, end height 10 mm"), std::string::npos) << given.out;
  EXPECT_LT(mean_pick_time(given.out), b);  // lower arch heights, earlier picks
}

}  // namespace
}  // namespace pickline
