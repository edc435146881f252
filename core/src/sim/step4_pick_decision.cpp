// Step 4a of the line simulation: the pick decision, shared by the offline simulation (step 4b,
// step4_robot_cycle.cpp) and the closed loop of `pickline-cli run`. Whenever the robot is free,
// every piece whose position has reached the controller joins the queue; pieces that can no
// longer be picked are dropped with their cause; the policy orders the rest and the robot
// commits to the first one with a feasible plan (step 3).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "pickline/sim/horizon_sequencing.hpp"
#include "pickline/sim/pick_scheduler.hpp"
#include "sim_internal.hpp"

namespace pickline::sim {

namespace {

detail::RobotState to_state(const SchedulerRobot& r) {
  detail::RobotState s;
  s.x = r.point.x;
  s.y = r.point.y;
  s.z = r.point.z;
  s.rotation = r.rotation;
  s.q = r.joints;
  s.place_index = r.place_index;
  return s;
}

}  // namespace

PickScheduler::PickScheduler(const cell::Cell& cell) : cell_(cell) {
  if (auto v = cell_.validate(); !v.ok()) {
    error_ = v;  // the cell file's pointer, as every cell error
    return;
  }
  reset_robot(0);
}

void PickScheduler::reset_robot(std::size_t index, std::optional<std::size_t> next) {
  if (!ok()) return;
  const auto& points = cell_.output.place_points;
  index = std::min(index, points.size() - 1);
  // The simulation's start state at that place point: elbow by the cell's rule, q4 mid-range.
  const detail::RobotState r = detail::robot_at_place(cell_, index);
  robot_.point = {r.x, r.y, r.z};
  robot_.joints = r.q;
  robot_.rotation = r.rotation;
  robot_.place_index = index;
  robot_.next_place = next ? std::min(*next, points.size() - 1) : (index + 1) % points.size();
}

void PickScheduler::add(const Workpiece& w) {
  if (!ok()) return;
  Entry e;
  e.piece = w;
  const auto frame = detail::belt_frame(cell_);
  e.deadline = detail::area_exit_time(detail::pick_area(cell_, frame), frame, w);
  // Stable insertion by availability: ties keep the order of add().
  const auto at = std::upper_bound(pending_.begin(), pending_.end(), w.detection_time,
                                   [](double t, const Entry& x) { return t < x.piece.detection_time; });
  pending_.insert(at, std::move(e));
}

std::optional<double> PickScheduler::next_available() const noexcept {
  if (pending_.empty()) return std::nullopt;
  return pending_.front().piece.detection_time;
}

std::vector<SchedulerDrop> PickScheduler::drop_all(MissCause cause, double t) {
  std::vector<SchedulerDrop> out;
  for (const auto& e : queue_) out.push_back({e.piece.id, cause, t});
  for (const auto& e : pending_) out.push_back({e.piece.id, cause, t});
  queue_.clear();
  pending_.clear();
  return out;
}

bool PickScheduler::withdraw(std::size_t id) {
  const auto same = [id](const Entry& e) { return e.piece.id == id; };
  return std::erase_if(queue_, same) + std::erase_if(pending_, same) > 0;
}

SchedulerStep PickScheduler::step(double t) {
  SchedulerStep out;
  if (!ok()) return out;

  // Admit every piece whose position has reached the controller. A piece that became available
  // while the robot stood free with an empty queue was "admitted idle": if it cannot be reached,
  // the robot was not to blame (unreachable), otherwise it left while the robot was busy.
  const bool idle = queue_.empty();
  std::size_t admitted = 0;
  while (admitted < pending_.size() && pending_[admitted].piece.detection_time <= t) {
    Entry e = std::move(pending_[admitted++]);
    e.admitted_idle = idle && e.piece.detection_time >= free_since_ - 1e-12;
    queue_.push_back(std::move(e));
  }
  pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(admitted));
  if (queue_.empty()) return out;

  auto cause_of_unreachable = [](const Entry& q) {
    return q.admitted_idle && !q.evaluated ? MissCause::UnreachableInTime : MissCause::LeftWhileBusy;
  };

  // Drop pieces that have already left the pick area (or never meet it) without planning.
  std::erase_if(queue_, [&](const Entry& q) {
    if (q.deadline >= t) return false;
    const bool never = !std::isfinite(q.deadline);
    out.dropped.push_back({q.piece.id, never ? MissCause::UnreachableInTime : cause_of_unreachable(q), t});
    return true;
  });
  if (queue_.empty()) return out;

  const detail::BeltFrame frame = detail::belt_frame(cell_);
  const detail::RobotState robot = to_state(robot_);

