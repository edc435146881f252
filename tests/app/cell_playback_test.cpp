// The playback frames (CellPlayback): a pick cycle's arm pose is the inverse kinematics of the
// door path (checked with the hand-written closed-form forward kinematics), D rides the belt at
// v_c and is where the tool picks it at T_total; a run's frames equal a LineSimulation stepped to
// the same times (the second method: the simulation itself).
#include <QtTest>
#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "CellPlayback.h"
#include "WorkbenchModel.h"
#include "pickline/sim/line_simulation.hpp"
#include "pickline/sim/run_replay.hpp"
#include "property_env.hpp"
#include "scara_closed_form.hpp"

namespace kin = pickline::kinematics;
namespace ps = pickline::sim;
using pickline::gui::PickCyclePlayback;
using pickline::gui::RunPlayback;

namespace {

// The closed form (tests/support/scara_closed_form.hpp): x_b = a1 cos q1 + a2 cos(q1 + q2), ...
using pickline::testing::handForward;

ps::SimulationConfig runConfig(std::size_t count, double rate, std::uint64_t seed) {
  ps::SimulationConfig c;
  c.count = count;
  c.seed = seed;
  c.stream.rate = rate;
  c.record_events = true;
  c.record_timeline = true;
  return c;
}

}  // namespace

class CellPlaybackTest : public QObject {
  Q_OBJECT
 private slots:
  void pickCycleFollowsTheDoorPathThroughTheKinematics() {
    pickline::gui::WorkbenchModel model;
    // A belt 40 mm above the place points: the door path's z is the cell's, not the belt's.
    auto cell = pickline::cell::default_cell();
    cell.conveyor.surface_z = 40.0;
    QVERIFY(model.setCell(cell));
    QVERIFY(model.waitForPlan());
    QCOMPARE(model.plan().cell.conveyor.surface_z, 40.0);
    const auto plan = model.sharedPlan();
    QVERIFY(plan->doorPathValid);
    QVERIFY(plan->doorIsPickCycle);
    PickCyclePlayback pb(plan);
    const auto& path = plan->doorPath;
    // The default cell's pick is at an area entry: the robot is early and holds above the pick
    // point (P8) for the prediction's wait; the playback ends at the pick time T = T_total + wait.
    const auto& pick = plan->selectedPrediction();
    QVERIFY(pick.reachable);
    QVERIFY(pick.wait_time > 0.0);
    QVERIFY(std::abs(pb.endTime() - pick.pick_time) < 1e-9);
    const double T = pb.endTime();
    const double holdAt = path.times.t_up + path.times.t_level;
    const auto tau = [&](double t) {  // path time, by hand
      return t < holdAt ? t : (t < holdAt + pick.wait_time ? holdAt : t - pick.wait_time);
    };
    QVERIFY(pb.elbow().has_value());
    const double sign = plan->cell.conveyor.direction == pickline::cell::BeltDirection::PositiveX ? 1.0 : -1.0;
    std::optional<kin::JointVector> previous;
    for (int k = 0; k <= 200; ++k) {
      const double t = T * k / 200.0;
      const auto f = pb.frameAt(t);
      QCOMPARE(f.time, t);
      QVERIFY2(f.joints.has_value(), f.caption.c_str());
      const auto tool = handForward(plan->cell.robot, *f.joints);
      const auto s = path.at(tau(t));
      QVERIFY2(std::hypot(tool.x - s.x, tool.y - s.y) < 1e-6 && std::abs(tool.z - s.z) < 1e-6,
               qPrintable(QStringLiteral("t = %1: arm at (%2, %3, %4), path at (%5, %6, %7)")
                              .arg(t).arg(tool.x).arg(tool.y).arg(tool.z).arg(s.x).arg(s.y).arg(s.z)));
      // The elbow never flips and the joints move continuously (no 2 pi jumps).
      if (previous) {
        QVERIFY((*f.joints)[1] * (*previous)[1] >= 0.0);
        QVERIFY(std::abs((*f.joints)[0] - (*previous)[0]) < 0.2);
      }
      previous = f.joints;
      QCOMPARE(f.workpieces.size(), std::size_t{1});
      const auto& d = f.workpieces.front();
      if (k < 200) {
        QCOMPARE(d.status, ps::WorkpieceStatus::BeingPicked);
        QVERIFY(std::abs(d.position.x - (plan->workpiece.x + sign * plan->input.conveyor_velocity * t)) < 1e-9);
        QVERIFY(std::abs(d.position.y - plan->workpiece.y) < 1e-9);
      }
      QVERIFY(f.move.has_value());
      QCOMPARE(f.move->zOffset, 0.0);  // the door path is in cell z
      QVERIFY(std::abs(*pb.plotTime(t) - tau(t)) < 1e-9);
    }
    // At T_total the tool is at the pick point and the workpiece has ridden there: the prediction
    // is right, and the frame shows D in the gripper.
    const auto end = pb.frameAt(T);
    QCOMPARE(end.workpieces.front().status, ps::WorkpieceStatus::Held);
    const double riddenX = plan->workpiece.x + sign * plan->input.conveyor_velocity * T;
    QVERIFY2(std::abs(riddenX - path.p4.x) < 0.05 && std::abs(plan->workpiece.y - path.p4.y) < 0.05,
             qPrintable(QStringLiteral("D at T: %1, pick point %2").arg(riddenX).arg(path.p4.x)));
    // Times outside the range are clamped.
    QCOMPARE(pb.frameAt(-1.0).time, 0.0);
    QVERIFY(std::abs(pb.frameAt(T + 5.0).time - T) < 1e-9);
    // During the hold the tool stays at P8, L_down above the pick point.
    const auto hold = pb.frameAt(holdAt + 0.5 * pick.wait_time);
    const auto held = handForward(plan->cell.robot, *hold.joints);
    QVERIFY(std::hypot(held.x - path.p4.x, held.y - path.p4.y) < 1e-6);
    QVERIFY(std::abs(held.z - (path.p4.z + path.times.down_length)) < 1e-6);
    QVERIFY(std::abs(path.p4.z - 40.0) < 1e-9);  // the pick is on the belt surface
  }

