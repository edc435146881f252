// Blended door path (pickline/path/blended_door_path.hpp): time model against a brute-force
// schedule, degeneration to eq. (1), limits at 1 ms samples and at every segment end, clearances,
// end points, continuity, lower bound, validation, and a seeded property test.
//
// Independent expectations: the brute-force schedule plans the rise, level and descent S-curves
// with motion::plan_scurve, finds t_h0 by bisection on the rise's evaluated z, and the earliest
// descent start by bisection on "the descent has not passed the end height before the level
// motion ended"; no closed form of the blended model is used there.
// Hand values, Table 1 (a) (F 450, a 1000, J 15000), L_up = L_down = 80, h_s = h_e = 20:
//   T_up = T_down = 0.636266916354502 s, t(20 mm) = 0.232405254079655 s (phase 2 of the rise)
//   T_total(L) = max(1.272533832709004, 0.464810508159309 + T_level(L)); L* where
//   T_level = 0.807723324549695 s (part II: v = a (T/2 - a/J) = 337.195 mm/s, L* = v (a/J + v/a))
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "pickline/motion/scurve.hpp"
#include "pickline/path/blended_door_path.hpp"
#include "pickline/path/door_path.hpp"
#include "property_env.hpp"

namespace pickline::path {
namespace {

constexpr double kRel = 1e-9;

DoorPathLimits table1a() {
  DoorPathLimits l;
  l.level = {450.0, 1000.0, 15000.0};
  return l;
}

motion::ScurveProfile rest_profile(double length, const motion::MotionLimits& l) {
  motion::ScurveInput in;
  in.distance = length;
  in.limits = l;
  const auto r = motion::plan_scurve(in);
  EXPECT_TRUE(r.ok());
  return r.profile;
}

// Brute-force schedule (see the file comment).
struct BruteForce {
  double t_h0, t_h1, t_d, t_total;
};
// The level motion runs above one plane P = max(z1 + h_s, z4 + h_e), z4 = z1 + up - down.
double plane_above_start(double up, double down, double h_s, double h_e) { return std::max(h_s, h_e + up - down); }

BruteForce brute_force(double level, double up, double down, double h_s0, double h_e0, const DoorPathLimits& lim) {
  const double h_s = std::min(plane_above_start(up, down, h_s0, h_e0), up);
  const double h_e = std::clamp(std::max(h_e0, h_s0 - (up - down)), 0.0, down);
  const motion::MotionLimits& vl = lim.vertical_limits();
  const auto rise = rest_profile(up, vl);
  const auto lev = rest_profile(level, lim.level);
  const auto desc = rest_profile(down, vl);
  // t_h0: first instant z reaches h_s (z increases monotonically on the rise).
  double lo = 0.0, hi = rise.duration;
  if (h_s >= up) lo = hi;
  for (int i = 0; i < 200 && h_s < up; ++i) {
    const double mid = 0.5 * (lo + hi);
    (rise.at(mid).s < h_s ? lo : hi) = mid;
  }
  const double t_h0 = h_s <= 0.0 ? 0.0 : hi;
  const double t_h1 = t_h0 + lev.duration;
  // Earliest descent start t_d >= T_up with z(t_h1) >= target + h_e, i.e. the descent has covered
  // at most L_down - h_e by t_h1.
  auto ok = [&](double t_d) {
    return t_d >= rise.duration && desc.at(std::max(t_h1 - t_d, 0.0)).s <= down - h_e;
  };
  lo = rise.duration;
  hi = rise.duration + lev.duration + desc.duration + 1.0;
  if (h_e <= 0.0 || ok(lo)) hi = lo;  // h_e = 0: z >= z4 always holds
  for (int i = 0; i < 200 && hi > lo; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ok(mid) ? hi : lo) = mid;
  }
  // The path ends when both the descent and the level motion have ended.
  return {t_h0, t_h1, hi, std::max(hi + desc.duration, t_h1)};
}

TEST(BlendedDoorTimes, HandComputedTable1a) {
  const ArchHeights arch{20.0, 20.0};
  const BlendedDoorModel m = make_blended_door_model(80.0, 80.0, arch, table1a());
  EXPECT_NEAR(m.t_up, 0.636266916354502, 1e-12);
  EXPECT_NEAR(m.t_up_to_start, 0.23240525407965462, 1e-12);
  EXPECT_NEAR(m.t_end_to_surface, 0.23240525407965462, 1e-12);
  EXPECT_NEAR(m.t_vertical, 1.272533832709004, 1e-12);
  EXPECT_NEAR(m.t_offset, 0.46481050815930924, 1e-12);
  const double tb = 1.272533832709004 - 0.46481050815930924;
  EXPECT_NEAR(m.level_time_breakpoint, tb, 1e-12);
  const double v = 1000.0 * (0.5 * tb - 1000.0 / 15000.0);
  EXPECT_NEAR(m.level_breakpoint, v * (1000.0 / 15000.0 + v / 1000.0), 1e-9);
  // L = 500 (part III): T_level = 1.6277777777777778 s, level-bound.
  const BlendedDoorTimes t = blended_door_times(500.0, 80.0, 80.0, arch, table1a());
  EXPECT_EQ(t.regime, BlendedRegime::LevelBound);
  EXPECT_NEAR(t.t_level, 1.6277777777777778, 1e-12);
  EXPECT_NEAR(t.t_total, 0.46481050815930924 + 1.6277777777777778, 1e-12);
  EXPECT_NEAR(t.t_sequential, 2 * 0.636266916354502 + 1.6277777777777778, 1e-12);
  EXPECT_NEAR(t.t_descent_start, t.t_total - 0.636266916354502, 1e-12);
  // L = 50: vertical-bound, T = T_up + T_down.
  const BlendedDoorTimes s = blended_door_times(50.0, 80.0, 80.0, arch, table1a());
  EXPECT_EQ(s.regime, BlendedRegime::VerticalBound);
  EXPECT_NEAR(s.t_total, 1.272533832709004, 1e-12);
  EXPECT_NEAR(s.t_descent_start, 0.636266916354502, 1e-12);
}

TEST(BlendedDoorTimes, AgreesWithBruteForceSchedule) {
  const DoorPathLimits lim = table1a();
  for (double h : {0.0, 5.0, 20.0, 40.0, 70.0, 80.0}) {
    for (double level : {0.0, 1.0, 10.0, 100.0, 150.0, 250.0, 600.0}) {
      const BlendedDoorTimes t = blended_door_times(level, 80.0, 60.0, ArchHeights{h, std::min(h, 60.0)}, lim);
      const BruteForce b = brute_force(level, 80.0, 60.0, h, std::min(h, 60.0), lim);
      EXPECT_NEAR(t.t_level_start, b.t_h0, 1e-9) << h << " " << level;
      // With h_e' = 0 every descent that ends by t_h1 is admissible; the model takes the latest.
      if (t.end_height_used > 0.0) {
        EXPECT_NEAR(t.t_descent_start, b.t_d, 1e-9) << h << " " << level;
      }
      EXPECT_NEAR(t.t_total, b.t_total, 1e-9) << h << " " << level;
    }
  }
}

TEST(BlendedDoorTimes, DegeneratesToSequentialEquationOne) {
  // Start height = L_up and end height = L_down: no overlap, exactly the paper's eq. (1).
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int c = 0; c < 2000; ++c) {
    DoorPathLimits lim;
    lim.level = {400 + 300 * u(rng), 1000 + 1000 * u(rng), 15000 + 35000 * u(rng)};
    if (c % 2) lim.vertical = motion::MotionLimits{200 + 300 * u(rng), 500 + 1500 * u(rng), 5000 + 30000 * u(rng)};
    const double up = 20 + 130 * u(rng), down = 20 + 130 * u(rng), level = 800 * u(rng) * u(rng);
    const BlendedDoorTimes t = blended_door_times(level, up, down, ArchHeights{up, down}, lim);
    const DoorTimes seq = door_times(level, up, down, 0.0, lim);
    ASSERT_EQ(t.t_total, seq.t_total) << c;
    ASSERT_EQ(t.t_sequential, seq.t_total) << c;
    ASSERT_EQ(t.regime, BlendedRegime::LevelBound);
  }
}

