#include "CellMapping.h"

#include "pickline/kinematics/scara.hpp"

namespace pickline::gui {

widgets::ParameterSet parametersFromCell(const cell::Cell& c, const motion::ScurveInput& levelMove) {
  widgets::ParameterSet p;
  p.level = levelMove;
  p.level.limits = c.motion;
  p.separateVerticalLimits = c.heights.vertical_limits.has_value();
  p.verticalLimits = c.heights.vertical_limits.value_or(c.motion);
  p.conveyorSpeed = c.conveyor.speed;
  p.upHeight = c.heights.up_height;
  p.downHeight = c.heights.down_height;
  p.arcRadius = c.heights.arc_radius;
  p.samplePeriod = c.strategy.sample_period;
  p.pickMode = c.strategy.pick_mode;
  return p;
}

void applyParameters(const widgets::ParameterSet& p, cell::Cell& c) {
  c.motion = p.level.limits;
  if (p.separateVerticalLimits)
    c.heights.vertical_limits = p.verticalLimits;
  else
    c.heights.vertical_limits.reset();
  c.conveyor.speed = p.conveyorSpeed;
  c.heights.up_height = p.upHeight;
  c.heights.down_height = p.downHeight;
  c.heights.arc_radius = p.arcRadius;
  c.strategy.sample_period = p.samplePeriod;
  c.strategy.pick_mode = p.pickMode;
}

cell::EffectorState effectorState(const cell::Cell& c, pick::Point2 effector) {
  const double z = c.output.place_points.empty() ? c.conveyor.surface_z : c.output.place_points.front().z;
  return {{effector.x, effector.y, z}};
}

cell::WorkpieceState workpieceState(const cell::Cell& c, pick::Point2 workpiece) {
  return {{workpiece.x, workpiece.y, c.conveyor.surface_z}};
}

std::vector<widgets::ParameterPreset> presetsFromLayout(const pick::ComparisonLayout& layout,
                                                        const widgets::ParameterSet& current) {
  std::vector<widgets::ParameterPreset> out;
  for (const auto& s : layout.sets) {
    widgets::ParameterPreset preset;
    preset.name = s.name + (s.group == "table1" ? "  (Table 1)" : s.group == "table2" ? "  (Table 2)" : "");
    preset.values = current;
    preset.values.level.limits = s.limits.level;
    preset.values.separateVerticalLimits = s.limits.vertical.has_value();
    preset.values.verticalLimits = s.limits.vertical_limits();
    preset.values.conveyorSpeed = s.conveyor_velocity;
    preset.values.upHeight = s.up_height;
    preset.values.downHeight = s.down_height;
    preset.values.arcRadius = layout.blend_radius;
    // Keep the level move planable under the new limits.
    preset.values.level.start_velocity = std::min(preset.values.level.start_velocity, s.limits.level.max_velocity);
    preset.values.level.end_velocity = std::min(preset.values.level.end_velocity, s.limits.level.max_velocity);
    out.push_back(std::move(preset));
  }
  return out;
}

pick::Point2 defaultEffector(const cell::Cell& c) {
  if (!c.output.place_points.empty()) return {c.output.place_points.front().x, c.output.place_points.front().y};
  return {c.robot.base.x, c.robot.base.y + 300.0};
}

pick::Point2 defaultWorkpiece(const cell::Cell& c) {
  // Half a second of belt travel before the pick window: the robot (about a second from E) meets
  // the workpiece inside the window, so the pick time follows F, a_max and J_max. (At the camera's
  // view, 3.5 s away in the default cell, the robot always arrived first and waited at the
  // window's edge: tuning seemed to do nothing.)
  const double lead = 0.5 * c.conveyor.speed;
  const double x = c.conveyor.direction == cell::BeltDirection::PositiveX ? c.pick_window.x_min - lead
                                                                          : c.pick_window.x_max + lead;
  return {x, c.conveyor.center_y};
}

}  // namespace pickline::gui
