// Step 3 of the blended door path: a lower bound on the duration of any admissible motion and
// the gap of the construction to it (docs/blended-door-path.md, section 3, proves each term).
//
// The constraints are the model's: the level motion only above the plane P (heights h_s', h_e').
//   level chain:   the level motion cannot start before z has risen h_s' (no motion from rest
//                  covers h_s' faster than full throttle), takes at least T_level(L) (projection
//                  onto P1P4 is a rest-to-rest 1D move), and after it z must still descend h_e'
//                  and stop (time reversal: full throttle again):
//                    T >= t_ft(h_s') + T_level(L) + t_ft(h_e')
//   vertical apex: z must reach the top (its maximum: v = 0 there, acceleration free) and come
//                  back to rest at P4:
//                    T >= t_apex(L_up) + t_apex(L_down)
// The construction attains the level chain whenever it is level-bound and h_s, h_e lie on the
// full-throttle part of the rise and the descent (gap 0, the shortest possible); when it is
// vertical-bound the gap is the cost of resting at the top (a = 0 there).
#include <algorithm>

#include "pickline/motion/rest_to_rest_timing.hpp"
#include "pickline/path/blended_door_path.hpp"

namespace pickline::path {

BlendedDoorBound blended_door_lower_bound(double level_distance, double up_height, double down_height,
                                          const ArchHeights& arch, const DoorPathLimits& limits) noexcept {
  BlendedDoorBound b;
  const double up = std::max(up_height, 0.0);
  const double down = std::max(down_height, 0.0);
  // The constraint is the common plane P of the model (heights h_s', h_e').
  const BlendedDoorModel m = make_blended_door_model(up, down, arch, limits);
  const double h_s = m.start_height_used;
  const double h_e = m.end_height_used;
  const motion::MotionLimits& vertical = limits.vertical_limits();
  b.t_free_to_start = motion::full_throttle_time(h_s, vertical);
  b.t_free_from_end = motion::full_throttle_time(h_e, vertical);
  b.t_level = motion::rest_to_rest_duration(std::max(level_distance, 0.0), limits.level);
  b.level_chain = b.t_free_to_start + b.t_level + b.t_free_from_end;
  b.t_apex_up = motion::apex_arrival_time(up, vertical);
  b.t_apex_down = motion::apex_arrival_time(down, vertical);
  b.vertical_apex = b.t_apex_up + b.t_apex_down;
  b.t_lower_bound = std::max(b.level_chain, b.vertical_apex);
  b.t_blended = blended_door_times(level_distance, m).t_total;
  b.gap = std::max(b.t_blended - b.t_lower_bound, 0.0);
  return b;
}

}  // namespace pickline::path
