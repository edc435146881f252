#pragma once
//! \file A finished line-simulation run kept for playback: the state of every workpiece and of the
//! robot at any instant, queried in any order (a playback scrubs back and forth), from the run's
//! workpieces, its final event log and its complete move timeline. No simulation runs again.
//!
//! RunReplay::workpiece_state(id, t) is what LineSimulation::workpiece_state(id) answered when the
//! simulation's clock stood at t, and robot(t) what LineSimulation::robot() answered (a property
//! test compares both at random times). The rule: a workpiece is decided at t when its decision
//! time is <= t (a piece the camera never reports is decided from the start); undecided pieces are
//! upstream before their detection time and queued after it; decided ones follow their event:
//! missed from the decision on, being picked until the pick instant, held (at the tool point of
//! the timeline) until the end of the release, then placed at their place point.
//!
//! Frame: cell frame. Units: mm, s, rad.

#include <cstddef>
#include <vector>

#include "pickline/cell/cell.hpp"
#include "pickline/common/validation.hpp"
#include "pickline/sim/line_simulation.hpp"
#include "pickline/sim/move_timeline.hpp"
#include "pickline/sim/workpiece_stream.hpp"

namespace pickline::sim {

//! Everything a playback of one run needs (plain data).
struct ReplayRecord {
  cell::Cell cell;                     //!< the cell that was simulated
  std::vector<Workpiece> workpieces;   //!< LineSimulation::workpieces(), in id order
  std::vector<WorkpieceEvent> events;  //!< the final event log (record_events), in id order
  MoveTimeline timeline;               //!< every executed move (record_timeline = true)
};

//! Moves the record out of a LineSimulation that has run to its end (run_to_end(), or advanced
//! until finished()). The simulation must have been configured with record_events and
//! record_timeline; RunReplay::validate() reports what is missing.
[[nodiscard]] ReplayRecord take_record(const cell::Cell& cell, LineSimulation&& finished);

//! State queries over a ReplayRecord at any time.
class RunReplay {
 public:
  RunReplay() = default;
  explicit RunReplay(ReplayRecord record);

  //! Empty when the record can be played back; otherwise the reason: "events" (not one event per
  //! workpiece in id order: the run did not record its events), "timeline" (entries not in time
  //! order or not contiguous), "timeline.entries" (the run dropped past entries: record_timeline
  //! was false) or "cell".
  [[nodiscard]] const Validation& validate() const noexcept { return m_error; }
  [[nodiscard]] bool ok() const noexcept { return m_error.ok(); }

  [[nodiscard]] const ReplayRecord& record() const noexcept { return m_record; }
  //! First arrival (0) [s].
  [[nodiscard]] double start_time() const noexcept { return 0.0; }
  //! The last event of the run: the latest of arrivals, decisions, releases and the timeline's
  //! end [s] (LineSimulation::end_time() of the finished run).
  [[nodiscard]] double end_time() const noexcept { return m_end; }

  //! The robot at time t [s]: MoveTimeline::at(t).
  [[nodiscard]] RobotSample robot(double t) const noexcept;
  //! State of workpiece `id` at time t [s] (a default state for an unknown id or an invalid
  //! record). `robot_at_t` avoids a second timeline lookup when the caller has robot(t).
  [[nodiscard]] WorkpieceState workpiece_state(std::size_t id, double t) const;
  [[nodiscard]] WorkpieceState workpiece_state(std::size_t id, double t, const RobotSample& robot_at_t) const;
  //! States of every workpiece at time t, in id order.
  [[nodiscard]] std::vector<WorkpieceState> workpiece_states(double t) const;

  //! Number of workpieces that have reached the belt entry by time t [s] (arrival_time <= t):
  //! ids are in arrival order, so they are the ids [0, arrived_count(t)).
  [[nodiscard]] std::size_t arrived_count(double t) const noexcept;

 private:
  ReplayRecord m_record;
  Validation m_error{Validation::invalid("events", "no run recorded")};
  double m_end{0.0};
};

}  // namespace pickline::sim