TEST(BlendedDoorTimes, StructureAroundTheBreakpoint) {
  DoorPathLimits lim = table1a();
  lim.vertical = motion::MotionLimits{300.0, 800.0, 10000.0};
  const ArchHeights arch{25.0, 15.0};
  const BlendedDoorModel m = make_blended_door_model(90.0, 70.0, arch, lim);
  ASSERT_GT(m.level_breakpoint, 0.0);
  for (double f : {0.0, 0.2, 0.5, 0.9, 0.999}) {
    const double level = f * m.level_breakpoint;
    const BlendedDoorTimes t = blended_door_times(level, m);
    EXPECT_EQ(t.regime, BlendedRegime::VerticalBound) << f;
    EXPECT_DOUBLE_EQ(t.t_total, m.t_vertical) << f;
    EXPECT_DOUBLE_EQ(m.t_total(level), t.t_total);
  }
  for (double f : {1.001, 1.5, 3.0, 10.0}) {
    const double level = f * m.level_breakpoint;
    const BlendedDoorTimes t = blended_door_times(level, m);
    EXPECT_EQ(t.regime, BlendedRegime::LevelBound) << f;
    EXPECT_NEAR(t.t_total - motion::rest_to_rest_duration(level, lim.level), m.t_offset, 1e-12) << f;
  }
  // Continuous at L*.
  EXPECT_NEAR(m.t_total(m.level_breakpoint), m.t_vertical, 1e-12);
}

