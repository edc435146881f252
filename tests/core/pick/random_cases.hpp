#pragma once
// Seeded random prediction problems over the ranges of the paper's Tables 1 and 2, shared by the
// property tests and (a copy in) the benchmark. Seed and count come from PICKLINE_SEED and
// PICKLINE_CASES.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "../../support/property_env.hpp"
#include "pickline/pick/prediction_input.hpp"

namespace pickline::pick::testing {

// PICKLINE_SEED / PICKLINE_CASES through the one strict parser of tests/support/property_env.hpp
// (junk is refused loudly there, never replaced by the default).
inline std::uint64_t env_u64(const char* name, std::uint64_t fallback) {
  if (std::string(name) == "PICKLINE_CASES") return pickline::testing::property_cases(fallback);
  return pickline::testing::property_seed(fallback);
}

//! Ranges: F 400..700 mm/s, a_max 1000..2000 mm/s^2, J_max 15000..50000 mm/s^3 (Tables 1, 2),
//! v_c 100..200 mm/s, L_up / L_down 60..150 mm. Workspace annulus around the origin, window
//! [x_min, x_max]; the effector anywhere in the annulus (also over the belt, to reach the
//! non-monotone region near E), the workpiece upstream of or inside the window, any lane.
inline PredictionInput random_case(std::mt19937_64& rng, double blend_radius_max = 0.0) {
  auto U = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  PredictionInput in;
  in.limits.level.max_velocity = U(400.0, 700.0);
  in.limits.level.max_acceleration = U(1000.0, 2000.0);
  in.limits.level.max_jerk = U(15000.0, 50000.0);
  in.conveyor_velocity = U(100.0, 200.0);
  in.up_height = U(60.0, 150.0);
  in.down_height = U(60.0, 150.0);
  in.blend_radius = blend_radius_max > 0.0 ? U(0.0, blend_radius_max) : 0.0;
  in.area.base = {0.0, 0.0};
  in.area.r_min = U(100.0, 200.0);
  in.area.r_max = U(500.0, 700.0);
  in.area.x_min = U(-450.0, -150.0);
  in.area.x_max = U(150.0, 450.0);
  const double rho = U(in.area.r_min, in.area.r_max);
  const double phi = U(-std::numbers::pi, std::numbers::pi);
  in.effector = {rho * std::cos(phi), rho * std::sin(phi)};
  const double lane = std::uniform_int_distribution<int>(0, 3)(rng);
  // One case in four puts the workpiece in the effector's lane (passes right under E).
  const double y = lane == 0 ? in.effector.y + U(-15.0, 15.0) : U(-in.area.r_max * 1.05, in.area.r_max * 1.05);
  in.workpiece = {U(-1000.0, 300.0), y};
  return in;
}

inline std::vector<PredictionInput> random_cases(std::uint64_t seed, std::size_t count,
                                                 double blend_radius_max = 0.0) {
  std::mt19937_64 rng(seed);
  std::vector<PredictionInput> out;
  out.reserve(count);
  for (std::size_t i = 0; i < count; ++i) out.push_back(random_case(rng, blend_radius_max));
  return out;
}

}  // namespace pickline::pick::testing
