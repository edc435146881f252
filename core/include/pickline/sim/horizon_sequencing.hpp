#pragma once
//! \file Pick sequencing over a horizon (after Han, Feng and Yu, arXiv 1912.08009, "Toward Fast and
//! Optimal Robotic Pick-and-Place on a Moving Conveyor"): which of the next K detected workpieces
//! the robot picks first so that the sequence over all K picks the most, then finishes earliest.
//!
//! The search is a dynamic program over (set of pieces picked, last piece) with the earliest
//! finish time per state (exact when a later start never gives an earlier finish, see
//! docs/horizon-sequencing.md), layer by layer (number of picks), with a bound (a state that
//! cannot beat the best sequence even if it picked every piece still catchable is pruned) and a
//! beam (at most `beam` states per layer, the earliest finishing) that bounds the work: at most
//! K * K * beam evaluations of the time model per decision.
//!
//! The time model is a function: `finish(piece, picks_before, start)` = the time the robot is free
//! again after picking `piece` when it was free at `start` [s] having made `picks_before` picks of
//! the sequence, +inf when it cannot pick it. HorizonModel is the simulation's real model (door
//! path, pick window, place moves); tests pass hand-made ones.
//!
//! Units: s.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "pickline/cell/cell.hpp"
#include "pickline/kinematics/scara.hpp"
#include "pickline/path/door_path.hpp"
#include "pickline/sim/workpiece_stream.hpp"

namespace pickline::sim {

//! Most pieces one horizon search takes (the masks are 32-bit; the policy uses <= kMaxHorizon).
inline constexpr std::size_t kMaxHorizonPieces = 16;

//! finish(piece, picks_before, start) [s]: +inf (or NaN) = the piece cannot be picked then.
using HorizonFinish = std::function<double(std::size_t piece, std::size_t picks_before, double start)>;

//! Work bound of one search.
struct HorizonOptions {
  std::size_t beam{64};  //!< most states kept per layer (earliest finish first), >= 1
  //! Deadline of each piece [s] (optional, same size as the pieces): a piece is still catchable
  //! from a state only if the state's finish is before it (used for the bound only). Empty = no bound.
  std::vector<double> deadlines;
};

//! The best sequence found.
struct HorizonSolution {
  std::vector<std::size_t> sequence;  //!< pieces in pick order (indices into the search's pieces)
  double finish{0.0};                 //!< finish time of the last pick (the start when empty) [s]
  std::size_t evaluations{0};         //!< calls of the time model
  bool exact{true};                   //!< false when the beam dropped a state (result may be suboptimal)
  //! Most picks (then earliest finish) of a sequence starting with piece i, per piece; 0 and +inf
  //! when no sequence starts with it. Lets the policy fall back to the next-best first pick.
  std::vector<std::size_t> best_picks_from;
  std::vector<double> best_finish_from;
};

//! Lexicographic order of two (picks, finish) values: more picks, then the earlier finish.
[[nodiscard]] constexpr bool horizon_better(std::size_t picks_a, double finish_a, std::size_t picks_b,
                                            double finish_b) noexcept {
  return picks_a != picks_b ? picks_a > picks_b : finish_a < finish_b;
}

//! The search (see the file comment) over `count` pieces (<= kMaxHorizonPieces; more are ignored)
//! with the robot free at `start` [s].
[[nodiscard]] HorizonSolution solve_horizon(std::size_t count, double start, const HorizonFinish& finish,
                                            const HorizonOptions& options = {});

//! Every ordered subset, one by one (count! * e sequences: small counts only, <= 8): the reference
//! the tests compare solve_horizon() with.
[[nodiscard]] HorizonSolution enumerate_horizon(std::size_t count, double start, const HorizonFinish& finish);

//! The simulation's time model of one pick (step 3 without the joint check): the cell's pick
//! prediction from the robot's point at `start` (pick window, door path, wait at the area entry),
//! the grip, the door path from the pick point to the place point of that cycle (round-robin from
//! `next_place`), the release. The first pick starts from the robot's present point and joints;
//! later ones from their place point with the joints simulate() starts there with.
class HorizonModel {
 public:
  //! `cell` valid; `pieces` the candidates (copied); the robot at `point` with `joints`; the first
  //! cycle places at `next_place`.
  HorizonModel(const cell::Cell& cell, std::vector<Workpiece> pieces, const path::Point3& point,
               const kinematics::JointVector& joints, std::size_t next_place);
  //! finish(piece, picks_before, start) of the file comment [s].
  [[nodiscard]] double finish(std::size_t piece, std::size_t picks_before, double start) const;
  //! As a HorizonFinish (refers to this object).
  [[nodiscard]] HorizonFinish function() const;
  //! Time each piece leaves the pick area [s] (-inf: never in it).
  [[nodiscard]] const std::vector<double>& deadlines() const noexcept { return deadlines_; }

 private:
  const cell::Cell* cell_;
  std::vector<Workpiece> pieces_;
  std::vector<double> deadlines_;
  path::Point3 point_;
  kinematics::JointVector joints_;
  std::size_t next_place_;
  std::vector<kinematics::JointVector> place_joints_;  // joints at rest at each place point
  path::DoorPathLimits limits_;
};

}  // namespace pickline::sim