BlendedDoorInput input(double h_s = 20.0, double h_e = 20.0) {
  BlendedDoorInput in;
  in.start = {100.0, -200.0, 10.0};
  in.target_x = 400.0;
  in.target_y = 200.0;  // level distance 500
  in.up_height = 80.0;
  in.down_height = 60.0;  // target z = 30
  in.arch = {h_s, h_e};
  in.limits = table1a();
  return in;
}

// Every check that holds for every valid plan: end points, limits at 1 ms samples and at every
// segment end (both sides), continuity of position/velocity/acceleration there, consistency of
// velocity with position (central differences), clearances, and T against the time model.
void check_path(const BlendedDoorPath& p, const std::string& label) {
  const BlendedDoorInput& in = p.input;
  const motion::MotionLimits& lv = in.limits.level;
  const motion::MotionLimits& vv = in.limits.vertical_limits();
  const double z1 = in.start.z, zt = p.p4.z;
  const double top = z1 + in.up_height;
  const BlendedDoorTimes& tm = p.times;

  // End points exact.
  const BlendedSample a0 = p.at(0.0), a1 = p.at(tm.t_total);
  EXPECT_EQ(a0.x, in.start.x) << label;
  EXPECT_EQ(a0.y, in.start.y) << label;
  EXPECT_EQ(a0.z, in.start.z) << label;
  EXPECT_EQ(a1.x, in.target_x) << label;
  EXPECT_EQ(a1.y, in.target_y) << label;
  EXPECT_NEAR(a1.z, z1 + in.up_height - in.down_height, 1e-12 * std::max(1.0, std::abs(zt))) << label;
  EXPECT_NEAR(a1.speed, 0.0, 1e-9) << label;

  // The top is always reached (the descent never starts before the rise has ended).
  EXPECT_GE(tm.t_descent_start, tm.t_up) << label;
  EXPECT_NEAR(p.at(tm.t_up).z, top, 1e-9 * std::max(1.0, std::abs(top))) << label;
  // The schedule's total agrees with the closed-form model.
  EXPECT_NEAR(tm.t_total,
              blended_door_times(p.level_distance, in.up_height, in.down_height, in.arch, in.limits).t_total,
              1e-9 * tm.t_total)
      << label;

  std::vector<double> times;
  for (const BlendedSample& s : p.sample(1e-3)) times.push_back(s.t);
  const double eps = 1e-9 * std::max(1.0, tm.t_total);
  for (double e : p.segment_ends()) {
    times.push_back(e);
    times.push_back(std::max(e - eps, 0.0));
    times.push_back(std::min(e + eps, tm.t_total));
  }
  // Dense around the two clearance instants.
  for (double c : {tm.t_level_start, tm.t_level_end, tm.t_descent_start})
    for (int k = -50; k <= 50; ++k) times.push_back(std::clamp(c + k * 1e-5, 0.0, tm.t_total));

  const double lim_v = lv.max_velocity * (1 + kRel), lim_a = lv.max_acceleration * (1 + kRel),
               lim_j = lv.max_jerk * (1 + kRel);
  const double vlim_v = vv.max_velocity * (1 + kRel), vlim_a = vv.max_acceleration * (1 + kRel),
               vlim_j = vv.max_jerk * (1 + kRel);
  const double tol_z = 1e-9 * std::max({1.0, std::abs(z1), std::abs(top)});
  for (double t : times) {
    const BlendedSample s = p.at(t);
    // Per axis and along the horizontal line.
    ASSERT_LE(std::abs(s.vx), lim_v) << label << " t=" << t;
    ASSERT_LE(std::abs(s.vy), lim_v) << label << " t=" << t;
    ASSERT_LE(std::hypot(s.vx, s.vy), lim_v) << label << " t=" << t;
    ASSERT_LE(std::hypot(s.ax, s.ay), lim_a) << label << " t=" << t;
    ASSERT_LE(std::hypot(s.jx, s.jy), lim_j) << label << " t=" << t;
    ASSERT_LE(std::abs(s.ax), lim_a) << label;
    ASSERT_LE(std::abs(s.jx), lim_j) << label;
    ASSERT_LE(std::abs(s.vz), vlim_v) << label << " t=" << t;
    ASSERT_LE(std::abs(s.az), vlim_a) << label << " t=" << t;
    ASSERT_LE(std::abs(s.jz), vlim_j) << label << " t=" << t;
    // 3D norms: at most both axes at their limit at once.
    ASSERT_LE(s.speed, std::hypot(lv.max_velocity, vv.max_velocity) * (1 + kRel)) << label;
    ASSERT_LE(std::sqrt(s.ax * s.ax + s.ay * s.ay + s.az * s.az),
              std::hypot(lv.max_acceleration, vv.max_acceleration) * (1 + kRel)) << label;
    ASSERT_LE(std::sqrt(s.jx * s.jx + s.jy * s.jy + s.jz * s.jz), std::hypot(lv.max_jerk, vv.max_jerk) * (1 + kRel))
        << label;
    // z never above the top, never below the lower end.
    ASSERT_LE(s.z, top + tol_z) << label;
    ASSERT_GE(s.z, std::min(z1, zt) - tol_z) << label;
    // Clearances. (1) Once the tool has left P1 horizontally it is at or above the start height
    // (until the descent starts, and until it is over P4 if P1's plane is the higher one).
    // (2) From the start of the level motion until it is horizontally over P4 it is at or above
    // the end height over P4. Both: between P1 and P4 it is above both planes.
    const double plane = std::max(z1 + in.arch.start_height, zt + in.arch.end_height);
    if (s.level_s > 0.0 && t <= tm.t_descent_start) {
      ASSERT_GE(s.z, z1 + in.arch.start_height - tol_z) << label << " t=" << t;
    }
    if (t >= tm.t_level_start && s.level_s < p.level_distance) {
      ASSERT_GE(s.z, zt + in.arch.end_height - tol_z) << label << " t=" << t;
    }
    if (s.level_s > 0.0 && s.level_s < p.level_distance) {
      ASSERT_GE(s.z, plane - tol_z) << label << " t=" << t;
    }
  }
  // Continuity at every segment end (position, velocity, acceleration of every axis).
  for (double e : p.segment_ends()) {
    const BlendedSample l = p.at(std::max(e - 1e-10, 0.0)), r = p.at(std::min(e + 1e-10, tm.t_total));
    const double scale_v = 1e-10 * std::max(lv.max_acceleration, vv.max_acceleration) * 2 + 1e-9;
    const double scale_a = 1e-10 * std::max(lv.max_jerk, vv.max_jerk) * 2 + 1e-9;
    const double scale_p = 2e-10 * (lv.max_velocity + vv.max_velocity) + 1e-9;
    EXPECT_NEAR(l.x, r.x, scale_p) << label;
    EXPECT_NEAR(l.y, r.y, scale_p) << label;
    EXPECT_NEAR(l.z, r.z, scale_p) << label;
    EXPECT_NEAR(l.vx, r.vx, scale_v) << label << " e=" << e;
    EXPECT_NEAR(l.vy, r.vy, scale_v) << label << " e=" << e;
    EXPECT_NEAR(l.vz, r.vz, scale_v) << label << " e=" << e;
    EXPECT_NEAR(l.ax, r.ax, scale_a) << label << " e=" << e;
    EXPECT_NEAR(l.az, r.az, scale_a) << label << " e=" << e;
  }
  // Velocity is the derivative of position (central differences at 1 ms samples).
  const double h = 1e-6;
  for (const BlendedSample& s : p.sample(7e-3)) {
    if (s.t < h || s.t > tm.t_total - h) continue;
    const BlendedSample m = p.at(s.t - h), q = p.at(s.t + h);
    EXPECT_NEAR((q.x - m.x) / (2 * h), s.vx, 1e-3) << label;
    EXPECT_NEAR((q.y - m.y) / (2 * h), s.vy, 1e-3) << label;
    EXPECT_NEAR((q.z - m.z) / (2 * h), s.vz, 1e-3) << label;
    // A jerk switch inside [t - h, t + h] costs up to J h in the central difference of v.
    EXPECT_NEAR((q.vz - m.vz) / (2 * h), s.az, vv.max_jerk * h + 1e-6) << label;
    EXPECT_NEAR((q.vx - m.vx) / (2 * h), s.ax, lv.max_jerk * h + 1e-6) << label;
  }
  // Lower bound.
  EXPECT_GE(p.bound.gap, 0.0);
  EXPECT_LE(p.bound.t_lower_bound, tm.t_total + 1e-12 * tm.t_total) << label;
}

