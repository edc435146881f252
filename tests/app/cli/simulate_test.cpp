// The simulate / sweep contract of pickline-cli (issue 4, section 4), on the real binary.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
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

// Table 1 of the paper (F, a_max, J_max, v_c, L_up = L_down), transcribed here, and Table 4's
// pairing of set (a) with the first kind of Table 3, (b) with the second, ...
struct Table1Row {
  const char* set;
  double F, a_max, J_max, v_c, L;
  const char* kind;
};
constexpr Table1Row kTable1[5] = {{"a", 450, 1000, 15000, 100, 80, "white_round"},
                                  {"b", 500, 1250, 20000, 150, 80, "green_round"},
                                  {"c", 550, 1500, 25000, 200, 60, "pcb_cable"},
                                  {"d", 600, 1750, 30000, 150, 70, "red_square"},
                                  {"e", 650, 2000, 35000, 100, 70, "blue_triangle"}};

// Rest-to-rest S-curve time (hand closed form, tests/core/sim/hand_models.hpp derives it).
double rest_to_rest(double L, double F, double a, double J) {
  if (L <= 2.0 * a * a * a / (J * J)) return 4.0 * std::cbrt(L / (2.0 * J));
  if (L <= F * (F / a + a / J)) {
    const double va = a * a / J;
    const double v = 0.5 * (-va + std::sqrt(va * va + 4.0 * a * L));
    return 2.0 * (v / a + a / J);
  }
  return L / F + F / a + a / J;
}

TEST(CliSimulate, Table4RunsTheTable1SetsAndPicksEverythingAtALowRate) {
  constexpr int n = 40;
  // --rate 3: 20 s between workpieces. On the default cell (place points x in [-150, 150] at
  // y = 200, belt y in [300, 500], pick window x in [-350, 350], entry x = -1200, grip and release
  // 50 ms) a cycle is at most 2 door moves over at most hypot(500, 300) mm, < 6.5 s for every set,
  // so the robot is idle when each piece is reported and reaches it inside the window: no misses.
  // The run ends when the last piece (arrival 20 (n - 1)) is released: after it has travelled
  // to the window (850 mm to x = -350 at the earliest, 1550 mm to x = 350 at the latest), plus the
  // grip, the place move (level distance from 100 to hypot(500, 300) mm) and the release.
  const auto r = run_cli("simulate --table4 --format json --count " + std::to_string(n) + " --rate 3");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["table4"].size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    const auto& t = kTable1[i];
    const auto& row = j["table4"][i];
    EXPECT_EQ(row["set"], t.set);
    EXPECT_EQ(row["workpiece"], t.kind);
    EXPECT_DOUBLE_EQ(row["F"].get<double>(), t.F);
    EXPECT_DOUBLE_EQ(row["a_max"].get<double>(), t.a_max);
    EXPECT_DOUBLE_EQ(row["J_max"].get<double>(), t.J_max);
    EXPECT_DOUBLE_EQ(row["v_c"].get<double>(), t.v_c);
    EXPECT_DOUBLE_EQ(row["L_up_down"].get<double>(), t.L);
    const double vert = rest_to_rest(t.L, t.F, t.a_max, t.J_max);
    const double place_min = 2.0 * vert + rest_to_rest(100.0, t.F, t.a_max, t.J_max);
    const double place_max = 2.0 * vert + rest_to_rest(std::hypot(500.0, 300.0), t.F, t.a_max, t.J_max);
    ASSERT_LT(2.0 * place_max + 0.1, 20.0);
    const double d_min = 20.0 * (n - 1) + 850.0 / t.v_c + 0.1 + place_min;
    const double d_max = 20.0 * (n - 1) + 1550.0 / t.v_c + 0.1 + place_max;
    for (const char* m : {"proposed", "ni"}) {
      const auto& s = row[m];
      EXPECT_EQ(s["generated"].get<int>(), n) << t.set << " " << m;
      EXPECT_EQ(s["missed"].get<int>(), 0) << t.set << " " << m;
      EXPECT_EQ(s["by_kind"].size(), 1u);
      EXPECT_EQ(s["by_kind"][t.kind]["generated"].get<int>(), n);
      EXPECT_GE(s["duration_s"].get<double>(), d_min) << t.set << " " << m;
      EXPECT_LE(s["duration_s"].get<double>(), d_max) << t.set << " " << m;
      EXPECT_GE(s["picks_per_min"].get<double>(), 60.0 * n / d_max) << t.set << " " << m;
      EXPECT_LE(s["picks_per_min"].get<double>(), 60.0 * n / d_min) << t.set << " " << m;
    }
  }
  const auto text = run_cli("simulate --table4 --count 20");
  ASSERT_EQ(text.status, 0);
  EXPECT_NE(text.out.find("Soft PCB cable"), std::string::npos);
}

// A second way to run the experiment: `simulate` on a cell file that carries set (x) of Table 1,
// with --kind and --method, gives exactly the figures of Table 4's row (x).
TEST(CliSimulate, Table4RowsEqualSimulateOnACellWithTheTable1Set) {
  const auto r = run_cli("simulate --table4 --format json --count 60 --rate 14 --stream poisson --seed 4");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto table = nlohmann::json::parse(r.out)["table4"];
  auto cell = nlohmann::ordered_json::parse(read_file(std::string(PICKLINE_SOURCE_DIR) + "/resources/default_cell.json"));
  for (std::size_t i : {1u, 2u, 4u}) {
    const auto& t = kTable1[i];
    cell["motion"] = {{"max_velocity", t.F}, {"max_acceleration", t.a_max}, {"max_jerk", t.J_max}};
    cell["conveyor"]["speed"] = t.v_c;
    cell["heights"]["up_height"] = t.L;
    cell["heights"]["down_height"] = t.L;
    const auto path = temp_dir() / (std::string("table1_") + t.set + ".json");
    write_file(path, cell.dump(2));
    for (const char* m : {"proposed", "ni"}) {
      const auto s = run_cli("simulate --cell '" + path.string() + "' --kind " + t.kind + " --method " + m +
                             " --count 60 --rate 14 --stream poisson --seed 4");
      ASSERT_EQ(s.status, 0) << s.err;
      auto got = nlohmann::json::parse(s.out);
      const auto& expected = table[i][m];
      for (auto it = expected.begin(); it != expected.end(); ++it)
        EXPECT_EQ(got[it.key()], it.value()) << "set " << t.set << " " << m << " " << it.key();
    }
  }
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
