// The simulate / sweep contract of pickline-cli (issue 4, section 4), on the real binary.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"

namespace pickline {
namespace {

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

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(CliSimulate, PrintsOneJsonObjectWithTheStatistics) {
  const auto r = run_cli("simulate --count 200 --seed 3 --rate 6");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"generated", "picked", "missed", "miss_causes", "picks_per_min", "cycle_mean_s",
                          "cycle_p95_s", "utilization"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["generated"].get<int>(), 200);
  EXPECT_EQ(j["picked"].get<int>() + j["missed"].get<int>(), 200);
  int causes = 0;
  for (const char* c : {"not_detected", "unreachable", "joint_limit", "left_while_busy"})
    causes += j["miss_causes"][c].get<int>();
  EXPECT_EQ(causes, j["missed"].get<int>());
  EXPECT_NEAR(j["picks_per_min"].get<double>(), 6.0, 0.3);
  EXPECT_GT(j["cycle_p95_s"].get<double>(), 0.0);
  EXPECT_EQ(j["method"], "proposed");
}

TEST(CliSimulate, SameSeedSameOutputAndOverloadMisses) {
  const auto a = run_cli("simulate --count 150 --seed 9 --stream poisson --rate 40 --policy edf --method ni");
  const auto b = run_cli("simulate --count 150 --seed 9 --stream poisson --rate 40 --policy edf --method ni");
  ASSERT_EQ(a.status, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
  const auto j = nlohmann::json::parse(a.out);
  EXPECT_GT(j["missed"].get<int>(), 30);  // 40/min is far beyond one pick per ~5 s
  EXPECT_EQ(j["policy"], "edf");
  EXPECT_EQ(j["method"], "ni");
}

TEST(CliSimulate, EventsCsvHasOneRowPerWorkpiece) {
  const auto path = temp_dir() / "events.csv";
  const auto r = run_cli("simulate --count 40 --stream burst --rate 12 --events '" + path.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = lines(read_file(path));
  ASSERT_EQ(rows.size(), 41u);
  EXPECT_EQ(rows[0].rfind("id,kind,arrival_time,y,orientation,detected,detection_time,outcome,cause", 0), 0u);
  const auto j = nlohmann::json::parse(r.out);
  const auto picked = std::count_if(rows.begin() + 1, rows.end(), [](const std::string& l) {
    return l.find(",picked,") != std::string::npos;
  });
  EXPECT_EQ(picked, j["picked"].get<int>());
}

TEST(CliSimulate, CellFileIsUsedAndBadCellsNameTheJsonPath) {
  // The shipped default cell gives the same result as no --cell.
  const std::string cell = std::string(PICKLINE_SOURCE_DIR) + "/resources/default_cell.json";
  const auto a = run_cli("simulate --count 50 --cell '" + cell + "'");
  const auto b = run_cli("simulate --count 50");
  ASSERT_EQ(a.status, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
  // A faster conveyor changes the result.
  auto text = read_file(cell);
  auto j = nlohmann::ordered_json::parse(text);
  j["conveyor"]["speed"] = 200.0;
  const auto fast = temp_dir() / "fast_cell.json";
  write_file(fast, j.dump(2));
  const auto c = run_cli("simulate --count 50 --cell '" + fast.string() + "'");
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_NE(c.out, b.out);
  // Bad cell: the JSON pointer is in the one-line message, exit 2.
  j["robot"]["link_lengths"][0] = -5.0;
  const auto bad = temp_dir() / "bad_cell.json";
  write_file(bad, j.dump(2));
  expect_usage_error("simulate --cell '" + bad.string() + "'", "/robot/link_lengths/0");
  write_file(bad, "{ not json");
  expect_usage_error("simulate --cell '" + bad.string() + "'", "--cell");
  expect_usage_error("simulate --cell /nonexistent/cell.json", "--cell");
}

TEST(CliSimulate, UsageErrorsNameTheArgument) {
  expect_usage_error("simulate --count 0", "--count");
  expect_usage_error("simulate --count abc", "--count");
  expect_usage_error("simulate --method magic", "--method");
  expect_usage_error("simulate --policy lifo", "--policy");
  expect_usage_error("simulate --stream trickle", "--stream");
  expect_usage_error("simulate --rate -3", "--rate");
  expect_usage_error("simulate --rate nan", "--rate");
  expect_usage_error("simulate --kind brick", "--kind");
  expect_usage_error("simulate --table4 --events x.csv", "--events");
  expect_usage_error("simulate --events /nonexistent/dir/e.csv --count 5", "--events");
}

TEST(CliSimulate, Table4PrintsMissedPicksPerMethodAndKind) {
  const auto r = run_cli("simulate --table4 --format json --count 60");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["table4"].size(), 5u);
  const char* kinds[] = {"white_round", "green_round", "pcb_cable", "red_square", "blue_triangle"};
  for (std::size_t i = 0; i < 5; ++i) {
    const auto& row = j["table4"][i];
    EXPECT_EQ(row["workpiece"], kinds[i]);
    for (const char* m : {"proposed", "ni"}) {
      EXPECT_EQ(row[m]["generated"].get<int>(), 60);
      EXPECT_EQ(row[m]["by_kind"].size(), 1u);
      EXPECT_TRUE(row[m]["by_kind"].contains(kinds[i]));
    }
  }
  EXPECT_DOUBLE_EQ(j["table4"][2]["v_c"].get<double>(), 200.0);  // set (c)
  const auto text = run_cli("simulate --table4 --count 20");
  ASSERT_EQ(text.status, 0);
  EXPECT_NE(text.out.find("Soft PCB cable"), std::string::npos);
}

TEST(CliSweep, CsvInGridOrderSameForAnyThreadCount) {
  const std::string args = "sweep --count 40 --F 400,600 --amax 1000,2000 --jmax 20000 --vc 100,150";
  const auto one = run_cli(args + " --threads 1");
  const auto two = run_cli(args + " --threads 2");
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_EQ(one.out, two.out);
  const auto rows = lines(one.out);
  ASSERT_EQ(rows.size(), 1u + 2 * 2 * 1 * 2);
  EXPECT_EQ(
      rows[0],
      "F,a_max,J_max,v_c,generated,picked,missed,miss_rate,picks_per_min,cycle_mean_s,utilization,error");
  EXPECT_EQ(rows[1].rfind("400,1000,20000,100,40,", 0), 0u) << rows[1];
  EXPECT_EQ(rows[8].rfind("600,2000,20000,150,40,", 0), 0u) << rows[8];
  // A grid point the cell rejects (v_c >= F) is reported in its row; the sweep goes on.
  const auto bad = run_cli("sweep --count 10 --F 400 --amax 1000 --jmax 20000 --vc 100,500 --threads 2");
  ASSERT_EQ(bad.status, 0) << bad.err;
  const auto brows = lines(bad.out);
  ASSERT_EQ(brows.size(), 3u);
  EXPECT_NE(brows[2].find("/conveyor/speed"), std::string::npos) << brows[2];
  expect_usage_error("sweep --threads 0", "--threads");
  expect_usage_error("sweep --F 400,-1", "--F");
}

}  // namespace
}  // namespace pickline
