// The predict / predict-batch / compare contract of pickline-cli (issue 3, section 6), on the
// real binary.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_expect.hpp"
#include "cli_runner.hpp"

namespace pickline {
namespace {

using testing::read_file;
using testing::expect_usage_error;
using testing::run_cli;
using testing::temp_dir;
using testing::write_file;
using testing::csv_rows;


std::size_t col(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  ADD_FAILURE() << "missing column " << name;
  return 0;
}

TEST(CliPredict, PrintsOneJsonObjectWithTheResultFields) {
  // Hand-computed in tests/core/pick/prediction_reference_test.cpp: T = 3.18237205387744 s. The
  // level move there passes 87 mm from the base: --r-min 50 keeps the inner circle out of its way.
  const auto r = run_cli("predict --effector 0,-300 --workpiece -500,300 --vc 100 --vmax 450 --amax 1000 "
                         "--jmax 15000 --lup 80 --ldown 80 --r-min 50");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j.at("reachable").get<bool>());
  EXPECT_NEAR(j.at("t_total").get<double>(), 3.18237205387744, 1e-9);
  EXPECT_NEAR(j.at("x_pick").get<double>(), -181.762794612256, 1e-6);
  EXPECT_DOUBLE_EQ(j.at("y_pick").get<double>(), 300.0);
  EXPECT_NEAR(j.at("t_up").get<double>() + j.at("t_level").get<double>() + j.at("t_down").get<double>(),
              j.at("t_total").get<double>(), 1e-12);
  EXPECT_NEAR(j.at("level_distance").get<double>(), 626.9271995257959, 1e-6);
  EXPECT_EQ(j.at("part").get<std::string>(), "III");
  EXPECT_EQ(j.at("interval").get<int>(), 0);
  EXPECT_GT(j.at("iterations").get<int>(), 0);
  EXPECT_EQ(j.at("method").get<std::string>(), "proposed");
  EXPECT_FALSE(j.at("critical_points").empty());
  for (const char* m : {"ni", "exhaustive"}) {
    const auto o = run_cli(std::string("predict --effector 0,-300 --workpiece -500,300 --r-min 50 --method ") + m);
    ASSERT_EQ(o.status, 0) << o.err;
    const auto k = nlohmann::json::parse(o.out);
    EXPECT_EQ(k.at("method").get<std::string>(), m);
    EXPECT_NEAR(k.at("t_total").get<double>(), 3.18237205387744, 1e-9);
  }
}

TEST(CliPredict, UnreachableIsAResultNotAnError) {
  const auto r = run_cli("predict --effector 20,-300 --workpiece 380,300 --x-min -400 --x-max 400");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j.at("reachable").get<bool>());
  EXPECT_NE(j.at("reason").get<std::string>().find("leaves the pick area"), std::string::npos);
  EXPECT_TRUE(j.at("t_total").is_null());
}

TEST(CliPredict, BlockedLevelMoveIsTheReason) {
  // The default cell's inner circle (r_min = 167.6 mm): every line from E = (20, -300) to the lane
  // y = 300 passes the base at 300 |x + 20| / sqrt((x - 20)^2 + 600^2), at most 145 mm for x in the
  // window [-300, 300] (at x = 300), so nothing in the window can be picked, although the robot
  // would be in time. (E = (0, -300), the hand case, is outside the default robot's q1 limits:
  // q1 = +-2.234 rad > 2.2 rad with either elbow, so the cell mapping refuses it.)
  const auto r = run_cli("predict --effector 20,-300 --workpiece -500,300 --x-min -300 --x-max 300");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j.at("reachable").get<bool>());
  EXPECT_EQ(j.at("reason").get<std::string>(),
            "level move to every pick in time enters the inner workspace circle (r_min)");
}

