// Step 4 of the line simulation: the robot cycle, as a simulation object with a clock. Detected
// workpieces enter the pick queue when their position reaches the controller; whenever the
// robot is free it chooses the next one by the scheduling policy, plans it (step 3), and runs
// pick -> grip -> place -> release, recorded as timeline entries. Workpieces that can no longer
// be picked are dropped with their cause. A decision is taken when the clock reaches the time
// the robot becomes free, from the state at that time, so the clock may advance in any steps.
// Step 5 (step5_statistics.cpp) turns the log into figures.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>

#include "pickline/sim/pick_scheduler.hpp"
#include "sim_internal.hpp"

namespace pickline::sim {

namespace {

void drop(WorkpieceEvent& e, MissCause cause, double t) {
  e.outcome = Outcome::Missed;
  e.cause = cause;
  e.decision_time = t;
}

}  // namespace

std::string_view to_string(WorkpieceStatus status) noexcept {
  switch (status) {
    case WorkpieceStatus::Upstream:
      return "upstream";
    case WorkpieceStatus::Queued:
      return "queued";
    case WorkpieceStatus::BeingPicked:
      return "being_picked";
    case WorkpieceStatus::Held:
      return "held";
    case WorkpieceStatus::Placed:
      return "placed";
    case WorkpieceStatus::Missed:
      return "missed";
  }
  return "upstream";
}

struct LineSimulation::Impl {
  cell::Cell cell;
  SimulationConfig config;
  Validation error;

  detail::BeltFrame frame;
  pick::PickArea area;
  std::vector<Workpiece> pieces;
  std::vector<WorkpieceEvent> events;
  std::vector<char> decided;        // the robot committed to the piece or dropped it
  std::vector<std::size_t> arrivals;  // detected pieces in order of availability (ties by id)
  std::vector<double> report_times;   // detection_time of every piece, sorted (events)

  std::optional<PickScheduler> decision;  // step 4a: queue, policy, plans, robot state
  std::size_t next_arrival{0};
  double t_free{0.0};  // time of the next decision [s]
  double busy_time{0.0};
  bool done{false};  // every decision is taken

  std::optional<std::vector<Workpiece>> supplied;  // workpieces given by the caller instead of generated

  double now{0.0};
  MoveTimeline timeline;
  std::size_t arrival_cursor{0};  // first piece arriving after `now`
  std::size_t report_cursor{0};   // first report time after `now`

  void start();
  void iterate();
  void commit(const PickCycle& c);
  void trim(double t);
  void set_clock(double t);
  [[nodiscard]] double last_event() const noexcept;
  [[nodiscard]] std::optional<double> next_event() const noexcept;
  [[nodiscard]] WorkpieceState state_of(std::size_t id, const RobotSample* robot_now) const;
};

void LineSimulation::Impl::start() {
  if (supplied) {
    pieces = std::move(*supplied);
    supplied.reset();
  } else {
    auto stream = generate_workpieces(cell, config.stream, config.count, config.seed);
    if (!stream.ok()) {  // Cell and config were validated: not expected.
      error = stream.error;
      return;
    }
    pieces = std::move(stream.workpieces);
  }
  frame = detail::belt_frame(cell);
  area = detail::pick_area(cell, frame);
  const std::size_t n = pieces.size();
  events.assign(n, WorkpieceEvent{});
  decided.assign(n, 0);
  report_times.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    auto& e = events[i];
    const auto& w = pieces[i];
    detail::init_event(e, i, w);
    if (!w.detected) {
      drop(e, MissCause::NotDetected, w.detection_time);
      decided[i] = 1;
    }
    report_times.push_back(w.detection_time);
  }
  std::sort(report_times.begin(), report_times.end());

  arrivals.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    if (pieces[i].detected) arrivals.push_back(i);
  std::stable_sort(arrivals.begin(), arrivals.end(), [&](std::size_t a, std::size_t b) {
    return pieces[a].detection_time < pieces[b].detection_time;
  });