  // A run's frame at t equals what a LineSimulation stepped to t reports: the robot's joints, the
  // state of every drawn workpiece, the door move it executes; every arrived workpiece that is
  // not long placed is drawn.
  void runFramesEqualTheSteppedSimulation() {
    const auto cell = pickline::cell::default_cell();
    const auto cfg = runConfig(80, 45.0, pickline::testing::property_seed());
    ps::LineSimulation whole(cell, cfg);
    QVERIFY(whole.ok());
    whole.run_to_end();
    auto replay = std::make_shared<const ps::RunReplay>(ps::take_record(cell, std::move(whole)));
    QVERIFY(replay->ok());
    RunPlayback pb(replay);
    QCOMPARE(pb.startTime(), 0.0);
    QVERIFY(pb.endTime() > 60.0);
    QVERIFY(!pb.plotTime(1.0).has_value());

    std::mt19937_64 rng(pickline::testing::property_seed());
    std::vector<double> times;
    const auto n = pickline::testing::property_cases(60);
    for (std::size_t i = 0; i < n; ++i) times.push_back(std::uniform_real_distribution<double>(0.0, pb.endTime())(rng));
    std::sort(times.begin(), times.end());
    ps::LineSimulation stepped(cell, cfg);
    int moving = 0;
    for (double t : times) {
      QVERIFY(stepped.advance_to(t));
      const auto f = pb.frameAt(t);
      const auto robot = stepped.robot();
      QVERIFY(f.joints.has_value());
      QVERIFY2(*f.joints == robot.q, qPrintable(QStringLiteral("t = %1").arg(t)));
      const auto tool = handForward(cell.robot, *f.joints);
      QVERIFY(std::hypot(tool.x - robot.tcp.x, tool.y - robot.tcp.y) < 1e-6);
      const auto* entry = stepped.current_move();
      if (entry && entry->move) {
        ++moving;
        QVERIFY(f.move.has_value());
        QCOMPARE(f.move->path->p1, entry->move->path.p1);
        QCOMPARE(f.move->path->p4, entry->move->path.p4);
      } else {
        QVERIFY(!f.move.has_value());
      }
      std::set<std::size_t> drawn;
      for (const auto& w : f.workpieces) {
        const auto s = stepped.workpiece_state(w.id);
        QCOMPARE(w.status, s.status);
        QCOMPARE(w.position, s.position);
        QCOMPARE(w.orientation, s.orientation);
        QCOMPARE(w.kind, stepped.workpieces()[w.id].kind);
        drawn.insert(w.id);
      }
      for (const auto& wp : stepped.workpieces()) {
        if (wp.arrival_time > t) continue;
        const auto& ev = stepped.events()[wp.id];
        const bool longPlaced = ev.outcome == ps::Outcome::Picked && ev.place_done_time + RunPlayback::kPlacedVisible < t &&
                                stepped.workpiece_state(wp.id).status == ps::WorkpieceStatus::Placed;
        QCOMPARE(drawn.count(wp.id) == 1, !longPlaced);
      }
    }
    QVERIFY(moving > 0);
  }
};

QTEST_MAIN(CellPlaybackTest)
#include "cell_playback_test.moc"
