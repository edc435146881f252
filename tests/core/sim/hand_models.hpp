#pragma once
// Closed forms the simulation tests compare with, written from their derivations, not from the
// code under test: the rest-to-rest 7-segment S-curve time, the door-path time of eq. (1), the
// SCARA's forward kinematics and a workpiece's position on the belt.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "pickline/cell/cell.hpp"

namespace pickline::testing::hand {

// Time [s] of the time-optimal rest-to-rest S-curve over L [mm] with F, a, J.
// With tau = a/J and v_a = a^2/J (the velocity gained while the acceleration ramps to a and back):
//  - no constant acceleration, no cruise (part I): four jerk phases of length t, peak velocity
//    J t^2, each half covers J t^3, so L = 2 J t^3 and T = 4 t = 4 cbrt(L / 2J). This holds while
//    J t <= a and J t^2 <= F, i.e. L <= 2 a^3 / J^2 (F >= v_a) or L <= 2 F sqrt(F / J) (F < v_a).
//  - constant acceleration, no cruise (part II, F >= v_a): peak v, each half lasts v/a + tau and
//    covers v (v/a + tau) / 2, so L = v^2/a + v a/J, v = (-v_a + sqrt(v_a^2 + 4 a L)) / 2 and
//    T = 2 (v/a + tau); up to L = F (F/a + tau) (R3).
//  - cruise (part III): T = L/F + F/a + tau (F >= v_a), T = L/F + 2 sqrt(F/J) (F < v_a).
inline double rest_to_rest(double L, double F, double a, double J) {
  if (L <= 0.0) return 0.0;
  const double va = a * a / J;
  if (F >= va) {
    if (L <= 2.0 * a * a * a / (J * J)) return 4.0 * std::cbrt(L / (2.0 * J));
    if (L <= F * (F / a + a / J)) {
      const double v = 0.5 * (-va + std::sqrt(va * va + 4.0 * a * L));
      return 2.0 * (v / a + a / J);
    }
    return L / F + F / a + a / J;
  }
  if (L <= 2.0 * F * std::sqrt(F / J)) return 4.0 * std::cbrt(L / (2.0 * J));
  return L / F + 2.0 * std::sqrt(F / J);
}

inline double rest_to_rest(double L, const motion::MotionLimits& l) {
  return rest_to_rest(L, l.max_velocity, l.max_acceleration, l.max_jerk);
}

// Segment times of eq. (1) with corner arcs: r_eff = min(r, L_up, L_down, L_level / 2); the rise
// covers L_up - r_eff, the level segment L_level + (pi - 2) r_eff (two quarter arcs replace 2 r of
// straight path), the descent L_down - r_eff.
struct DoorTimes {
  double up{0.0}, level{0.0}, down{0.0};
  [[nodiscard]] double total() const { return up + level + down; }
};

inline DoorTimes door_times(double level_distance, double up, double down, double r,
                            const motion::MotionLimits& level, const motion::MotionLimits& vertical) {
  const double re = std::min({r, up, down, level_distance / 2.0});
  return {rest_to_rest(up - re, vertical), rest_to_rest(level_distance + (std::numbers::pi - 2.0) * re, level),
          rest_to_rest(down - re, vertical)};
}

// Door times of the pick move (place point `from` -> belt point (x, y)) and of the place move
// (belt point -> place point `to`) of a cell, with its unscaled limits (cell.hpp: the pick move
// rises by L_down + surface - from.z and descends L_down; the place move rises L_up and descends
// L_up + surface - to.z).
inline DoorTimes pick_move_times(const cell::Cell& c, const cell::PlacePoint& from, double x, double y) {
  const auto vertical = c.heights.vertical_limits ? *c.heights.vertical_limits : c.motion;
  const double up = c.heights.down_height + c.conveyor.surface_z - from.z;
  return door_times(std::hypot(x - from.x, y - from.y), up, c.heights.down_height, c.heights.arc_radius,
                    c.motion, vertical);
}

inline DoorTimes place_move_times(const cell::Cell& c, double x, double y, const cell::PlacePoint& to) {
  const auto vertical = c.heights.vertical_limits ? *c.heights.vertical_limits : c.motion;
  const double down = c.heights.up_height + c.conveyor.surface_z - to.z;
  return door_times(std::hypot(x - to.x, y - to.y), c.heights.up_height, down, c.heights.arc_radius, c.motion,
                    vertical);
}

// Forward kinematics of the SCARA in the cell frame (docs/simulation.md section 1).
struct Point {
  double x{0.0}, y{0.0}, z{0.0};
};
inline Point forward(const kinematics::ScaraParameters& r, double q1, double q2, double q3) {
  const double a1 = r.link_lengths[0];
  const double a2 = r.link_lengths[1];
  const double xb = a1 * std::cos(q1) + a2 * std::cos(q1 + q2);
  const double yb = a1 * std::sin(q1) + a2 * std::sin(q1 + q2);
  const double c = std::cos(r.base.yaw);
  const double s = std::sin(r.base.yaw);
  return {r.base.x + c * xb - s * yb, r.base.y + s * xb + c * yb, r.base.z + q3};
}

// Centre of a workpiece on conveyor I at time t: it passed entry_x at `arrival` and moves at v_c
// along +x or -x.
inline Point on_belt(const cell::ConveyorIn& b, double arrival, double y, double t) {
  const double dir = b.direction == cell::BeltDirection::PositiveX ? 1.0 : -1.0;
  return {b.entry_x + dir * b.speed * (t - arrival), y, b.surface_z};
}

}  // namespace pickline::testing::hand
