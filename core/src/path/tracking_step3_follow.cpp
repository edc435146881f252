// Tracking pick, step 3: following the workpiece. x moves at exactly v_c (zero acceleration and
// jerk, so it joins the intercept's end and the leave's start smoothly); z descends, rests for the
// grip and lifts, each a rest-to-rest S-curve of core/motion.
#include <algorithm>
#include <cmath>

#include "tracking_internal.hpp"

namespace pickline::path {

Validation FollowInput::validate() const {
  if (auto v = with_prefix("z_limits.", z_limits.validate()); !v.ok()) return v;
  if (auto v = check_point("meeting", meeting); !v.ok()) return v;
  if (auto v = check_range("belt_velocity", belt_velocity, -motion::kMaxVelocityLimit, motion::kMaxVelocityLimit, "mm/s");
      !v.ok())
    return v;
  if (auto v = check_range("descent", descent, 0.0, kMaxCoordinate, "mm"); !v.ok()) return v;
  if (auto v = check_range("grip_time", grip_time, 0.0, 1.0e3, "s"); !v.ok()) return v;
  if (auto v = check_range("lift", lift, 0.0, kMaxCoordinate, "mm"); !v.ok()) return v;
  return Validation::valid();
}

namespace {
motion::ScurveProfile rest_profile(double length, const motion::MotionLimits& l) {
  motion::ScurveInput in;
  in.distance = length;
  in.limits = l;
  motion::PlanResult r = motion::plan_scurve(in);
  return r.profile;  // always Ok for a validated length >= 0 from rest
}
}  // namespace

FollowResult plan_follow(const FollowInput& input) {
  FollowResult r;
  if (auto v = input.validate(); !v.ok()) {
    r.error = std::move(v);
    return r;
  }
  FollowSegment& s = r.segment;
  s.input = input;
  s.descent_profile = rest_profile(input.descent, input.z_limits);
  s.lift_profile = rest_profile(input.lift, input.z_limits);
  s.t_grip_start = s.descent_profile.duration;
  s.t_grip_end = s.t_grip_start + input.grip_time;
  s.duration = s.t_grip_end + s.lift_profile.duration;
  r.status = motion::SyncStatus::Ok;
  return r;
}

TrackingSample FollowSegment::at(double t) const noexcept {
  t = std::clamp(t, 0.0, duration);
  TrackingSample s;
  s.t = t;
  s.x = input.meeting.x + input.belt_velocity * t;
  s.vx = input.belt_velocity;
  s.y = input.meeting.y;
  if (t < t_grip_start) {
    const motion::ProfileState st = descent_profile.at(t);
    s.z = input.meeting.z - st.s;
    s.vz = -st.v;
    s.az = -st.a;
    s.jz = -st.j;
  } else if (t < t_grip_end || lift_profile.duration <= 0.0) {
    s.z = input.meeting.z - input.descent;
  } else {
    const motion::ProfileState st = lift_profile.at(t - t_grip_end);
    s.z = input.meeting.z - input.descent + st.s;
    s.vz = st.v;
    s.az = st.a;
    s.jz = t - t_grip_end < lift_profile.duration ? st.j : 0.0;
  }
  return s;
}

std::vector<TrackingSample> FollowSegment::sample(double period) const {
  return sample_piece(duration, period, [this](double t) { return at(t); });
}

}  // namespace pickline::path
