// The scene on the belt: a stream looked up by time (hand values), the line simulation's stream in
// the belt frame compared with what sim::simulate itself records, the encoder model.
#include <gtest/gtest.h>

#include <cmath>

#include "pickline/camera/scene.hpp"
#include "pickline/sim/line_simulation.hpp"

namespace pc = pickline::camera;
using K = pickline::sim::WorkpieceKind;

TEST(StreamScene, PositionsFollowTheBelt) {
  const pc::StreamScene scene({{0, K::RedSquare, 1.0, 10.0, 0.3}, {1, K::WhiteRound, 2.0, -20.0, 0.0}}, 100.0);
  auto p = scene.pieces_at(3.0, 0.0, 1000.0);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].id, 0u);
  EXPECT_DOUBLE_EQ(p[0].position.x, 200.0);  // entered at t = 1, 2 s at 100 mm/s
  EXPECT_DOUBLE_EQ(p[0].position.y, 10.0);
  EXPECT_DOUBLE_EQ(p[0].angle, 0.3);
  EXPECT_DOUBLE_EQ(p[1].position.x, 100.0);
  // Window [150, 160]: the square (x 200, circumradius 14.1) is outside, the round (100 +- 35) too.
  EXPECT_TRUE(scene.pieces_at(3.0, 150.0, 160.0).empty());
  // Window [180, 190]: the square reaches in (200 - 14.14 < 190).
  EXPECT_EQ(scene.pieces_at(3.0, 180.0, 190.0).size(), 1u);
  EXPECT_DOUBLE_EQ(scene.belt_travel(2.5), 250.0);
}

TEST(LineStream, IsTheLineSimulationsStream) {
  for (const auto dir : {pickline::cell::BeltDirection::PositiveX, pickline::cell::BeltDirection::NegativeX})
    for (const auto stream : {pickline::sim::StreamKind::Regular, pickline::sim::StreamKind::Poisson}) {
      pickline::cell::Cell cell;
      cell.conveyor.direction = dir;
      if (dir == pickline::cell::BeltDirection::NegativeX) {
        // Mirror the layout so the cell stays valid.
        cell.conveyor.entry_x = 1200;
        cell.camera.fov_x_min = 700;
        cell.camera.fov_x_max = 900;
      }
      pickline::sim::SimulationConfig config;
      config.count = 60;
      config.seed = 42;
      config.stream.kind = stream;
      config.stream.rate = 12;
      const auto pieces = pc::line_stream(cell, config);
      const auto sim = pickline::sim::simulate(cell, config);
      if (!sim.ok()) GTEST_SKIP() << sim.error.message;
      ASSERT_EQ(pieces.size(), sim.events.size());
      const double d = dir == pickline::cell::BeltDirection::PositiveX ? 1.0 : -1.0;
      for (std::size_t i = 0; i < pieces.size(); ++i) {
        const auto& e = sim.events[i];
        EXPECT_EQ(pieces[i].id, e.id);
        EXPECT_EQ(pieces[i].kind, e.kind);
        EXPECT_DOUBLE_EQ(pieces[i].entry_time, e.arrival_time);
        EXPECT_DOUBLE_EQ(pieces[i].y, d * (e.y - cell.conveyor.center_y));
        EXPECT_DOUBLE_EQ(pieces[i].angle, e.orientation);
      }
    }
  pickline::sim::SimulationConfig bad;
  bad.count = 0;
  EXPECT_TRUE(pc::line_stream(pickline::cell::Cell{}, bad).empty());
}

TEST(BeltEncoderModel, CountsFollowTheBelt) {
  const pc::BeltEncoderModel e{10.0, 100.0, 2.0, 500};
  EXPECT_EQ(e.count_at(2.0), 500);
  EXPECT_EQ(e.count_at(3.0), 500 + 1000);  // 100 mm at 10 counts/mm
  EXPECT_EQ(e.count_at(1.5), 500 - 500);
  EXPECT_EQ(e.count_at(2.00004), 500);     // 0.04 counts rounds to 0
}
