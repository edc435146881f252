// Frame conversions of the camera side: board <-> belt (the board's pose, a mirror) and
// belt <-> cell (conveyor I's entry, centre line and direction). frames.hpp defines the frames.
#include <cmath>
#include <numbers>

#include "pickline/camera/frames.hpp"
#include "pickline/cell/cell.hpp"

namespace pickline::camera {

double wrap_angle(double angle) noexcept {
  const double two_pi = 2.0 * std::numbers::pi;
  double a = std::fmod(angle + std::numbers::pi, two_pi);
  if (a < 0.0) a += two_pi;
  return a - std::numbers::pi;
}

// Board axes in the belt frame: ex = (cos a, sin a), ey = (sin a, -cos a) (ex turned by -90 deg),
// so p_belt = origin + x * ex + y * ey.
BeltPoint board_to_belt(const BoardPose& pose, BoardPoint p) noexcept {
  const double c = std::cos(pose.angle), s = std::sin(pose.angle);
  return {pose.x + p.x * c + p.y * s, pose.y + p.x * s - p.y * c};
}

BoardPoint belt_to_board(const BoardPose& pose, BeltPoint p) noexcept {
  const double c = std::cos(pose.angle), s = std::sin(pose.angle);
  const double dx = p.x - pose.x, dy = p.y - pose.y;
  return {dx * c + dy * s, dx * s - dy * c};
}

double board_to_belt_angle(const BoardPose& pose, double board_angle) noexcept {
  // direction (cos b, sin b) in the board maps to cos b * ex + sin b * ey = (cos(a - b), sin(a - b)).
  return wrap_angle(pose.angle - board_angle);
}

CellPoint belt_to_cell(const cell::ConveyorIn& conveyor, BeltPoint p) noexcept {
  const double dir = conveyor.direction == cell::BeltDirection::PositiveX ? 1.0 : -1.0;
  return {conveyor.entry_x + dir * p.x, conveyor.center_y + dir * p.y};
}

BeltPoint cell_to_belt(const cell::ConveyorIn& conveyor, CellPoint p) noexcept {
  const double dir = conveyor.direction == cell::BeltDirection::PositiveX ? 1.0 : -1.0;
  return {dir * (p.x - conveyor.entry_x), dir * (p.y - conveyor.center_y)};
}

double belt_to_cell_angle(const cell::ConveyorIn& conveyor, double belt_angle) noexcept {
  return conveyor.direction == cell::BeltDirection::PositiveX ? wrap_angle(belt_angle)
                                                               : wrap_angle(belt_angle + std::numbers::pi);
}

}  // namespace pickline::camera
