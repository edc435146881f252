// Step 4 of the line simulation: the robot cycle. Detected workpieces enter the pick queue when
// their position reaches the controller; whenever the robot is free it chooses the next one by
// the scheduling policy, plans it (step 3), and runs pick -> grip -> place -> release. Workpieces
// that can no longer be picked are dropped with their cause. Step 5 turns the log into figures.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "sim_internal.hpp"

namespace pickline::sim {

namespace {

using detail::PickPlan;
using detail::PlanOutcome;
using detail::RobotState;
using detail::Workpiece;

struct QueueEntry {
  std::size_t id{0};
  double deadline{0.0};       // time the piece leaves the pick area [s]
  bool admitted_idle{false};  // the robot was free when the piece became available
  bool evaluated{false};      // a plan was attempted at least once
};

void drop(WorkpieceEvent& e, MissCause cause, double t) {
  e.outcome = Outcome::Missed;
  e.cause = cause;
  e.decision_time = t;
}

}  // namespace

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  q = std::clamp(q, 0.0, 1.0);
  // Nearest rank: the smallest value with at least q of the values at or below it.
  auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())));
  rank = std::clamp<std::size_t>(rank, 1, values.size());
  return values[rank - 1];
}

SimulationResult simulate(const cell::Cell& cell, const SimulationConfig& config) {
  SimulationResult result;
  if (auto v = cell.validate(); !v.ok()) {
    result.error = Validation::invalid("cell" + v.field, v.message);
    return result;
  }
  if (auto v = config.validate(); !v.ok()) {
    result.error = v;
    return result;
  }
  if (auto v = detail::check_move_sampling(cell); !v.ok()) {  // bounded work before any sampling
    result.error = Validation::invalid("cell" + v.field, v.message);
    return result;
  }

  const detail::BeltFrame frame = detail::belt_frame(cell);
  const pick::PickArea area = detail::pick_area(cell, frame);
  const std::vector<Workpiece> pieces = detail::generate_workpieces(cell, config);
  const std::size_t n = pieces.size();
  std::vector<WorkpieceEvent> events(n);
  for (std::size_t i = 0; i < n; ++i) {
    auto& e = events[i];
    const auto& w = pieces[i];
    e.id = i;
    e.kind = w.kind;
    e.arrival_time = w.arrival_time;
    e.y = w.y;
    e.orientation = w.orientation;
    e.detected = w.detected;
    e.detection_time = w.detection_time;
    if (!w.detected) drop(e, MissCause::NotDetected, w.detection_time);
  }

  // Detected pieces in order of availability (ties by id): the controller's input queue.
  std::vector<std::size_t> arrivals;
  arrivals.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    if (pieces[i].detected) arrivals.push_back(i);
  std::stable_sort(arrivals.begin(), arrivals.end(), [&](std::size_t a, std::size_t b) {
    return pieces[a].detection_time < pieces[b].detection_time;
  });

  // The robot starts at the first place point, elbow by the cell's rule.
  RobotState robot;
  {
    const auto& p0 = cell.output.place_points.front();
    robot.x = p0.x;
    robot.y = p0.y;
    robot.z = p0.z;
    kinematics::JointVector mid;
    for (int j = 0; j < kinematics::kJointCount; ++j)
      mid[j] = 0.5 * (cell.robot.joint_limits[j].min + cell.robot.joint_limits[j].max);
    // Tool rotation with q4 in the middle of its range.
    const auto ik = kinematics::inverse(cell.robot, kinematics::Pose{p0.x, p0.y, p0.z, 0.0},
                                        cell.strategy.elbow_rule, mid);
    robot.q = ik.q;  // reachable: Cell::validate() checked the place points
    robot.q[3] = mid[3];
    robot.rotation = cell.robot.base.yaw + robot.q[0] + robot.q[1] + robot.q[3];
  }

  const cell::SchedulingPolicy policy = cell.strategy.policy;
  std::vector<QueueEntry> queue;
  std::size_t next_arrival = 0;
  double t_free = 0.0;
  double busy_time = 0.0;
  std::size_t next_place = cell.output.place_points.size() > 1 ? 1 : 0;
  std::vector<std::size_t> order;

  while (true) {
    // Admit every piece whose position has reached the controller.
    const bool idle = queue.empty();
    while (next_arrival < arrivals.size() && pieces[arrivals[next_arrival]].detection_time <= t_free) {
      const std::size_t id = arrivals[next_arrival++];
      const bool admitted_idle = idle && pieces[id].detection_time >= t_free - 1e-12;
      queue.push_back({id, detail::area_exit_time(area, frame, pieces[id]), admitted_idle, false});
    }
    if (queue.empty()) {
      if (next_arrival >= arrivals.size()) break;
      t_free = std::max(t_free, pieces[arrivals[next_arrival]].detection_time);
      continue;
    }

    // Drop pieces that have already left the pick area (or never meet it) without planning.
    std::erase_if(queue, [&](const QueueEntry& q) {
      if (q.deadline >= t_free) return false;
      const bool never = !std::isfinite(q.deadline);
      drop(events[q.id],
           never || (q.admitted_idle && !q.evaluated) ? MissCause::UnreachableInTime
                                                      : MissCause::LeftWhileBusy,
           t_free);
      return true;
    });
    if (queue.empty()) continue;

    // Candidate order by policy. FIFO and EDF plan lazily in order; STF needs every prediction.
    order.resize(queue.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::vector<PickPlan> plans(queue.size());
    std::vector<bool> planned(queue.size(), false);
    auto plan_of = [&](std::size_t qi) -> PickPlan& {
      if (!planned[qi]) {
        plans[qi] = detail::plan_pick(cell, frame, robot, pieces[queue[qi].id], t_free, next_place);
        planned[qi] = true;
      }
      return plans[qi];
    };
    if (policy == cell::SchedulingPolicy::EarliestDeadline) {
      std::stable_sort(order.begin(), order.end(),
                       [&](std::size_t a, std::size_t b) { return queue[a].deadline < queue[b].deadline; });
    } else if (policy == cell::SchedulingPolicy::ShortestTime) {
      // Rank by the predicted time to the grip (cheap); the joint checks then run lazily in that
      // order, as for the other policies. Unreachable candidates sort last and are dropped below.
      std::vector<double> key(queue.size());
      for (std::size_t qi = 0; qi < queue.size(); ++qi) {
        const auto pr = detail::predict_pick(cell, frame, robot, pieces[queue[qi].id], t_free);
        key[qi] = pr.reachable ? pr.pick_time : std::numeric_limits<double>::infinity();
      }
      std::stable_sort(order.begin(), order.end(),
                       [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
    }

    std::optional<std::size_t> chosen;
    std::vector<bool> remove(queue.size(), false);
    for (std::size_t qi : order) {
      PickPlan& p = plan_of(qi);
      QueueEntry& q = queue[qi];
      if (p.outcome == PlanOutcome::Planned) {
        chosen = qi;
        break;
      }
      // Not pickable from here, now. Unreachable now means unreachable later too (the piece only
      // moves on and the robot can only be later): drop it.
      const MissCause cause =
          p.outcome == PlanOutcome::JointLimit
              ? MissCause::JointLimit
              : (q.admitted_idle && !q.evaluated ? MissCause::UnreachableInTime : MissCause::LeftWhileBusy);
      drop(events[q.id], cause, t_free);
      remove[qi] = true;
    }
    for (auto& q : queue) q.evaluated = true;

    if (chosen) {
      const std::size_t qi = *chosen;
      const PickPlan& p = plans[qi];
      WorkpieceEvent& e = events[queue[qi].id];
      const double grip_at = t_free + p.prediction.pick_time;
      const double place_start = grip_at + cell.strategy.grip_time;
      const double done = place_start + p.place_duration + cell.strategy.release_time;
      e.outcome = Outcome::Picked;
      e.decision_time = t_free;
      e.pick_time = grip_at;
      e.pick_x = p.pick_x;
      e.pick_y = p.pick_y;
      e.wait_time = p.prediction.wait_time;
      e.place_done_time = done;
      e.place_index = static_cast<int>(next_place);
      e.cycle_time = done - t_free;
      e.time_scale = std::min(p.time_scale, p.place_scale);
      e.prediction_iterations = p.prediction.iterations;
      busy_time +=
          p.prediction.t_total + cell.strategy.grip_time + p.place_duration + cell.strategy.release_time;
      const auto& to = cell.output.place_points[next_place];
      robot.x = to.x;
      robot.y = to.y;
      robot.z = to.z;
      robot.rotation = p.place_rotation;
      robot.q = p.place_joints;
      robot.place_index = next_place;
      next_place = (next_place + 1) % cell.output.place_points.size();
      remove[qi] = true;
      t_free = done;
    }
    std::size_t k = 0;
    for (std::size_t qi = 0; qi < queue.size(); ++qi)
      if (!remove[qi]) queue[k++] = queue[qi];
    queue.resize(k);
  }

  // Step 5: statistics.
  Statistics& s = result.stats;
  s.generated = n;
  std::vector<double> cycles;
  cycles.reserve(n);
  double end = 0.0;
  double wait_sum = 0.0;
  for (const auto& e : events) {
    const auto kind = static_cast<std::size_t>(e.kind);
    ++s.generated_by_kind[kind];
    end = std::max(end, e.arrival_time);
    if (e.outcome == Outcome::Picked) {
      ++s.picked;
      cycles.push_back(e.cycle_time);
      wait_sum += e.wait_time;
      if (e.time_scale < 1.0) ++s.slowed_down;
      end = std::max(end, e.place_done_time);
    } else {
      ++s.missed_by_kind[kind];
      ++s.miss_causes[static_cast<std::size_t>(e.cause)];
      end = std::max(end, e.decision_time);
    }
  }
  s.missed = n - s.picked;
  s.duration = end;
  s.picks_per_minute = end > 0.0 ? static_cast<double>(s.picked) * 60.0 / end : 0.0;
  if (!cycles.empty()) {
    s.cycle_mean = std::accumulate(cycles.begin(), cycles.end(), 0.0) / static_cast<double>(cycles.size());
    s.cycle_p95 = percentile(cycles, 0.95);
    s.mean_wait = wait_sum / static_cast<double>(cycles.size());
  }
  s.utilization = end > 0.0 ? std::min(1.0, busy_time / end) : 0.0;
  if (config.record_events) result.events = std::move(events);
  return result;
}

}  // namespace pickline::sim
