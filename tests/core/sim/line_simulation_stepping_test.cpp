// The steppable line simulation and its move timeline (issue 8, section 2): stepping in any
// increments equals one jump, the timeline's TCP is the forward kinematics of its joints, the
// tool meets the workpiece where the belt has carried it at the pick instant, the phases come in
// the documented order with the hand-computed durations, the sampled joint velocities respect
// the limits, and the workpieces' statuses follow their life cycle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "hand_models.hpp"
#include "pickline/sim/line_simulation.hpp"
#include "property_env.hpp"

namespace ps = pickline::sim;
namespace pc = pickline::cell;
namespace hand = pickline::testing::hand;

namespace {

ps::SimulationConfig config(std::size_t count, double rate, std::uint64_t seed = 1,
                            ps::StreamKind kind = ps::StreamKind::Regular) {
  ps::SimulationConfig c;
  c.count = count;
  c.seed = seed;
  c.stream.kind = kind;
  c.stream.rate = rate;
  c.record_timeline = true;
  return c;
}

// Cells that exercise the frames and the door path: the default, a -x belt, an offset turned
// base with separate vertical limits and unequal heights, corner arcs with a faster line.
std::vector<std::pair<const char*, pc::Cell>> cells() {
  std::vector<std::pair<const char*, pc::Cell>> out;
  out.emplace_back("default", pc::Cell{});
  pc::Cell m;
  m.conveyor.direction = pc::BeltDirection::NegativeX;
  m.conveyor.entry_x = 1200.0;
  m.camera.fov_x_min = 700.0;
  m.camera.fov_x_max = 900.0;
  out.emplace_back("mirrored", m);
  pc::Cell t;
  t.robot.base = {40.0, -30.0, 210.0, 1.2};
  t.heights.vertical_limits = pickline::motion::MotionLimits{300.0, 2500.0, 40000.0};
  t.heights.up_height = 60.0;
  t.heights.down_height = 90.0;
  out.emplace_back("turned_base", t);
  pc::Cell a;
  a.heights.arc_radius = 25.0;
  a.motion = {600.0, 1800.0, 30000.0};
  a.conveyor.speed = 160.0;
  a.camera.detection_latency = 0.2;
  out.emplace_back("arcs", a);
  for (auto& [name, c] : out) EXPECT_TRUE(c.validate().ok()) << name << ": " << c.validate().message;
  return out;
}

// Everything observable at the present time.
struct Snapshot {
  double t{0.0};
  std::vector<ps::WorkpieceState> pieces;
  ps::RobotSample robot;
  std::optional<double> next;
  bool operator==(const Snapshot&) const = default;
};

Snapshot snapshot(const ps::LineSimulation& s) {
  return {s.time(), s.workpiece_states(), s.robot(), s.next_event_time()};
}

}  // namespace

TEST(LineSimulationStepping, RunToEndGivesTheBatchResult) {
  pc::Cell cell;
  cell.camera.miss_probability = 0.05;
  for (auto kind : {ps::StreamKind::Regular, ps::StreamKind::Poisson, ps::StreamKind::Burst}) {
    auto cfg = config(150, 16.0, 5, kind);
    ps::LineSimulation s(cell, cfg);
    ASSERT_TRUE(s.ok());
    std::size_t steps = 0;
    while (s.advance_to_next_event()) ++steps;
    EXPECT_TRUE(s.finished());
    ASSERT_TRUE(s.end_time());
    EXPECT_EQ(s.time(), *s.end_time());
    EXPECT_GT(steps, 3 * 150u);  // arrivals, reports, decisions and six phase changes per pick
    const auto stepped = s.result();
    const auto batch = ps::simulate(cell, cfg);
    ASSERT_TRUE(batch.ok());
    EXPECT_EQ(stepped.stats.picked, batch.stats.picked);
    EXPECT_EQ(stepped.stats.miss_causes, batch.stats.miss_causes);
    EXPECT_EQ(stepped.stats.duration, batch.stats.duration);
    EXPECT_EQ(stepped.stats.cycle_mean, batch.stats.cycle_mean);
    EXPECT_EQ(stepped.stats.utilization, batch.stats.utilization);
    ASSERT_EQ(stepped.events.size(), batch.events.size());
    for (std::size_t i = 0; i < batch.events.size(); ++i) {
      EXPECT_EQ(stepped.events[i].outcome, batch.events[i].outcome) << i;
      EXPECT_EQ(stepped.events[i].pick_time, batch.events[i].pick_time) << i;
      EXPECT_EQ(stepped.events[i].decision_time, batch.events[i].decision_time) << i;
    }
    // The end is the last event of the log: the simulated duration.
    EXPECT_EQ(*s.end_time(), batch.stats.duration);
  }
}

