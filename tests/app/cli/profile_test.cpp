// The profile / profile-batch contract of pickline-cli (README "CLI contract"), on the real binary.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <random>
#include <sstream>

#include "cli_runner.hpp"
#include "pickline/motion/scurve.hpp"

namespace pickline {
namespace {

using testing::run_cli;
using testing::temp_dir;

using testing::csv_rows;

TEST(CliProfile, PrintsOneJsonObjectWithTheContractFields) {
  const auto r = run_cli("profile --distance 300 --vmax 450 --amax 1000 --jmax 15000");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j.at("duration").get<double>(), 1.183333333, 1e-9);
  ASSERT_EQ(j.at("segments").size(), 7u);
  double sum = 0;
  for (const auto& t : j.at("segments")) sum += t.get<double>();
  EXPECT_NEAR(sum, j.at("duration").get<double>(), 1e-12);
  EXPECT_DOUBLE_EQ(j.at("v_peak").get<double>(), 450.0);
  EXPECT_EQ(j.at("part").get<std::string>(), "III");
  EXPECT_NEAR(j.at("thresholds").at("R2").get<double>(), 8.88889, 1e-5);
  EXPECT_NEAR(j.at("thresholds").at("R3").get<double>(), 232.5, 1e-9);
  EXPECT_TRUE(j.at("thresholds").contains("R1"));
}

TEST(CliProfile, NonzeroEndsAndSamplesFile) {
  const auto path = (temp_dir() / "samples.csv").string();
  const auto r = run_cli("profile --distance 120 --vs 100 --ve 400 --vmax 600 --amax 1750 --jmax 30000 --ts 0.002 --samples '" + path + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j.at("duration").get<double>(), 0.368499903, 1e-9);
  const auto rows = csv_rows(testing::read_file(path));
  ASSERT_GE(rows.size(), 3u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"t", "j", "a", "v", "s"}));
  // 0, 2, ..., 368 ms then the exact end: 185 samples + end + header.
  EXPECT_EQ(rows.size(), 1u + 185u + 1u);
  EXPECT_NEAR(std::stod(rows[1][3]), 100.0, 1e-12);
  EXPECT_NEAR(std::stod(rows.back()[0]), 0.368499903, 1e-9);
  EXPECT_NEAR(std::stod(rows.back()[3]), 400.0, 1e-7);
  EXPECT_NEAR(std::stod(rows.back()[4]), 120.0, 1e-7);
}

TEST(CliProfile, UsageErrorsExitTwoWithOneErrorLineNamingTheArgument) {
  struct Case {
    std::string args, needle;
  };
  const Case cases[] = {
      {"profile --vmax 450 --amax 1000 --jmax 15000", "--distance"},
      {"profile --distance -5 --vmax 450 --amax 1000 --jmax 15000", "--distance"},
      {"profile --distance 10 --vmax 0 --amax 1000 --jmax 15000", "--vmax"},
      {"profile --distance 10 --vmax 450 --amax nan --jmax 15000", "--amax"},
      {"profile --distance 10 --vmax 450 --amax 1000 --jmax -1", "--jmax"},
      {"profile --distance 10 --vmax 450 --amax 1000 --jmax 15000 --vs 500", "--vs"},
      {"profile --distance 10 --vmax 450 --amax 1000 --jmax 15000 --ve -1", "--ve"},
      {"profile --distance 10 --vmax 450 --amax 1000 --jmax 15000 --ts 0", "--ts"},
      {"profile --distance abc --vmax 450 --amax 1000 --jmax 15000", "--distance"},
      {"profile-batch", "--in"},
      {"profile-batch --in /nonexistent/file.csv", "--in"},
  };
  for (const auto& c : cases) {
    const auto r = run_cli(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("error:", 0), 0u) << c.args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << "\n" << r.err;
  }
}

TEST(CliProfile, ShorterThanDirectChangeIsAnErrorWithTheShortestDistance) {
  const auto r = run_cli("profile --distance 50 --vs 450 --vmax 450 --amax 1000 --jmax 15000");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err.rfind("error:", 0), 0u);
  EXPECT_NE(r.err.find("116.25"), std::string::npos) << r.err;
}

