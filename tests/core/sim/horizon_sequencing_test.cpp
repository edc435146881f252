// The horizon search (sim/horizon_sequencing.hpp): a hand-built instance whose optimum is derived
// by hand, the beam's flag, the search against brute-force enumeration on seeded random instances
// (hand time model and the simulation's real model), and the policy in the line simulation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "pickline/sim/horizon_sequencing.hpp"
#include "pickline/sim/line_simulation.hpp"
#include "pickline/sim/pick_scheduler.hpp"
#include "pickline/sim/workpiece_stream.hpp"
#include "property_env.hpp"

namespace ps = pickline::sim;
namespace pc = pickline::cell;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Jobs with a fixed duration that must start by a latest time (and not before a release).
struct Job {
  double release{0.0}, latest{0.0}, duration{0.0};
};

ps::HorizonFinish job_model(const std::vector<Job>& jobs, double per_pick = 0.0) {
  return [jobs, per_pick](std::size_t i, std::size_t k, double t) {
    const double s = std::max(t, jobs[i].release);
    if (s > jobs[i].latest) return kInf;
    return s + jobs[i].duration + per_pick * static_cast<double>(k % 2);
  };
}

// The finish time of a sequence, replayed step by step.
double replay(const ps::HorizonFinish& f, const std::vector<std::size_t>& seq, double start) {
  double t = start;
  for (std::size_t k = 0; k < seq.size(); ++k) t = f(seq[k], k, t);
  return t;
}

