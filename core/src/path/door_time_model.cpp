// The door path's time model, paper eq. (1): T_total = T_up + T_level + T_down, each a
// rest-to-rest S-curve along the path's arc length.
//
// Where the arcs go (paper Figure 3: T_up is the time of P1P5, T_level of P5P8, T_down of P8P4):
// the arc P5P6 is the first part of the level move and the arc P7P8 its last part, so
//   P1P5 = L_up - r,  P5P8 = (L_level - 2r) + 2 * (pi r / 2) = L_level + (pi - 2) r,  P8P4 = L_down - r.
// With r = 0 the three moves are exactly "up L_up", "level L_level", "down L_down". A radius
// larger than min(L_up, L_down, L_level / 2) does not fit the corners and is shrunk to that
// (prediction needs T_total for every level distance, including ones shorter than 2r).
#include <algorithm>
#include <numbers>

#include "pickline/motion/rest_to_rest.hpp"
#include "pickline/path/door_path.hpp"

namespace pickline::path {

DoorTimes door_times(double level_distance, double up_height, double down_height, double blend_radius,
                     const DoorPathLimits& limits) noexcept {
  DoorTimes t;
  const double level = std::max(level_distance, 0.0);
  const double r = std::clamp(blend_radius, 0.0, std::min({up_height, down_height, 0.5 * level}));
  t.blend_radius = r;
  t.up_length = std::max(up_height - r, 0.0);
  t.down_length = std::max(down_height - r, 0.0);
  t.level_length = level + (std::numbers::pi - 2.0) * r;
  const motion::RestToRestLaw vertical(limits.vertical_limits());
  t.t_up = vertical.duration(t.up_length);
  t.t_level = motion::RestToRestLaw(limits.level).duration(t.level_length);
  t.t_down = vertical.duration(t.down_length);
  t.t_total = t.t_up + t.t_level + t.t_down;
  return t;
}

}  // namespace pickline::path