TEST(BlendedDoorPath, PlannedPathHoldsEverything) {
  for (double h : {0.0, 10.0, 20.0, 59.0}) {
    for (auto [tx, ty] : {std::pair{400.0, 200.0}, std::pair{130.0, -190.0}, std::pair{100.0, -200.0}}) {
      BlendedDoorInput in = input(h, std::min(h, 60.0));
      in.target_x = tx;
      in.target_y = ty;
      const BlendedDoorResult r = plan_blended_door_path(in);
      ASSERT_TRUE(r.ok()) << r.error.message;
      check_path(r.path, "h=" + std::to_string(h) + " tx=" + std::to_string(tx));
    }
  }
}

TEST(BlendedDoorPath, ScheduleAndPhases) {
  const BlendedDoorResult r = plan_blended_door_path(input());
  ASSERT_TRUE(r.ok());
  const BlendedDoorPath& p = r.path;
  EXPECT_DOUBLE_EQ(p.level_distance, 500.0);
  EXPECT_NEAR(p.direction_x, 0.6, 1e-15);
  EXPECT_NEAR(p.direction_y, 0.8, 1e-15);
  EXPECT_EQ(p.times.regime, BlendedRegime::LevelBound);
  // P1 at z 10, P4 at z 30: the planes are 10 + 20 = 30 and 30 + 20 = 50; the higher governs, so
  // the level motion starts when z passes 50 mm, half of the 80 mm rise: exactly T_up / 2.
  EXPECT_DOUBLE_EQ(p.times.start_height_used, 40.0);
  EXPECT_DOUBLE_EQ(p.times.end_height_used, 20.0);
  EXPECT_NEAR(p.at(p.times.t_level_start).z, 50.0, 1e-9);
  EXPECT_NEAR(p.times.t_level_start, 0.5 * 0.636266916354502, 1e-12);
  // The level motion ends exactly when z passes 50 mm on the way down.
  EXPECT_NEAR(p.at(p.times.t_level_end).z, 50.0, 1e-9);
  EXPECT_EQ(p.at(0.1).level, LevelPhase::Waiting);
  EXPECT_EQ(p.at(0.1).vertical, VerticalPhase::Rising);
  EXPECT_EQ(p.at(0.33).level, LevelPhase::Moving);
  EXPECT_EQ(p.at(p.times.t_up + 0.01).vertical, VerticalPhase::AtTop);
  EXPECT_EQ(p.at(p.times.t_total - 0.01).vertical, VerticalPhase::Descending);
  EXPECT_EQ(p.at(p.times.t_total - 0.01).level, LevelPhase::Arrived);
  // Blended vs sequential: with h = 20 of 80 / 60 the overlap saves T_up + T_down - t_offset.
  const DoorTimes seq = door_times(500.0, 80.0, 60.0, 0.0, table1a());
  EXPECT_NEAR(seq.t_total - p.times.t_total, (seq.t_up - p.times.t_level_start) +
                                                 (seq.t_down - p.times.t_end_to_surface), 1e-12);
  // Samples at 1 ms end exactly at P4.
  const auto samples = p.sample(1e-3);
  EXPECT_DOUBLE_EQ(samples.front().t, 0.0);
  EXPECT_DOUBLE_EQ(samples.back().t, p.times.t_total);
  EXPECT_EQ(samples.back().x, 400.0);
  EXPECT_EQ(samples.back().y, 200.0);
  EXPECT_NEAR(samples.back().z, 30.0, 1e-12);
  EXPECT_TRUE(p.sample(0.0).empty());
  EXPECT_TRUE(p.sample(std::nan("")).empty());
}

