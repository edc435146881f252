#pragma once
//! \file The workbench's numbers <-> the cell model, and the state (E, D) of the one pick
//! mapping (cell/pick_problem.hpp). E and D are cell-frame points in the GUI.

#include "pickline/cell/cell.hpp"
#include "pickline/cell/pick_problem.hpp"
#include "pickline/pick/comparison_study.hpp"
#include "pickline/pick/prediction_input.hpp"
#include "pickline/widgets/ParameterSet.h"

#include <vector>

namespace pickline::gui {

//! The panel's numbers for `cell`; the level move (L, v_s, v_e) is not part of a cell and comes
//! from `levelMove`.
[[nodiscard]] widgets::ParameterSet parametersFromCell(const cell::Cell& cell, const motion::ScurveInput& levelMove);

//! Writes the panel's numbers into `cell` (limits, heights, arc, vertical limits, v_c, T_s, pick mode).
void applyParameters(const widgets::ParameterSet& parameters, cell::Cell& cell);

//! The effector state of E = (x, y) [mm, cell frame]: at the height of the first place point (where
//! the simulation's robot starts), so the pick move's heights are the simulation's.
[[nodiscard]] cell::EffectorState effectorState(const cell::Cell& cell, pick::Point2 effector);
//! The workpiece state of D = (x, y) [mm, cell frame] on conveyor I.
[[nodiscard]] cell::WorkpieceState workpieceState(const cell::Cell& cell, pick::Point2 workpiece);

//! Presets from the comparison layout's parameter sets (Table 1, Table 2), each applied on top of
//! `current` (fields a set does not give keep their current values).
[[nodiscard]] std::vector<widgets::ParameterPreset> presetsFromLayout(const pick::ComparisonLayout& layout,
                                                                      const widgets::ParameterSet& current);

//! Default positions [mm, cell frame]: E at the first place point, D on the belt's centre line half a second of
//! belt travel (0.5 s x v_c) upstream of the pick window, so that the robot meets it inside the
//! window without waiting and the limits decide the pick time [mm].
[[nodiscard]] pick::Point2 defaultEffector(const cell::Cell& cell);
[[nodiscard]] pick::Point2 defaultWorkpiece(const cell::Cell& cell);

}  // namespace pickline::gui
