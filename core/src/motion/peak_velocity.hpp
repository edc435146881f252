#pragma once
// Internal: step 2 of the S-curve planner (see step2_peak_velocity.cpp).
#include "pickline/motion/scurve.hpp"

namespace pickline::motion::detail {

//! Peak of the profile: v_peak and, without the rounding of v_peak - v_high, the rise above
//! v_high = max(v_s, v_e) (tiny rises matter: a side's time goes with sqrt(rise)).
struct PeakSolution {
  double v_peak;  //!< [mm/s]
  double rise;    //!< v_peak - max(v_s, v_e) [mm/s], computed directly
};

//! Peak velocity of the profile of length `distance` [mm] in `part`.
PeakSolution solve_peak_velocity(double distance, const Segmentation& seg, Part part, double start_velocity,
                                 double end_velocity, const MotionLimits& limits) noexcept;

}  // namespace pickline::motion::detail