TEST(BlendedDoorPath, LowerBoundIsAttainedWhenLevelBound) {
  // h_s = h_e = 20 lie on the full-throttle part of the rise / descent (phase 2 ends at 23.98 mm),
  // so the level-bound construction is the shortest possible: gap 0.
  BlendedDoorInput in = input(20.0, 20.0);
  in.down_height = 80.0;  // P1 and P4 level
  const BlendedDoorResult r = plan_blended_door_path(in);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.path.times.regime, BlendedRegime::LevelBound);
  EXPECT_NEAR(r.path.bound.gap, 0.0, 1e-12);
  EXPECT_NEAR(r.path.bound.t_lower_bound, r.path.times.t_total, 1e-12);
  // Vertical-bound (short level move): the gap is the cost of resting at the top, twice
  // T_up - t_apex for L_up = L_down = 80: 2 (0.636266916354502 - 0.6035834409047262).
  const BlendedDoorBound b = blended_door_lower_bound(30.0, 80.0, 80.0, ArchHeights{20.0, 20.0}, table1a());
  EXPECT_NEAR(b.gap, 2 * (0.636266916354502 - 0.6035834409047262), 1e-9);
  EXPECT_NEAR(b.t_lower_bound, 2 * 0.6035834409047262, 1e-9);
}

