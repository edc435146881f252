#pragma once
// Private: turning a pick position into a PredictionResult (shared by the three methods).
#include "door_model.hpp"
#include "level_move_model.hpp"
#include "pickline/pick/prediction.hpp"

namespace pickline::pick::detail {

//! find_critical_points with already built models (saves rebuilding them). `level` = nullptr:
//! without the level-move rule (the pick stretches are the area stretches).
CriticalPoints find_critical_points(const PredictionInput& input, const DoorModel& m,
                                    const LevelMoveModel* level) noexcept;

//! The status that says a pick is blocked by `block` (None: TooLate).
PredictionStatus blocked_status(LevelMoveBlock block) noexcept;

//! Result for the status `status` without a pick.
PredictionResult no_pick(const CriticalPoints& cp, Method method, PredictionStatus status, int evaluations);

//! Result for a pick at x [mm] (workpiece time (x - x_d)/v_c). at_entry: the pick is at an area
//! entry where the robot waits.
PredictionResult pick_at(const PredictionInput& in, const DoorModel& m, const CriticalPoints& cp, Method method,
                         double x, bool at_entry, int evaluations);

//! Status when the path has no future stretch inside the area.
PredictionStatus empty_status(const CriticalPoints& cp) noexcept;

}  // namespace pickline::pick::detail