  // The robot starts at the first place point, elbow by the cell's rule (PickScheduler).
  decision.emplace(cell);
  const SchedulerRobot& r0 = decision->robot();

  timeline.robot = cell.robot;
  timeline.initial_point = r0.point;
  timeline.initial_joints = r0.joints;
  timeline.initial_time = 0.0;
}

// One pass of the decision loop at time t_free: the scheduler (step 4a) admits, drops what has
// left, plans by policy and commits to the first feasible candidate. Sets `done` when nothing is
// left to decide.
void LineSimulation::Impl::iterate() {
  // Feed the scheduler every piece whose position has reached the controller by now.
  while (next_arrival < arrivals.size() && pieces[arrivals[next_arrival]].detection_time <= t_free)
    decision->add(pieces[arrivals[next_arrival++]]);
  SchedulerStep s = decision->step(t_free);
  for (const auto& d : s.dropped) {
    drop(events[d.workpiece], d.cause, d.time);
    decided[d.workpiece] = 1;
  }
  if (s.cycle) {
    commit(*s.cycle);
    return;
  }
  if (decision->queued() > 0 || !s.dropped.empty()) return;  // decide again at the same time
  if (next_arrival >= arrivals.size()) {
    done = true;
    return;
  }
  t_free = std::max(t_free, pieces[arrivals[next_arrival]].detection_time);
}

void detail::init_event(WorkpieceEvent& e, std::size_t id, const Workpiece& w) noexcept {
  e.id = id;
  e.kind = w.kind;
  e.arrival_time = w.arrival_time;
  e.y = w.y;
  e.orientation = w.orientation;
  e.detected = w.detected;
  e.detection_time = w.detection_time;
}

void detail::record_pick(WorkpieceEvent& e, const PickCycle& c) noexcept {
  e.outcome = Outcome::Picked;
  e.decision_time = c.decision_time;
  e.pick_time = c.pick_time;
  e.pick_x = c.pick_point.x;
  e.pick_y = c.pick_point.y;
  e.pick_rotation = c.pick_rotation;
  e.place_rotation = c.place_rotation;
  e.wait_time = c.prediction.wait_time;
  e.place_done_time = c.release_end;
  e.place_index = static_cast<int>(c.place_index);
  e.cycle_time = c.release_end - c.decision_time;
  e.time_scale = std::min(c.time_scale, c.place_scale);
  e.prediction_iterations = c.prediction.iterations;
}