TEST(HorizonSequencing, HandInstanceOptimumByHand) {
  // A must start by 1, B by 2.5, C by 10; durations 2, 2, 1; robot free at 0.
  // Shortest first (C, A) then B would start at 3 > 2.5: 2 picks. A, B, C: A 0-2, B 2-4, C 4-5:
  // 3 picks, finish 5. Every other order: A, C, B (B at 3: no), B first (A at 2: no), C first
  // (then only one of A, B): at most 2. So the unique optimum is A, B, C with finish 5.
  const std::vector<Job> jobs{{0, 1, 2}, {0, 2.5, 2}, {0, 10, 1}};
  const auto f = job_model(jobs);
  const auto s = ps::solve_horizon(3, 0.0, f);
  EXPECT_EQ(s.sequence, (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_DOUBLE_EQ(s.finish, 5.0);
  EXPECT_TRUE(s.exact);
  // Best sequences by first pick: A -> 3 picks (finish 5); B -> B, C (finish 3); C -> C, A or C, B (finish 3).
  EXPECT_EQ(s.best_picks_from, (std::vector<std::size_t>{3, 2, 2}));
  EXPECT_DOUBLE_EQ(s.best_finish_from[0], 5.0);
  EXPECT_DOUBLE_EQ(s.best_finish_from[1], 3.0);
  EXPECT_DOUBLE_EQ(s.best_finish_from[2], 3.0);
  const auto e = ps::enumerate_horizon(3, 0.0, f);
  EXPECT_EQ(e.sequence, s.sequence);
  // 3 + 3 * 2 + 3 * 2 * 1 = 15 sequence steps at most; infeasible branches are cut earlier.
  EXPECT_LE(e.evaluations, 15u);
}

TEST(HorizonSequencing, NothingPickableGivesAnEmptySequence) {
  const std::vector<Job> jobs{{0, -1, 1}, {0, -2, 1}};
  const auto s = ps::solve_horizon(2, 0.0, job_model(jobs));
  EXPECT_TRUE(s.sequence.empty());
  EXPECT_DOUBLE_EQ(s.finish, 0.0);
  EXPECT_EQ(s.best_picks_from, (std::vector<std::size_t>{0, 0}));
  EXPECT_TRUE(ps::solve_horizon(0, 1.0, job_model(jobs)).sequence.empty());
}

TEST(HorizonSequencing, BeamOfOneIsFlaggedAndNeverBetterThanTheOptimum) {
  // Earliest-finish-first (the beam of 1) takes C (finish 1), then A (finish 3): 2 picks; the
  // optimum is A, B, C (3 picks). The beam had to drop states: exact = false.
  const std::vector<Job> jobs{{0, 1, 2}, {0, 2.5, 2}, {0, 10, 1}};
  ps::HorizonOptions o;
  o.beam = 1;
  const auto s = ps::solve_horizon(3, 0.0, job_model(jobs), o);
  EXPECT_FALSE(s.exact);
  EXPECT_EQ(s.sequence.size(), 2u);
  EXPECT_EQ(s.sequence.front(), 2u);
}

TEST(HorizonSequencing, BoundPrunesWithoutChangingTheOptimum) {
  const std::uint64_t seed = pickline::testing::property_seed();
  const std::size_t cases = pickline::testing::property_cases(300);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t c = 0; c < cases; ++c) {
    const std::size_t n = 1 + c % 8;
    std::vector<Job> jobs(n);
    std::vector<double> deadlines(n);
    for (std::size_t i = 0; i < n; ++i) {
      jobs[i].release = 4.0 * u(rng);
      jobs[i].latest = jobs[i].release + 3.0 * u(rng);
      jobs[i].duration = 0.2 + 2.0 * u(rng);
      deadlines[i] = jobs[i].latest;  // cannot start after it: a valid bound
    }
    const auto f = job_model(jobs, 0.3);
    ps::HorizonOptions wide;
    wide.beam = 1u << 20;
    ps::HorizonOptions bounded = wide;
    bounded.deadlines = deadlines;
    const auto e = ps::enumerate_horizon(n, 0.0, f);
    for (const auto& o : {wide, bounded}) {
      const auto s = ps::solve_horizon(n, 0.0, f, o);
      ASSERT_TRUE(s.exact);
      ASSERT_EQ(s.sequence.size(), e.sequence.size()) << "seed " << seed << " case " << c;
      ASSERT_NEAR(s.finish, e.finish, 1e-12) << "seed " << seed << " case " << c;
      EXPECT_NEAR(replay(f, s.sequence, 0.0), s.finish, 1e-12);
      // The overall optimum's first pick reaches the optimum.
      if (!s.sequence.empty()) EXPECT_EQ(s.best_picks_from[s.sequence.front()], s.sequence.size());
    }
  }
}

// The simulation's real time model: dense random pieces upstream of the default cell's pick area.
TEST(HorizonSequencing, RealTimeModelEqualsEnumeration) {
  const std::uint64_t seed = pickline::testing::property_seed();
  const std::size_t cases = pickline::testing::property_cases(40);
  const pc::Cell cell;
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::size_t nontrivial = 0;
  for (std::size_t c = 0; c < cases; ++c) {
    ps::StreamConfig stream;
    stream.kind = ps::StreamKind::Poisson;
    stream.rate = 30.0 + 60.0 * u(rng);
    const std::size_t n = 3 + c % 4;  // 3..6 pieces
    const auto ws = ps::generate_workpieces(cell, stream, n, seed + c);
    ASSERT_TRUE(ws.ok());
    std::vector<ps::Workpiece> pieces = ws.workpieces;
    const double start = pieces.front().detection_time + 4.0 * u(rng);
    // The robot at rest at a place point as the scheduler starts it there (public state).
    ps::PickScheduler sched(cell);
    sched.reset_robot(c % cell.output.place_points.size());
    const auto& r = sched.robot();
    const ps::HorizonModel model(cell, pieces, r.point, r.joints, r.next_place);
    const auto f = model.function();
    ps::HorizonOptions o;
    o.beam = 1u << 20;
    o.deadlines = model.deadlines();
    const auto s = ps::solve_horizon(n, start, f, o);
    const auto e = ps::enumerate_horizon(n, start, f);
    ASSERT_EQ(s.sequence.size(), e.sequence.size()) << "seed " << seed << " case " << c;
    ASSERT_NEAR(s.finish, e.finish, 1e-9) << "seed " << seed << " case " << c;
    EXPECT_NEAR(replay(f, s.sequence, start), s.finish, 1e-9);
    if (e.sequence.size() >= 2) ++nontrivial;
  }
  EXPECT_GT(nontrivial, cases / 4) << "the instances should allow sequences of several picks";
}

TEST(HorizonSequencing, RealModelPickTakesAtLeastTheDoorMoves) {
  // One piece, robot at place point 0: finish - start >= grip + release + two door moves of at
  // least the two vertical moves each (a lower bound independent of the prediction).
  const pc::Cell cell;
  ps::StreamConfig stream;
  const auto ws = ps::generate_workpieces(cell, stream, 1, 7);
  ASSERT_TRUE(ws.ok());
  const ps::PickScheduler sched(cell);
  const ps::HorizonModel model(cell, ws.workpieces, sched.robot().point, sched.robot().joints, sched.robot().next_place);
  const double t0 = ws.workpieces[0].detection_time;
  const double f = model.finish(0, 0, t0);
  ASSERT_TRUE(std::isfinite(f));
  const auto limits = pc::door_path_limits(cell);
  const double vertical = pickline::motion::rest_to_rest_duration(cell.heights.up_height, limits.vertical_limits());
  EXPECT_GE(f - t0, cell.strategy.grip_time + cell.strategy.release_time + 4.0 * vertical - 1e-9);
  // Never before the piece arrives in the pick window: its centre reaches x_min at
  // arrival + (x_min - entry) / v_c.
  const double reach = ws.workpieces[0].arrival_time + (cell.pick_window.x_min - cell.conveyor.entry_x) / cell.conveyor.speed;
  EXPECT_GE(f, reach);
  // After the piece left the area: infeasible.
  EXPECT_FALSE(std::isfinite(model.finish(0, 0, model.deadlines()[0] + 1.0)));
  EXPECT_FALSE(std::isfinite(model.finish(5, 0, t0)));  // no such piece
}

TEST(HorizonSequencing, HorizonPolicyConservesWorkpiecesAndIsDeterministic) {
  pc::Cell cell;
  cell.strategy.policy = pc::SchedulingPolicy::Horizon;
  for (int k : {1, 4, 10}) {
    cell.strategy.horizon = k;
    ps::SimulationConfig config;
    config.count = 150;
    config.stream.kind = ps::StreamKind::Poisson;
    config.stream.rate = 25.0;
    const auto a = ps::simulate(cell, config);
    ASSERT_TRUE(a.ok()) << a.error.message;
    EXPECT_EQ(a.stats.picked + a.stats.missed, a.stats.generated);
    std::size_t causes = 0;
    for (auto n : a.stats.miss_causes) causes += n;
    EXPECT_EQ(causes, a.stats.missed);
    const auto b = ps::simulate(cell, config);
    EXPECT_EQ(a.stats.picked, b.stats.picked);
    EXPECT_EQ(a.stats.duration, b.stats.duration);
    // Overloaded (25/min on a line of ~12/min): misses, but picks too.
    EXPECT_GT(a.stats.missed, 0u);
    EXPECT_GT(a.stats.picked, 50u);
  }
}

TEST(HorizonSequencing, HorizonOfOneWithNoChoiceMatchesFifoOnASparseStream) {
  // Below capacity every piece is alone in the queue when the robot is free: any policy picks it.
  pc::Cell fifo;
  pc::Cell horizon = fifo;
  horizon.strategy.policy = pc::SchedulingPolicy::Horizon;
  ps::SimulationConfig config;
  config.count = 80;
  config.stream.rate = 6.0;
  const auto a = ps::simulate(fifo, config);
  const auto b = ps::simulate(horizon, config);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a.stats.picked, 80u);
  ASSERT_EQ(a.events.size(), b.events.size());
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    EXPECT_EQ(a.events[i].pick_time, b.events[i].pick_time) << i;
    EXPECT_EQ(a.events[i].place_index, b.events[i].place_index) << i;
  }
}

}  // namespace