// Property: random step sizes, next-event steps and one jump reach identical states (exact ==)
// at common checkpoints, with and without keeping the whole timeline.
TEST(LineSimulationStepping, AnyStepsEqualOneJump) {
  std::mt19937_64 rng(pickline::testing::property_seed(17));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto all = cells();
  const int n = std::max(1, static_cast<int>(pickline::testing::property_cases(8)));
  for (int c = 0; c < n; ++c) {
    pc::Cell cell = all[static_cast<std::size_t>(c) % all.size()].second;
    cell.strategy.policy = static_cast<pc::SchedulingPolicy>(c % 3);
    auto cfg = config(60, 8.0 + 20.0 * u(rng), rng(), static_cast<ps::StreamKind>(c % 3));
    cfg.record_timeline = c % 2 == 0;
    ps::LineSimulation random_steps(cell, cfg);
    ps::LineSimulation event_steps(cell, cfg);
    ASSERT_TRUE(random_steps.ok()) << random_steps.error().message;
    std::vector<double> checkpoints;
    for (int k = 1; k <= 12; ++k) checkpoints.push_back(k * 40.0 * u(rng) + k * 20.0);
    std::sort(checkpoints.begin(), checkpoints.end());
    for (double t : checkpoints) {
      while (random_steps.time() < t)
        ASSERT_TRUE(random_steps.advance_to(std::min(t, random_steps.time() + 3.0 * u(rng) * u(rng))));
      while (event_steps.next_event_time() && *event_steps.next_event_time() <= t)
        ASSERT_TRUE(event_steps.advance_to_next_event());
      ASSERT_TRUE(event_steps.advance_to(t));
      ps::LineSimulation jump(cell, cfg);
      ASSERT_TRUE(jump.advance_to(t));
      const Snapshot j = snapshot(jump);
      EXPECT_TRUE(snapshot(random_steps) == j) << "case " << c << " t " << t;
      EXPECT_TRUE(snapshot(event_steps) == j) << "case " << c << " t " << t;
    }
    // The clock never runs backwards and rejects non-finite times.
    const double now = random_steps.time();
    EXPECT_FALSE(random_steps.advance_to(now - 1.0));
    EXPECT_FALSE(random_steps.advance_to(NAN));
    EXPECT_FALSE(random_steps.advance_to(INFINITY));
    EXPECT_EQ(random_steps.time(), now);
  }
}

// Between two consecutive events nothing changes status or phase; the positions on the belt
// move as the belt does.
TEST(LineSimulationStepping, NothingChangesBetweenEvents) {
  pc::Cell cell;
  cell.camera.miss_probability = 0.1;
  ps::LineSimulation s(cell, config(40, 20.0, 3, ps::StreamKind::Poisson));
  ps::LineSimulation probe(cell, config(40, 20.0, 3, ps::StreamKind::Poisson));
  while (true) {
    const auto before = s.workpiece_states();
    const auto robot = s.robot();
    const auto next = s.next_event_time();
    if (!next) break;
    const double mid = 0.5 * (s.time() + *next);
    ASSERT_TRUE(probe.advance_to(mid));
    const auto during = probe.workpiece_states();
    for (std::size_t i = 0; i < before.size(); ++i) {
      ASSERT_EQ(during[i].status, before[i].status) << "piece " << i << " at " << mid;
      if (before[i].status == ps::WorkpieceStatus::Upstream || before[i].status == ps::WorkpieceStatus::Queued) {
        const auto& w = s.workpieces()[i];
        const auto p = hand::on_belt(cell.conveyor, w.arrival_time, w.y, mid);
        EXPECT_NEAR(during[i].position.x, p.x, 1e-9);
      }
    }
    EXPECT_EQ(probe.robot().phase, robot.phase) << mid;
    EXPECT_EQ(probe.robot().workpiece, robot.workpiece) << mid;
    ASSERT_TRUE(s.advance_to_next_event());
  }
  EXPECT_TRUE(s.finished());
}

