// Closed loop, Qt-free parts: measuring a door move's start and the end of its final descent
// from feedback samples (samples taken from the planned path shifted by a known delay, with and
// without the neighbouring moves in the window, at 8 ms and at sparse periods), and the run
// summary from hand-made records (counts, nearest-rank percentiles, per-epoch duration, JSON).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "pickline/cell/cell.hpp"
#include "pickline/sim/closed_loop.hpp"
#include "property_env.hpp"

namespace ps = pickline::sim;
namespace pp = pickline::path;

namespace {

pp::DoorPath door(pp::Point3 from, double tx, double ty, double up, double down) {
  pp::DoorPathInput in;
  in.start = from;
  in.target_x = tx;
  in.target_y = ty;
  in.up_height = up;
  in.down_height = down;
  in.limits = pickline::cell::door_path_limits(pickline::cell::Cell{});
  const auto r = pp::plan_door_path(in);
  EXPECT_TRUE(r.ok()) << r.error.message;
  return r.path;
}

// Samples of the tool every `period` from t0, where the move really starts at `start`: at rest
// at P1 before, along the path, at rest at P4 after; then `after` (a second move from P4).
std::vector<ps::ToolSample> samples(const pp::DoorPath& d, double start, double t0, double t1, double period,
                                    const pp::DoorPath* after = nullptr, double after_start = 0.0) {
  std::vector<ps::ToolSample> out;
  for (double t = t0; t <= t1; t += period) {
    pp::Point3 p;
    if (after && t >= after_start) {
      const auto s = after->at(t - after_start);
      p = {s.x, s.y, s.z};
    } else if (t <= start) {
      p = d.p1;
    } else {
      const auto s = d.at(t - start);
      p = {s.x, s.y, s.z};
    }
    out.push_back({t, p.x, p.y, p.z});
  }
  return out;
}

TEST(ClosedLoopMeasurement, StartAndArrivalOfAShiftedMoveAreRecovered) {
  const auto d = door({-150, 200, 0}, -350, 420, 80, 80);
  const double planned = 10.0;
  for (double delay : {0.0, 0.0123, -0.0371, 0.2}) {
    const double actual = planned + delay;
    const auto s = samples(d, actual, planned - 1.0, planned + d.times.t_total + 1.0, 0.008);
    const auto m = ps::measure_door_start(d, planned, s);
    ASSERT_TRUE(m) << delay;
    EXPECT_NEAR(m->time, actual, 1e-6) << delay;
    EXPECT_LT(m->spread, 1e-6);
    EXPECT_GT(m->samples, 20u);  // T_up = 0.64 s at 8 ms
    const auto a = ps::measure_door_arrival(d, planned + d.times.t_total, s);
    ASSERT_TRUE(a) << delay;
    EXPECT_NEAR(a->time, actual + d.times.t_total, 1e-6) << delay;
    EXPECT_NEAR(a->x, -350.0, 1e-9);
    EXPECT_NEAR(a->y, 420.0, 1e-9);
  }
}

TEST(ClosedLoopMeasurement, SparseSamplesStillGiveTheExactInstant) {
  // A feedback every 160 ms of the line (8 ms of wall time at a time scale of 20): a handful of
  // samples in the rise, each on the planned S-curve.
  const auto d = door({50, 200, 0}, -350, 330, 80, 80);
  std::mt19937_64 rng(pickline::testing::property_seed());
  std::uniform_real_distribution<double> phase(0.0, 0.16);
  for (int k = 0; k < 50; ++k) {
    const double t0 = 5.0 + phase(rng);
    const auto s = samples(d, 6.0, t0, 6.0 + d.times.t_total + 1.0, 0.16);
    const auto m = ps::measure_door_start(d, 6.0, s);
    ASSERT_TRUE(m);
    EXPECT_NEAR(m->time, 6.0, 1e-6);
    const auto a = ps::measure_door_arrival(d, 6.0 + d.times.t_total, s);
    ASSERT_TRUE(a);
    EXPECT_NEAR(a->time, 6.0 + d.times.t_total, 1e-6);
  }
}

TEST(ClosedLoopMeasurement, NeighbouringMovesOverTheSamePointAreIgnored) {
  // The place move leaves from the pick point right after the pick move arrived there: its rise
  // passes the same heights over the same point as the pick move's descent.
  const auto pick = door({-150, 200, 0}, -350, 420, 80, 80);
  const auto place = door({-350, 420, 0}, 50, 200, 80, 80);
  const double start = 3.0;
  const double place_start = start + pick.times.t_total + 0.05;
  const auto s = samples(pick, start, 2.0, place_start + place.times.t_total, 0.008, &place, place_start);
  const auto a = ps::measure_door_arrival(pick, start + pick.times.t_total, s, 1.0);
  ASSERT_TRUE(a);
  EXPECT_NEAR(a->time, start + pick.times.t_total, 1e-6);
  const auto m = ps::measure_door_start(place, place_start, s, 1.0);
  ASSERT_TRUE(m);
  EXPECT_NEAR(m->time, place_start, 1e-6);
}

TEST(ClosedLoopMeasurement, NothingToMeasureGivesNothing) {
  const auto d = door({-150, 200, 0}, -350, 420, 80, 80);
  std::vector<ps::ToolSample> resting;
  for (int i = 0; i < 100; ++i) resting.push_back({i * 0.008, -150, 200, 0});
  EXPECT_FALSE(ps::measure_door_start(d, 0.2, resting));
  EXPECT_FALSE(ps::measure_door_arrival(d, 0.2 + d.times.t_total, resting));
  EXPECT_FALSE(ps::measure_door_start(d, 0.2, {}));
}

ps::RunRecord picked(std::uint64_t id, double timing_ms, double position, std::size_t epoch = 0) {
  ps::RunRecord r;
  r.id = id;
  r.kind = "white_round";
  r.epoch = epoch;
  r.detected = true;
  r.decided = true;
  r.picked = true;
  r.arrival_time = 10.0 * static_cast<double>(id);
  r.release_end = r.arrival_time + 12.0;
  r.place_index = 1;
  r.measured = true;
  r.timing_error = timing_ms * 1e-3;
  r.position_error = position;
  return r;
}

TEST(ClosedLoopSummary, CountsPercentilesAndDurationFromHandMadeRecords) {
  std::vector<ps::RunRecord> records;
  // 20 picks with timing errors -10, +1, ..., position errors 0.05 * k.
  for (std::uint64_t k = 1; k <= 20; ++k)
    records.push_back(picked(k, k == 1 ? -10.0 : static_cast<double>(k), 0.05 * static_cast<double>(k)));
  ps::RunRecord miss;
  miss.id = 21;
  miss.detected = true;
  miss.decided = true;
  miss.cause = ps::RunMissCause::GripMissed;
  miss.arrival_time = 210.0;
  miss.decision_time = 215.0;
  records.push_back(miss);
  ps::RunRecord gap;
  gap.id = 22;
  gap.detected = false;
  gap.decided = true;
  gap.cause = ps::RunMissCause::NotDetected;
  records.push_back(gap);
  // A second epoch (a restarted controller: its own clock), 1 pick from t = 0 to 12.
  records.push_back(picked(0, 2.0, 0.5, 1));
  records.back().arrival_time = 0.0;
  records.back().release_end = 12.0;

  ps::RunContext ctx;
  ctx.reconnects = 1;
  ctx.end = "completed";
  ctx.alarms.push_back({1.0, 0, -2, 0, "collision detected"});
  const auto s = ps::summarize(records, ctx);
  EXPECT_EQ(s.generated, 23u);
  EXPECT_EQ(s.detected, 22u);
  EXPECT_EQ(s.picked, 21u);
  EXPECT_EQ(s.missed, 2u);
  EXPECT_EQ(s.miss_causes[static_cast<std::size_t>(ps::RunMissCause::GripMissed)], 1u);
  EXPECT_EQ(s.miss_causes[static_cast<std::size_t>(ps::RunMissCause::NotDetected)], 1u);
  // Epoch 0: first arrival 10, last event max(release 212, decision 215) = 215; epoch 1: 12.
  EXPECT_DOUBLE_EQ(s.duration, (215.0 - 10.0) + 12.0);
  EXPECT_DOUBLE_EQ(s.picks_per_minute, 21.0 * 60.0 / 217.0);
  // |timing| in ms: 10, 2, 3, ..., 20 and 2 (epoch 1): 21 values. Nearest rank p95 = the
  // ceil(0.95 * 21) = 20th smallest: 19.
  EXPECT_EQ(s.timing_error_ms.count, 21u);
  EXPECT_DOUBLE_EQ(s.timing_error_ms.max, 20.0);
  EXPECT_DOUBLE_EQ(s.timing_error_ms.p95, 19.0);
  double sum = 10.0 + 2.0;
  for (int k = 2; k <= 20; ++k) sum += k;
  EXPECT_NEAR(s.timing_error_ms.mean, sum / 21.0, 1e-12);
  double bias = -10.0 + 2.0;
  for (int k = 2; k <= 20; ++k) bias += k;
  EXPECT_NEAR(s.timing_bias_ms, bias / 21.0, 1e-12);
  // Position: 0.05 .. 1.0 and 0.5: p95 = 20th smallest of 21 = 0.95.
  EXPECT_NEAR(s.position_error_mm.p95, 0.95, 1e-12);
  EXPECT_NEAR(s.position_error_mm.max, 1.0, 1e-12);

  const auto j = nlohmann::json::parse(ps::run_summary_json(s));
  for (const char* key : {"generated", "picked", "missed", "miss_causes", "picks_per_min", "pick_timing_error_ms",
                          "pick_position_error_mm", "alarms", "reconnects", "refused", "end"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["miss_causes"].size(), ps::kRunMissCauseCount);
  EXPECT_EQ(j["miss_causes"]["grip_missed"], 1);
  EXPECT_EQ(j["alarms"][0]["text"], "collision detected");
  EXPECT_EQ(j["reconnects"], 1);
  for (const char* key : {"mean", "p95", "max"}) {
    EXPECT_TRUE(j["pick_timing_error_ms"].contains(key));
    EXPECT_TRUE(j["pick_position_error_mm"].contains(key));
  }
  const auto row = nlohmann::json::parse(ps::run_record_json(records[0]));
  EXPECT_EQ(row["outcome"], "picked");
  EXPECT_TRUE(row["cause"].is_null());
  EXPECT_DOUBLE_EQ(row["timing_error_ms"].get<double>(), -10.0);
}

TEST(ClosedLoopSummary, EmptyRunAndCauseNames) {
  const auto s = ps::summarize({}, {});
  EXPECT_EQ(s.generated, 0u);
  EXPECT_DOUBLE_EQ(s.picks_per_minute, 0.0);
  EXPECT_EQ(s.timing_error_ms.count, 0u);
  EXPECT_EQ(ps::to_string(ps::run_cause(ps::MissCause::LeftWhileBusy)), "left_while_busy");
  EXPECT_EQ(ps::to_string(ps::run_cause(ps::MissCause::UnreachableInTime)), "unreachable");
  EXPECT_EQ(ps::to_string(ps::RunMissCause::LinkLost), "link_lost");
}

}  // namespace
