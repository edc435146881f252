// Validation of the door-path inputs: every field named, every range stated.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "pickline/path/door_path.hpp"

namespace pickline::path {


Validation DoorPathLimits::validate() const {
  if (auto v = with_prefix("level.", level.validate()); !v.ok()) return v;
  if (vertical) {
    if (auto v = with_prefix("vertical.", vertical->validate()); !v.ok()) return v;
  }
  return Validation::valid();
}

Validation DoorPathInput::validate() const {
  if (auto v = limits.validate(); !v.ok()) return with_prefix("limits.", v);
  if (auto v = check_range("start.x", start.x, -kMaxCoordinate, kMaxCoordinate, "mm"); !v.ok()) return v;
  if (auto v = check_range("start.y", start.y, -kMaxCoordinate, kMaxCoordinate, "mm"); !v.ok()) return v;
  if (auto v = check_range("start.z", start.z, -kMaxCoordinate, kMaxCoordinate, "mm"); !v.ok()) return v;
  if (auto v = check_range("target_x", target_x, -kMaxCoordinate, kMaxCoordinate, "mm"); !v.ok()) return v;
  if (auto v = check_range("target_y", target_y, -kMaxCoordinate, kMaxCoordinate, "mm"); !v.ok()) return v;
  if (auto v = check_range_open_low("up_height", up_height, 0.0, kMaxCoordinate, "mm"); !v.ok()) return v;
  if (auto v = check_range_open_low("down_height", down_height, 0.0, kMaxCoordinate, "mm"); !v.ok())
    return v;
  if (auto v = check_range("blend_radius", blend_radius, 0.0, kMaxCoordinate, "mm"); !v.ok()) return v;
  if (!shrink_blend_to_fit) {
    const double level = std::hypot(target_x - start.x, target_y - start.y);
    const double r_max = std::min({up_height, down_height, 0.5 * level});
    if (blend_radius > r_max)
      return Validation::invalid(
          "blend_radius",
          fmt::format("blend_radius must be in [0, min(up_height, down_height, level distance / 2)] = "
                      "[0, {:g}] mm, got {:g}",
                      r_max, blend_radius));
  }
  return Validation::valid();
}

}  // namespace pickline::path