// The timeline sampled at an odd period over whole runs: the TCP (from the door paths) equals
// the forward kinematics of the joints (from the continuous inverse kinematics) within 1e-6 mm;
// the tool rotation is base yaw + q1 + q2 + q4; entries are contiguous.
TEST(MoveTimeline, TcpIsTheForwardKinematicsOfTheJoints) {
  for (const auto& [name, cell] : cells()) {
    ps::LineSimulation s(cell, config(40, 12.0, 2, ps::StreamKind::Poisson));
    s.run_to_end();
    const auto& tl = s.timeline();
    ASSERT_FALSE(tl.entries.empty()) << name;
    for (std::size_t i = 1; i < tl.entries.size(); ++i)
      ASSERT_NEAR(tl.entries[i].start, tl.entries[i - 1].end(), 1e-9) << name << " entry " << i;
    const auto samples = tl.sample(0.00137);
    ASSERT_GT(samples.size(), 1000u) << name;
    double worst = 0.0;
    for (const auto& r : samples) {
      const auto p = hand::forward(cell.robot, r.q[0], r.q[1], r.q[2]);
      worst = std::max({worst, std::abs(p.x - r.tcp.x), std::abs(p.y - r.tcp.y), std::abs(p.z - r.tcp.z)});
      ASSERT_NEAR(r.tcp.rotation, cell.robot.base.yaw + r.q[0] + r.q[1] + r.q[3], 1e-12);
      for (int j = 0; j < 4; ++j)
        ASSERT_TRUE(cell.robot.joint_limits[j].contains(r.q[j], 1e-9)) << name << " q" << j + 1 << " at " << r.t;
    }
    EXPECT_LT(worst, 1e-6) << name;
    // at() (binary search) and the sequential sampler agree.
    for (std::size_t k = 0; k < samples.size(); k += 97) EXPECT_TRUE(tl.at(samples[k].t) == samples[k]) << name;
  }
}

// At the pick instant the tool is where the belt has carried the workpiece: computed here from
// its arrival time, the belt speed and direction, independently of the prediction.
TEST(MoveTimeline, ToolMeetsTheWorkpieceAtThePickInstant) {
  for (const auto& [name, cell] : cells()) {
    ps::LineSimulation s(cell, config(60, 14.0, 4, ps::StreamKind::Burst));
    s.run_to_end();
    const auto& tl = s.timeline();
    std::size_t picked = 0;
    for (const auto& e : s.events()) {
      if (e.outcome != ps::Outcome::Picked) continue;
      ++picked;
      const auto expected = hand::on_belt(cell.conveyor, e.arrival_time, e.y, e.pick_time);
      const auto r = tl.at(e.pick_time);
      EXPECT_NEAR(r.tcp.x, expected.x, 1e-6) << name << " piece " << e.id;
      EXPECT_NEAR(r.tcp.y, expected.y, 1e-6) << name << " piece " << e.id;
      EXPECT_NEAR(r.tcp.z, expected.z, 1e-6) << name << " piece " << e.id;
      EXPECT_EQ(r.phase, ps::RobotPhase::Grip);
      EXPECT_EQ(r.workpiece, e.id);
      // Just before, the tool is still descending onto it: above it by what the rest of the
      // descent covers.
      const auto before = tl.at(e.pick_time - 1e-3);
      EXPECT_EQ(before.phase, ps::RobotPhase::Down) << name << " piece " << e.id;
      EXPECT_GT(before.tcp.z, expected.z);
      EXPECT_NEAR(before.tcp.x, expected.x, 1e-9);
      // The gripped tool rotation matches the piece's orientation up to its symmetry.
      const double sym = ps::shape_of(e.kind).symmetry;
      if (sym > 0.0) {
        const double k = (r.tcp.rotation - e.orientation) / sym;
        EXPECT_NEAR(k, std::round(k), 1e-9) << name << " piece " << e.id;
      }
    }
    EXPECT_GT(picked, 15u) << name;
    // The simulation's own state at the pick instant: held, at the tool (in time order).
    std::vector<ps::WorkpieceEvent> picks;
    for (const auto& e : s.events())
      if (e.outcome == ps::Outcome::Picked) picks.push_back(e);
    std::sort(picks.begin(), picks.end(), [](const auto& a, const auto& b) { return a.pick_time < b.pick_time; });
    ps::LineSimulation step(cell, config(60, 14.0, 4, ps::StreamKind::Burst));
    for (const auto& e : picks) {
      ASSERT_TRUE(step.advance_to(e.pick_time - 1e-6));
      EXPECT_EQ(step.workpiece_state(e.id).status, ps::WorkpieceStatus::BeingPicked);
      ASSERT_TRUE(step.advance_to(e.pick_time));
      const auto w = step.workpiece_state(e.id);
      EXPECT_EQ(w.status, ps::WorkpieceStatus::Held);
      const auto expected = hand::on_belt(cell.conveyor, e.arrival_time, e.y, e.pick_time);
      EXPECT_NEAR(w.position.x, expected.x, 1e-6);
      EXPECT_NEAR(w.position.y, expected.y, 1e-6);
      EXPECT_NEAR(w.position.z, expected.z, 1e-6);
    }
  }
}

