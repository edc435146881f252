// Issue 10, section 4 end to end: the real pickline-robot-sim with a controller slower than the
// cell (--speed-scale 0.9 --jerk-scale 0.8), the real `pickline-cli run --record`, then
// `pickline-cli fit` on the recording must recover the simulator's effective limits within 2 %.
//
// Expected limits, from docs/robot-sim.md section 5 (and app/robot-sim/ControllerMotion.cpp,
// controllerLimits/scaled), not from the fit: the controller's Cartesian maximums are the cell's
// /motion times the scale flags, velocity x speed-scale, acceleration x accel-scale (not given:
// 1), jerk x jerk-scale; the ratios SpeedL/AccL stay 100 % (the client never sets them). The
// built-in cell is Table 1 (a): F = 450 mm/s, a_max = 1000 mm/s^2, J_max = 15000 mm/s^3, no
// vertical limits (z uses the level ones, scaled the same way). So F = 405, a_max = 1000,
// J_max = 12000 for the level and the vertical moves.
//
// Independent check of the measured durations: the simulator's log gives each Jump's duration;
// with the default arch (sequential door path, eq. (1)) it is rise + level + descent, so the
// measured durations of the three moves inside one Jump must add up to it.
#include <gtest/gtest.h>

#include <cmath>

#include "closed_loop_harness.hpp"