// Executes cycle c from t_free: the event log, the timeline entries; the robot is free again
// at the end of the release.
void LineSimulation::Impl::commit(const PickCycle& c) {
  const std::size_t id = c.workpiece;
  WorkpieceEvent& e = events[id];
  detail::record_pick(e, c);
  decided[id] = 1;
  busy_time += c.busy;

  // Timeline: idle until now, then the four entries of the cycle.
  const double idle_from = timeline.end_time();
  if (c.decision_time > idle_from) {
    TimelineEntry w;
    w.kind = MoveKind::Wait;
    w.start = idle_from;
    w.duration = c.decision_time - idle_from;
    w.point = c.start;
    w.joints = c.start_joints;
    timeline.entries.push_back(std::move(w));
  }
  TimelineEntry pm;
  pm.kind = MoveKind::PickMove;
  pm.start = c.decision_time;
  pm.duration = c.prediction.pick_time;
  pm.workpiece = id;
  pm.point = c.start;
  pm.joints = c.start_joints;
  if (c.tracking) {
    pm.tracking = c.tracking;
  } else {
    pm.move = std::make_shared<const DoorMove>(
        make_door_move(cell.robot, c.pick_path, c.pick_blended, c.start_joints, c.pick_joints));
  }
  // The prediction's wait: the robot holds at the end of the level segment, above the pick point,
  // and descends so that it reaches the belt exactly at the pick instant. A blended path has no
  // rest inside it: the robot holds at its start (the move starts later, like a controller's Jump).
  pm.hold_at = c.pick_blended ? 0.0 : c.pick_path.times.t_up + c.pick_path.times.t_level;
  pm.hold_duration = c.hold;
  timeline.entries.push_back(std::move(pm));

  TimelineEntry grip;
  grip.kind = MoveKind::GripDwell;
  grip.start = c.pick_time;
  grip.duration = cell.strategy.grip_time;
  grip.workpiece = id;
  grip.point = c.pick_point;
  grip.joints = c.pick_joints;
  if (c.tracking) {  // the tool follows the workpiece during the grip
    grip.tracking = c.tracking;
    grip.tracking_time = c.pick_time - c.decision_time;
  }
  timeline.entries.push_back(std::move(grip));

  TimelineEntry place;
  place.kind = MoveKind::PlaceMove;
  place.start = c.grip_end;
  place.duration = c.place_blended ? c.place_blended->times.t_total : c.place_path.times.t_total;
  place.workpiece = id;
  place.point = c.pick_point;
  place.joints = c.pick_joints;
  if (c.tracking) {
    place.duration = c.place_end - c.grip_end;
    place.tracking = c.tracking;
    place.tracking_time = c.grip_end - c.decision_time;
  } else {
    place.move = std::make_shared<const DoorMove>(
        make_door_move(cell.robot, c.place_path, c.place_blended, c.pick_joints, c.place_joints));
  }
  timeline.entries.push_back(std::move(place));

  TimelineEntry release;
  release.kind = MoveKind::ReleaseDwell;
  release.start = c.place_end;
  release.duration = cell.strategy.release_time;
  release.workpiece = id;
  release.point = c.place_point;
  release.joints = c.place_joints;
  timeline.entries.push_back(std::move(release));

  t_free = c.release_end;
}

// Without record_timeline: forget the entries that ended at or before t (the last one stays:
// it gives the idle pose after it).
void LineSimulation::Impl::trim(double t) {
  if (config.record_timeline) return;
  auto& en = timeline.entries;
  std::size_t k = 0;
  while (k + 1 < en.size() && en[k].end() <= t) ++k;
  if (k > 0) en.erase(en.begin(), en.begin() + static_cast<std::ptrdiff_t>(k));
}

void LineSimulation::Impl::set_clock(double t) {
  now = t;
  while (arrival_cursor < pieces.size() && pieces[arrival_cursor].arrival_time <= now) ++arrival_cursor;
  while (report_cursor < report_times.size() && report_times[report_cursor] <= now) ++report_cursor;
  trim(now);
}

double LineSimulation::Impl::last_event() const noexcept {
  double end = std::max(t_free, timeline.end_time());
  if (!pieces.empty()) end = std::max({end, pieces.back().arrival_time, report_times.back()});
  return end;
}

std::optional<double> LineSimulation::Impl::next_event() const noexcept {
  double best = std::numeric_limits<double>::infinity();
  auto consider = [&](double t) {
    if (t > now && t < best) best = t;
  };
  if (!done) consider(t_free);
  if (arrival_cursor < pieces.size()) consider(pieces[arrival_cursor].arrival_time);
  if (report_cursor < report_times.size()) consider(report_times[report_cursor]);
  // Robot phase changes: entry starts (the next start is the boundary), the phase change inside a
  // door move, the end of the last entry; from the last entry back to the present one.
  const auto& en = timeline.entries;
  for (std::size_t i = en.size(); i-- > 0;) {
    const TimelineEntry& e = en[i];
    consider(e.start);
    if (e.kind == MoveKind::PickMove || e.kind == MoveKind::PlaceMove) consider(e.phase_change());
    if (i + 1 == en.size()) consider(e.end());
    if (e.start <= now) break;
  }
  if (!std::isfinite(best)) return std::nullopt;
  return best;
}

