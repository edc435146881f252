// Step 1 of the blended door path: its time model (docs/blended-door-path.md, section 2).
//
// Heights: the level motion runs above one plane P = max(z1 + h_s, z4 + h_e); the schedule uses
// h_s' = P - z1 and h_e' = P - z4 (equal to h_s, h_e when P1 and P4 are level and h_s = h_e).
//
// z rises with the rest-to-rest S-curve of L_up (duration T_up); the level S-curve of L (duration
// T_level, eq. (5)-(9)) starts when z passes the start height h_s, at t_up_to_start; the descent
// (rest-to-rest S-curve of L_down, duration T_down) starts at t_d and passes the end height h_e
// above the target t_end_to_surface before its end. The level motion must end before z drops
// below h_e, and the descent may not start before the top is reached:
//   t_d + (T_down - t_end_to_surface) >= t_up_to_start + T_level,   t_d >= T_up.
// The earliest t_d is the larger of the two, so
//   T_total = t_d + T_down = max(T_up + T_down, t_up_to_start + T_level + t_end_to_surface).
// Only T_level depends on L: T_total = T_level(L) + t_offset for T_level >= T_up + T_down - t_offset
// (level-bound) and the constant T_up + T_down below (vertical-bound). The breakpoint distance
// L* is the inverse of the rest-to-rest duration there (closed form).
// By the point symmetry of a rest-to-rest profile, the descent's time from h_e above the target
// to the target equals the time a rise of L_down takes to reach h_e.
// With h_s = L_up and h_e = L_down: t_up_to_start = T_up, t_end_to_surface = T_down and the
// model is eq. (1): T_up + T_level + T_down, summed in the same order, so bit for bit equal.
#include <algorithm>
#include <cmath>

#include "pickline/motion/rest_to_rest_timing.hpp"
#include "pickline/path/blended_door_path.hpp"

namespace pickline::path {

BlendedDoorModel make_blended_door_model(double up_height, double down_height, const ArchHeights& arch,
                                         const DoorPathLimits& limits) noexcept {
  BlendedDoorModel m;
  const double up = std::max(up_height, 0.0);
  const double down = std::max(down_height, 0.0);
  // One clearance plane for the whole level motion: P = max(z1 + h_s, z4 + h_e), z4 - z1 = up - down.
  const double h_s0 = std::clamp(arch.start_height, 0.0, up);
  const double h_e0 = std::clamp(arch.end_height, 0.0, down);
  const double h_s = std::clamp(std::max(h_s0, h_e0 + (up - down)), 0.0, up);
  const double h_e = std::clamp(std::max(h_e0, h_s0 - (up - down)), 0.0, down);
  m.start_height_used = h_s;
  m.end_height_used = h_e;
  const motion::MotionLimits& vertical = limits.vertical_limits();
  m.level = limits.level;
  m.t_up = motion::rest_to_rest_duration(up, vertical);
  m.t_down = motion::rest_to_rest_duration(down, vertical);
  m.t_up_to_start = motion::rest_to_rest_time_at_position(up, h_s, vertical);
  m.t_end_to_surface = motion::rest_to_rest_time_at_position(down, h_e, vertical);
  m.t_vertical = m.t_up + m.t_down;
  m.t_offset = m.t_up_to_start + m.t_end_to_surface;
  m.level_time_breakpoint = std::max(m.t_vertical - m.t_offset, 0.0);
  m.level_breakpoint = motion::rest_to_rest_distance(m.level_time_breakpoint, limits.level);
  return m;
}

double BlendedDoorModel::t_total(double level_distance) const noexcept {
  const double t_level = motion::rest_to_rest_duration(std::max(level_distance, 0.0), level);
  return std::max(t_vertical, (t_up_to_start + t_level) + t_end_to_surface);
}

BlendedDoorTimes blended_door_times(double level_distance, const BlendedDoorModel& m) noexcept {
  BlendedDoorTimes t;
  t.start_height_used = m.start_height_used;
  t.end_height_used = m.end_height_used;
  t.t_up = m.t_up;
  t.t_down = m.t_down;
  t.t_up_to_start = m.t_up_to_start;
  t.t_end_to_surface = m.t_end_to_surface;
  t.t_offset = m.t_offset;
  t.level_breakpoint = m.level_breakpoint;
  t.t_level = motion::rest_to_rest_duration(std::max(level_distance, 0.0), m.level);
  t.t_level_start = m.t_up_to_start;
  t.t_level_end = m.t_up_to_start + t.t_level;
  const double level_chain = t.t_level_end + m.t_end_to_surface;
  t.regime = level_chain >= m.t_vertical ? BlendedRegime::LevelBound : BlendedRegime::VerticalBound;
  t.t_total = std::max(m.t_vertical, level_chain);
  t.t_descent_start = std::max(m.t_up, t.t_total - m.t_down);
  t.t_sequential = m.t_up + t.t_level + m.t_down;
  return t;
}

BlendedDoorTimes blended_door_times(double level_distance, double up_height, double down_height,
                                    const ArchHeights& arch, const DoorPathLimits& limits) noexcept {
  return blended_door_times(level_distance, make_blended_door_model(up_height, down_height, arch, limits));
}

const char* to_string(DoorKind kind) noexcept {
  return kind == DoorKind::Blended ? "blended" : "sequential";
}

std::optional<DoorKind> door_kind_from_string(std::string_view name) noexcept {
  if (name == "sequential") return DoorKind::Sequential;
  if (name == "blended") return DoorKind::Blended;
  return std::nullopt;
}

const char* to_string(BlendedRegime regime) noexcept {
  return regime == BlendedRegime::VerticalBound ? "vertical-bound" : "level-bound";
}

}  // namespace pickline::path
