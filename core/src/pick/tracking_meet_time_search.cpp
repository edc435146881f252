// Tracking pick in prediction: the search for the earliest meet time at which rise -> intercept ->
// follow -> leave exists within the limits, the pick area and the joint limits
// (pickline/pick/tracking_prediction.hpp; docs/tracking-pick.md, section 7).
#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "pickline/pick/tracking_prediction.hpp"

namespace pickline::pick {

namespace {

constexpr double kMaxCoord = 1.0e6;
//! Most 1 ms samples of one plan's joint check (a wait of ~1000 s at 1 ms).
constexpr double kMaxPlanSamples = 1.0e6;
//! Bisection tolerance of the meet time after a joint failure [s].
constexpr double kMeetTolerance = 1e-6;

// The problem fixed for every candidate meet time.
struct Context {
  const TrackingPickInput* in{nullptr};
  path::TrackingLimits limits;
  motion::MotionLimits z_limits;
  motion::ScurveProfile rise;
  double t_up{0.0};
  double approach_z{0.0};
  double grip_z{0.0};
  double lift_z{0.0};
  double follow_duration{0.0};
  double q4{0.0};
};

// Eq. (5)/(7): the time of a velocity change by dv with a = 0 at both ends.
double change_time(double dv, const motion::MotionLimits& l) noexcept {
  dv = std::abs(dv);
  const double a = l.max_acceleration, j = l.max_jerk;
  return dv <= a * a / j ? 2.0 * std::sqrt(dv / j) : a / j + dv / a;
}

struct Candidate {
  bool kinematic{false};  // intercept, follow and leave planned
  bool feasible{false};   // and the joint check passed (or no robot)
  TrackingPickPlan plan;
};

Candidate build(const Context& c, double meet_time) {
  const TrackingPickInput& in = *c.in;
  const PredictionInput& p = in.problem;
  const double v_c = p.conveyor_velocity;
  Candidate out;
  TrackingPickPlan& plan = out.plan;
  plan.start = p.effector;
  plan.q4 = c.q4;
  plan.rise = c.rise;
  plan.approach_z = c.approach_z;
  plan.grip_z = c.grip_z;
  plan.lift_z = c.lift_z;
  plan.meet_time = meet_time;
  plan.meeting = {p.workpiece.x + v_c * meet_time, p.workpiece.y};

  path::InterceptInput ii;
  ii.start = {p.effector.x, p.effector.y, c.approach_z};
  ii.meeting = {plan.meeting.x, plan.meeting.y, c.approach_z};
  ii.belt_velocity = v_c;
  ii.meeting_time = meet_time - c.t_up;
  ii.limits = c.limits;
  path::TrackingResult intercept = path::plan_intercept(ii);
  if (!intercept.ok()) return out;
  plan.intercept = std::move(intercept.move);

  path::FollowInput fi;
  fi.meeting = ii.meeting;
  fi.belt_velocity = v_c;
  fi.descent = p.down_height;
  fi.grip_time = in.grip_time;
  fi.lift = in.lift_height;
  fi.z_limits = c.z_limits;
  path::FollowResult follow = path::plan_follow(fi);
  if (!follow.ok()) return out;
  plan.follow = std::move(follow.segment);
  plan.grip_start = meet_time + plan.follow.t_grip_start;
  plan.grip_end = meet_time + plan.follow.t_grip_end;
  plan.leave_start = meet_time + plan.follow.duration;
  plan.grip_point = {p.workpiece.x + v_c * plan.grip_start, p.workpiece.y};

  path::LeaveInput li;
  li.start = {plan.meeting.x + v_c * plan.follow.duration, plan.meeting.y, c.lift_z};
  li.belt_velocity = v_c;
  if (in.leave_target) {
    li.target = {in.leave_target->x, in.leave_target->y, c.lift_z};
  } else {
    const double brake = 0.5 * v_c * change_time(v_c, c.limits.x);  // eq. (6)
    li.target = {li.start.x + brake, li.start.y, c.lift_z};
  }
  li.limits = c.limits;
  path::TrackingResult leave = path::plan_leave(li);
  if (!leave.ok()) return out;
  plan.leave = std::move(leave.move);
  plan.duration = plan.leave_start + plan.leave.duration;
  out.kinematic = true;

  if (!in.robot) {
    out.feasible = true;
    return out;
  }
  if (plan.duration / in.sample_period > kMaxPlanSamples) return out;
  kinematics::FeasibilityOptions opt;
  opt.rotation_mode = kinematics::RotationMode::Joint;
  opt.start_joints = in.start_joints;
  plan.joints = kinematics::check_joint_feasibility(*in.robot, plan.sample(in.sample_period), opt);
  out.feasible = plan.joints.feasible();
  return out;
}

TrackingPickPlan failed(TrackingPickStatus status) {
  TrackingPickPlan plan;
  plan.status = status;
  return plan;
}

}  // namespace

std::string_view to_string(TrackingPickStatus status) noexcept {
  switch (status) {
    case TrackingPickStatus::Planned: return "planned";
    case TrackingPickStatus::InvalidInput: return "invalid input";
    case TrackingPickStatus::NoIntersection: return "path misses the pick area";
    case TrackingPickStatus::AlreadyPassed: return "workpiece has left the pick area";
    case TrackingPickStatus::TooLate: return "robot cannot meet the workpiece before it leaves the pick area";
    case TrackingPickStatus::JointLimit: return "every meeting in time breaks a joint limit";
  }
  return "unknown";
}

path::TrackingLimits tracking_limits(const PredictionInput& problem, bool hold_norm) noexcept {
  return path::TrackingLimits::from_door_limits(problem.limits, hold_norm);
}

Validation TrackingPickInput::validate() const {
  if (auto v = with_prefix("problem.", problem.validate()); !v.ok()) return v;
  if (auto v = check_range("effector_z", effector_z, -kMaxCoord, kMaxCoord, "mm"); !v.ok()) return v;
  if (auto v = check_range("lift_height", lift_height, 0.0, kMaxCoord, "mm"); !v.ok()) return v;
  if (auto v = check_range("grip_time", grip_time, 0.0, 10.0, "s"); !v.ok()) return v;
  if (leave_target) {
    if (auto v = check_range("leave_target.x", leave_target->x, -kMaxCoord, kMaxCoord, "mm"); !v.ok()) return v;
    if (auto v = check_range("leave_target.y", leave_target->y, -kMaxCoord, kMaxCoord, "mm"); !v.ok()) return v;
  }
  if (robot) {
    if (auto v = with_prefix("robot.", robot->validate()); !v.ok()) return v;
  }
  if (start_joints) {
    for (int k = 0; k < kinematics::kJointCount; ++k)
      if (!std::isfinite((*start_joints)[k]))
        return Validation::invalid(fmt::format("start_joints[{}]", k),
                                   fmt::format("start_joints[{}] must be a finite number, got {}", k,
                                               format_value((*start_joints)[k])));
  }
  if (auto v = check_range("sample_period", sample_period, 1e-4, 0.1, "s"); !v.ok()) return v;
  if (auto v = check_range("scan_step", scan_step, 1e-4, 1.0, "s"); !v.ok()) return v;
  const double fx = tracking_limits(problem, hold_norm).x.max_velocity;
  if (!(problem.conveyor_velocity < fx))
    return Validation::invalid(
        "problem.conveyor_velocity",
        fmt::format("problem.conveyor_velocity: v_c must be below the x axis' F = {} mm/s of the tracking pick{}, got {}",
                    format_value(fx), hold_norm ? " (level F / sqrt(2): hold_norm)" : "",
                    format_value(problem.conveyor_velocity)));
  return Validation::valid();
}

path::TrackingSample TrackingPickPlan::at(double t) const noexcept {
  t = std::clamp(t, 0.0, duration);
  path::TrackingSample s;
  const double t_up = rise.duration;
  if (t < t_up) {
    const motion::ProfileState r = rise.at(t);
    s.x = start.x;
    s.y = start.y;
    s.z = approach_z - rise.input.distance + r.s;
    s.vz = r.v;
    s.az = r.a;
    s.jz = r.j;
  } else if (t < meet_time) {
    s = intercept.at(t - t_up);
  } else if (t < leave_start) {
    s = follow.at(t - meet_time);
  } else {
    s = leave.at(t - leave_start);
  }
  s.t = t;
  return s;
}

kinematics::SampledTrajectory TrackingPickPlan::sample(double period) const {
  kinematics::SampledTrajectory out;
  if (!(period >= 1e-5 && period <= 0.1) || !(duration / period <= kMaxPlanSamples)) return out;
  const auto n = static_cast<std::size_t>(std::floor(duration / period));
  out.reserve(n + 2);
  for (std::size_t i = 0; i <= n; ++i) {
    const path::TrackingSample s = at(static_cast<double>(i) * period);
    out.push_back({static_cast<double>(i) * period, s.x, s.y, s.z, q4});
  }
  // The exact end, unless the grid already ends there (or a quarter period before it).
  if (duration - out.back().t > 0.25 * period) {
    const path::TrackingSample s = at(duration);
    out.push_back({duration, s.x, s.y, s.z, q4});
  }
  return out;
}

TrackingPickPlan plan_tracking_pick(const TrackingPickInput& input) {
  if (auto v = input.validate(); !v.ok()) {
    TrackingPickPlan plan;
    plan.error = std::move(v);
    return plan;
  }
  const PredictionInput& p = input.problem;
  const double v_c = p.conveyor_velocity;
  Context c;
  c.in = &input;
  c.limits = tracking_limits(p, input.hold_norm);
  c.z_limits = p.limits.vertical_limits();
  c.approach_z = input.effector_z + p.up_height;
  c.grip_z = c.approach_z - p.down_height;
  c.lift_z = c.grip_z + input.lift_height;
  {
    motion::ScurveInput r;
    r.distance = p.up_height;
    r.limits = c.z_limits;
    c.rise = motion::plan_scurve(r).profile;  // rest to rest, L > 0: always planned
    c.t_up = c.rise.duration;
  }
  {
    path::FollowInput f;
    f.descent = p.down_height;
    f.grip_time = input.grip_time;
    f.lift = input.lift_height;
    f.z_limits = c.z_limits;
    c.follow_duration = path::plan_follow(f).segment.duration;
  }
  if (input.start_joints) {
    c.q4 = (*input.start_joints)[3];
  } else if (input.robot) {
    c.q4 = std::clamp(0.0, input.robot->joint_limits[3].min, input.robot->joint_limits[3].max);
  }

  const AreaStretches stretches = area_stretches(p.area, p.workpiece.y);
  if (stretches.empty()) return failed(TrackingPickStatus::NoIntersection);
  // Meet-time window of each stretch: meeting at or after its entry, follow ending at or before its exit.
  struct Window {
    double lo, hi;
  };
  std::array<Window, 2> windows{};
  double last_hi = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < stretches.count; ++k) {
    const AreaStretch& s = stretches.items[k];
    windows[k] = {(s.x_begin - p.workpiece.x) / v_c, (s.x_end - v_c * c.follow_duration - p.workpiece.x) / v_c};
    if (windows[k].lo <= windows[k].hi) last_hi = std::max(last_hi, windows[k].hi);
  }
  if (!(last_hi >= 0.0)) return failed(TrackingPickStatus::AlreadyPassed);
  if (last_hi < c.t_up) return failed(TrackingPickStatus::TooLate);