TEST(BlendedDoorPath, VerticalOnlyMove) {
  BlendedDoorInput in = input();
  in.target_x = in.start.x;
  in.target_y = in.start.y;
  const BlendedDoorResult r = plan_blended_door_path(in);
  ASSERT_TRUE(r.ok()) << r.error.message;
  EXPECT_EQ(r.path.times.t_level, 0.0);
  EXPECT_EQ(r.path.times.regime, BlendedRegime::VerticalBound);
  EXPECT_NEAR(r.path.times.t_total, r.path.times.t_up + r.path.times.t_down, 1e-15);
  check_path(r.path, "vertical only");
}

TEST(BlendedDoorPath, RejectsBadInput) {
  BlendedDoorInput in = input();
  in.arch.start_height = 81.0;  // above L_up
  BlendedDoorResult r = plan_blended_door_path(in);
  EXPECT_EQ(r.status, BlendedDoorStatus::InvalidInput);
  EXPECT_EQ(r.error.field, "arch.start_height");
  EXPECT_NE(r.error.message.find("[0, 80]"), std::string::npos) << r.error.message;
  EXPECT_NE(r.error.message.find("81"), std::string::npos) << r.error.message;
  in = input();
  in.arch.end_height = 61.0;  // above L_down
  EXPECT_EQ(plan_blended_door_path(in).error.field, "arch.end_height");
  in = input();
  in.arch.start_height = -1.0;
  EXPECT_EQ(plan_blended_door_path(in).error.field, "arch.start_height");
  in = input();
  in.arch.end_height = std::nan("");
  EXPECT_EQ(plan_blended_door_path(in).error.field, "arch.end_height");
  in = input();
  in.up_height = 0.0;
  EXPECT_EQ(plan_blended_door_path(in).error.field, "up_height");
  in = input();
  in.limits.vertical = motion::MotionLimits{450.0, 1000.0, -5.0};
  EXPECT_EQ(plan_blended_door_path(in).error.field.rfind("limits.vertical.max_jerk", 0), 0u);
  in = input();
  in.target_y = std::numeric_limits<double>::infinity();
  EXPECT_EQ(plan_blended_door_path(in).error.field, "target_y");
}

