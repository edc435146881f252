// Step 6 of the line simulation (after the run): playback of a finished run. The state of a
// workpiece at any time follows from its final event (decision, pick instant, end of the release,
// place point) and the complete move timeline (the tool point while it is held), by the same
// rules LineSimulation::Impl::state_of() applies at its present time.
#include <algorithm>
#include <cmath>

#include "pickline/sim/run_replay.hpp"

namespace pickline::sim {

ReplayRecord take_record(const cell::Cell& cell, LineSimulation&& finished) {
  ReplayRecord r;
  r.cell = cell;
  r.workpieces = finished.workpieces();
  r.timeline = finished.timeline();
  r.events = std::move(finished).result().events;
  return r;
}

RunReplay::RunReplay(ReplayRecord record) : m_record(std::move(record)), m_error{} {
  const auto& w = m_record.workpieces;
  const auto& ev = m_record.events;
  const auto& en = m_record.timeline.entries;
  if (auto v = m_record.cell.validate(); !v.ok()) {
    m_error = Validation::invalid("cell", "the recorded cell is not valid: " + v.message);
    return;
  }
  if (ev.size() != w.size()) {
    m_error = Validation::invalid("events", "the run recorded " + std::to_string(ev.size()) + " events for " +
                                                std::to_string(w.size()) +
                                                " workpieces (simulate with record_events = true)");
    return;
  }
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (w[i].id != i || ev[i].id != i) {
      m_error = Validation::invalid("events", "workpiece and event ids must be 0, 1, ... in order; index " +
                                                  std::to_string(i) + " holds another id");
      return;
    }
    if (ev[i].outcome == Outcome::Picked &&
        (ev[i].place_index < 0 ||
         static_cast<std::size_t>(ev[i].place_index) >= m_record.cell.output.place_points.size())) {
      m_error = Validation::invalid("events", "event " + std::to_string(i) + " has a place index outside the cell's " +
                                                  std::to_string(m_record.cell.output.place_points.size()) +
                                                  " place points");
      return;
    }
  }
  if (!en.empty() && en.front().start > m_record.timeline.initial_time + 1e-9) {
    m_error = Validation::invalid("timeline.entries",
                                  "the timeline starts after its initial time: the run dropped past entries "
                                  "(simulate with record_timeline = true)");
    return;
  }
  for (std::size_t i = 1; i < en.size(); ++i) {
    const double gap = std::abs(en[i].start - en[i - 1].end());
    if (!(en[i].start >= en[i - 1].start) || gap > 1e-6 * std::max(1.0, std::abs(en[i].start))) {
      m_error = Validation::invalid("timeline", "timeline entry " + std::to_string(i) +
                                                    " does not start where entry " + std::to_string(i - 1) +
                                                    " ends");
      return;
    }
  }
  double end = m_record.timeline.end_time();
  for (std::size_t i = 0; i < w.size(); ++i) {
    end = std::max({end, w[i].arrival_time, w[i].detection_time});
    if (w[i].detected) end = std::max(end, ev[i].decision_time);
    if (ev[i].outcome == Outcome::Picked) end = std::max(end, ev[i].place_done_time);
  }
  m_end = end;
}

RobotSample RunReplay::robot(double t) const noexcept { return m_record.timeline.at(t); }

WorkpieceState RunReplay::workpiece_state(std::size_t id, double t) const {
  if (!ok() || id >= m_record.workpieces.size()) return {};
  const auto& e = m_record.events[id];
  const bool held = e.outcome == Outcome::Picked && t >= e.pick_time && t < e.place_done_time &&
                    t >= e.decision_time;
  return held ? workpiece_state(id, t, robot(t)) : workpiece_state(id, t, RobotSample{});
}

WorkpieceState RunReplay::workpiece_state(std::size_t id, double t, const RobotSample& r) const {
  WorkpieceState s;
  if (!ok() || id >= m_record.workpieces.size()) return s;
  s.id = id;
  const Workpiece& w = m_record.workpieces[id];
  const WorkpieceEvent& e = m_record.events[id];
  s.position = belt_position(m_record.cell.conveyor, w, t);
  s.orientation = w.orientation;
  // A piece the camera never reports is decided (dropped) from the start; every other piece when
  // the clock reaches its decision.
  const bool decided = !w.detected || e.decision_time <= t;
  if (!decided) {
    s.status = t < w.detection_time ? WorkpieceStatus::Upstream : WorkpieceStatus::Queued;
    return s;
  }
  if (e.outcome == Outcome::Missed) {
    if (t < e.decision_time) {
      s.status = WorkpieceStatus::Upstream;
    } else {
      s.status = WorkpieceStatus::Missed;
      s.cause = e.cause;
    }
    return s;
  }
  if (t < e.pick_time) {
    s.status = WorkpieceStatus::BeingPicked;
  } else if (t < e.place_done_time) {
    s.status = WorkpieceStatus::Held;
    s.position = {r.tcp.x, r.tcp.y, r.tcp.z};
    s.orientation = w.orientation + (r.tcp.rotation - e.pick_rotation);
  } else {
    s.status = WorkpieceStatus::Placed;
    const auto& to = m_record.cell.output.place_points[static_cast<std::size_t>(e.place_index)];
    s.position = {to.x, to.y, to.z};
    s.orientation = w.orientation + (e.place_rotation - e.pick_rotation);
  }
  return s;
}

std::vector<WorkpieceState> RunReplay::workpiece_states(double t) const {
  std::vector<WorkpieceState> out;
  if (!ok()) return out;
  const RobotSample r = robot(t);
  out.reserve(m_record.workpieces.size());
  for (std::size_t i = 0; i < m_record.workpieces.size(); ++i) out.push_back(workpiece_state(i, t, r));
  return out;
}

std::size_t RunReplay::arrived_count(double t) const noexcept {
  const auto& w = m_record.workpieces;
  const auto it =
      std::partition_point(w.begin(), w.end(), [t](const Workpiece& p) { return p.arrival_time <= t; });
  return static_cast<std::size_t>(it - w.begin());
}

}  // namespace pickline::sim
