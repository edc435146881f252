// `simulate --robots N [--claim upstream|balanced]`, `--policy horizon --horizon K` and
// `--zero-miss-rate` on the real binary (issue 12, sections 3 and 4).
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.hpp"

namespace pickline {
namespace {

using testing::csv_rows;
using testing::read_file;
using testing::run_cli;
using testing::temp_dir;
using testing::write_file;

void expect_usage_error(const std::string& args, const std::string& names) {
  const auto r = run_cli(args);
  EXPECT_EQ(r.status, 2) << args;
  EXPECT_EQ(r.err.rfind("error:", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(names), std::string::npos) << args << " -> " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(CliSimulateRobots, SparseStreamIsPickedUpstreamAndPerRobotSumsToTheLine) {
  const auto dir = temp_dir();
  const auto events = (dir / "events.csv").string();
  const auto r = run_cli("simulate --robots 2 --count 60 --rate 5 --events " + events);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["robots"], 2);
  EXPECT_EQ(j["claim"], "upstream");
  EXPECT_EQ(j["picked"], 60);
  ASSERT_EQ(j["per_robot"].size(), 2u);
  EXPECT_EQ(j["per_robot"][0]["picked"], 60);
  EXPECT_EQ(j["per_robot"][1]["picked"], 0);
  // Robot 1 sits one pitch (default 800 mm) downstream.
  EXPECT_DOUBLE_EQ(j["per_robot"][1]["base_x"].get<double>() - j["per_robot"][0]["base_x"].get<double>(), 800.0);
  const auto rows = csv_rows(read_file(events));
  ASSERT_EQ(rows.size(), 61u);
  EXPECT_EQ(rows[0].back(), "robot");
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_EQ(rows[i].back(), "0") << i;
}

TEST(CliSimulateRobots, DenseStreamUsesBothRobots) {
  for (const char* claim : {"upstream", "balanced"}) {
    const auto r = run_cli(std::string("simulate --robots 2 --count 200 --rate 20 --claim ") + claim);
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    const int a = j["per_robot"][0]["picked"], b = j["per_robot"][1]["picked"];
    EXPECT_EQ(a + b, j["picked"].get<int>()) << claim;
    EXPECT_GT(b, 40) << claim;
    EXPECT_EQ(j["claim"], claim);
  }
}

TEST(CliSimulateRobots, RobotsListedInTheCellFile) {
  const auto dir = temp_dir();
  auto cell = nlohmann::json::parse(read_file(std::string(PICKLINE_SOURCE_DIR) + "/resources/default_cell.json"));
  cell["version"] = 4;
  cell["line"]["robots"] = nlohmann::json::array({{{"offset_x", 0.0}}, {{"offset_x", 1000.0}}, {{"offset_x", 2000.0}}});
  write_file(dir / "line.json", cell.dump(2));
  const auto r = run_cli("simulate --cell " + (dir / "line.json").string() + " --count 100 --rate 30");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["robots"], 3);
  EXPECT_DOUBLE_EQ(j["per_robot"][2]["base_x"].get<double>(), 2000.0);
  expect_usage_error("simulate --cell " + (dir / "line.json").string() + " --robots 2", "lists 3 robots, 2 asked for");
  cell["line"]["robots"] = nlohmann::json::array({{{"offset_x", 0}}, {{"offset_x", 1}}, {{"offset_x", 2}}, {{"offset_x", 3}}, {{"offset_x", 4}}});
  write_file(dir / "five.json", cell.dump(2));
  expect_usage_error("simulate --cell " + (dir / "five.json").string(), "/line/robots");
}

TEST(CliSimulateRobots, HorizonPolicy) {
  const auto r = run_cli("simulate --policy horizon --horizon 4 --count 100 --stream poisson --rate 20");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["policy"], "horizon");
  EXPECT_EQ(j["horizon"], 4);
  EXPECT_EQ(j["picked"].get<int>() + j["missed"].get<int>(), 100);
}

TEST(CliSimulateRobots, ZeroMissRate) {
  const auto r = run_cli("simulate --zero-miss-rate --count 60 --rate-step 2 --max-rate 40");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const double z = j["zero_miss_rate_per_min"];
  EXPECT_GT(z, 7.0);
  EXPECT_LT(z, 17.0);
  EXPECT_DOUBLE_EQ(j["first_miss_rate_per_min"].get<double>(), z + 2.0);
  // The grid rates around it, simulated on their own.
  const auto at = nlohmann::json::parse(run_cli("simulate --count 60 --rate " + std::to_string(z)).out);
  EXPECT_EQ(at["missed"], 0);
  const auto above = nlohmann::json::parse(run_cli("simulate --count 60 --rate " + std::to_string(z + 2.0)).out);
  EXPECT_GT(above["missed"].get<int>(), 0);
}

TEST(CliSimulateRobots, BadOptionsAreNamed) {
  expect_usage_error("simulate --robots 0", "--robots");
  expect_usage_error("simulate --robots 5", "--robots");
  expect_usage_error("simulate --robots two", "--robots");
  expect_usage_error("simulate --claim nearest", "--claim");
  expect_usage_error("simulate --policy horizon --horizon 11", "--horizon");
  expect_usage_error("simulate --policy horizon --horizon 0", "--horizon");
  expect_usage_error("simulate --horizon 3", "--horizon: only used by the horizon policy");
  expect_usage_error("simulate --rate-step 1", "--rate-step");
  expect_usage_error("simulate --zero-miss-rate --rate-step 0", "--rate-step");
  expect_usage_error("simulate --zero-miss-rate --rate-step 0.001 --max-rate 60000", "--rate-step");
  expect_usage_error("simulate --robots 2 --trace t.csv", "--trace");
  expect_usage_error("simulate --table4 --robots 2", "--table4");
}

}  // namespace
}  // namespace pickline