WorkpieceState LineSimulation::Impl::state_of(std::size_t id, const RobotSample* robot_now) const {
  WorkpieceState s;
  s.id = id;
  const Workpiece& w = pieces[id];
  const WorkpieceEvent& e = events[id];
  s.position = belt_position(cell.conveyor, w, now);
  s.orientation = w.orientation;
  if (!decided[id]) {
    s.status = now < w.detection_time ? WorkpieceStatus::Upstream : WorkpieceStatus::Queued;
    return s;
  }
  if (e.outcome == Outcome::Missed) {
    if (now < e.decision_time) {  // only a piece the camera never reports is decided in advance
      s.status = WorkpieceStatus::Upstream;
    } else {
      s.status = WorkpieceStatus::Missed;
      s.cause = e.cause;
    }
    return s;
  }
  if (now < e.pick_time) {
    s.status = WorkpieceStatus::BeingPicked;
  } else if (now < e.place_done_time) {
    s.status = WorkpieceStatus::Held;
    const RobotSample r = robot_now ? *robot_now : timeline.at(now);
    s.position = {r.tcp.x, r.tcp.y, r.tcp.z};
    s.orientation = w.orientation + (r.tcp.rotation - e.pick_rotation);
  } else {
    s.status = WorkpieceStatus::Placed;
    const auto& to = cell.output.place_points[static_cast<std::size_t>(e.place_index)];
    s.position = {to.x, to.y, to.z};
    s.orientation = w.orientation + (e.place_rotation - e.pick_rotation);
  }
  return s;
}

LineSimulation::LineSimulation(const cell::Cell& cell, const SimulationConfig& config)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (auto v = cell.validate(); !v.ok()) {
    m.error = v;  // the cell file's pointer, as every cell error
    return;
  }
  if (auto v = config.validate(); !v.ok()) {
    m.error = v;
    return;
  }
  if (auto v = detail::check_move_sampling(cell); !v.ok()) {  // bounded work before any sampling
    m.error = v;  // "/motion", a cell pointer
    return;
  }
  m.cell = cell;
  m.config = config;
  m.start();
  if (m.error.ok()) advance_to(0.0);
}

namespace {
// The caller's workpieces: what the generator guarantees, checked.
Validation check_supplied(const std::vector<Workpiece>& ws) {
  if (ws.empty() || ws.size() > kMaxWorkpieces)
    return Validation::invalid("workpieces",
                               fmt::format("workpieces must hold 1 to {} workpieces, got {}", kMaxWorkpieces, ws.size()));
  for (std::size_t i = 0; i < ws.size(); ++i) {
    const auto& w = ws[i];
    const auto bad = [i](const char* f, const std::string& rule) {
      const std::string field = fmt::format("workpieces[{}].{}", i, f);
      return Validation::invalid(field, field + " " + rule);
    };
    if (w.id != i) return bad("id", fmt::format("must equal its index {}, got {}", i, w.id));
    if (!std::isfinite(w.arrival_time) || (i > 0 && w.arrival_time < ws[i - 1].arrival_time))
      return bad("arrival_time", fmt::format("must be finite and not before the previous one [s], got {}", w.arrival_time));
    if (!std::isfinite(w.y)) return bad("y", fmt::format("must be finite [mm], got {}", w.y));
    if (!std::isfinite(w.orientation)) return bad("orientation", fmt::format("must be finite [rad], got {}", w.orientation));
    if (!std::isfinite(w.detection_time) || w.detection_time < 0.0)
      return bad("detection_time", fmt::format("must be finite and >= 0 [s], got {}", w.detection_time));
  }
  return {};
}
}  // namespace

LineSimulation::LineSimulation(const cell::Cell& cell, const SimulationConfig& config, std::vector<Workpiece> workpieces)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (auto v = cell.validate(); !v.ok()) {
    m.error = Validation::invalid("cell" + v.field, v.message);
    return;
  }
  if (auto v = config.validate(); !v.ok()) {
    m.error = v;
    return;
  }
  if (auto v = check_supplied(workpieces); !v.ok()) {
    m.error = v;
    return;
  }
  m.cell = cell;
  m.config = config;
  m.supplied = std::move(workpieces);
  m.start();
  if (m.error.ok()) advance_to(0.0);
}

