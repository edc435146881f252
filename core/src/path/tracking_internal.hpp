#pragma once
// Internal helpers shared by the tracking-pick steps.
#include <array>
#include <functional>
#include <optional>
#include <vector>

#include "pickline/path/tracking_pick.hpp"

namespace pickline::path {

//! "<name>.x", ".y", ".z" in the coordinate range.
Validation check_point(const char* name, const Point3& p);

//! The three axis moves of a state-to-state move.
std::array<motion::AxisMoveInput, 3> axis_moves(const Point3& start, const Velocity3& v0, const Point3& target,
                                                const Velocity3& vT, const TrackingLimits& limits);

//! Synchronizes the three axes (errors renamed to x / y / z).
TrackingResult plan_synchronized_move(const std::array<motion::AxisMoveInput, 3>& axes,
                                      std::optional<double> duration);

//! Samples at 0, T_s, ... and the exact end.
std::vector<TrackingSample> sample_piece(double duration, double period,
                                         const std::function<TrackingSample(double)>& at);

}  // namespace pickline::path