TEST(CliPredict, BadInputIsAUsageErrorNamingTheOption) {
  const std::string base = "predict --effector 20,-300 --workpiece -500,300 ";
  expect_usage_error(base + "--vc nan", "--vc");
  expect_usage_error(base + "--vc -3", "--vc");
  expect_usage_error(base + "--vc 450", "--vc");  // v_c >= F
  expect_usage_error(base + "--vmax 0", "--vmax");
  expect_usage_error(base + "--lup 0", "--lup");
  expect_usage_error(base + "--ldown -5", "--ldown");
  expect_usage_error(base + "--r-min 700", "--r-min");
  expect_usage_error(base + "--x-min 100 --x-max 50", "--x-max");
  expect_usage_error(base + "--method newton", "--method");
  expect_usage_error(base + "--jmax abc", "--jmax");
  expect_usage_error("predict --effector 0,100 --workpiece -500,300", "--effector");  // inside r_min
  expect_usage_error("predict --effector 0 --workpiece -500,300", "--effector");
  expect_usage_error("predict --workpiece -500,300", "--effector");
}

TEST(CliPredict, CellFileSuppliesLimitsHeightsAndArea) {
  const std::string cell = std::string(PICKLINE_SOURCE_DIR) + "/resources/default_cell.json";
  // The shipped file is part of the product: missing, it is a failure, not a reason to skip.
  ASSERT_TRUE(std::filesystem::is_regular_file(cell)) << "missing shipped file " << cell;
  const auto r = run_cli("predict --cell '" + cell + "' --effector 0,200 --workpiece -600,400");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j.at("reachable").get<bool>());
  // A flag next to --cell overrides the cell's value.
  const auto o = run_cli("predict --cell '" + cell + "' --effector 0,200 --workpiece -600,400 --vc 150");
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_NE(nlohmann::json::parse(o.out).at("t_total").get<double>(), j.at("t_total").get<double>());
  expect_usage_error("predict --cell '" + (temp_dir() / "missing-cell.json").string() +
                         "' --effector 0,200 --workpiece -600,400",
                     "--cell");
}

