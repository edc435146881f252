// Tracking pick building blocks (pickline/path/tracking_pick.hpp): intercept, follow, leave.
// Independent expectations: end states from integrating each axis' jerk sequence in the test,
// minimum times from the core S-curve (plan_scurve / rest_to_rest_duration, for moves where the
// x axis' meeting point lies ahead), the workpiece's own motion x_d + v_c t, and a brute-force
// scan of the meeting time for earliest_intercept.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "pickline/motion/scurve.hpp"
#include "pickline/path/tracking_pick.hpp"
#include "property_env.hpp"

namespace pickline::path {
namespace {

TrackingLimits limits() {
  DoorPathLimits d;
  d.level = {450.0, 1000.0, 15000.0};
  d.vertical = motion::MotionLimits{300.0, 800.0, 10000.0};
  return TrackingLimits::from_door_limits(d, false);
}

// Integrates one axis' jerk sequence (rests included) in steps of at most 1 ms.
struct End {
  double p, v, a;
};
End integrate_axis(const motion::AxisProfile& prof) {
  double p = prof.input.start_position, v = prof.input.start_velocity, a = 0.0;
  auto run = [&](double duration, double jerk) {
    for (double left = duration; left > 0.0;) {
      const double dt = std::min(left, 1e-3);
      p += (v + (0.5 * a + jerk * dt / 6.0) * dt) * dt;
      v += (a + 0.5 * jerk * dt) * dt;
      a += jerk * dt;
      left -= dt;
    }
  };
  run(prof.rest_before, 0.0);
  for (int k = 0; k < 7; ++k) run(prof.durations[k], prof.jerks[k]);
  run(prof.rest_after, 0.0);
  return {p, v, a};
}

void check_limits(const std::vector<TrackingSample>& samples, const TrackingLimits& l, const std::string& label) {
  const double r = 1 + 1e-9;
  for (const TrackingSample& s : samples) {
    ASSERT_LE(std::abs(s.vx), l.x.max_velocity * r) << label << " t=" << s.t;
    ASSERT_LE(std::abs(s.vy), l.y.max_velocity * r) << label << " t=" << s.t;
    ASSERT_LE(std::abs(s.vz), l.z.max_velocity * r) << label << " t=" << s.t;
    ASSERT_LE(std::abs(s.ax), l.x.max_acceleration * r) << label << " t=" << s.t;
    ASSERT_LE(std::abs(s.ay), l.y.max_acceleration * r) << label << " t=" << s.t;
    ASSERT_LE(std::abs(s.az), l.z.max_acceleration * r) << label << " t=" << s.t;
    ASSERT_LE(std::abs(s.jx), l.x.max_jerk * r) << label << " t=" << s.t;
    ASSERT_LE(std::abs(s.jy), l.y.max_jerk * r) << label << " t=" << s.t;
    ASSERT_LE(std::abs(s.jz), l.z.max_jerk * r) << label << " t=" << s.t;
  }
}

// 1 ms samples plus both sides of every segment end of every axis.
std::vector<TrackingSample> dense(const TrackingMove& m) {
  std::vector<TrackingSample> out = m.sample(1e-3);
  for (const motion::AxisProfile& a : m.profile.axes)
    for (const motion::AxisSample& b : a.boundaries)
      for (double dt : {-1e-9, 0.0, 1e-9}) out.push_back(m.at(std::clamp(b.t + dt, 0.0, m.duration)));
  return out;
}

TEST(TrackingPick, InterceptArrivesOnTheBeltAtTheRequestedTime) {
  InterceptInput in;
  in.start = {0.0, -380.0, 40.0};
  in.meeting = {-120.0, 260.0, 20.0};  // upstream of the start: x must overshoot and come back
  in.belt_velocity = 150.0;
  in.limits = limits();
  const TrackingResult earliest = plan_intercept(in);
  ASSERT_TRUE(earliest.ok()) << earliest.error.message;
  for (double extra : {0.0, 0.2, 1.0}) {
    in.meeting_time = earliest.move.duration + extra;
    const TrackingResult r = plan_intercept(in);
    ASSERT_TRUE(r.ok()) << r.error.message;
    const TrackingMove& m = r.move;
    EXPECT_DOUBLE_EQ(m.duration, *in.meeting_time);
    // Position and velocity match at the meeting instant to 1e-9 (integrated independently).
    const End x = integrate_axis(m.profile.axes[0]), y = integrate_axis(m.profile.axes[1]),
              z = integrate_axis(m.profile.axes[2]);
    EXPECT_NEAR(x.p, in.meeting.x, 1e-9 * 400);
    EXPECT_NEAR(y.p, in.meeting.y, 1e-9 * 400);
    EXPECT_NEAR(z.p, in.meeting.z, 1e-9 * 400);
    EXPECT_NEAR(x.v, 150.0, 1e-9 * 450);
    EXPECT_NEAR(y.v, 0.0, 1e-9 * 450);
    EXPECT_NEAR(z.v, 0.0, 1e-9 * 450);
    EXPECT_NEAR(x.a, 0.0, 1e-9 * 1000);
    const TrackingSample end = m.at(m.duration);
    EXPECT_NEAR(end.x, in.meeting.x, 1e-9 * 400);
    EXPECT_NEAR(end.vx, 150.0, 1e-9 * 450);
    EXPECT_NEAR(end.ax, 0.0, 1e-9);
    const TrackingSample start = m.at(0.0);
    EXPECT_EQ(start.x, in.start.x);
    EXPECT_EQ(start.vx, 0.0);
    check_limits(dense(m), in.limits, "intercept +" + std::to_string(extra));
  }
  in.meeting_time = 0.5 * earliest.move.duration;
  const TrackingResult early = plan_intercept(in);
  EXPECT_EQ(early.status, motion::SyncStatus::BelowMinimumDuration);
  EXPECT_EQ(early.error.field.substr(1), ".duration");
}

TEST(TrackingPick, EarliestInterceptIsTheSlowestAxisMinimum) {
  // Meeting point ahead of the start in x: x is a monotone move from rest to v_c (plan_scurve).
  InterceptInput in;
  in.start = {-300.0, -350.0, 40.0};
  in.meeting = {150.0, 120.0, 20.0};
  in.belt_velocity = 100.0;
  in.limits = limits();
  const TrackingResult r = plan_intercept(in);
  ASSERT_TRUE(r.ok()) << r.error.message;
  motion::ScurveInput sx;
  sx.distance = 450.0;
  sx.end_velocity = 100.0;
  sx.limits = in.limits.x;
  const double tx = motion::plan_scurve(sx).profile.duration;
  const double ty = motion::rest_to_rest_duration(470.0, in.limits.y);
  const double tz = motion::rest_to_rest_duration(20.0, in.limits.z);
  EXPECT_NEAR(r.move.duration, std::max({tx, ty, tz}), 1e-9);
}

TEST(TrackingPick, FollowStaysOnTheWorkpiece) {
  FollowInput f;
  f.meeting = {-80.0, 260.0, 20.0};
  f.belt_velocity = 150.0;
  f.descent = 18.0;
  f.grip_time = 0.08;
  f.lift = 25.0;
  f.z_limits = limits().z;
  const FollowResult r = plan_follow(f);
  ASSERT_TRUE(r.ok()) << r.error.message;
  const FollowSegment& s = r.segment;
  EXPECT_NEAR(s.duration,
              motion::rest_to_rest_duration(18.0, f.z_limits) + 0.08 + motion::rest_to_rest_duration(25.0, f.z_limits),
              1e-12);
  for (const TrackingSample& p : s.sample(1e-3)) {
    // The workpiece met at t = 0 is at x = -80 + 150 t: the tool is exactly on it.
    EXPECT_NEAR(p.x, -80.0 + 150.0 * p.t, 1e-12);
    EXPECT_EQ(p.vx, 150.0);
    EXPECT_EQ(p.ax, 0.0);
    EXPECT_EQ(p.y, 260.0);
    EXPECT_LE(p.z, 27.0 + 1e-12);  // meeting 20, down 18, up 25
    EXPECT_GE(p.z, 2.0 - 1e-9);
    EXPECT_LE(std::abs(p.vz), f.z_limits.max_velocity * (1 + 1e-9));
    EXPECT_LE(std::abs(p.az), f.z_limits.max_acceleration * (1 + 1e-9));
  }
  // At the grip height for the whole grip.
  for (double t = s.t_grip_start; t <= s.t_grip_end; t += 0.005) {
    EXPECT_NEAR(s.at(t).z, 2.0, 1e-9);
    EXPECT_NEAR(s.at(t).vz, 0.0, 1e-9);
  }
  EXPECT_NEAR(s.at(s.duration).z, 27.0, 1e-9);
  FollowInput bad = f;
  bad.grip_time = -1.0;
  EXPECT_EQ(plan_follow(bad).error.field, "grip_time");
  bad = f;
  bad.descent = std::nan("");
  EXPECT_EQ(plan_follow(bad).error.field, "descent");
}

TEST(TrackingPick, WholePickJoinsSmoothly) {
  // A workpiece at x = -500 on the lane y = 260, belt 150 mm/s; the tool at rest at the place point.
  const TrackingLimits lim = limits();
  const Point3 place{0.0, -380.0, 40.0};
  const WorkpieceTrack wp{-500.0, 260.0, 150.0};
  const EarliestIntercept meet = earliest_intercept(place, wp, 20.0, lim);
  ASSERT_EQ(meet.status, InterceptSearchStatus::Found) << meet.error.message;
  InterceptInput ii;
  ii.start = place;
  ii.meeting = meet.meeting;
  ii.belt_velocity = wp.belt_velocity;
  ii.meeting_time = meet.meeting_time;
  ii.limits = lim;
  const TrackingResult intercept = plan_intercept(ii);
  ASSERT_TRUE(intercept.ok()) << intercept.error.message;
  FollowInput fi;
  fi.meeting = meet.meeting;
  fi.belt_velocity = wp.belt_velocity;
  fi.z_limits = lim.z;
  const FollowResult follow = plan_follow(fi);
  ASSERT_TRUE(follow.ok());
  const TrackingSample f_end = follow.segment.at(follow.segment.duration);
  LeaveInput li;
  li.start = {f_end.x, f_end.y, f_end.z};
  li.belt_velocity = wp.belt_velocity;
  li.target = place;
  li.limits = lim;
  const TrackingResult leave = plan_leave(li);
  ASSERT_TRUE(leave.ok()) << leave.error.message;

  auto same = [](const TrackingSample& a, const TrackingSample& b, const char* where) {
    EXPECT_NEAR(a.x, b.x, 1e-9) << where;
    EXPECT_NEAR(a.y, b.y, 1e-9) << where;
    EXPECT_NEAR(a.z, b.z, 1e-9) << where;
    EXPECT_NEAR(a.vx, b.vx, 1e-9) << where;
    EXPECT_NEAR(a.vy, b.vy, 1e-9) << where;
    EXPECT_NEAR(a.vz, b.vz, 1e-9) << where;
    EXPECT_NEAR(a.ax, b.ax, 1e-9) << where;
    EXPECT_NEAR(a.ay, b.ay, 1e-9) << where;
    EXPECT_NEAR(a.az, b.az, 1e-9) << where;
  };
  same(intercept.move.at(intercept.move.duration), follow.segment.at(0.0), "meeting");
  same(f_end, leave.move.at(0.0), "leave");
  // On the workpiece: at the meeting instant and during the follow (workpiece x = x_d + v_c t).
  const double T = meet.meeting_time;
  EXPECT_NEAR(intercept.move.at(T).x, wp.x + wp.belt_velocity * T, 1e-9);
  EXPECT_NEAR(intercept.move.at(T).y, wp.y, 1e-9);
  for (const TrackingSample& s : follow.segment.sample(1e-3))
    EXPECT_NEAR(s.x, wp.x + wp.belt_velocity * (T + s.t), 1e-9);
  // The leave ends at rest at the place point.
  const TrackingSample end = leave.move.at(leave.move.duration);
  EXPECT_NEAR(end.x, place.x, 1e-9);
  EXPECT_NEAR(end.y, place.y, 1e-9);
  EXPECT_NEAR(end.z, place.z, 1e-9);
  EXPECT_NEAR(end.vx, 0.0, 1e-9);
  check_limits(dense(intercept.move), lim, "intercept");
  check_limits(dense(leave.move), lim, "leave");
}

TEST(TrackingPick, EarliestInterceptAgainstBruteForceScan) {
  const TrackingLimits lim = limits();
  std::mt19937_64 rng(testing::property_seed());
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::size_t cases = testing::property_cases(20);
  for (std::size_t c = 0; c < cases; ++c) {
    const Point3 start{-200 + 400 * u(rng), -400 + 100 * u(rng), 30 + 40 * u(rng)};
    const WorkpieceTrack wp{-700 + 500 * u(rng), 100 + 300 * u(rng), 100 + 100 * u(rng)};
    const double z_m = 10 + 20 * u(rng);
    const EarliestIntercept e = earliest_intercept(start, wp, z_m, lim, 6.0, 1e-3);
    ASSERT_EQ(e.status, InterceptSearchStatus::Found) << c;
    // Brute force: the first T on a 0.2 ms grid at which plan_intercept succeeds.
    auto feasible = [&](double T) {
      InterceptInput in;
      in.start = start;
      in.meeting = {wp.x + wp.belt_velocity * T, wp.y, z_m};
      in.belt_velocity = wp.belt_velocity;
      in.meeting_time = T;
      in.limits = lim;
      return plan_intercept(in).ok();
    };
    double first = -1.0;
    for (double T = 0.0; T <= 6.0; T += 2e-4)
      if (feasible(T)) {
        first = T;
        break;
      }
    ASSERT_GE(first, 0.0) << c;
    EXPECT_NEAR(e.meeting_time, first, 2e-4 + 1e-9) << c;
    EXPECT_TRUE(feasible(e.meeting_time)) << c;
    EXPECT_FALSE(feasible(e.meeting_time - 1e-6)) << c;
  }
  // Bad input names the field.
  EXPECT_EQ(earliest_intercept({}, WorkpieceTrack{0.0, 0.0, 900.0}, 0.0, lim).error.field, "workpiece.belt_velocity");
  EXPECT_EQ(earliest_intercept({}, WorkpieceTrack{}, 0.0, lim, 10.0, 0.0).error.field, "step");
}

TEST(TrackingPick, RejectsBadInput) {
  InterceptInput in;
  in.limits = limits();
  in.belt_velocity = 500.0;  // > F of x (450)
  EXPECT_EQ(plan_intercept(in).error.field, "belt_velocity");
  in.belt_velocity = 100.0;
  in.meeting.y = std::nan("");
  EXPECT_EQ(plan_intercept(in).error.field, "meeting.y");
  in.meeting.y = 0.0;
  in.limits.z.max_jerk = 0.0;
  EXPECT_EQ(plan_intercept(in).error.field.rfind("limits.z.max_jerk", 0), 0u);
  LeaveInput li;
  li.limits = limits();
  li.duration = -2.0;
  EXPECT_EQ(plan_leave(li).error.field, "duration");
}

}  // namespace
}  // namespace pickline::path