  // (a) the limits alone: the earliest intercept of the workpiece after the rise.
  const path::WorkpieceTrack track{p.workpiece.x + v_c * c.t_up, p.workpiece.y, v_c};
  const path::Point3 e_top{p.effector.x, p.effector.y, c.approach_z};
  const path::EarliestIntercept ei =
      path::earliest_intercept(e_top, track, c.approach_z, c.limits, last_hi - c.t_up, 1e-3);
  if (ei.status != path::InterceptSearchStatus::Found) return failed(TrackingPickStatus::TooLate);
  const double t_kin = c.t_up + ei.meeting_time;

  bool kinematic_in_time = false;
  int candidates = 0;
  auto finish = [&](Candidate&& cand, std::size_t k, bool at_entry) {
    TrackingPickPlan plan = std::move(cand.plan);
    plan.status = TrackingPickStatus::Planned;
    plan.earliest_meet = t_kin;
    plan.stretch = static_cast<int>(k);
    plan.at_entry = at_entry;
    plan.candidates = candidates;
    return plan;
  };
  for (std::size_t k = 0; k < stretches.count; ++k) {
    const Window w = windows[k];
    const double t0 = std::max(w.lo, t_kin);
    if (!(t0 <= w.hi)) continue;
    // (b) + (c): scan the window from its earliest time; refine after a failure.
    double prev = std::numeric_limits<double>::quiet_NaN();
    for (double t = t0;; t += input.scan_step) {
      const double tm = std::min(t, w.hi);
      Candidate cand = build(c, tm);
      ++candidates;
      kinematic_in_time = kinematic_in_time || cand.kinematic;
      if (cand.feasible) {
        if (std::isnan(prev)) return finish(std::move(cand), k, w.lo > t_kin);
        double lo = prev, hi = tm;
        while (hi - lo > kMeetTolerance) {
          const double mid = 0.5 * (lo + hi);
          Candidate m = build(c, mid);
          ++candidates;
          if (m.feasible) {
            hi = mid;
            cand = std::move(m);
          } else {
            lo = mid;
          }
        }
        return finish(std::move(cand), k, false);
      }
      prev = tm;
      if (tm >= w.hi) break;
    }
  }
  return failed(kinematic_in_time ? TrackingPickStatus::JointLimit : TrackingPickStatus::TooLate);
}

}  // namespace pickline::pick

namespace pickline::pick {

std::string_view to_string(PickMode mode) noexcept { return mode == PickMode::Tracking ? "tracking" : "static"; }

std::optional<PickMode> pick_mode_from_string(std::string_view name) noexcept {
  if (name == "static") return PickMode::Static;
  if (name == "tracking") return PickMode::Tracking;
  return std::nullopt;
}

}  // namespace pickline::pick
