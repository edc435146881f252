// The line simulation on workpieces given by the caller (the vision pipeline's view of the
// stream): the generated stream given back reproduces simulate() exactly; pieces marked as not
// detected are missed as "not detected" at their detection time and never picked; the others
// keep their fate when the line is below capacity; bad workpieces name the field.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pickline/sim/line_simulation.hpp"
#include "pickline/sim/workpiece_stream.hpp"

namespace ps = pickline::sim;
namespace pc = pickline::cell;

namespace {
ps::SimulationConfig config(std::size_t count, double rate, std::uint64_t seed) {
  ps::SimulationConfig c;
  c.count = count;
  c.seed = seed;
  c.stream.rate = rate;
  return c;
}
}  // namespace

TEST(SuppliedWorkpieces, TheGeneratedStreamGivesTheSameRun) {
  const pc::Cell cell;
  for (std::uint64_t seed : {1u, 7u}) {
    const auto cfg = config(60, 20.0, seed);
    const auto stream = ps::generate_workpieces(cell, cfg.stream, cfg.count, cfg.seed);
    ASSERT_TRUE(stream.ok());
    const auto a = ps::simulate(cell, cfg);
    const auto b = ps::simulate(cell, cfg, stream.workpieces);
    ASSERT_TRUE(a.ok());
    ASSERT_TRUE(b.ok()) << b.error.message;
    EXPECT_EQ(a.stats.picked, b.stats.picked);
    EXPECT_EQ(a.stats.miss_causes, b.stats.miss_causes);
    ASSERT_EQ(a.events.size(), b.events.size());
    for (std::size_t i = 0; i < a.events.size(); ++i) {
      EXPECT_EQ(a.events[i].outcome, b.events[i].outcome) << i;
      EXPECT_EQ(a.events[i].pick_time, b.events[i].pick_time) << i;
    }
  }
}

TEST(SuppliedWorkpieces, UndetectedPiecesAreMissedAsNotDetected) {
  const pc::Cell cell;
  const auto cfg = config(40, 10.0, 3);  // 10 per minute: far below the cycle capacity
  auto stream = ps::generate_workpieces(cell, cfg.stream, cfg.count, cfg.seed);
  ASSERT_TRUE(stream.ok());
  const auto base = ps::simulate(cell, cfg);
  ASSERT_TRUE(base.ok());
  ASSERT_EQ(base.stats.picked, 40u);  // precondition: everything is picked at this rate
  auto ws = stream.workpieces;
  std::size_t dropped = 0;
  for (std::size_t i = 0; i < ws.size(); i += 3) {
    ws[i].detected = false;
    ++dropped;
  }
  const auto r = ps::simulate(cell, cfg, ws);
  ASSERT_TRUE(r.ok()) << r.error.message;
  EXPECT_EQ(r.stats.miss_causes[static_cast<std::size_t>(ps::MissCause::NotDetected)], dropped);
  EXPECT_EQ(r.stats.picked, 40u - dropped);
  for (std::size_t i = 0; i < ws.size(); ++i) {
    const auto& e = r.events[i];
    if (i % 3 == 0) {
      EXPECT_EQ(e.outcome, ps::Outcome::Missed) << i;
      EXPECT_EQ(e.cause, ps::MissCause::NotDetected) << i;
      EXPECT_FALSE(e.detected) << i;
    } else {
      EXPECT_EQ(e.outcome, ps::Outcome::Picked) << i;
    }
  }
  // A later detection (e.g. the tracker's third sighting) is when the controller learns of it.
  ws = stream.workpieces;
  for (auto& w : ws) w.detection_time += 0.1;
  const auto later = ps::simulate(cell, cfg, ws);
  ASSERT_TRUE(later.ok());
  for (std::size_t i = 0; i < ws.size(); ++i) EXPECT_DOUBLE_EQ(later.events[i].detection_time, ws[i].detection_time);
}

TEST(SuppliedWorkpieces, BadWorkpiecesNameTheField) {
  const pc::Cell cell;
  const auto cfg = config(5, 10.0, 1);
  const auto stream = ps::generate_workpieces(cell, cfg.stream, cfg.count, cfg.seed);
  ASSERT_TRUE(stream.ok());
  const auto expect_error = [&](std::vector<ps::Workpiece> ws, const std::string& field) {
    ps::LineSimulation sim(cell, cfg, std::move(ws));
    EXPECT_FALSE(sim.ok());
    EXPECT_EQ(sim.error().field, field) << sim.error().message;
    EXPECT_NE(sim.error().message.find(field), std::string::npos) << sim.error().message;
  };
  expect_error({}, "workpieces");
  auto ws = stream.workpieces;
  ws[2].id = 7;
  expect_error(ws, "workpieces[2].id");
  ws = stream.workpieces;
  ws[3].arrival_time = ws[2].arrival_time - 1.0;
  expect_error(ws, "workpieces[3].arrival_time");
  ws = stream.workpieces;
  ws[1].detection_time = std::numeric_limits<double>::quiet_NaN();
  expect_error(ws, "workpieces[1].detection_time");
  ws = stream.workpieces;
  ws[4].y = std::numeric_limits<double>::infinity();
  expect_error(ws, "workpieces[4].y");
}
