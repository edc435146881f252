#pragma once
// Internal: the two-sided profile family of the synchronized axis planner
// (see sync_step1_family.cpp and docs/tracking-pick.md, section 2).
#include <array>

#include "pickline/motion/synchronized_profile.hpp"

namespace pickline::motion::detail {

//! One velocity change with a = 0 at both ends, as fast as the limits allow (eqs. (5), (7)).
struct VelocityChange {
  double time;      // [s]
  double distance;  // (v_from + v_to)/2 * time [mm]
};

//! The family for one axis: d = p_T - p0, end velocities, limits.
struct Family {
  double v0, vT, d;
  double f, a, j, a_over_j, inv_a, inv_j, threshold;  // threshold = a^2/J

  explicit Family(const AxisMoveInput& in) noexcept;

  [[nodiscard]] VelocityChange change(double v_from, double v_to) const noexcept;
  //! g(v): both sides' time without cruise [s].
  [[nodiscard]] double sides_time(double v) const noexcept;
  //! S(v): both sides' distance without cruise [mm].
  [[nodiscard]] double sides_distance(double v) const noexcept;
  //! T(v) = g(v) + (d - S(v))/v: the duration with cruise velocity v != 0 (meaningful where the
  //! cruise time (d - S)/v is >= 0).
  [[nodiscard]] double duration(double v) const noexcept;
};

//! An admissible piece of cruise velocities (lo, hi) and the durations it yields. A piece with
//! v_lo == v_hi is a single root of S(v) = d (the profile without cruise, t_c = 0): it matters
//! where S only touches d, e.g. d equal to the direct change v0 -> vT.
struct Piece {
  double v_lo, v_hi;     // cruise velocity range [mm/s]
  double t_at_lo, t_at_hi;  // duration at each end (+inf next to v = 0)
  bool dwell;            // v_c = 0 exactly with S(0) = d: a rest of any length
};

//! All admissible pieces (at most kMaxPieces), from the roots of S(v) = d.
inline constexpr int kMaxPieces = 72;
struct PieceSet {
  std::array<Piece, kMaxPieces> pieces{};
  int count{0};
};
[[nodiscard]] PieceSet admissible_pieces(const Family& fam);

//! The profile of a valid input for a duration T it can take (step 3; used by step 5).
[[nodiscard]] AxisProfile plan_axis_for(const AxisMoveInput& in, const PieceSet& set, double T);

}  // namespace pickline::motion::detail
