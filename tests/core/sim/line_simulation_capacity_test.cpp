// Hand-computed simulation cases (issue 8, section 6): a cell whose cycle follows from the S-curve
// closed forms, a regular stream below its capacity with known picks/min, cycle, wait,
// utilization and no misses, and the miss fraction past capacity.
//
// The cell: one place point P = (0, 200, 0) and the belt surface at z = 0, so every vertical
// segment is L_up = L_down = 80 mm; no corner arcs; Table 1 (a) limits (F 450, a 1000, J 15000)
// for every segment. A belt 20 mm wide with green round sheets (radius 10 mm) only, so every
// workpiece runs along y = 400 exactly. The pick window [-150, 150] lies inside the annulus
// (r from 400 to 427 mm; r_min 168, r_max 600), so a piece enters the pick area at x = -150.
// A door move over the level distance L lasts T_door(L) = 2 T(80) + T(L) (eq. (1)); from P to the
// entry point (-150, 400), L = 250 mm. When the robot is early it picks at the entry, so the cycle
// (pick move + grip + place move back to P + release) is C = 2 T_door(250) + 0.1 s.
#include <gtest/gtest.h>

#include <cmath>

#include "hand_models.hpp"
#include "pickline/sim/line_simulation.hpp"

namespace ps = pickline::sim;
namespace pc = pickline::cell;
namespace hand = pickline::testing::hand;

namespace {

constexpr double kGrip = 0.05;
constexpr double kRelease = 0.05;

pc::Cell hand_cell(double belt_speed) {
  pc::Cell c;
  c.name = "hand-computed capacity cell";
  c.motion = {450.0, 1000.0, 15000.0};
  c.heights.up_height = 80.0;
  c.heights.down_height = 80.0;
  c.heights.arc_radius = 0.0;
  c.heights.vertical_limits.reset();
  c.conveyor.speed = belt_speed;
  c.conveyor.belt_width = 20.0;
  c.conveyor.center_y = 400.0;
  c.conveyor.surface_z = 0.0;
  c.conveyor.entry_x = -1200.0;
  // Whole piece in view from x = -1105 + 10 = -1095, i.e. 105 mm after the entry.
  c.camera.fov_x_min = -1105.0;
  c.camera.fov_x_max = -1000.0;
  c.camera.frame_rate = 30.0;
  c.camera.detection_latency = 0.0;
  c.camera.miss_probability = 0.0;
  c.pick_window = {-150.0, 150.0};
  c.output.place_points = {pc::PlacePoint{0.0, 200.0, 0.0}};
  c.strategy.policy = pc::SchedulingPolicy::Fifo;
  c.strategy.grip_time = kGrip;
  c.strategy.release_time = kRelease;
  return c;
}

ps::SimulationConfig regular(std::size_t count, double rate) {
  ps::SimulationConfig c;
  c.count = count;
  c.seed = 5;
  c.stream.kind = ps::StreamKind::Regular;
  c.stream.rate = rate;
  c.stream.kinds = {ps::WorkpieceKind::GreenRound};
  return c;
}

double door(double level) { return 2.0 * hand::rest_to_rest(80.0, 450.0, 1000.0, 15000.0) + hand::rest_to_rest(level, 450.0, 1000.0, 15000.0); }

// Cycle at the entry (level distance 250 mm both ways).
double cycle_at_entry() { return 2.0 * door(250.0) + kGrip + kRelease; }

}  // namespace

TEST(HandComputedCapacity, TheCellIsWhatTheDerivationAssumes) {
  const pc::Cell c = hand_cell(100.0);
  ASSERT_TRUE(c.validate().ok()) << c.validate().message;
  // T(80) = 0.636266916 s and T(250) = 250/450 + 450/1000 + 1000/15000 (cruise: 250 > R3 = 232.5).
  EXPECT_NEAR(hand::rest_to_rest(80.0, 450.0, 1000.0, 15000.0), 0.636266916, 1e-9);
  EXPECT_NEAR(door(250.0), 2 * 0.636266916 + 250.0 / 450.0 + 0.45 + 1.0 / 15.0, 1e-8);
  EXPECT_NEAR(cycle_at_entry(), 4.789513, 1e-6);
  const auto s = ps::generate_workpieces(c, regular(5, 10.0).stream, 5, 5);
  ASSERT_TRUE(s.ok());
  for (const auto& w : s.workpieces) EXPECT_EQ(w.y, 400.0);
}

