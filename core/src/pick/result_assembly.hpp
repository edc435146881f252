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

//! find_critical_points into an existing object (its arrays are reused, not re-initialised).
void build_critical_points(CriticalPoints& cp, const PredictionInput& input, const DoorModel& m,
                           const LevelMoveModel* level) noexcept;

//! A thread-local CriticalPoints for the methods: built in place by build_critical_points, so a
//! prediction neither allocates nor re-initialises the fixed-capacity arrays (~4 kB).
CriticalPoints& scratch_points() noexcept;

//! PredictionInput::validate() without the last check (validate_level_move_start).
Validation validate_fields(const PredictionInput& input);

//! The methods with an already built level-move model (input valid, start admissible).
PredictionResult predict_proposed(const PredictionInput& input, const LevelMoveModel& level) noexcept;
PredictionResult predict_ni(const PredictionInput& input, const LevelMoveModel& level) noexcept;
PredictionResult predict_exhaustive(const PredictionInput& input, const LevelMoveModel& level) noexcept;

//! The status that says a pick is blocked by `block` (None: TooLate).
PredictionStatus blocked_status(LevelMoveBlock block) noexcept;

//! Result for the status `status` without a pick.
PredictionResult no_pick(const CriticalPoints& cp, Method method, PredictionStatus status, int evaluations);

//! Result for a pick at x [mm] (workpiece time (x - x_d)/v_c). at_entry: the pick is at an area
//! entry where the robot waits.
PredictionResult pick_at(const PredictionInput& in, const DoorModel& m, const CriticalPoints& cp,
                         Method method, double x, bool at_entry, int evaluations);

//! Status when the path has no future stretch inside the area.
PredictionStatus empty_status(const CriticalPoints& cp) noexcept;

}  // namespace pickline::pick::detail
