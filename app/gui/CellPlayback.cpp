#include "CellPlayback.h"

#include <algorithm>
#include <cstdio>
#include <string_view>

#include "pickline/cell/frames.hpp"

namespace pickline::gui {

namespace {

template <typename... Args>
std::string format(const char* f, Args... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, args...);
  return buf;
}

std::string str(std::string_view v) { return std::string(v); }

}  // namespace

PickCyclePlayback::PickCyclePlayback(std::shared_ptr<const WorkbenchPlan> plan) : m_plan(std::move(plan)) {
  if (m_plan && m_plan->isTracking() && m_plan->tracking.planned()) {
    // The tracking pick: E's elbow and joints as the plan's joint check had them.
    m_tracking = true;
    const auto& in = m_plan->trackingInput;
    const kinematics::Pose start{m_plan->effector.x, m_plan->effector.y, in.effector_z, 0.0};
    const auto ik = kinematics::inverse(m_plan->cell.robot, start, kinematics::ElbowRule::Nearest,
                                        in.start_joints.value_or(kinematics::JointVector::Zero()));
    if (ik.status == kinematics::IkStatus::Ok) {
      m_elbow = ik.elbow;  // nearest to E's joints: their elbow
      m_start = ik.q;
    }
    return;
  }
  if (!m_plan || !m_plan->doorPathValid) return;
  m_path = std::shared_ptr<const path::DoorPath>(m_plan, &m_plan->doorPath);
  m_holdAt = m_path->times.t_up + m_path->times.t_level;
  if (m_plan->doorIsPickCycle) {
    const auto& pick = m_plan->selectedPrediction();
    if (pick.reachable && pick.wait_time > 0.0) m_wait = pick.wait_time;
  }
  const auto& p1 = m_plan->doorPath.p1;
  const kinematics::Pose start{p1.x, p1.y, p1.z, 0.0};
  const auto ik = kinematics::inverse(m_plan->cell.robot, start, kinematics::ElbowRule::Nearest,
                                      kinematics::JointVector::Zero());
  if (ik.status == kinematics::IkStatus::Ok) {
    m_elbow = ik.elbow;
    m_start = ik.q;
  }
}

double PickCyclePlayback::endTime() const {
  if (m_tracking) return m_plan->tracking.duration;
  return m_path ? m_path->times.t_total + m_wait : 0.0;
}

double PickCyclePlayback::pathTime(double t) const {
  if (m_tracking) return std::clamp(t, 0.0, endTime());
  if (!m_path) return 0.0;
  t = std::clamp(t, 0.0, endTime());
  if (t <= m_holdAt) return t;
  if (t <= m_holdAt + m_wait) return m_holdAt;
  return std::min(t - m_wait, m_path->times.t_total);
}

std::optional<double> PickCyclePlayback::plotTime(double t) const {
  if (m_tracking) return pathTime(t);  // the tracking plots' axis is the plan's time
  if (!m_path) return std::nullopt;
  return pathTime(t);
}

std::string PickCyclePlayback::description() const {
  if (m_tracking) {
    const auto& t = m_plan->tracking;
    return format("tracking pick, meet %.3f s, grip %.3f s, leave %.3f s, T = %.3f s", t.meet_time, t.grip_start,
                  t.leave_start, t.duration);
  }
  if (!m_path) return "no door path";
  if (m_plan->doorIsPickCycle && m_wait > 0.0)
    return format("pick cycle, T = %.3f s (T_total %.3f s + wait %.3f s above the pick point)", endTime(),
                  m_path->times.t_total, m_wait);
  return m_plan->doorIsPickCycle ? format("pick cycle, T = %.3f s", m_path->times.t_total)
                                 : format("door path without a pick, T = %.3f s", m_path->times.t_total);
}