  // Candidate order by policy. FIFO and EDF plan lazily in order; STF ranks by the predicted
  // time to the grip (cheap), then plans lazily in that order. Plans are kept only for the
  // candidates actually planned (a plan holds two door paths).
  const cell::SchedulingPolicy policy = cell_.strategy.policy;
  std::vector<std::size_t> order(queue_.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (policy == cell::SchedulingPolicy::EarliestDeadline) {
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return queue_[a].deadline < queue_[b].deadline; });
  } else if (policy == cell::SchedulingPolicy::ShortestTime) {
    // Unreachable candidates sort last and are dropped below.
    std::vector<double> key(queue_.size());
    for (std::size_t qi = 0; qi < queue_.size(); ++qi) {
      const auto pr = detail::predict_pick(cell_, frame, robot, queue_[qi].piece, t);
      key[qi] = pr.reachable ? pr.pick_time : std::numeric_limits<double>::infinity();
    }
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
  } else if (policy == cell::SchedulingPolicy::Horizon) {
    // The next K detections (queue order = availability order) are sequenced on the time model
    // (horizon_sequencing.hpp); candidates are tried by the best sequence that starts with them
    // (most picks, then earliest finish), the pieces beyond the horizon after them by deadline.
    const std::size_t k = std::min<std::size_t>(queue_.size(), static_cast<std::size_t>(cell_.strategy.horizon));
    std::vector<Workpiece> pieces;
    pieces.reserve(k);
    for (std::size_t qi = 0; qi < k; ++qi) pieces.push_back(queue_[qi].piece);
    const HorizonModel model(cell_, std::move(pieces), robot_.point, robot_.joints, robot_.next_place);
    HorizonOptions options;
    options.deadlines = model.deadlines();
    const HorizonSolution sol = solve_horizon(k, t, model.function(), options);
    std::vector<std::size_t> rank(queue_.size(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      const bool ha = a < k, hb = b < k;
      if (ha != hb) return ha;
      if (!ha) return queue_[a].deadline < queue_[b].deadline;
      if (!sol.sequence.empty() && (a == sol.sequence.front()) != (b == sol.sequence.front()))
        return a == sol.sequence.front();
      if (sol.best_picks_from[a] != sol.best_picks_from[b]) return sol.best_picks_from[a] > sol.best_picks_from[b];
      if (sol.best_finish_from[a] != sol.best_finish_from[b]) return sol.best_finish_from[a] < sol.best_finish_from[b];
      return queue_[a].deadline < queue_[b].deadline;
    });
  }

  std::optional<std::size_t> chosen;
  detail::PickPlan plan;
  std::vector<bool> remove(queue_.size(), false);
  for (std::size_t qi : order) {
    Entry& q = queue_[qi];
    plan = cell_.strategy.pick_mode == pick::PickMode::Tracking
               ? detail::plan_tracking(cell_, robot, q.piece, frame.position_in_cell(q.piece, t), robot_.next_place)
               : detail::plan_pick(cell_, frame, robot, q.piece, t, robot_.next_place);
    if (plan.outcome == detail::PlanOutcome::Planned) {
      chosen = qi;
      break;
    }
    // Not pickable from here, now. Unreachable now means unreachable later too (the piece only
    // moves on and the robot can only be later): drop it.
    const MissCause cause =
        plan.outcome == detail::PlanOutcome::JointLimit ? MissCause::JointLimit : cause_of_unreachable(q);
    out.dropped.push_back({q.piece.id, cause, t});
    remove[qi] = true;
  }
  for (auto& q : queue_) q.evaluated = true;

  if (chosen) {
    const std::size_t qi = *chosen;
    const auto& to = cell_.output.place_points[robot_.next_place];
    PickCycle c;
    c.workpiece = queue_[qi].piece.id;
    c.decision_time = t;
    c.pick_time = t + plan.prediction.pick_time;
    c.hold = std::max(0.0, plan.prediction.pick_time - plan.pick_duration);
    c.grip_end = c.pick_time + cell_.strategy.grip_time;
    c.place_end = c.grip_end + plan.place_duration;
    c.release_end = c.place_end + cell_.strategy.release_time;
    c.from_place = robot_.place_index;
    c.place_index = robot_.next_place;
    c.start = robot_.point;
    c.start_rotation = robot_.rotation;
    c.pick_point = {plan.pick_x, plan.pick_y, cell_.conveyor.surface_z};
    c.pick_rotation = plan.pick_rotation;
    c.place_point = {to.x, to.y, to.z};
    c.place_rotation = plan.place_rotation;
    c.start_joints = robot_.joints;
    c.pick_joints = plan.pick_joints;
    c.place_joints = plan.place_joints;
    c.pick_path = std::move(plan.pick_path);
    c.place_path = std::move(plan.place_path);
    c.pick_blended = std::move(plan.pick_blended);
    c.place_blended = std::move(plan.place_blended);
    c.time_scale = plan.time_scale;
    c.place_scale = plan.place_scale;
    c.prediction = plan.prediction;
    c.busy = plan.prediction.t_total + cell_.strategy.grip_time +
             (c.place_blended ? c.place_blended->times.t_total : c.place_path.times.t_total) +
             cell_.strategy.release_time;
    if (plan.tracking) {
      const pick::TrackingPickPlan& tp = plan.tracking->plan;
      c.hold = 0.0;
      c.grip_end = t + tp.grip_end;
      c.place_end = t + plan.tracking->duration();
      c.release_end = c.place_end + cell_.strategy.release_time;
      c.busy = c.release_end - t - plan.prediction.wait_time;
      c.tracking = plan.tracking;
    }

    robot_.point = c.place_point;
    robot_.rotation = c.place_rotation;
    robot_.joints = c.place_joints;
    robot_.place_index = c.place_index;
    robot_.next_place = (c.place_index + 1) % cell_.output.place_points.size();
    free_since_ = c.release_end;
    remove[qi] = true;
    out.cycle = std::move(c);
  }
  std::size_t k = 0;
  for (std::size_t qi = 0; qi < queue_.size(); ++qi)
    if (!remove[qi]) queue_[k++] = std::move(queue_[qi]);
  queue_.resize(k);
  return out;
}

}  // namespace pickline::sim