TEST(CliPredictBatch, RowsPassThroughAndBadRowsGetAnError) {
  const auto dir = temp_dir();
  const std::string header = "id,xe,ye,xd,yd,vc,vmax,amax,jmax,lup,ldown,base_x,base_y,r_min,r_max,x_min,x_max";
  // The hand-computed case of prediction_reference_test.cpp (r_min 50: its line passes 87 mm
  // from the base).
  const std::string good = "0,-300,-500,300,100,450,1000,15000,80,80,0,0,50,600,-400,400";
  std::string text = "note," + header + ",method\n";
  text += "\"a,b\",1," + good + ",\n";
  text += "x,2," + good + ",ni\n";
  text += "y,3,0,-300,-500,300,nan,450,1000,15000,80,80,0,0,150,600,-400,400,\n";  // NaN v_c
  text += "z,4,0,-300,380,300,100,450,1000,15000,80,80,0,0,150,600,-400,400,exhaustive\n";  // too late
  text += "w,5,0,-300,-500,300,100,450,1000,15000,80,0,0,0,150,600,-400,400,\n";  // L_down = 0
  text += "v,6,0,-300,-500,300,100,450,1000,15000,80,80,0,0,600,150,-400,400,\n";  // r_min >= r_max
  text += "u,7,0,-300,-500,300,100,450,1000,15000,80,80,0,0,150,600,400,-400,\n";  // empty window
  write_file(dir / "in.csv", text);
  const auto r = run_cli("predict-batch --in '" + (dir / "in.csv").string() + "' --out '" +
                         (dir / "out.csv").string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = csv_rows(read_file(dir / "out.csv"));
  ASSERT_EQ(rows.size(), 8u);
  const auto& h = rows[0];
  for (const char* c : {"reachable", "t_total", "t_up", "t_level", "t_down", "x_pick", "y_pick", "part",
                        "interval", "iterations", "error"})
    (void)col(h, c);
  EXPECT_EQ(h[0], "note");
  EXPECT_EQ(rows[1][0], "a,b");  // passthrough, quoted
  EXPECT_EQ(rows[1][col(h, "reachable")], "true");
  EXPECT_NEAR(std::stod(rows[1][col(h, "t_total")]), 3.18237205387744, 1e-9);
  EXPECT_EQ(rows[1][col(h, "part")], "III");
  EXPECT_TRUE(rows[1][col(h, "error")].empty());
  EXPECT_EQ(rows[2][col(h, "reachable")], "true");
  EXPECT_NE(rows[3][col(h, "error")].find("vc"), std::string::npos);
  EXPECT_EQ(rows[4][col(h, "reachable")], "false");
  EXPECT_NE(rows[5][col(h, "error")].find("ldown"), std::string::npos);
  EXPECT_NE(rows[6][col(h, "error")].find("r_min"), std::string::npos);
  EXPECT_NE(rows[7][col(h, "error")].find("x_max"), std::string::npos);
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_EQ(rows[i].size(), h.size()) << i;
}

TEST(CliPredictBatch, MissingColumnIsAUsageError) {
  const auto dir = temp_dir();
  write_file(dir / "bad.csv", "xe,ye\n1,2\n");
  expect_usage_error("predict-batch --in '" + (dir / "bad.csv").string() + "'", "--in");
  expect_usage_error("predict-batch --in '" + (dir / "nope.csv").string() + "'", "--in");
}

TEST(CliCompare, WritesCasesAndSummary) {
  const auto dir = temp_dir() / "cmp";
  const auto r = run_cli("compare --repeats 1 --out '" + dir.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("T2-1"), std::string::npos);
  const auto cases = csv_rows(read_file(dir / "cases.csv"));
  ASSERT_FALSE(cases.empty());
  EXPECT_EQ(cases[0], (std::vector<std::string>{"set", "case", "method", "reachable", "t_total", "t_up", "t_level",
                                                "t_down", "x_pick", "y_pick", "part", "iterations", "solve_ns"}));
  EXPECT_EQ(cases.size(), 1u + 13u * 36u * 3u);  // 13 sets x 36 cases x 3 methods
  const auto summary = csv_rows(read_file(dir / "summary.csv"));
  ASSERT_FALSE(summary.empty());
  EXPECT_EQ(summary[0], (std::vector<std::string>{"set", "method", "cases", "reachable", "mean_t_total",
                                                  "mean_solve_ns", "mean_pick_time", "door"}));
  EXPECT_EQ(summary.size(), 1u + 13u * 3u);
  // Proposed and exhaustive agree on every case of the study.
  for (std::size_t i = 1; i + 2 < cases.size(); i += 3) {
    ASSERT_EQ(cases[i][2], "proposed");
    ASSERT_EQ(cases[i + 2][2], "exhaustive");
    EXPECT_EQ(cases[i][3], cases[i + 2][3]);
    if (cases[i][3] == "true") {
      EXPECT_NEAR(std::stod(cases[i][4]), std::stod(cases[i + 2][4]), 1e-6);
    }
  }
  expect_usage_error("compare --layout '" + (temp_dir() / "missing.json").string() + "'", "--layout");
}

}  // namespace
}  // namespace pickline

namespace pickline {
namespace {
TEST(CliPredict, WithoutCellUsesTheBuiltInDefaultCell) {
  // The default cell's pick window is [-350, 350]: a workpiece at x = 380 has already passed it.
  const auto r = pickline::testing::run_cli("predict --effector 20,-300 --workpiece 380,300");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j.at("reachable").get<bool>());
  // Same answer as with the shipped default cell file.
  const auto f = pickline::testing::run_cli(std::string("predict --effector 20,-300 --workpiece -500,300 --cell '") +
                                            PICKLINE_SOURCE_DIR + "/resources/default_cell.json'");
  const auto d = pickline::testing::run_cli("predict --effector 20,-300 --workpiece -500,300");
  ASSERT_EQ(f.status, 0) << f.err;
  ASSERT_EQ(d.status, 0) << d.err;
  EXPECT_EQ(nlohmann::json::parse(f.out), nlohmann::json::parse(d.out));
}
}  // namespace
}  // namespace pickline