LineSimulation::~LineSimulation() = default;
LineSimulation::LineSimulation(LineSimulation&&) noexcept = default;
LineSimulation& LineSimulation::operator=(LineSimulation&&) noexcept = default;

const Validation& LineSimulation::error() const noexcept { return impl_->error; }
bool LineSimulation::ok() const noexcept { return impl_->error.ok(); }
double LineSimulation::time() const noexcept { return impl_->now; }

std::optional<double> LineSimulation::next_event_time() const noexcept {
  if (!ok()) return std::nullopt;
  return impl_->next_event();
}

bool LineSimulation::finished() const noexcept { return !next_event_time().has_value(); }

std::optional<double> LineSimulation::end_time() const noexcept {
  if (!ok() || !impl_->done) return std::nullopt;
  return impl_->last_event();
}

bool LineSimulation::advance_to(double t) {
  Impl& m = *impl_;
  if (!ok() || !std::isfinite(t) || t < m.now) return false;
  while (!m.done && m.t_free <= t) {
    m.iterate();
    m.trim(std::min(m.t_free, t));
  }
  m.set_clock(t);
  return true;
}

bool LineSimulation::advance_to_next_event() {
  const auto t = next_event_time();
  return t && advance_to(*t);
}

void LineSimulation::run_to_end() {
  Impl& m = *impl_;
  if (!ok()) return;
  while (!m.done) {
    m.iterate();
    m.trim(m.t_free);
  }
  m.set_clock(std::max(m.now, m.last_event()));
}

const std::vector<Workpiece>& LineSimulation::workpieces() const noexcept { return impl_->pieces; }

WorkpieceState LineSimulation::workpiece_state(std::size_t id) const {
  if (!ok() || id >= impl_->pieces.size()) return {};
  return impl_->state_of(id, nullptr);
}

std::vector<WorkpieceState> LineSimulation::workpiece_states() const {
  std::vector<WorkpieceState> out;
  if (!ok()) return out;
  const RobotSample r = robot();
  out.reserve(impl_->pieces.size());
  for (std::size_t i = 0; i < impl_->pieces.size(); ++i) out.push_back(impl_->state_of(i, &r));
  return out;
}

RobotSample LineSimulation::robot() const {
  if (!ok()) return {};
  return impl_->timeline.at(impl_->now);
}

const TimelineEntry* LineSimulation::current_move() const noexcept {
  if (!ok()) return nullptr;
  const auto& en = impl_->timeline.entries;
  const double t = impl_->now;
  const auto it =
      std::partition_point(en.begin(), en.end(), [t](const TimelineEntry& e) { return e.start <= t; });
  if (it == en.begin()) return nullptr;
  const TimelineEntry& e = *(it - 1);
  if (it == en.end() && t >= e.end()) return nullptr;
  return &e;
}

const MoveTimeline& LineSimulation::timeline() const noexcept { return impl_->timeline; }
const std::vector<WorkpieceEvent>& LineSimulation::events() const noexcept { return impl_->events; }

SimulationResult LineSimulation::result() const& {
  SimulationResult r;
  r.error = impl_->error;
  if (!ok()) return r;
  r.stats = detail::statistics(impl_->events, impl_->decided, impl_->busy_time);
  if (impl_->config.record_events) r.events = impl_->events;
  return r;
}

SimulationResult LineSimulation::result() && {
  SimulationResult r;
  r.error = impl_->error;
  if (!ok()) return r;
  r.stats = detail::statistics(impl_->events, impl_->decided, impl_->busy_time);
  if (impl_->config.record_events) r.events = std::move(impl_->events);
  return r;
}

}  // namespace pickline::sim
