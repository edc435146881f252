#include "pickline/widgets/ParameterSet.h"

#include <string>

namespace pickline::widgets {

double fieldValue(const ParameterSet& s, ParameterField f) noexcept {
  switch (f) {
    case ParameterField::MaxVelocity: return s.level.limits.max_velocity;
    case ParameterField::MaxAcceleration: return s.level.limits.max_acceleration;
    case ParameterField::MaxJerk: return s.level.limits.max_jerk;
    case ParameterField::StartVelocity: return s.level.start_velocity;
    case ParameterField::EndVelocity: return s.level.end_velocity;
    case ParameterField::Distance: return s.level.distance;
    case ParameterField::ConveyorSpeed: return s.conveyorSpeed;
    case ParameterField::LiftUp: return s.upHeight;
    case ParameterField::LiftDown: return s.downHeight;
    case ParameterField::ArcRadius: return s.arcRadius;
    case ParameterField::SamplePeriod: return s.samplePeriod;
    case ParameterField::VerticalMaxVelocity: return s.verticalLimits.max_velocity;
    case ParameterField::VerticalMaxAcceleration: return s.verticalLimits.max_acceleration;
    case ParameterField::VerticalMaxJerk: return s.verticalLimits.max_jerk;
    case ParameterField::EffectorX: return s.effector.x;
    case ParameterField::EffectorY: return s.effector.y;
    case ParameterField::WorkpieceX: return s.workpiece.x;
    case ParameterField::WorkpieceY: return s.workpiece.y;
  }
  return 0.0;
}

void setFieldValue(ParameterSet& s, ParameterField f, double v) noexcept {
  switch (f) {
    case ParameterField::MaxVelocity: s.level.limits.max_velocity = v; break;
    case ParameterField::MaxAcceleration: s.level.limits.max_acceleration = v; break;
    case ParameterField::MaxJerk: s.level.limits.max_jerk = v; break;
    case ParameterField::StartVelocity: s.level.start_velocity = v; break;
    case ParameterField::EndVelocity: s.level.end_velocity = v; break;
    case ParameterField::Distance: s.level.distance = v; break;
    case ParameterField::ConveyorSpeed: s.conveyorSpeed = v; break;
    case ParameterField::LiftUp: s.upHeight = v; break;
    case ParameterField::LiftDown: s.downHeight = v; break;
    case ParameterField::ArcRadius: s.arcRadius = v; break;
    case ParameterField::SamplePeriod: s.samplePeriod = v; break;
    case ParameterField::VerticalMaxVelocity: s.verticalLimits.max_velocity = v; break;
    case ParameterField::VerticalMaxAcceleration: s.verticalLimits.max_acceleration = v; break;
    case ParameterField::VerticalMaxJerk: s.verticalLimits.max_jerk = v; break;
    case ParameterField::EffectorX: s.effector.x = v; break;
    case ParameterField::EffectorY: s.effector.y = v; break;
    case ParameterField::WorkpieceX: s.workpiece.x = v; break;
    case ParameterField::WorkpieceY: s.workpiece.y = v; break;
  }
}

namespace {
// Core field names of the values the panel edits: the cell's JSON pointers, and the members of
// the level move (motion::ScurveInput) and of the plot sampling. Exact names only: a pointer not
// listed (e.g. /robot/joint_max_velocity/2) belongs to no panel field.
struct CoreField {
  std::string_view name;
  ParameterField field;
};
constexpr CoreField kCoreFields[] = {
    {"/motion/max_velocity", ParameterField::MaxVelocity},
    {"/motion/max_acceleration", ParameterField::MaxAcceleration},
    {"/motion/max_jerk", ParameterField::MaxJerk},
    {"/heights/vertical_limits/max_velocity", ParameterField::VerticalMaxVelocity},
    {"/heights/vertical_limits/max_acceleration", ParameterField::VerticalMaxAcceleration},
    {"/heights/vertical_limits/max_jerk", ParameterField::VerticalMaxJerk},
    {"/conveyor/speed", ParameterField::ConveyorSpeed},
    // The tracking pick's input (pick::TrackingPickInput::validate): v_c against the x axis' F.
    {"problem.conveyor_velocity", ParameterField::ConveyorSpeed},
    {"lift_height", ParameterField::LiftUp},
    {"/heights/up_height", ParameterField::LiftUp},
    {"/heights/down_height", ParameterField::LiftDown},
    {"/heights/arc_radius", ParameterField::ArcRadius},
    {"/strategy/sample_period", ParameterField::SamplePeriod},
    {"max_velocity", ParameterField::MaxVelocity},
    {"max_acceleration", ParameterField::MaxAcceleration},
    {"max_jerk", ParameterField::MaxJerk},
    {"start_velocity", ParameterField::StartVelocity},
    {"end_velocity", ParameterField::EndVelocity},
    {"distance", ParameterField::Distance},
    {"sample_period", ParameterField::SamplePeriod},
    // E and D: the pick problem's state (cell::validate_pick_problem) and the document's pointers.
    {"effector.x", ParameterField::EffectorX},
    {"effector.y", ParameterField::EffectorY},
    {"workpiece.x", ParameterField::WorkpieceX},
    {"workpiece.y", ParameterField::WorkpieceY},
    {"/workbench/effector/x", ParameterField::EffectorX},
    {"/workbench/effector/y", ParameterField::EffectorY},
    {"/workbench/workpiece/x", ParameterField::WorkpieceX},
    {"/workbench/workpiece/y", ParameterField::WorkpieceY},
    {"/workbench/level_move/distance", ParameterField::Distance},
    {"/workbench/level_move/start_velocity", ParameterField::StartVelocity},
    {"/workbench/level_move/end_velocity", ParameterField::EndVelocity},
};
}  // namespace

bool fieldFromCoreName(std::string_view coreField, ParameterField* field) noexcept {
  for (const CoreField& f : kCoreFields)
    if (f.name == coreField) {
      *field = f.field;
      return true;
    }
  return false;
}

}  // namespace pickline::widgets
