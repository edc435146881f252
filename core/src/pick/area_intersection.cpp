// Intersection of a workpiece path (the line y = y_d) with the pick area: the chord of the outer
// workspace circle, minus the chord of the inner circle, clipped to the conveyor window.
#include <algorithm>
#include <cmath>

#include "pickline/pick/pick_area.hpp"

namespace pickline::pick {

AreaStretches area_stretches(const PickArea& area, double y) noexcept {
  AreaStretches out;
  const double dy = y - area.base.y;
  if (!(std::abs(dy) <= area.r_max)) return out;
  const double w_out = std::sqrt(std::max(area.r_max * area.r_max - dy * dy, 0.0));
  const double lo = std::max(area.base.x - w_out, area.x_min);
  const double hi = std::min(area.base.x + w_out, area.x_max);
  if (!(lo <= hi)) return out;
  auto push = [&](double a, double b) {
    if (a <= b && out.count < out.items.size()) out.items[out.count++] = {a, b};
  };
  if (std::abs(dy) < area.r_min) {
    const double w_in = std::sqrt(std::max(area.r_min * area.r_min - dy * dy, 0.0));
    push(lo, std::min(hi, area.base.x - w_in));
    push(std::max(lo, area.base.x + w_in), hi);
  } else {
    push(lo, hi);
  }
  return out;
}

}  // namespace pickline::pick
