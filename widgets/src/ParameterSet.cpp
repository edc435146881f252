#include "pickline/widgets/ParameterSet.h"

#include <cctype>
#include <string>
#include <utility>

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

bool fieldFromCoreName(std::string_view coreField, ParameterField* field) noexcept {
  // E and D (the prediction problem's members and the document's pointers).
  constexpr std::pair<std::string_view, ParameterField> kPositions[] = {
      {"effector.x", ParameterField::EffectorX},           {"effector.y", ParameterField::EffectorY},
      {"workpiece.x", ParameterField::WorkpieceX},         {"workpiece.y", ParameterField::WorkpieceY},
      {"/workbench/effector/x", ParameterField::EffectorX}, {"/workbench/effector/y", ParameterField::EffectorY},
      {"/workbench/workpiece/x", ParameterField::WorkpieceX}, {"/workbench/workpiece/y", ParameterField::WorkpieceY},
  };
  for (const auto& [name, f] : kPositions)
    if (coreField == name) {
      *field = f;
      return true;
    }
  // Core names look like "max_velocity (F)" or "door.vertical_limits.max_jerk (J_max)"; match the
  // snake_case words, ignoring the parenthesised symbol.
  std::string name;
  for (char c : coreField) {
    if (c == '(') break;
    name.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  }
  const auto has = [&name](std::string_view w) { return name.find(w) != std::string::npos; };
  const bool vertical = has("vertical");
  ParameterField f{};
  if (has("max_velocity") || has("velocity_limit")) {
    f = vertical ? ParameterField::VerticalMaxVelocity : ParameterField::MaxVelocity;
  } else if (has("max_acceleration") || has("acceleration_limit")) {
    f = vertical ? ParameterField::VerticalMaxAcceleration : ParameterField::MaxAcceleration;
  } else if (has("max_jerk") || has("jerk_limit")) {
    f = vertical ? ParameterField::VerticalMaxJerk : ParameterField::MaxJerk;
  } else if (has("start_velocity")) {
    f = ParameterField::StartVelocity;
  } else if (has("end_velocity")) {
    f = ParameterField::EndVelocity;
  } else if (has("conveyor") || has("belt_speed") || has("v_c")) {
    f = ParameterField::ConveyorSpeed;
  } else if (has("lift") || has("up_height") || has("l_up")) {
    f = ParameterField::LiftUp;
  } else if (has("lower") || has("down_height") || has("l_down")) {
    f = ParameterField::LiftDown;
  } else if (has("radius") || has("arc")) {
    f = ParameterField::ArcRadius;
  } else if (has("sample") || has("period")) {
    f = ParameterField::SamplePeriod;
  } else if (has("distance")) {
    f = ParameterField::Distance;
  } else {
    return false;
  }
  *field = f;
  return true;
}

}  // namespace pickline::widgets
