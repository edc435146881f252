#pragma once
//! \file The numbers an engineer edits in the workbench, as core structs (no Qt types).
//!
//! The widgets show and emit this aggregate; the app layer plans from it. Units are the core's
//! (mm, s, mm/s, mm/s^2, mm/s^3); the UI never converts.

#include "pickline/motion/scurve.hpp"
#include "pickline/pick/prediction_input.hpp"
#include "pickline/pick/tracking_prediction.hpp"

#include <array>
#include <string>
#include <string_view>

namespace pickline::widgets {

//! Everything the parameters panel edits.
struct ParameterSet {
  motion::ScurveInput level;              //!< level move: L, v_s, v_e and F, a_max, J_max
  bool separateVerticalLimits{false};     //!< false: the up/down moves use the level limits
  motion::MotionLimits verticalLimits;    //!< limits of the up/down moves when separate [mm/s, mm/s^2, mm/s^3]
  double conveyorSpeed{100.0};            //!< v_c, belt speed along +X [mm/s]
  double upHeight{80.0};                    //!< L_up, height of the up move [mm]
  double downHeight{80.0};                  //!< L_down, height of the down move [mm]
  double arcRadius{0.0};                  //!< r, corner arc radius of the door path [mm]
  double samplePeriod{0.001};             //!< T_s, sampling period for plots and CSV [s]
  pick::Point2 effector;                  //!< E, the effector's position, cell frame [mm]
  pick::Point2 workpiece;                 //!< D, the workpiece's position, cell frame [mm]
  //! How the robot picks (the cell's /strategy/pick_mode): the paper's static pick at the end of
  //! the door path, or the tracking pick (meet, follow, leave: pick::plan_tracking_pick).
  pick::PickMode pickMode{pick::PickMode::Static};

  //! The limits in effect for the up/down moves.
  [[nodiscard]] const motion::MotionLimits& effectiveVerticalLimits() const noexcept {
    return separateVerticalLimits ? verticalLimits : level.limits;
  }
  bool operator==(const ParameterSet&) const = default;
};

//! One editable number of a ParameterSet (the panel's rows, the undo commands' merge key).
enum class ParameterField {
  MaxVelocity,
  MaxAcceleration,
  MaxJerk,
  StartVelocity,
  EndVelocity,
  Distance,
  ConveyorSpeed,
  LiftUp,
  LiftDown,
  ArcRadius,
  SamplePeriod,
  VerticalMaxVelocity,
  VerticalMaxAcceleration,
  VerticalMaxJerk,
  EffectorX,
  EffectorY,
  WorkpieceX,
  WorkpieceY,
};

inline constexpr int kParameterFieldCount = 18;

//! Value of one field [its unit].
[[nodiscard]] double fieldValue(const ParameterSet& set, ParameterField field) noexcept;
//! Sets one field [its unit].
void setFieldValue(ParameterSet& set, ParameterField field, double value) noexcept;

//! The field a core Validation::field names, by a table of exact names: the cell's JSON pointers
//! ("/motion/max_velocity", "/heights/vertical_limits/max_jerk", ...) and the level move's
//! members ("start_velocity", "distance", "sample_period"). False for any other field.
[[nodiscard]] bool fieldFromCoreName(std::string_view coreField, ParameterField* field) noexcept;

//! A named parameter set (the paper's Table 1 (a)-(e), Table 2, a file's values).
struct ParameterPreset {
  std::string name;    //!< shown in the preset list, e.g. "Table 1 (a)"
  ParameterSet values; //!< what choosing it sets
};

}  // namespace pickline::widgets
