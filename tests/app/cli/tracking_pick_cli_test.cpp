// `simulate --pick-mode static|tracking`, `tracking-bench` and the refusal of a tracking cell by
// `run`, on the real binary (issue 12, section 2).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.hpp"

namespace pickline {
namespace {

using testing::read_file;
using testing::run_cli;
using testing::temp_dir;
using testing::write_file;

TEST(CliTrackingPick, SimulatePickMode) {
  const std::string args = "simulate --count 40 --rate 10 --seed 3";
  const auto plain = run_cli(args);
  const auto stat = run_cli(args + " --pick-mode static");
  const auto track = run_cli(args + " --pick-mode tracking");
  ASSERT_EQ(plain.status, 0) << plain.err;
  ASSERT_EQ(stat.status, 0) << stat.err;
  ASSERT_EQ(track.status, 0) << track.err;
  EXPECT_EQ(plain.out, stat.out);  // static is the default, byte for byte
  const auto j = nlohmann::json::parse(track.out);
  EXPECT_EQ(j["pick_mode"], "tracking");
  EXPECT_GT(j["picked"].get<int>(), 30);
  EXPECT_FALSE(nlohmann::json::parse(stat.out).contains("pick_mode"));

  const auto bad = run_cli(args + " --pick-mode moving");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--pick-mode"), std::string::npos) << bad.err;
}

TEST(CliTrackingPick, CellSettingAndRunRefusesIt) {
  const auto dir = temp_dir();
  auto cell = nlohmann::json::parse(read_file(std::string(PICKLINE_SOURCE_DIR) + "/resources/default_cell.json"));
  cell["strategy"]["pick_mode"] = "tracking";
  write_file(dir / "tracking.json", cell.dump(2));
  const auto sim = run_cli("simulate --count 20 --rate 10 --cell " + (dir / "tracking.json").string());
  ASSERT_EQ(sim.status, 0) << sim.err;
  EXPECT_EQ(nlohmann::json::parse(sim.out)["pick_mode"], "tracking");
  const auto run = run_cli("run --robot 127.0.0.1 --encoder 127.0.0.1:1502 --detections 127.0.0.1:9999 --cell " +
                           (dir / "tracking.json").string());
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("/strategy/pick_mode"), std::string::npos) << run.err;
}

TEST(CliTrackingPick, BenchErrorsAreBeltSpeedTimesOffset) {
  const auto r = run_cli("tracking-bench --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["sets"].size(), 6u);
  // v_c of the default cell and of Table 1 (a)-(e), by hand.
  const double v_c[6] = {100, 100, 150, 200, 150, 100};
  for (std::size_t s = 0; s < 6; ++s) {
    const auto& set = j["sets"][s];
    EXPECT_GT(set["both_planned"].get<int>(), 0) << set["set"];
    for (const auto& [name, value] : set["static"]["max_position_error_mm"].items()) {
      const double ms = std::stod(name.substr(0, name.size() - 2));
      EXPECT_NEAR(value.get<double>(), v_c[s] * std::abs(ms) * 1e-3, 1e-9) << set["set"] << " " << name;
    }
    for (const auto& [name, value] : set["tracking"]["max_position_error_mm"].items())
      EXPECT_LE(value.get<double>(), 1e-9) << set["set"] << " " << name;
    EXPECT_GE(set["tracking"]["min_velocity_margin"].get<double>(), -1e-6);
    EXPECT_GE(set["static"]["min_velocity_margin"].get<double>(), -1e-6);
  }
}

}  // namespace
}  // namespace pickline
