// `pickline-cli optimize` on the real binary (issue 12 section 5). Expectations come from
// elsewhere: the cell's zero-miss rate from the upward scan `simulate --zero-miss-rate` (a second
// method), the search box and the wear index from the hand formulas of docs/optimizer.md, the
// chosen cell file checked by an independent `simulate` run, the sharded grid compared with cmp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_runner.hpp"

namespace pickline {
namespace {

using testing::read_file;
using testing::run_cli;
using testing::temp_dir;
using testing::write_file;

// Small and quick: one policy, one door, 2 levels per limit (9 designs), 60 workpieces per simulation.
const std::string kFast =
    " --policy fifo --door sequential --count 60 --levels 2 --rate-step 0.25 --max-rate 60 --tolerance 0.05 --threads 2";

std::string path(const std::string& name) { return (temp_dir() / name).string(); }

nlohmann::json run_json(const std::string& args) {
  const auto r = run_cli(args);
  EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
  EXPECT_EQ(r.err, "") << args;
  const auto j = nlohmann::json::parse(r.out, nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << r.out;
  return j;
}

void expect_error(const testing::CliRun& r, int status, const std::vector<std::string>& names, const std::string& what) {
  EXPECT_EQ(r.status, status) << what << "\n" << r.err;
  EXPECT_EQ(r.err.rfind("error:", 0), 0u) << what << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_TRUE(r.out.empty()) << what << "\n" << r.out.substr(0, 200);
  for (const auto& n : names) EXPECT_NE(r.err.find(n), std::string::npos) << what << ": '" << n << "' not in " << r.err;
}

// The wear index by its definition (docs/optimizer.md), with the default cell's box worked out by
// hand: F_hi = q3's 1100 mm/s, a_hi = q3's 12000 mm/s^2, J_hi = 12000 / (10 x 1 ms).
double hand_wear(double F, double a, double J) { return (F / 1100.0 + a / 12000.0 + J / 1.2e6) / 3.0; }

// The default cell's zero-miss rate by the upward scan, on the same grid and stream.
double scan_zero_miss_rate() {
  static const double rate = [] {
    const auto j = run_json("simulate --zero-miss-rate --policy fifo --count 60 --rate-step 0.25 --max-rate 60");
    return j["zero_miss_rate_per_min"].get<double>();
  }();
  return rate;
}

std::string number(double v) {
  std::string s = nlohmann::json(v).dump();
  return s;
}

void expect_verified_by_simulate(const std::string& cell_file, double rate, const nlohmann::json& result,
                                 const nlohmann::json& verification) {
  // The written cell holds the reported limits and policy ...
  const auto cell = nlohmann::json::parse(read_file(cell_file));
  EXPECT_EQ(cell["motion"]["max_velocity"].get<double>(), result["F"].get<double>());
  EXPECT_EQ(cell["motion"]["max_acceleration"].get<double>(), result["a_max"].get<double>());
  EXPECT_EQ(cell["motion"]["max_jerk"].get<double>(), result["J_max"].get<double>());
  EXPECT_EQ(cell["strategy"]["policy"], result["policy"]);
  // ... and an independent `simulate` of it at the rate misses nothing, with the printed figures.
  const auto sim = run_json("simulate --cell '" + cell_file + "' --count 60 --rate " + number(rate));
  EXPECT_EQ(sim["missed"], 0);
  EXPECT_EQ(sim["picked"], 60);
  EXPECT_EQ(verification["missed"], 0);
  EXPECT_EQ(verification["generated"], 60);
  EXPECT_EQ(verification["rate_per_min"].get<double>(), rate);
  EXPECT_EQ(sim["picks_per_min"].get<double>(), verification["picks_per_min"].get<double>());
}

TEST(CliOptimize, TargetRateTheCellReachesNeedsNoMoreWearThanTheCell) {
  const double z = scan_zero_miss_rate();
  ASSERT_GT(z, 5.0);
  const std::string out = path("target_cell.json");
  const auto j = run_json("optimize --target-rate " + number(z) + kFast + " --out-cell '" + out + "'");
  EXPECT_EQ(j["mode"], "target_rate");
  // The box of the default cell by hand (docs/optimizer.md, "Search box").
  EXPECT_EQ(j["search"]["box"]["F"], nlohmann::json::array({110.0, 1100.0}));
  EXPECT_EQ(j["search"]["box"]["a_max"], nlohmann::json::array({600.0, 12000.0}));
  EXPECT_EQ(j["search"]["box"]["J_max"], nlohmann::json::array({6000.0, 1.2e6}));
  const auto& r = j["result"];
  const double F = r["F"], a = r["a_max"], J = r["J_max"];
  EXPECT_NEAR(r["wear"].get<double>(), hand_wear(F, a, J), 1e-12);
  EXPECT_LE(r["wear"].get<double>(), hand_wear(450.0, 1000.0, 15000.0) + 1e-12);
  EXPECT_GE(F, 110.0);
  EXPECT_LE(F, 1100.0);
  EXPECT_GE(a, 600.0);
  EXPECT_GE(J, 6000.0);
  EXPECT_EQ(r["policy"], "fifo");
  EXPECT_EQ(r["door"], "sequential");
  // The cell's own limits: its bisection rate is never below the scan's.
  EXPECT_GE(j["cell_limits"]["zero_miss_rate_per_min"].get<double>(), z);
  EXPECT_EQ(j["cell_limits"]["F"], 450.0);
  expect_verified_by_simulate(out, z, r, j["verification"]);
  EXPECT_LE(j["evaluations"]["total"].get<int>(), j["evaluations"]["cap"].get<int>());
  EXPECT_EQ(j["evaluations"]["total"].get<int>(),
            j["evaluations"]["grid"].get<int>() + j["evaluations"]["refinement"].get<int>() +
                j["evaluations"]["result_rate"].get<int>() + 1);
}

TEST(CliOptimize, LowerTargetsNeedLowerOrEqualWear) {
  // Within one grid (the candidates of a lower target include those of a higher one) the chosen
  // wear does not rise when the target falls; checked on three targets.
  const double z = scan_zero_miss_rate();
  double previous = 0.0;
  for (double target : {z / 2.0, z, z * 1.5}) {
    const auto j = run_json("optimize --target-rate " + number(target) + kFast);
    const double w = j["result"]["wear"];
    EXPECT_GE(w, previous - 0.02) << target;  // refinement tolerance 5 % per limit
    previous = w;
    EXPECT_EQ(j["verification"]["missed"], 0);
  }
}

TEST(CliOptimize, MaximizeIsAtLeastTheCellsOwnZeroMissRate) {
  const double z = scan_zero_miss_rate();
  const std::string out = path("max_cell.json");
  const auto j = run_json("optimize --maximize-rate" + kFast + " --out-cell '" + out + "'");
  EXPECT_EQ(j["mode"], "maximize_rate");
  const double best = j["max_zero_miss_rate_per_min"];
  EXPECT_GE(best, z);
  EXPECT_GT(best, 1.5 * z) << "the joint box allows far more than the default cell's limits";
  expect_verified_by_simulate(out, best, j["result"], j["verification"]);
  // The Pareto front: wear and rate strictly rising, wear as defined, the best rate at its end.
  const auto& front = j["pareto_front"];
  ASSERT_GE(front.size(), 2u);
  for (std::size_t i = 0; i < front.size(); ++i) {
    const auto& p = front[i];
    EXPECT_NEAR(p["wear"].get<double>(), hand_wear(p["F"], p["a_max"], p["J_max"]), 1e-12);
    EXPECT_GT(p["picked"].get<int>(), 0);
    if (i == 0) continue;
    EXPECT_GT(p["wear"].get<double>(), front[i - 1]["wear"].get<double>());
    EXPECT_GT(p["zero_miss_rate_per_min"].get<double>(), front[i - 1]["zero_miss_rate_per_min"].get<double>());
  }
  EXPECT_GE(front.back()["zero_miss_rate_per_min"].get<double>(), best);
  // A target above the best rate is refused naming --target-rate and the best found.
  if (best + 5.0 <= 60.0) {
    const auto r = run_cli("optimize --target-rate " + number(best + 5.0) + kFast);
    expect_error(r, 1, {"--target-rate", "highest zero-miss rate found"}, "unreachable");
  }
}

TEST(CliOptimize, DeterministicForAnyThreadCount) {
  const std::string args = "optimize --target-rate 15 --policy fifo --count 60 --levels 2 --max-rate 60 --tolerance 0.05";
  const auto a = run_cli(args + " --threads 1");
  const auto b = run_cli(args + " --threads 2");
  ASSERT_EQ(a.status, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
}

TEST(CliOptimize, ShardedGridMergedGivesTheSingleRunsGridAndResult) {
  const std::string single_grid = path("opt_single_grid.csv");
  const auto single = run_cli("optimize --maximize-rate" + kFast + " --grid-out '" + single_grid + "'");
  ASSERT_EQ(single.status, 0) << single.err;
  const auto target_single = run_cli("optimize --target-rate 20" + kFast);
  ASSERT_EQ(target_single.status, 0) << target_single.err;
  for (int n : {2, 3}) {
    std::string parts;
    for (int k = n; k >= 1; --k) {  // written and given in reverse order
      const std::string part = path("opt_part_" + std::to_string(k) + "of" + std::to_string(n) + ".csv");
      const auto r = run_cli("optimize" + kFast + " --shard " + std::to_string(k) + "/" + std::to_string(n) +
                             " --grid-out '" + part + "'");
      ASSERT_EQ(r.status, 0) << r.err;
      parts += " '" + part + "'";
    }
    const std::string merged = path("opt_merged_" + std::to_string(n) + ".csv");
    ASSERT_EQ(run_cli("sweep-merge" + parts + " --out '" + merged + "'").status, 0);
    EXPECT_EQ(std::system(("cmp -s '" + single_grid + "' '" + merged + "'").c_str()), 0) << n;
    const auto from_grid = run_cli("optimize --maximize-rate" + kFast + " --grid '" + merged + "'");
    ASSERT_EQ(from_grid.status, 0) << from_grid.err;
    EXPECT_EQ(from_grid.out, single.out) << n;
    const auto target_from_grid = run_cli("optimize --target-rate 20" + kFast + " --grid '" + merged + "'");
    EXPECT_EQ(target_from_grid.out, target_single.out) << n;
  }
  // A grid of other options is refused (fingerprint), so is a single part.
  expect_error(run_cli("optimize --maximize-rate --policy fifo --count 61 --levels 2 --rate-step 0.25 --max-rate 60 "
                       "--grid '" + single_grid + "'"),
               2, {"--grid", "fingerprint"}, "foreign grid");
  expect_error(run_cli("optimize --maximize-rate" + kFast + " --grid '" + path("opt_part_1of2.csv") + "'"), 2,
               {"--grid", "sweep-merge"}, "part as grid");
}

TEST(CliOptimize, BadInputIsAClearError) {
  const std::string base = "optimize" + kFast;
  expect_error(run_cli(base), 2, {"--target-rate/--maximize-rate"}, "no mode");
  expect_error(run_cli(base + " --target-rate 10 --maximize-rate"), 2, {"--target-rate/--maximize-rate"}, "both");
  expect_error(run_cli(base + " --target-rate abc"), 2, {"--target-rate"}, "abc");
  expect_error(run_cli(base + " --target-rate 0"), 2, {"--target-rate"}, "zero");
  expect_error(run_cli(base + " --target-rate 61"), 2, {"--target-rate", "--max-rate"}, "above max rate");
  expect_error(run_cli(base + " --maximize-rate --rate 5"), 2, {"--rate"}, "--rate");
  expect_error(run_cli(base + " --maximize-rate --max-evaluations 10"), 2, {"--max-evaluations", "cap of 10"}, "cap");
  expect_error(run_cli(base + " --maximize-rate --max-evaluations 0"), 2, {"--max-evaluations"}, "cap 0");
  expect_error(run_cli(base + " --maximize-rate --range-F 50,200"), 2, {"--range-F", "LO", "110"}, "F below belt");
  expect_error(run_cli(base + " --maximize-rate --range-F 200,5000"), 2, {"--range-F", "HI", "1100"}, "F above joints");
  expect_error(run_cli(base + " --maximize-rate --range-amax 5000,1000"), 2, {"--range-amax", "LO must be <= HI"}, "lo>hi");
  expect_error(run_cli(base + " --maximize-rate --range-jmax 1e4"), 2, {"--range-jmax", "LO,HI"}, "one value");
  expect_error(run_cli(base + " --maximize-rate --levels 9"), 2, {"--levels"}, "levels");
  expect_error(run_cli(base + " --maximize-rate --tolerance 0.9"), 2, {"--tolerance"}, "tolerance");
  expect_error(run_cli(base + " --shard 1/2"), 2, {"--shard", "--grid-out"}, "shard without out");
  expect_error(run_cli(base + " --shard 1/2 --grid-out '" + path("x.csv") + "' --maximize-rate"), 2, {"--shard"},
               "shard with mode");
  expect_error(run_cli(base + " --shard 3/2 --grid-out '" + path("x.csv") + "'"), 2, {"--shard", "K/N"}, "bad shard");
  write_file(path("broken_cell.json"), "{\"format\": \"pickline-cell\"");
  expect_error(run_cli(base + " --maximize-rate --cell '" + path("broken_cell.json") + "'"), 2, {"--cell"}, "cell");
  // A target no design of a small, slow box reaches: exit 1, naming the flag and the best found.
  expect_error(run_cli(base + " --target-rate 50 --range-F 110,150 --range-amax 600,700 --range-jmax 6000,7000"), 1,
               {"--target-rate", "highest zero-miss rate found", "--range-F"}, "unreachable");
}

}  // namespace
}  // namespace pickline
