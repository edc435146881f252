// Door-path geometry (paper Figure 3): corners P2, P3, arc end points P5..P8, the arc-length
// parameterisation, and planning of the three S-curves of eq. (1) along it.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "pickline/path/door_path.hpp"

namespace pickline::path {

namespace {

Point3 add(Point3 a, double s, Point3 d) { return {a.x + s * d.x, a.y + s * d.y, a.z + s * d.z}; }

// Horizontal unit direction from start to target; +X when they coincide (any direction works).
Point3 level_direction(const DoorPathInput& in, double level) {
  if (level > 0.0) return {(in.target_x - in.start.x) / level, (in.target_y - in.start.y) / level, 0.0};
  return {1.0, 0.0, 0.0};
}

motion::ScurveProfile plan_segment(double length, const motion::MotionLimits& limits) {
  motion::ScurveInput in;
  in.distance = length;
  in.limits = limits;
  motion::PlanResult r = motion::plan_scurve(in);
  if (r.ok()) return r.profile;
  motion::ScurveProfile empty;  // only for length 0 if the planner refused it: zero duration
  empty.input = in;
  return empty;
}

}  // namespace

DoorPathResult plan_door_path(const DoorPathInput& input) {
  DoorPathResult result;
  if (auto v = input.validate(); !v.ok()) {
    result.status = DoorPathStatus::InvalidInput;
    result.error = std::move(v);
    return result;
  }
  DoorPath& p = result.path;
  p.input = input;
  p.level_distance = std::hypot(input.target_x - input.start.x, input.target_y - input.start.y);
  p.times = door_times(p.level_distance, input.up_height, input.down_height, input.blend_radius, input.limits);
  const double r = p.times.blend_radius;
  p.blend_radius = r;
  const Point3 up{0.0, 0.0, 1.0};
  const Point3 dir = level_direction(input, p.level_distance);
  p.p1 = input.start;
  p.p2 = add(p.p1, input.up_height, up);
  p.p3 = {input.target_x, input.target_y, p.p2.z};
  p.p4 = {input.target_x, input.target_y, p.p2.z - input.down_height};
  p.p5 = add(p.p2, -r, up);
  p.p6 = add(p.p2, r, dir);
  p.p7 = add(p.p3, -r, dir);
  p.p8 = add(p.p3, -r, up);
  p.length = p.times.up_length + p.times.level_length + p.times.down_length;

  const motion::MotionLimits& vertical = input.limits.vertical_limits();
  p.up_profile = plan_segment(p.times.up_length, vertical);
  p.level_profile = plan_segment(p.times.level_length, input.limits.level);
  p.down_profile = plan_segment(p.times.down_length, vertical);
  // The profile durations are the authoritative segment times (they agree with the closed form
  // of door_times to rounding; tests check it).
  p.times.t_up = p.up_profile.duration;
  p.times.t_level = p.level_profile.duration;
  p.times.t_down = p.down_profile.duration;
  p.times.t_total = p.times.t_up + p.times.t_level + p.times.t_down;
  result.status = DoorPathStatus::Ok;
  return result;
}

DoorSegment DoorPath::segment_at_length(double s) const noexcept {
  const double arc = 0.5 * std::numbers::pi * blend_radius;
  const double a = times.up_length;
  const double b = a + arc;
  const double c = b + (level_distance - 2.0 * blend_radius);
  const double d = c + arc;
  if (s < a) return DoorSegment::Up;
  if (s < b) return DoorSegment::UpArc;
  if (s < c) return DoorSegment::Level;
  if (s < d) return DoorSegment::DownArc;
  return DoorSegment::Down;
}

Point3 DoorPath::point_at_length(double s) const noexcept {
  s = std::clamp(s, 0.0, length);
  const double r = blend_radius;
  const double arc = 0.5 * std::numbers::pi * r;
  const Point3 up{0.0, 0.0, 1.0};
  const Point3 dir = level_direction(input, level_distance);
  const double straight = std::max(level_distance - 2.0 * r, 0.0);
  const double s_a = times.up_length;
  const double s_b = s_a + arc;
  const double s_c = s_b + straight;
  const double s_d = s_c + arc;
  if (s <= s_a) return add(p1, s, up);
  if (s <= s_b) {
    // Arc 1, centre C1 = P6 - r up; angle 0 at P5, pi/2 at P6.
    const double th = (s - s_a) / r;
    const Point3 c1 = add(p6, -r, up);
    return add(add(c1, -r * std::cos(th), dir), r * std::sin(th), up);
  }
  if (s <= s_c) return add(p6, s - s_b, dir);
  if (s <= s_d) {
    // Arc 2, centre C2 = P7 - r up; angle 0 at P7, pi/2 at P8.
    const double th = (s - s_c) / r;
    const Point3 c2 = add(p7, -r, up);
    return add(add(c2, r * std::sin(th), dir), r * std::cos(th), up);
  }
  return add(p8, -(s - s_d), up);
}

DoorPathInput door_move_input(const Point3& start, double target_x, double target_y, double up_height,
                              double down_height, double blend_radius, const DoorPathLimits& limits) {
  DoorPathInput d;
  d.start = start;
  d.target_x = target_x;
  d.target_y = target_y;
  d.up_height = up_height;
  d.down_height = down_height;
  d.blend_radius = blend_radius;
  d.shrink_blend_to_fit = true;
  d.limits = limits;
  return d;
}

}  // namespace pickline::path
