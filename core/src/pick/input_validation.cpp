// Validation of the prediction inputs: every field named, every range stated.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "pickline/pick/pick_area.hpp"
#include "pickline/pick/prediction_input.hpp"
#include "range_checks.hpp"
#include "result_assembly.hpp"

namespace pickline::pick {

Validation PickArea::validate() const {
  if (!detail::in_closed(base.x, -kMaxCoordinate, kMaxCoordinate))
    return check_range("base.x", base.x, -kMaxCoordinate, kMaxCoordinate, "mm");
  if (!detail::in_closed(base.y, -kMaxCoordinate, kMaxCoordinate))
    return check_range("base.y", base.y, -kMaxCoordinate, kMaxCoordinate, "mm");
  if (!detail::in_closed(r_max, 0.0, kMaxCoordinate))
    return check_range("r_max", r_max, 0.0, kMaxCoordinate, "mm");
  if (!(r_max > 0.0))
    return Validation::invalid("r_max", fmt::format("r_max must be a finite number in (0, {:g}] mm, got {:g}",
                                                    kMaxCoordinate, r_max));
  if (!detail::in_closed(r_min, 0.0, kMaxCoordinate))
    return check_range("r_min", r_min, 0.0, kMaxCoordinate, "mm");
  if (!(r_min < r_max))
    return Validation::invalid(
        "r_min",
        fmt::format("r_min must be in [0, r_max) = [0, {:g}) mm (r_min < r_max), got {:g}", r_max, r_min));
  if (!detail::in_closed(x_min, -kMaxCoordinate, kMaxCoordinate))
    return check_range("x_min", x_min, -kMaxCoordinate, kMaxCoordinate, "mm");
  if (!detail::in_closed(x_max, -kMaxCoordinate, kMaxCoordinate))
    return check_range("x_max", x_max, -kMaxCoordinate, kMaxCoordinate, "mm");
  if (!(x_max > x_min))
    return Validation::invalid(
        "x_max",
        fmt::format("x_max must be in (x_min, {:g}] = ({:g}, {:g}] mm (the pick window [x_min, x_max] "
                    "is empty), got {:g}",
                    kMaxCoordinate, x_min, kMaxCoordinate, x_max));
  if (base.x + r_max < x_min || base.x - r_max > x_max)
    return Validation::invalid(
        "x_max",
        fmt::format("x_max: the pick window [x_min, x_max] = [{:g}, {:g}] mm must overlap the workspace "
                    "[base.x - r_max, base.x + r_max] = [{:g}, {:g}] mm (the pick area is empty)",
                    x_min, x_max, base.x - r_max, base.x + r_max));
  return Validation::valid();
}

bool PickArea::contains(Point2 p) const noexcept {
  const double d = std::hypot(p.x - base.x, p.y - base.y);
  return d >= r_min && d <= r_max && p.x >= x_min && p.x <= x_max;
}

Validation PredictionInput::validate() const {
  if (auto v = detail::validate_fields(*this); !v.ok()) return v;
  // Last, as it needs every other field valid: can a level move start at E?
  return validate_level_move_start(area, arm, effector, "effector");
}

Validation detail::validate_fields(const PredictionInput& in) {
  const auto& [effector, workpiece, conveyor_velocity, up_height, down_height, blend_radius, limits, door, arch,
               area, arm] = in;
  if (auto v = limits.validate(); !v.ok()) return with_prefix("limits.", v);
  if (auto v = area.validate(); !v.ok()) return with_prefix("area.", v);
  if (arm)
    if (auto v = arm->validate(); !v.ok()) return with_prefix("arm.", v);
  if (!detail::in_closed(effector.x, -kMaxCoordinate, kMaxCoordinate))
    return check_range("effector.x", effector.x, -kMaxCoordinate, kMaxCoordinate, "mm");
  if (!detail::in_closed(effector.y, -kMaxCoordinate, kMaxCoordinate))
    return check_range("effector.y", effector.y, -kMaxCoordinate, kMaxCoordinate, "mm");
  if (!detail::in_closed(workpiece.x, -kMaxCoordinate, kMaxCoordinate))
    return check_range("workpiece.x", workpiece.x, -kMaxCoordinate, kMaxCoordinate, "mm");
  if (!detail::in_closed(workpiece.y, -kMaxCoordinate, kMaxCoordinate))
    return check_range("workpiece.y", workpiece.y, -kMaxCoordinate, kMaxCoordinate, "mm");
  if (!detail::in_closed(conveyor_velocity, kMinConveyorVelocity, kMaxConveyorVelocity))
    return check_range("conveyor_velocity", conveyor_velocity, kMinConveyorVelocity, kMaxConveyorVelocity, "mm/s");
  const double f = limits.level.max_velocity;
  if (!(conveyor_velocity < f))
    return Validation::invalid(
        "conveyor_velocity",
        fmt::format("conveyor_velocity must be in [{:g}, F) = [{:g}, {:g}) mm/s with F = limits.level.max_velocity "
                    "(with v_c >= F the robot can never catch up), got {:g}",
                    kMinConveyorVelocity, kMinConveyorVelocity, f, conveyor_velocity));
  if (!detail::in_open_low(up_height, 0.0, kMaxCoordinate))
    return check_range_open_low("up_height", up_height, 0.0, kMaxCoordinate, "mm");
  if (!detail::in_open_low(down_height, 0.0, kMaxCoordinate))
    return check_range_open_low("down_height", down_height, 0.0, kMaxCoordinate, "mm");
  if (!detail::in_closed(blend_radius, 0.0, std::min(up_height, down_height)))
    return check_range("blend_radius", blend_radius, 0.0, std::min(up_height, down_height),
                       "mm (0 to min(up_height, down_height))");
  if (door != path::DoorKind::Sequential && door != path::DoorKind::Blended)
    return Validation::invalid("door", fmt::format("door must be sequential or blended, got {}", static_cast<int>(door)));
  if (door == path::DoorKind::Blended) {
    if (!detail::in_closed(arch.start_height, 0.0, up_height))
      return check_range("arch.start_height", arch.start_height, 0.0, up_height, "mm (0 to up_height)");
    if (!detail::in_closed(arch.end_height, 0.0, down_height))
      return check_range("arch.end_height", arch.end_height, 0.0, down_height, "mm (0 to down_height)");
  }
  return Validation::valid();
}

}  // namespace pickline::pick
