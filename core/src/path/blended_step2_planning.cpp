// Step 2 of the blended door path: geometry, the three S-curves and their schedule.
//
// The rise (z: P1.z -> top, L_up), the level move (along P1P4, L) and the descent (z: top -> P4.z,
// L_down) are each the time-optimal rest-to-rest S-curve of core/motion (plan_scurve). Their
// start times come from the time model of step 1 (t_h0 = t_up_to_start), with the profile
// durations as the authoritative segment times, exactly as DoorPath does for eq. (1):
//   t_h1 = t_h0 + T_level,  t_d = max(T_up, t_h1 - (T_down - t_end_to_surface)),  T = t_d + T_down.
#include <algorithm>
#include <cmath>

#include "pickline/path/blended_door_path.hpp"

namespace pickline::path {

namespace {

motion::ScurveProfile plan_rest_to_rest(double length, const motion::MotionLimits& limits) {
  motion::ScurveInput in;
  in.distance = std::max(length, 0.0);
  in.limits = limits;
  motion::PlanResult r = motion::plan_scurve(in);
  if (r.ok()) return r.profile;
  motion::ScurveProfile empty;  // unreachable for valid input (L >= 0 is always feasible from rest)
  empty.input = in;
  return empty;
}

}  // namespace

BlendedDoorResult plan_blended_door_path(const BlendedDoorInput& input) {
  BlendedDoorResult result;
  if (auto v = input.validate(); !v.ok()) {
    result.status = BlendedDoorStatus::InvalidInput;
    result.error = std::move(v);
    return result;
  }
  BlendedDoorPath& p = result.path;
  p.input = input;
  p.p1 = input.start;
  p.top_z = input.start.z + input.up_height;
  p.p4 = {input.target_x, input.target_y, p.top_z - input.down_height};
  const double dx = input.target_x - input.start.x;
  const double dy = input.target_y - input.start.y;
  p.level_distance = std::hypot(dx, dy);
  if (p.level_distance > 0.0) {
    p.direction_x = dx / p.level_distance;
    p.direction_y = dy / p.level_distance;
  }
  const BlendedDoorModel model =
      make_blended_door_model(input.up_height, input.down_height, input.arch, input.limits);
  p.times = blended_door_times(p.level_distance, model);

  const motion::MotionLimits& vertical = input.limits.vertical_limits();
  p.rise = plan_rest_to_rest(input.up_height, vertical);
  p.level = plan_rest_to_rest(p.level_distance, input.limits.level);
  p.descent = plan_rest_to_rest(input.down_height, vertical);

  BlendedDoorTimes& t = p.times;
  t.t_up = p.rise.duration;
  t.t_level = p.level.duration;
  t.t_down = p.descent.duration;
  t.t_level_start = std::min(model.t_up_to_start, t.t_up);
  t.t_level_end = t.t_level_start + t.t_level;
  const double descent_to_end_height = std::max(t.t_down - model.t_end_to_surface, 0.0);
  t.t_descent_start = std::max(t.t_up, t.t_level_end - descent_to_end_height);
  t.t_total = t.t_descent_start + t.t_down;
  t.t_sequential = t.t_up + t.t_level + t.t_down;

  p.bound = blended_door_lower_bound(p.level_distance, input.up_height, input.down_height, input.arch,
                                     input.limits);
  p.bound.t_blended = t.t_total;
  p.bound.gap = std::max(t.t_total - p.bound.t_lower_bound, 0.0);
  result.status = BlendedDoorStatus::Ok;
  return result;
}

}  // namespace pickline::path