TEST(BlendedDoorPathProperty, RandomMoves) {
  std::mt19937_64 rng(testing::property_seed());
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::size_t cases = testing::property_cases(1500);
  std::size_t vertical_bound = 0, level_bound = 0, gap_zero = 0;
  for (std::size_t c = 0; c < cases; ++c) {
    BlendedDoorInput in;
    in.limits.level = {400 + 300 * u(rng), 1000 + 1000 * u(rng), 15000 + 35000 * u(rng)};
    if (c % 3 == 0)
      in.limits.vertical = motion::MotionLimits{150 + 400 * u(rng), 500 + 2000 * u(rng), 5000 + 40000 * u(rng)};
    in.start = {-400 + 800 * u(rng), -400 + 800 * u(rng), -50 + 100 * u(rng)};
    const double level = c % 7 == 0 ? 0.0 : 700 * u(rng) * u(rng);
    const double ang = 2 * std::numbers::pi * u(rng);
    in.target_x = in.start.x + level * std::cos(ang);
    in.target_y = in.start.y + level * std::sin(ang);
    in.up_height = 10 + 150 * u(rng);
    in.down_height = 10 + 150 * u(rng);
    in.arch.start_height = c % 11 == 0 ? in.up_height : in.up_height * u(rng);
    in.arch.end_height = c % 13 == 0 ? 0.0 : in.down_height * u(rng);
    if (c % 4 == 1) {  // the common cell: P1 and P4 level, low arch heights
      in.down_height = in.up_height;
      in.arch = {0.3 * in.up_height * u(rng), 0.3 * in.up_height * u(rng)};
    }
    const BlendedDoorResult r = plan_blended_door_path(in);
    ASSERT_TRUE(r.ok()) << r.error.message;
    const BlendedDoorPath& p = r.path;
    const std::string label = "case " + std::to_string(c);
    check_path(p, label);
    if (HasFatalFailure()) return;
    const BruteForce b = brute_force(p.level_distance, in.up_height, in.down_height, in.arch.start_height,
                                     in.arch.end_height, in.limits);
    ASSERT_NEAR(p.times.t_total, b.t_total, 1e-9 * std::max(1.0, b.t_total))
        << label << " L=" << p.level_distance << " up=" << in.up_height << " down=" << in.down_height
        << " hs=" << in.arch.start_height << " he=" << in.arch.end_height << " t_h0=" << b.t_h0 << "/"
        << p.times.t_level_start << " t_d=" << b.t_d << "/" << p.times.t_descent_start;
    ASSERT_NEAR(p.times.t_level_start, b.t_h0, 1e-9) << label;
    // Never slower than the sequential door path.
    ASSERT_LE(p.times.t_total, p.times.t_sequential + 1e-12) << label;
    (p.times.regime == BlendedRegime::VerticalBound ? vertical_bound : level_bound)++;
    // Shortest possible (gap 0) when level-bound and both heights lie on the full-throttle part
    // of their S-curve (up to the end of the constant-acceleration segment t2).
    if (p.times.regime == BlendedRegime::LevelBound && p.times.start_height_used <= p.rise.boundaries[2].s &&
        p.times.end_height_used <= p.descent.boundaries[2].s) {
      ASSERT_LE(p.bound.gap, 1e-12 * p.times.t_total) << label;
      ++gap_zero;
    }
  }
  if (cases >= 300) {
    EXPECT_GT(vertical_bound, cases / 20);
    EXPECT_GT(level_bound, cases / 20);
    EXPECT_GT(gap_zero, cases / 100);
  }
}

}  // namespace
}  // namespace pickline::path