widgets::CellFrame PickCyclePlayback::frameAt(double t) const {
  widgets::CellFrame f;
  if (!m_plan) return f;
  const double zBelt = m_plan->cell.conveyor.surface_z;
  const double total = endTime();
  t = std::clamp(t, 0.0, total);
  f.time = t;
  path::Point3 tool{m_plan->effector.x, m_plan->effector.y, zBelt};
  const cell::BeltFrame frame = cell::belt_frame(m_plan->cell.conveyor);
  if (m_tracking) {
    const auto s = m_plan->tracking.at(t);
    const cell::CellPoint c = frame.to_cell(pick::Point2{s.x, s.y}, s.z);
    tool = {c.x, c.y, c.z};
  } else if (m_path) {
    const auto s = m_path->at(pathTime(t));
    tool = {s.x, s.y, s.z};
    f.move = widgets::FrameMove{m_path, 0.0};
  }
  std::string arm;
  if (m_elbow) {
    const auto ik = kinematics::inverse_with_elbow(m_plan->cell.robot, {tool.x, tool.y, tool.z, 0.0}, *m_elbow, m_start);
    if (ik.status == kinematics::IkStatus::Ok)
      f.joints = ik.q;
    else
      arm = "  arm: " + str(kinematics::to_string(ik.status));
  } else {
    arm = "  arm: E has no inverse kinematics";
  }
  widgets::FrameWorkpiece d;
  d.id = 0;
  d.kind = sim::WorkpieceKind::RedSquare;
  // Tracking: gripped from the grip's start on (the tool is on it, moving with the belt).
  const bool held = m_tracking ? t >= m_plan->tracking.grip_start : m_plan->doorIsPickCycle && m_path && t >= total;
  const double sign = m_plan->cell.conveyor.direction == cell::BeltDirection::PositiveX ? 1.0 : -1.0;
  d.position = held ? tool
                    : path::Point3{m_plan->workpiece.x + sign * m_plan->input.conveyor_velocity * t, m_plan->workpiece.y,
                                   zBelt};
  d.status = held ? sim::WorkpieceStatus::Held : sim::WorkpieceStatus::BeingPicked;
  f.workpieces.push_back(d);
  f.caption = format(m_tracking ? "tracking pick  t = %.3f / %.3f s" : "pick cycle  t = %.3f / %.3f s", t, total) + arm;
  if (m_wait > 0.0 && t > m_holdAt && t < m_holdAt + m_wait) f.caption += "  waiting above the pick point";
  return f;
}

RunPlayback::RunPlayback(std::shared_ptr<const sim::RunReplay> replay) : m_replay(std::move(replay)) {}

double RunPlayback::startTime() const { return m_replay->start_time(); }
double RunPlayback::endTime() const { return m_replay->end_time(); }

std::string RunPlayback::description() const {
  const auto& r = m_replay->record();
  return format("run of %zu workpieces, %.1f s", r.workpieces.size(), m_replay->end_time());
}

widgets::CellFrame RunPlayback::frameAt(double t) const {
  widgets::CellFrame f;
  if (!m_replay->ok()) return f;
  const auto& rec = m_replay->record();
  t = std::clamp(t, startTime(), endTime());
  f.time = t;
  const auto robot = m_replay->robot(t);
  f.joints = robot.q;
  // The door move executed at t: the last entry starting at or before t.
  const auto& entries = rec.timeline.entries;
  auto it = std::upper_bound(entries.begin(), entries.end(), t,
                             [](double v, const sim::TimelineEntry& e) { return v < e.start; });
  if (it != entries.begin()) {
    const auto& e = *std::prev(it);
    if (e.move && t <= e.end()) f.move = widgets::FrameMove{std::shared_ptr<const path::DoorPath>(e.move, &e.move->path), 0.0};
  }
  const std::size_t arrived = m_replay->arrived_count(t);
  f.workpieces.reserve(std::min<std::size_t>(arrived, 512));
  for (std::size_t id = 0; id < arrived; ++id) {
    const auto& ev = rec.events[id];
    if (ev.outcome == sim::Outcome::Picked && ev.place_done_time + kPlacedVisible < t) continue;
    const auto s = m_replay->workpiece_state(id, t, robot);
    if (s.status == sim::WorkpieceStatus::Placed && ev.place_done_time + kPlacedVisible < t) continue;
    widgets::FrameWorkpiece w;
    w.id = id;
    w.kind = rec.workpieces[id].kind;
    w.position = s.position;
    w.orientation = s.orientation;
    w.status = s.status;
    f.workpieces.push_back(w);
  }
  const auto phase = sim::to_string(robot.phase);
  f.caption = format("run  t = %.3f s  ", t) + str(phase);
  if (robot.workpiece) f.caption += format("  workpiece %zu", *robot.workpiece);
  return f;
}

}  // namespace pickline::gui