// Phases in the documented order, one workpiece per cycle (the one the log says was picked in
// that cycle), and the phase durations from the hand closed forms: the descent T(L_down - r_eff),
// the grip, the rise of the place move T(L_up - r_eff), the release; the hold above the pick
// point is the prediction's wait.
TEST(MoveTimeline, PhasesComeInTheDocumentedOrderWithHandDurations) {
  using P = ps::RobotPhase;
  const std::map<P, std::vector<P>> next{
      {P::Idle, {P::ToPick}}, {P::ToPick, {P::Down}}, {P::Down, {P::Grip}}, {P::Grip, {P::Up}},
      {P::Up, {P::ToPlace}},  {P::ToPlace, {P::Release}}, {P::Release, {P::Idle, P::ToPick}}};
  for (const auto& [name, cell] : cells()) {
    ps::LineSimulation s(cell, config(30, 9.0, 6));
    s.run_to_end();
    std::vector<const ps::WorkpieceEvent*> picks;
    for (const auto& e : s.events())
      if (e.outcome == ps::Outcome::Picked) picks.push_back(&e);
    std::sort(picks.begin(), picks.end(), [](auto a, auto b) { return a->decision_time < b->decision_time; });
    ASSERT_GT(picks.size(), 20u) << name;
    const double period = 5e-4;
    const auto samples = s.timeline().sample(period);
    // Runs of equal phase: (phase, first time, last time, workpiece).
    struct Run {
      P phase;
      double t0, t1;
      std::optional<std::size_t> piece;
    };
    std::vector<Run> runs;
    for (const auto& r : samples) {
      if (runs.empty() || runs.back().phase != r.phase || runs.back().piece != r.workpiece)
        runs.push_back({r.phase, r.t, r.t, r.workpiece});
      runs.back().t1 = r.t;
    }
    EXPECT_EQ(runs.front().phase, P::Idle) << name;
    std::size_t cycle = 0;
    const auto vertical = cell.heights.vertical_limits ? *cell.heights.vertical_limits : cell.motion;
    for (std::size_t i = 0; i + 1 < runs.size(); ++i) {
      const auto& allowed = next.at(runs[i].phase);
      ASSERT_NE(std::find(allowed.begin(), allowed.end(), runs[i + 1].phase), allowed.end())
          << name << ": " << ps::to_string(runs[i].phase) << " -> " << ps::to_string(runs[i + 1].phase);
      if (runs[i].phase == P::Idle) {
        EXPECT_FALSE(runs[i].piece);
        continue;
      }
      ASSERT_TRUE(runs[i].piece) << name;
      if (runs[i].phase == P::ToPick) {
        ASSERT_LT(cycle, picks.size());
        EXPECT_EQ(*runs[i].piece, picks[cycle]->id) << name << " cycle " << cycle;
        EXPECT_NEAR(runs[i].t0, picks[cycle]->decision_time, period + 1e-9);
        ++cycle;
      }
      const double length = runs[i].t1 - runs[i].t0 + period;  // within one period
      const auto& e = *picks[cycle - 1];
      const double r = cell.heights.arc_radius;
      if (runs[i].phase == P::Down) {
        const double d = cell.heights.down_height;
        const double expected = hand::rest_to_rest(d - std::min(r, d), vertical);
        if (e.time_scale == 1.0) {
          EXPECT_NEAR(length, expected, period + 1e-9) << name;
        }
        EXPECT_NEAR(runs[i].t1 + period, e.pick_time, period + 1e-9);
      }
      if (runs[i].phase == P::Grip) {
        EXPECT_NEAR(length, cell.strategy.grip_time, period + 1e-9);
      }
      if (runs[i].phase == P::Release) {
        EXPECT_NEAR(length, cell.strategy.release_time, period + 1e-9);
        EXPECT_NEAR(runs[i].t1 + period, e.place_done_time, period + 1e-9);
      }
      if (runs[i].phase == P::Up && e.time_scale == 1.0) {
        const double up = cell.heights.up_height;
        EXPECT_NEAR(length, hand::rest_to_rest(up - std::min(r, up), vertical), period + 1e-9) << name;
      }
      if (runs[i].phase == P::ToPick && e.time_scale == 1.0) {
        // Rise + level (hand door times from the previous place point) + the hold.
        const auto& from = cell.output.place_points[cycle == 1 ? 0 : static_cast<std::size_t>(picks[cycle - 2]->place_index)];
        const auto times = hand::pick_move_times(cell, from, e.pick_x, e.pick_y);
        EXPECT_NEAR(length, times.up + times.level + e.wait_time, period + 1e-6) << name << " cycle " << cycle;
      }
    }
    EXPECT_EQ(cycle, picks.size()) << name;
  }
}

