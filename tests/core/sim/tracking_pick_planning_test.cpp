// Static vs tracking pick of a cell (pickline/sim/tracking_pick_planning.hpp). Independent
// expectations: the static tool rests at the pick point while the piece moves on, so a grip that
// is off by delta misses by |v_c| delta (by hand); the tracking tool moves with the piece (error 0);
// both descend the same rest-to-rest S-curve of L_down (the door path's down segment vs the
// follow's descent: two codes); the cycle's pieces from the core S-curve by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "pickline/cell/cell.hpp"
#include "pickline/motion/scurve.hpp"
#include "pickline/sim/tracking_pick_planning.hpp"

namespace pickline::sim {
namespace {

const std::vector<double> kOffsets{-0.020, -0.010, -0.005, -0.002, -0.001, 0.0,
                                   0.001,  0.002,  0.005,  0.010,  0.020};

TEST(TrackingPickPlanning, PositionErrorUnderATimingError) {
  for (double v_c : {100.0, 200.0}) {
    cell::Cell cell = cell::default_cell();
    cell.conveyor.speed = v_c;
    int compared = 0;
    for (std::size_t place = 0; place < cell.output.place_points.size(); ++place) {
      const PickModeComparison r = compare_pick_modes(cell, place, {-650.0, 400.0, 0.0}, kOffsets);
      if (!r.static_pick.planned || !r.tracking.planned) continue;
      ++compared;
      for (std::size_t k = 0; k < kOffsets.size(); ++k) {
        const double d = kOffsets[k];
        EXPECT_NEAR(r.static_pick.position_error[k], v_c * std::abs(d), 1e-9) << "place " << place << " offset " << d;
        EXPECT_LE(r.tracking.position_error[k], 1e-9) << "place " << place << " offset " << d;
        if (d >= 0.0) {  // at the grip height during the dwell (grip_time 0.05 s)
          EXPECT_NEAR(r.static_pick.height_error[k], 0.0, 1e-9);
          EXPECT_NEAR(r.tracking.height_error[k], 0.0, 1e-9);
        } else {  // still descending: both the same S-curve, 80 mm rest to rest
          EXPECT_GT(r.tracking.height_error[k], 0.0);
          EXPECT_NEAR(r.static_pick.height_error[k], r.tracking.height_error[k], 1e-9) << d;
        }
      }
    }
    EXPECT_EQ(compared, 4) << "v_c " << v_c;
  }
}

TEST(TrackingPickPlanning, CycleIsThePiecesAndTheJointsHold) {
  const cell::Cell cell = cell::default_cell();
  const TrackingPickSummary s = plan_tracking_pick_from_place(cell, 1, {-650.0, 400.0, 0.0});
  ASSERT_EQ(s.status, PickPlanStatus::Planned) << pick::to_string(s.tracking_status);
  const motion::MotionLimits z = cell::vertical_limits(cell);
  const double L = cell.heights.down_height;
  // Rise 80 (place z 0 -> approach 80), follow = descent 80 + grip + lift 80, descent 80 to the place.
  EXPECT_NEAR(s.plan.rise.duration, motion::rest_to_rest_duration(L, z), 1e-12);
  EXPECT_NEAR(s.plan.leave_start - s.plan.meet_time,
              2 * motion::rest_to_rest_duration(L, z) + cell.strategy.grip_time, 1e-12);
  EXPECT_NEAR(s.cycle_time,
              s.plan.duration + motion::rest_to_rest_duration(cell.heights.up_height, z) + cell.strategy.release_time,
              1e-12);
  // The leave ends above the next place point (index 2).
  const cell::PlacePoint& to = cell.output.place_points[2];
  const path::TrackingSample end = s.plan.at(s.plan.duration);
  EXPECT_NEAR(end.x, to.x, 1e-9);
  EXPECT_NEAR(end.y, to.y, 1e-9);
  EXPECT_NEAR(s.grip.z, cell.conveyor.surface_z, 1e-12);
  EXPECT_TRUE(s.plan.joints.feasible());
  const PickModeComparison r = compare_pick_modes(cell, 1, {-650.0, 400.0, 0.0}, {0.0});
  for (const PickModeFigures* f : {&r.static_pick, &r.tracking}) {
    ASSERT_TRUE(f->planned);
    EXPECT_GE(f->velocity_margin, -1e-6);
    EXPECT_LE(f->velocity_margin, 1.0);
    EXPECT_GE(f->acceleration_margin, -1e-6);
  }
  EXPECT_NEAR(r.tracking.cycle_time, s.cycle_time, 1e-12);
}

TEST(TrackingPickPlanning, MirroredBeltGivesTheMirroredPlan) {
  // A -x belt is the +x cell turned by pi about z: the same plan in the turned frame.
  cell::Cell a = cell::default_cell();
  cell::Cell b = a;
  b.conveyor.direction = cell::BeltDirection::NegativeX;
  b.conveyor.center_y = -a.conveyor.center_y;
  b.conveyor.entry_x = -a.conveyor.entry_x;
  b.camera.fov_x_min = -a.camera.fov_x_max;
  b.camera.fov_x_max = -a.camera.fov_x_min;
  b.pick_window = {-a.pick_window.x_max, -a.pick_window.x_min};
  b.robot.base.yaw = kinematics::wrap_angle(a.robot.base.yaw + 3.14159265358979323846);
  for (auto& p : b.output.place_points) p = {-p.x, -p.y, p.z};
  b.output.center_y = -a.output.center_y;
  ASSERT_TRUE(b.validate().ok()) << b.validate().message;
  const TrackingPickSummary sa = plan_tracking_pick_from_place(a, 0, {-650.0, 400.0, 0.0});
  const TrackingPickSummary sb = plan_tracking_pick_from_place(b, 0, {650.0, -400.0, 0.0});
  ASSERT_EQ(sa.status, PickPlanStatus::Planned);
  ASSERT_EQ(sb.status, PickPlanStatus::Planned) << pick::to_string(sb.tracking_status);
  EXPECT_NEAR(sa.plan.meet_time, sb.plan.meet_time, 1e-9);
  EXPECT_NEAR(sa.grip.x, -sb.grip.x, 1e-9);
  EXPECT_NEAR(sa.grip.y, -sb.grip.y, 1e-9);
  EXPECT_NEAR(sa.cycle_time, sb.cycle_time, 1e-9);
}

}  // namespace
}  // namespace pickline::sim
