// Validation of the blended door-path inputs: every field named, every range stated.
#include <fmt/format.h>

#include "pickline/path/blended_door_path.hpp"

namespace pickline::path {

Validation ArchHeights::validate() const {
  if (auto v = check_range("start_height", start_height, 0.0, kMaxCoordinate, "mm"); !v.ok()) return v;
  if (auto v = check_range("end_height", end_height, 0.0, kMaxCoordinate, "mm"); !v.ok()) return v;
  return Validation::valid();
}

Validation BlendedDoorInput::validate() const {
  if (auto v = limits.validate(); !v.ok()) return with_prefix("limits.", v);
  if (auto v = check_range("start.x", start.x, -kMaxCoordinate, kMaxCoordinate, "mm"); !v.ok()) return v;
  if (auto v = check_range("start.y", start.y, -kMaxCoordinate, kMaxCoordinate, "mm"); !v.ok()) return v;
  if (auto v = check_range("start.z", start.z, -kMaxCoordinate, kMaxCoordinate, "mm"); !v.ok()) return v;
  if (auto v = check_range("target_x", target_x, -kMaxCoordinate, kMaxCoordinate, "mm"); !v.ok()) return v;
  if (auto v = check_range("target_y", target_y, -kMaxCoordinate, kMaxCoordinate, "mm"); !v.ok()) return v;
  if (auto v = check_range_open_low("up_height", up_height, 0.0, kMaxCoordinate, "mm"); !v.ok()) return v;
  if (auto v = check_range_open_low("down_height", down_height, 0.0, kMaxCoordinate, "mm"); !v.ok()) return v;
  if (auto v = arch.validate(); !v.ok()) return with_prefix("arch.", v);
  if (arch.start_height > up_height)
    return Validation::invalid(
        "arch.start_height",
        fmt::format("arch.start_height must be in [0, up_height] = [0, {:g}] mm (the rise cannot pass a height "
                    "above the top), got {:g}",
                    up_height, arch.start_height));
  if (arch.end_height > down_height)
    return Validation::invalid(
        "arch.end_height",
        fmt::format("arch.end_height must be in [0, down_height] = [0, {:g}] mm (the descent cannot start its "
                    "vertical part above the top), got {:g}",
                    down_height, arch.end_height));
  return Validation::valid();
}

}  // namespace pickline::path