// Finite differences of the joints sampled at 1 ms stay within the velocity limits (a mean of
// q' over the step cannot exceed its peak), also on a cell whose slow elbow forces slow-downs.
TEST(MoveTimeline, SampledJointVelocitiesStayWithinTheLimits) {
  auto all = cells();
  pc::Cell slow;
  slow.robot.joint_max_velocity[1] = 1.5;
  all.emplace_back("slow_elbow", slow);
  for (const auto& [name, cell] : all) {
    ps::LineSimulation s(cell, config(30, 10.0, 8, ps::StreamKind::Poisson));
    s.run_to_end();
    const auto samples = s.timeline().sample(1e-3);
    ASSERT_GT(samples.size(), 1000u);
    std::array<double, 4> peak{};
    for (std::size_t k = 1; k < samples.size(); ++k) {
      const double dt = samples[k].t - samples[k - 1].t;
      for (int j = 0; j < 4; ++j) {
        const double v = std::abs(samples[k].q[j] - samples[k - 1].q[j]) / dt;
        peak[j] = std::max(peak[j], v);
        ASSERT_LE(v, cell.robot.joint_max_velocity[j] * (1.0 + 1e-6))
            << name << " q" << j + 1 << " at " << samples[k].t;
      }
    }
    // The arm does move (the check is not vacuous).
    EXPECT_GT(peak[0], 0.1) << name;
    EXPECT_GT(peak[2], 100.0) << name;
    if (std::string(name) == "slow_elbow") {
      EXPECT_GT(s.result().stats.slowed_down, 0u);
      EXPECT_GT(peak[1], 0.9 * 1.5);  // slowed down to just below the limit
    }
  }
}