// Below capacity: 10/min, gap g = 6 s > C = 4.79 s. Piece i arrives at a_i = 6 i, is reported at
// d_i = a_i + 32/30 s (first frame k/30 after 105 mm at 100 mm/s = 1.05 s) and reaches the pick
// area entry at e_i = a_i + 1050/100 = a_i + 10.5 s. The robot takes piece 0 at d_0 and every
// later piece when it has released the previous one, at r_{i-1} = e_{i-1} + grip + T_door(250)
// + release (piece i is reported by then), and is always early: r_{i-1} + T_door(250) = e_i -
// (g - C) < e_i. So every pick is at the entry at e_i, and
//   duration   D = e_{N-1} + grip + T_door + release = 6 (N-1) + 10.5 + 0.1 + T_door
//   picks/min  = 60 N / D
//   cycle      c_0 = e_0 + 0.1 + T_door - d_0, c_i = g for i >= 1
//   wait       w_0 = e_0 - d_0 - T_door,       w_i = g - C for i >= 1
//   utilization = N C / D.
TEST(HandComputedCapacity, BelowCapacityKnownThroughputAndNoMisses) {
  const pc::Cell cell = hand_cell(100.0);
  constexpr std::size_t n = 50;
  const double g = 6.0;
  const double td = door(250.0);
  const double c = cycle_at_entry();
  const double d0 = 32.0 / 30.0;
  const double e0 = 10.5;
  const auto r = ps::simulate(cell, regular(n, 10.0));
  ASSERT_TRUE(r.ok()) << r.error.message;
  const auto& s = r.stats;
  EXPECT_EQ(s.picked, n);
  EXPECT_EQ(s.missed, 0u);
  EXPECT_EQ(s.slowed_down, 0u);
  const double duration = g * (n - 1) + e0 + kGrip + td + kRelease;
  EXPECT_NEAR(s.duration, duration, 1e-9);
  EXPECT_NEAR(s.picks_per_minute, 60.0 * n / duration, 1e-9);
  EXPECT_NEAR(s.cycle_mean, ((e0 + kGrip + td + kRelease - d0) + g * (n - 1)) / n, 1e-9);
  EXPECT_NEAR(s.mean_wait, ((e0 - d0 - td) + (g - c) * (n - 1)) / n, 1e-9);
  EXPECT_NEAR(s.utilization, n * c / duration, 1e-9);
  for (const auto& e : r.events) {
    EXPECT_NEAR(e.pick_time, g * static_cast<double>(e.id) + e0, 1e-9) << e.id;
    EXPECT_NEAR(e.pick_x, -150.0, 1e-9);
    EXPECT_NEAR(e.decision_time, e.id == 0 ? d0 : g * static_cast<double>(e.id - 1) + e0 + kGrip + td + kRelease,
                1e-9);
  }
}

// Past capacity the robot is always busy and the picked fraction is g / C_pick, where C_pick is
// the cycle at the pick positions; so the miss fraction is 1 - g / C_pick, i.e. 1/3 at a rate of
// 1.5 x the capacity 60 / C and 1/2 at 2 x. Tolerance, from the derivation: the belt is slow
// (20 mm/s: pieces s = 20 g apart, 4 or more in the window) so a catchable piece is always
// there. FIFO takes the oldest piece it can still catch, i.e. one at most s + 20 T_door upstream
// of the exit x = 150 (the older ones are dropped as left_while_busy), so the pick is in
// [150 - s, 150] and, by the window's symmetry about P, C_pick lies in [C(150 - s), C] with
// C(x) = 2 T_door(hypot(x, 200)) + 0.1 (= C at x = +-150). Hence 1 - g / C(150 - s) <= miss
// fraction <= 1 - g / C = 1/3 (resp. 1/2) in steady state. The start-up (the robot picks at the
// entry and falls behind by C - g per pick until its picks reach the exit: at most 12 picks
// before any drop) and the run-out after the last arrival move the fraction of N = 900 pieces by
// at most 12 / 900 downwards and 4 / 900 upwards.
TEST(HandComputedCapacity, MissFractionPastCapacity) {
  const double c = cycle_at_entry();
  const double capacity = 60.0 / c;  // picks/min at the entry geometry
  constexpr std::size_t n = 900;
  for (double factor : {1.5, 2.0}) {
    const pc::Cell cell = hand_cell(20.0);
    const double rate = factor * capacity;
    const double g = 60.0 / rate;
    const double s = 20.0 * g;  // spacing on the belt [mm]
    const double c_low = 2.0 * door(std::hypot(150.0 - s, 200.0)) + kGrip + kRelease;
    const double lo = 1.0 - g / c_low - 12.0 / n;
    const double hi = 1.0 - g / c + 4.0 / n;
    const auto r = ps::simulate(cell, regular(n, rate));
    ASSERT_TRUE(r.ok()) << r.error.message;
    const double miss = static_cast<double>(r.stats.missed) / static_cast<double>(n);
    EXPECT_GE(miss, lo) << "rate " << factor << " x capacity";
    EXPECT_LE(miss, hi) << "rate " << factor << " x capacity";
    EXPECT_NEAR(miss, 1.0 - 1.0 / factor, 0.035) << "rate " << factor << " x capacity";
    // Every miss is a piece that left while the robot was busy; the robot never idles.
    EXPECT_EQ(r.stats.miss_causes[static_cast<std::size_t>(ps::MissCause::LeftWhileBusy)], r.stats.missed);
    EXPECT_GT(r.stats.utilization, 0.97);
    RecordProperty(factor == 1.5 ? "miss_fraction_1_5x" : "miss_fraction_2x", std::to_string(miss));
  }
}
