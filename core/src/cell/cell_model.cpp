// The cell model: validation with JSON-pointer field names, the default cell, small helpers.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "pickline/cell/cell.hpp"
#include "pickline/cell/cell_fields.hpp"

namespace pickline::cell {

namespace {

// The table's field at `pointer` (every pointer used below is a row of cell_fields.cpp).
const CellField& field(std::string_view pointer) {
  std::size_t index = 0;
  const CellField* f = find_cell_field(pointer, &index);
  return *f;
}

std::string quantity(double value, std::string_view unit) {
  return unit.empty() ? format_value(value) : fmt::format("{} {}", format_value(value), unit);
}

// Every field against its range, lists item by item (the field table's part of validate()).
Validation validate_fields(const Cell& cell) {
  for (const CellGroup& g : cell_groups()) {
    if (g.kind != CellGroup::Kind::List) continue;
    const std::size_t n = g.size(cell);
    if (n < g.min_items || n > g.max_items)
      return Validation::invalid(FieldName{g.pointer, g.label, {}}, fmt::format("{} items", n),
                                 fmt::format("{} to {} items", g.min_items, g.max_items));
  }
  for (const CellField& f : cell_fields()) {
    std::size_t count = 1;
    for (const CellGroup& g : cell_groups()) {
      if (f.pointer.rfind(g.pointer, 0) != 0 || f.pointer.size() <= g.pointer.size() ||
          f.pointer[g.pointer.size()] != '/')
        continue;
      count = g.size(cell);  // list: its items; optional: 0 when absent
    }
    for (std::size_t i = 0; i < count; ++i)
      if (auto v = check_field(cell, f, i); !v.ok()) return v;
  }
  return Validation::valid();
}

// Whether the rectangle [x0, x1] x [y0, y1] meets the annulus r_min <= |p - c| <= r_max.
bool rectangle_meets_annulus(double x0, double x1, double y0, double y1, double cx, double cy, double r_min,
                             double r_max) noexcept {
  const double dx_near = std::max({x0 - cx, 0.0, cx - x1}), dy_near = std::max({y0 - cy, 0.0, cy - y1});
  const double dx_far = std::max(std::abs(x0 - cx), std::abs(x1 - cx));
  const double dy_far = std::max(std::abs(y0 - cy), std::abs(y1 - cy));
  // The distance to the centre takes every value between its minimum and maximum on the
  // (connected) rectangle.
  return std::hypot(dx_near, dy_near) <= r_max && std::hypot(dx_far, dy_far) >= r_min;
}

}  // namespace

std::string_view to_string(BeltDirection direction) noexcept {
  return direction == BeltDirection::PositiveX ? "+x" : "-x";
}


std::string_view to_string(SchedulingPolicy policy) noexcept {
  switch (policy) {
    case SchedulingPolicy::Fifo:
      return "fifo";
    case SchedulingPolicy::EarliestDeadline:
      return "edf";
    case SchedulingPolicy::ShortestTime:
      return "stf";
    case SchedulingPolicy::Horizon:
      return "horizon";
  }
  return "fifo";
}

Validation Cell::validate() const {
  const Cell& c = *this;
  if (auto v = validate_fields(c); !v.ok()) return v;
  if (version != kCellFormatVersion)
    return field_error(c, field("/version"), 0, fmt::format("{} (a cell in memory is of the current version)",
                                                           kCellFormatVersion));

  // Rules across members, in file order.
  for (int j = 0; j < kinematics::kJointCount; ++j) {
    const kinematics::JointRange& r = robot.joint_limits[static_cast<std::size_t>(j)];
    if (!(r.max > r.min)) {
      const CellField& lo = field(fmt::format("/robot/joint_limits/{}/min", j));
      return field_error(c, field(fmt::format("/robot/joint_limits/{}/max", j)), 0,
                         fmt::format("greater than {} ({})", lo.pointer, quantity(r.min, lo.unit)));
    }
  }
  const double min_height = std::min(heights.up_height, heights.down_height);
  if (!(heights.arc_radius <= min_height))
    return field_error(c, field("/heights/arc_radius"), 0,
                       fmt::format("a finite number in [0, min(L_up, L_down)] = [0, {}] mm", format_value(min_height)));
  // The arch heights of the blended door (only checked when it is used: a sequential cell keeps
  // any heights): in (0, top] with the pick move's top L_down and the place move's L_up above the belt.
  if (heights.door == path::DoorKind::Blended) {
    const struct {
      const char* pointer;
      double value;
      double top;
      const char* top_name;
    } arches[] = {
        {"/heights/pick_arch/start_height", heights.pick_arch.start_height, heights.down_height, "/heights/down_height"},
        {"/heights/pick_arch/end_height", heights.pick_arch.end_height, heights.down_height, "/heights/down_height"},
        {"/heights/place_arch/start_height", heights.place_arch.start_height, heights.up_height, "/heights/up_height"},
        {"/heights/place_arch/end_height", heights.place_arch.end_height, heights.up_height, "/heights/up_height"},
    };
    for (const auto& a : arches)
      if (!(a.value <= a.top))
        return field_error(c, field(a.pointer), 0,
                           fmt::format("in (0, {}] mm = (0, {}] (the move's top height; /heights/door is \"blended\")",
                                       format_value(a.top), a.top_name));
  }
  if (!(conveyor.speed < motion.max_velocity))
    return field_error(c, field("/conveyor/speed"), 0,
                       fmt::format("less than /motion/max_velocity ({} mm/s) so the robot can catch up",
                                   format_value(motion.max_velocity)));
  const bool forward = conveyor.direction == BeltDirection::PositiveX;
  if (forward && !(conveyor.entry_x <= camera.fov_x_min))
    return field_error(c, field("/conveyor/entry_x"), 0,
                       fmt::format("at most /camera/fov_x_min ({} mm) for a +x belt (upstream of the camera)",
                                   format_value(camera.fov_x_min)));
  if (!forward && !(conveyor.entry_x >= camera.fov_x_max))
    return field_error(c, field("/conveyor/entry_x"), 0,
                       fmt::format("at least /camera/fov_x_max ({} mm) for a -x belt (upstream of the camera)",
                                   format_value(camera.fov_x_max)));
  if (!(camera.fov_x_max > camera.fov_x_min))
    return field_error(c, field("/camera/fov_x_max"), 0,
                       fmt::format("greater than /camera/fov_x_min ({} mm)", format_value(camera.fov_x_min)));
  if (camera.calibration) {
    if (auto v = camera.calibration->validate(); !v.ok()) {
      // The calibration's own fields are members of /camera/calibration in the cell.
      const std::string inner = v.field;
      v.field = "/camera/calibration/" + inner;
      if (const auto at = v.message.find(inner); at != std::string::npos && !inner.empty())
        v.message.replace(at, inner.size(), v.field);
      return v;
    }
  }
  if (!(pick_window.x_max > pick_window.x_min))
    return field_error(c, field("/pick_window/x_max"), 0,
                       fmt::format("greater than /pick_window/x_min ({} mm)", format_value(pick_window.x_min)));

  // The belt surface and the travel heights must be within the Z stroke.
  const kinematics::Workspace ws = kinematics::workspace(robot);
  const double top = conveyor.surface_z + std::max(heights.up_height, heights.down_height);
  if (conveyor.surface_z < ws.z_min - 1e-9 || conveyor.surface_z > ws.z_max + 1e-9)
    return field_error(c, field("/conveyor/surface_z"), 0,
                       fmt::format("within the robot's Z range [{}, {}] mm (/robot/base/z + /robot/joint_limits/2)",
                                   format_value(ws.z_min), format_value(ws.z_max)));
  if (top > ws.z_max + 1e-9)
    return field_error(c, field(heights.up_height >= heights.down_height ? "/heights/up_height" : "/heights/down_height"),
                       0,
                       fmt::format("at most {} mm so that the travel height /conveyor/surface_z + max(L_up, L_down) "
                                   "= {} mm is within the robot's highest z {} mm",
                                   format_value(ws.z_max - conveyor.surface_z), format_value(top),
                                   format_value(ws.z_max)));

  // The pick area (window x annulus) must meet conveyor I, or no workpiece can ever be picked
  // (the same cell is refused by predict and simulate).
  const BeltSpan span = belt_span(conveyor);
  if (!rectangle_meets_annulus(pick_window.x_min, pick_window.x_max, span.y_min, span.y_max, robot.base.x,
                               robot.base.y, ws.r_min, ws.r_max))
    return Validation::invalid(
        "/pick_window",
        fmt::format("/pick_window: the pick window x in [{}, {}] mm on conveyor I (y in [{}, {}] mm) must overlap "
                    "the robot's workspace (distance {} to {} mm from the base at ({}, {}) mm): the pick area is empty",
                    format_value(pick_window.x_min), format_value(pick_window.x_max), format_value(span.y_min),
                    format_value(span.y_max), format_value(ws.r_min), format_value(ws.r_max),
                    format_value(robot.base.x), format_value(robot.base.y)));

  // The place points.
  const double z_ceiling = conveyor.surface_z + min_height - heights.arc_radius;
  for (std::size_t i = 0; i < output.place_points.size(); ++i) {
    const PlacePoint& p = output.place_points[i];
    const std::string base = fmt::format("/output/place_points/{}", i);
    // The door moves to and from the point need up/down heights >= the arc radius (and > 0).
    if (!(p.z < z_ceiling))
      return field_error(c, field(base + "/z"), i,
                         fmt::format("below /conveyor/surface_z + min(L_up, L_down) - /heights/arc_radius = {} mm",
                                     format_value(z_ceiling)));
    if (!kinematics::reachable(robot, p.x, p.y, p.z))
      return Validation::invalid(
          base, fmt::format("{} ({}, {}, {}) mm is outside the robot's workspace (joint limits)", base,
                            format_value(p.x), format_value(p.y), format_value(p.z)));
    if (!kinematics::reachable(robot, p.x, p.y, top))
      return Validation::invalid(
          base, fmt::format("{}: the travel height {} mm above it is outside the Z stroke", base, format_value(top)));
  }
  return Validation::valid();
}

Cell default_cell() { return Cell{}; }

motion::MotionLimits vertical_limits(const Cell& cell) noexcept {
  return cell.heights.vertical_limits ? *cell.heights.vertical_limits : cell.motion;
}

BeltSpan belt_span(const ConveyorIn& conveyor) noexcept {
  return {conveyor.center_y - 0.5 * conveyor.belt_width, conveyor.center_y + 0.5 * conveyor.belt_width};
}

path::DoorPathLimits door_path_limits(const Cell& cell) {
  path::DoorPathLimits limits;
  limits.level = cell.motion;
  limits.vertical = cell.heights.vertical_limits;
  return limits;
}

MoveHeights pick_move_heights(const Cell& cell, double start_z) noexcept {
  const double down = cell.heights.down_height;
  return {down + cell.conveyor.surface_z - start_z, down};
}

MoveHeights pick_move_heights(const Cell& cell, const PlacePoint& from) noexcept {
  return pick_move_heights(cell, from.z);
}

MoveHeights place_move_heights(const Cell& cell, const PlacePoint& to) noexcept {
  const double up = cell.heights.up_height;
  return {up, up + cell.conveyor.surface_z - to.z};
}

path::ArchHeights pick_move_arch(const Cell& cell, double start_z) noexcept {
  const MoveHeights h = pick_move_heights(cell, start_z);
  return {std::clamp(cell.heights.pick_arch.start_height, 0.0, std::max(h.up, 0.0)),
          std::clamp(cell.heights.pick_arch.end_height, 0.0, h.down)};
}

path::ArchHeights place_move_arch(const Cell& cell, const PlacePoint& to) noexcept {
  const MoveHeights h = place_move_heights(cell, to);
  return {std::clamp(cell.heights.place_arch.start_height, 0.0, h.up),
          std::clamp(cell.heights.place_arch.end_height, 0.0, std::max(h.down, 0.0))};
}

}  // namespace pickline::cell