// Every workpiece goes through its statuses in order (upstream -> queued -> being picked -> held
// -> placed, or -> missed), at the times of the log; at most one is being picked or held; a
// held piece is at the tool, a placed one at its place point.
TEST(LineSimulationStepping, WorkpiecesFollowTheirLifeCycle) {
  using S = ps::WorkpieceStatus;
  auto rank = [](S s) {
    switch (s) {
      case S::Upstream: return 0;
      case S::Queued: return 1;
      case S::BeingPicked: return 2;
      case S::Held: return 3;
      case S::Placed: return 4;
      case S::Missed: return 4;
    }
    return 0;
  };
  pc::Cell cell;
  cell.camera.miss_probability = 0.1;
  auto cfg = config(80, 20.0, 12, ps::StreamKind::Poisson);
  const auto log = ps::simulate(cell, cfg);
  ps::LineSimulation s(cell, cfg);
  std::vector<S> last(80, S::Upstream);
  while (s.advance_to(s.time() + 0.25)) {
    const auto states = s.workpiece_states();
    const auto robot = s.robot();
    int active = 0;
    for (const auto& w : states) {
      const auto& e = log.events[w.id];
      ASSERT_GE(rank(w.status), rank(last[w.id])) << "piece " << w.id << " at " << s.time();
      if (last[w.id] == S::Missed || last[w.id] == S::Placed) {
        ASSERT_EQ(w.status, last[w.id]);
      }
      last[w.id] = w.status;
      switch (w.status) {
        case S::Upstream:
          EXPECT_LT(s.time(), e.detection_time);
          break;
        case S::Queued:
          EXPECT_GE(s.time(), e.detection_time);
          EXPECT_TRUE(e.detected);
          break;
        case S::BeingPicked:
        case S::Held:
          ++active;
          EXPECT_EQ(robot.workpiece, w.id);
          if (w.status == S::Held) {
            EXPECT_EQ(w.position.x, robot.tcp.x);
            EXPECT_EQ(w.position.z, robot.tcp.z);
          }
          break;
        case S::Placed: {
          const auto& p = cell.output.place_points[static_cast<std::size_t>(e.place_index)];
          EXPECT_EQ(w.position.x, p.x);
          EXPECT_EQ(w.position.y, p.y);
          EXPECT_GE(s.time(), e.place_done_time);
          break;
        }
        case S::Missed:
          ASSERT_TRUE(w.cause);
          EXPECT_EQ(*w.cause, e.cause);
          EXPECT_EQ(e.outcome, ps::Outcome::Missed);
          break;
      }
    }
    EXPECT_LE(active, 1);
    // The current move is the timeline entry the robot sample comes from.
    const ps::TimelineEntry* move = s.current_move();
    if (robot.phase == ps::RobotPhase::Idle) {
      EXPECT_TRUE(!move || move->kind == ps::MoveKind::Wait);
    } else {
      ASSERT_NE(move, nullptr);
      EXPECT_EQ(move->kind, robot.move);
      EXPECT_EQ(move->workpiece, robot.workpiece);
      EXPECT_LE(move->start, s.time());
      EXPECT_GE(move->end(), s.time());
      EXPECT_TRUE(ps::evaluate(cell.robot, *move, s.time()) == robot);
    }
    if (s.finished()) break;
  }
  for (std::size_t i = 0; i < last.size(); ++i)
    EXPECT_EQ(last[i], log.events[i].outcome == ps::Outcome::Picked ? S::Placed : S::Missed) << i;
}