namespace pickline::testing {
namespace {

constexpr const char* kScaleText = "20";

TEST(LimitFit, RecoversTheSimulatorsEffectiveLimitsFromARecordedRun) {
  const auto t0 = Clock::now();
  Simulator sim;
  sim.run({"--time-scale", kScaleText, "--speed-scale", "0.9", "--jerk-scale", "0.8", "--count", "30", "--seed", "3",
           "--stream-start", "enable"});
  ASSERT_EQ(sim.start.at("scales").at("speed").get<double>(), 0.9);
  ASSERT_EQ(sim.start.at("scales").at("accel").get<double>(), 1.0);
  ASSERT_EQ(sim.start.at("scales").at("jerk").get<double>(), 0.8);
  const double F = 450.0 * 0.9, A = 1000.0 * 1.0, J = 15000.0 * 0.8;

  const std::string rec = tempPath("fit-run") + ".plrec";
  Child client;
  auto args = clientArgs(sim.ports);
  args.insert(args.end(), {"--time-scale", kScaleText, "--count", "30", "--timeout", "100", "--record", rec});
  client.start(PICKLINE_CLI, args, false);
  ASSERT_EQ(client.wait(150.0), 0) << client.err();
  sim.process.kill(SIGTERM);
  sim.process.wait(10.0);

  const std::string cellOut = tempPath("fitted-cell") + ".json";
  Child fit;
  fit.start(PICKLINE_CLI, {"fit", rec, "--write-cell", cellOut}, false);
  ASSERT_EQ(fit.wait(60.0), 0) << fit.err();
  const json out = json::parse(fit.out());
  const json& level = out.at("level").at("fit");
  ASSERT_EQ(level.at("status"), "ok") << out.dump(2).substr(0, 2000);
  for (const char* k : {"max_velocity", "max_acceleration", "max_jerk"})
    ASSERT_EQ(level.at(k).at("identifiability"), "identified") << k;
  const double fF = level.at("max_velocity").at("value"), fA = level.at("max_acceleration").at("value"),
               fJ = level.at("max_jerk").at("value");
  EXPECT_NEAR(fF / F, 1.0, 0.02);
  EXPECT_NEAR(fA / A, 1.0, 0.02);
  EXPECT_NEAR(fJ / J, 1.0, 0.02);
  // 30 cycles, a pick and a place Jump each: 60 level moves, 120 vertical moves (80 mm rise and descent).
  EXPECT_GE(level.at("moves_used").get<int>(), 50);
  std::printf("fit: F %.9g (%.3g %%), a_max %.9g (%.3g %%), J_max %.9g (%.3g %%), rms %.3g mm, %d level moves, %.1f s\n",
              fF, 100.0 * (fF / F - 1.0), fA, 100.0 * (fA / A - 1.0), fJ, 100.0 * (fJ / J - 1.0),
              level.at("rms_residual_mm").get<double>(), level.at("moves_used").get<int>(), since(t0));

  // Vertical moves of 80 mm never reach F (R3 = F (a/J + F/a) = 197.8 mm): only a bound, no value.
  const json& vertical = out.at("vertical").at("fit");
  ASSERT_EQ(vertical.at("status"), "ok");
  EXPECT_EQ(vertical.at("max_velocity").at("identifiability"), "not_reached");
  EXPECT_FALSE(vertical.at("max_velocity").contains("value"));
  EXPECT_LT(vertical.at("max_velocity").at("lower_bound").get<double>(), F);
  EXPECT_NEAR(vertical.at("max_acceleration").at("value").get<double>() / A, 1.0, 0.02);
  EXPECT_NEAR(vertical.at("max_jerk").at("value").get<double>() / J, 1.0, 0.02);

  // Planned (cell limits) against executed: the controller is slower on every move.
  for (const json& m : out.at("level").at("moves")) {
    EXPECT_GT(m.at("duration_difference_s").get<double>(), 0.0);
    EXPECT_GT(m.at("measured_duration_s").get<double>(), m.at("planned_duration_s").get<double>());
  }
  // The measured durations against the simulator's own Jump durations.
  std::vector<std::pair<double, double>> moves;  // start, measured duration
  for (const char* axis : {"level", "vertical"})
    for (const json& m : out.at(axis).at("moves")) moves.emplace_back(m.at("t_start_s"), m.at("measured_duration_s"));
  int jumps = 0;
  for (const json& e : sim.log()) {
    if (e.at("event") != "move_start" || e.at("command") != "Jump") continue;
    const double t = e.at("t"), d = e.at("duration");
    double sum = 0.0;
    int inside = 0;
    for (const auto& [s, md] : moves)
      if (s >= t - 0.002 && s < t + d - 0.01) {
        sum += md;
        ++inside;
      }
    if (inside != 3) continue;  // e.g. the first Jump from the home pose (no rise to measure)
    ++jumps;
    EXPECT_NEAR(sum, d, 0.002) << "Jump at t = " << t;
  }
  EXPECT_GE(jumps, 50);

  // The written cell: the recording's cell with /motion replaced by the fit, nothing else changed.
  const json written = json::parse(readText(cellOut));
  EXPECT_EQ(written.at("motion").at("max_velocity").get<double>(), fF);
  EXPECT_EQ(written.at("motion").at("max_acceleration").get<double>(), fA);
  EXPECT_EQ(written.at("motion").at("max_jerk").get<double>(), fJ);
  json a = written, b = json::parse(readText(std::string(PICKLINE_SOURCE_DIR) + "/resources/default_cell.json"));
  a.erase("motion");
  b.erase("motion");
  EXPECT_EQ(a, b);  // the run used the built-in cell (no --cell)

  Child plain;
  plain.start(PICKLINE_CLI, {"fit", rec, "--min-moves", "1000000"}, false);
  EXPECT_EQ(plain.wait(60.0), 1);  // too few moves: no fit, exit 1
  EXPECT_NE(plain.err().find("moves: at least 1000000 moves"), std::string::npos) << plain.err();
  // The fitted cell loads and fits again to the same limits (the cell carries them now).
  Child again;
  again.start(PICKLINE_CLI, {"fit", rec, "--cell", cellOut}, false);
  ASSERT_EQ(again.wait(60.0), 0) << again.err();
  const json out2 = json::parse(again.out());
  EXPECT_NEAR(out2.at("level").at("fit").at("max_velocity").at("ratio_to_planned").get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(out2.at("level").at("trend").at("duration_difference_max_s").get<double>(), 0.0, 1e-3);
  EXPECT_EQ(out2.at("cell"), cellOut);
}

}  // namespace
}  // namespace pickline::testing