TEST(CliProfileBatch, ColumnsInAnyOrderPassThroughAndPerRowErrors) {
  const auto in = (temp_dir() / "batch_in.csv").string();
  const auto out = (temp_dir() / "batch_out.csv").string();
  testing::write_file(in,
                      "id,jmax,amax,vmax,vf,v0,pf,p0,note\n"
                      "1,15000,1000,450,0,0,300,0,\"rest, to rest\"\n"
                      "2,15000,1000,450,0,450,50,0,infeasible\n"
                      "3,15000,1000,abc,0,0,10,0,bad number\n"
                      "4,30000,1750,600,400,100,220,100,nonzero ends\n"
                      "5,15000,1000,450,0,0,0,10,backwards\n");
  const auto r = run_cli("profile-batch --in '" + in + "' --out '" + out + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = csv_rows(testing::read_file(out));
  ASSERT_EQ(rows.size(), 6u);
  const std::vector<std::string> header = {"id", "jmax", "amax", "vmax", "vf", "v0", "pf", "p0", "note",
                                           "duration", "t1", "t2", "t3", "t4", "t5", "t6", "t7",
                                           "v_peak", "part", "error"};
  EXPECT_EQ(rows[0], header);
  for (const auto& row : rows) ASSERT_EQ(row.size(), header.size());
  EXPECT_EQ(rows[1][8], "rest, to rest");
  EXPECT_NEAR(std::stod(rows[1][9]), 1.183333333, 1e-9);
  EXPECT_EQ(rows[1][18], "III");
  EXPECT_EQ(rows[1][19], "");
  EXPECT_EQ(rows[2][9], "");
  EXPECT_NE(rows[2][19].find("116.25"), std::string::npos) << rows[2][19];
  EXPECT_EQ(rows[3][9], "");
  EXPECT_NE(rows[3][19].find("vmax"), std::string::npos) << rows[3][19];
  EXPECT_NEAR(std::stod(rows[4][9]), 0.368499903, 1e-9);
  EXPECT_EQ(rows[4][18], "I-II");
  EXPECT_EQ(rows[5][9], "");
  EXPECT_NE(rows[5][19].find("pf - p0"), std::string::npos) << rows[5][19];
}

TEST(CliProfileBatch, MissingColumnIsAUsageError) {
  const auto in = (temp_dir() / "batch_missing.csv").string();
  testing::write_file(in, "p0,pf,v0,vf,vmax,amax\n0,1,0,0,1,1\n");
  const auto r = run_cli("profile-batch --in '" + in + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("jmax"), std::string::npos) << r.err;
}

TEST(CliProfileBatch, MatchesTheLibraryOnRandomRows) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::ostringstream csv;
  csv << "p0,pf,v0,vf,vmax,amax,jmax\n";
  std::vector<motion::ScurveInput> inputs;
  for (int i = 0; i < 500; ++i) {
    motion::ScurveInput in;
    in.limits = {100 + 900 * u(rng), 500 + 3000 * u(rng), 5000 + 1e5 * u(rng)};
    in.distance = 1 + 800 * u(rng);
    const double p0 = 1000 * u(rng);
    csv << fmt::format("{},{},0,0,{},{},{}\n", p0, p0 + in.distance, in.limits.max_velocity,
                       in.limits.max_acceleration, in.limits.max_jerk);
    in.distance = (p0 + in.distance) - p0;
    inputs.push_back(in);
  }
  const auto in_path = (temp_dir() / "batch_random.csv").string();
  testing::write_file(in_path, csv.str());
  const auto r = run_cli("profile-batch --in '" + in_path + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = csv_rows(r.out);
  ASSERT_EQ(rows.size(), inputs.size() + 1);
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const auto plan = motion::plan_scurve(inputs[i]);
    ASSERT_TRUE(plan.ok());
    EXPECT_NEAR(std::stod(rows[i + 1][7]), plan.profile.duration, 1e-12) << i;
  }
}

}  // namespace
}  // namespace pickline