TEST(WorkpieceStream, IsThePublicStreamOfTheSimulation) {
  pc::Cell cell;
  cell.camera.miss_probability = 0.2;
  ps::StreamConfig stream;
  stream.kind = ps::StreamKind::Burst;
  stream.rate = 30.0;
  const auto a = ps::generate_workpieces(cell, stream, 500, 42);
  ASSERT_TRUE(a.ok());
  ASSERT_EQ(a.workpieces.size(), 500u);
  auto cfg = config(500, 30.0, 42, ps::StreamKind::Burst);
  ps::LineSimulation s(cell, cfg);
  EXPECT_EQ(s.workpieces(), a.workpieces);
  const auto log = ps::simulate(cell, cfg);
  for (std::size_t i = 0; i < 500; ++i) {
    const auto& w = a.workpieces[i];
    EXPECT_EQ(w.id, i);
    EXPECT_EQ(log.events[i].arrival_time, w.arrival_time);
    EXPECT_EQ(log.events[i].y, w.y);
    EXPECT_EQ(log.events[i].kind, w.kind);
    EXPECT_EQ(log.events[i].detected, w.detected);
    if (i > 0) {
      EXPECT_GE(w.arrival_time, a.workpieces[i - 1].arrival_time);
    }
    const auto p = ps::belt_position(cell.conveyor, w, w.arrival_time + 2.5);
    EXPECT_NEAR(p.x, cell.conveyor.entry_x + 250.0, 1e-9);
    EXPECT_EQ(p.z, cell.conveyor.surface_z);
  }
  // Same seed, same stream; another seed, another one.
  EXPECT_EQ(ps::generate_workpieces(cell, stream, 500, 42).workpieces, a.workpieces);
  EXPECT_NE(ps::generate_workpieces(cell, stream, 500, 43).workpieces[3].y, a.workpieces[3].y);
  // Bad input names the field.
  EXPECT_EQ(ps::generate_workpieces(cell, stream, 0, 1).error.field, "count");
  EXPECT_EQ(ps::generate_workpieces(cell, stream, ps::kMaxWorkpieces + 1, 1).error.field, "count");
  stream.rate = -1.0;
  EXPECT_EQ(ps::generate_workpieces(cell, stream, 5, 1).error.field, "stream.rate");
  stream.rate = 10.0;
  cell.conveyor.speed = -1.0;
  EXPECT_EQ(ps::generate_workpieces(cell, stream, 5, 1).error.field, "/conveyor/speed");
  // A -x belt carries the pieces towards -x.
  pc::Cell m;
  m.conveyor.direction = pc::BeltDirection::NegativeX;
  m.conveyor.entry_x = 1200.0;
  m.camera.fov_x_min = 700.0;
  m.camera.fov_x_max = 900.0;
  const auto b = ps::generate_workpieces(m, stream, 3, 1);
  ASSERT_TRUE(b.ok()) << b.error.message;
  EXPECT_NEAR(ps::belt_position(m.conveyor, b.workpieces[1], b.workpieces[1].arrival_time + 1.0).x, 1100.0, 1e-9);
}

TEST(LineSimulationStepping, BadInputIsReportedAndNothingRuns) {
  pc::Cell cell;
  cell.robot.link_lengths[0] = -1.0;
  ps::LineSimulation s(cell, config(10, 6.0));
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.error().field, "/robot/link_lengths/0");
  EXPECT_FALSE(s.advance_to(1.0));
  EXPECT_FALSE(s.next_event_time());
  EXPECT_TRUE(s.workpieces().empty());
  EXPECT_TRUE(s.workpiece_states().empty());
  s.run_to_end();
  EXPECT_FALSE(s.result().ok());
  ps::LineSimulation c(pc::Cell{}, config(0, 6.0));
  EXPECT_EQ(c.error().field, "count");
}

TEST(HandModels, RestToRestMatchesTheReferenceTable) {
  // /work/shared/notes/reference-values.md (hand-derived elsewhere): T(10), T(80), T(300), T(600).
  struct Row {
    double F, a, J, t10, t80, t300, t600;
  };
  const Row rows[] = {{450, 1000, 15000, 0.277485177, 0.636266916, 1.183333333, 1.850000000},
                      {500, 1250, 20000, 0.251989446, 0.572310014, 1.062500000, 1.662500000},
                      {550, 1500, 25000, 0.233921419, 0.525761026, 0.972121212, 1.517575758},
                      {600, 1750, 30000, 0.220128483, 0.489911739, 0.901190476, 1.401190476},
                      {650, 2000, 35000, 0.209103183, 0.461203875, 0.843681319, 1.305219780},
                      {400, 1000, 30000, 0.236092084, 0.600000000, 1.183333333, 1.933333333},
                      {700, 1500, 50000, 0.196032125, 0.492853469, 0.924930165, 1.353809524}};
  for (const auto& r : rows) {
    EXPECT_NEAR(hand::rest_to_rest(10, r.F, r.a, r.J), r.t10, 1e-9);
    EXPECT_NEAR(hand::rest_to_rest(80, r.F, r.a, r.J), r.t80, 1e-9);
    EXPECT_NEAR(hand::rest_to_rest(300, r.F, r.a, r.J), r.t300, 1e-9);
    EXPECT_NEAR(hand::rest_to_rest(600, r.F, r.a, r.J), r.t600, 1e-9);
  }
}
