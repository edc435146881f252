// Evaluation of the move timeline: the tool point and q4 of a door move at any time (the same
// sample the joint check of step 3 takes), the joints through a continuous inverse kinematics
// with the move's elbow, and the sampling of a whole timeline.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "pickline/motion/scurve.hpp"
#include "pickline/sim/move_timeline.hpp"

namespace pickline::sim {

namespace pk = kinematics;

std::string_view to_string(MoveKind kind) noexcept {
  switch (kind) {
    case MoveKind::Wait:
      return "wait";
    case MoveKind::PickMove:
      return "pick_move";
    case MoveKind::GripDwell:
      return "grip_dwell";
    case MoveKind::PlaceMove:
      return "place_move";
    case MoveKind::ReleaseDwell:
      return "release_dwell";
  }
  return "wait";
}

std::string_view to_string(RobotPhase phase) noexcept {
  switch (phase) {
    case RobotPhase::Idle:
      return "idle";
    case RobotPhase::ToPick:
      return "to_pick";
    case RobotPhase::Down:
      return "down";
    case RobotPhase::Grip:
      return "grip";
    case RobotPhase::Up:
      return "up";
    case RobotPhase::ToPlace:
      return "to_place";
    case RobotPhase::Release:
      return "release";
  }
  return "idle";
}

namespace {

// Horizontal geometry of one tool point for a fixed elbow, in the base frame: the direction
// theta of the point from the base axis, the elbow angle's principal value q2 and
// beta = atan2(a2 sin q2, a1 + a2 cos q2), so that q1 = theta - beta (x_b + i y_b =
// e^{i q1} (a1 + a2 e^{i q2})). Same law of cosines as inverse_all().
struct PlanarAngles {
  double theta{0.0};
  double beta{0.0};
  double q2{0.0};
};

PlanarAngles planar_angles(const pk::ScaraParameters& robot, double x, double y, double elbow_sign) noexcept {
  const double c = std::cos(robot.base.yaw);
  const double s = std::sin(robot.base.yaw);
  const double dx = x - robot.base.x;
  const double dy = y - robot.base.y;
  const double xb = c * dx + s * dy;
  const double yb = -s * dx + c * dy;
  const double a1 = robot.link_lengths[0];
  const double a2 = robot.link_lengths[1];
  const double c2 = std::clamp((xb * xb + yb * yb - a1 * a1 - a2 * a2) / (2.0 * a1 * a2), -1.0, 1.0);
  const double s2 = elbow_sign * std::sqrt(std::max(0.0, 1.0 - c2 * c2));
  return {std::atan2(yb, xb), std::atan2(a2 * s2, a1 + a2 * c2), std::atan2(s2, c2)};
}

pk::JointVector joints_at(const pk::ScaraParameters& robot, const DoorMove& m,
                          const pk::TrajectorySample& p) noexcept {
  const PlanarAngles a = planar_angles(robot, p.x, p.y, m.elbow_sign);
  pk::JointVector q;
  // The base direction changes by less than pi along the straight horizontal projection, so the
  // wrapped difference is the continuous one; beta and q2 are continuous for a fixed elbow.
  q[0] = m.start_joints[0] + pk::wrap_angle(a.theta - m.theta_start) - (a.beta - m.beta_start);
  q[1] = m.start_joints[1] + (a.q2 - m.q2_principal_start);
  q[2] = p.z - robot.base.z;
  q[3] = p.rotation;
  return q;
}

double tool_rotation(const pk::ScaraParameters& robot, const pk::JointVector& q) noexcept {
  return robot.base.yaw + q[0] + q[1] + q[3];
}

}  // namespace

DoorMove make_door_move(const pk::ScaraParameters& robot, path::DoorPath path, const pk::JointVector& start_joints,
                        const pk::JointVector& end_joints) {
  DoorMove m;
  m.path = std::move(path);
  m.start_joints = start_joints;
  m.end_joints = end_joints;
  m.elbow_sign = start_joints[1] >= 0.0 ? 1.0 : -1.0;
  const PlanarAngles a = planar_angles(robot, m.path.p1.x, m.path.p1.y, m.elbow_sign);
  m.theta_start = a.theta;
  m.beta_start = a.beta;
  m.q2_principal_start = a.q2;
  return m;
}

DoorMove make_door_move(const pk::ScaraParameters& robot, path::DoorPath path,
                        std::optional<path::BlendedDoorPath> blended, const pk::JointVector& start_joints,
                        const pk::JointVector& end_joints) {
  DoorMove m = make_door_move(robot, std::move(path), start_joints, end_joints);
  m.blended = std::move(blended);
  return m;
}

pk::TrajectorySample door_move_sample(const path::DoorPath& door, double q4_start, double q4_end,
                                      double t) noexcept {
  const path::DoorTimes& tm = door.times;
  t = std::clamp(t, 0.0, tm.t_total);
  if (t >= tm.t_total) {
    const path::Point3 p = door.point_at_length(door.length);
    return {t, p.x, p.y, p.z, q4_end};
  }
  if (t < tm.t_up) {
    const double s = door.up_profile.duration > 0.0 ? door.up_profile.at(t).s : 0.0;
    const path::Point3 p = door.point_at_length(s);
    return {t, p.x, p.y, p.z, q4_start};
  }
  if (t <= tm.t_up + tm.t_level) return door_level_sample(door, q4_start, q4_end, t);
  const double s = tm.up_length + tm.level_length +
                   (door.down_profile.duration > 0.0 ? door.down_profile.at(t - tm.t_up - tm.t_level).s : 0.0);
  const path::Point3 p = door.point_at_length(s);
  return {t, p.x, p.y, p.z, q4_end};
}

pk::TrajectorySample blended_move_sample(const path::BlendedDoorPath& path, double q4_start, double q4_end,
                                         double t) noexcept {
  const path::BlendedSample b = path.at(t);
  const double frac = path.level_distance > 0.0 ? std::clamp(b.level_s / path.level_distance, 0.0, 1.0)
                                                : (b.level == path::LevelPhase::Waiting ? 0.0 : 1.0);
  return {b.t, b.x, b.y, b.z, q4_start + (q4_end - q4_start) * frac};
}

pk::TrajectorySample door_move_sample(const DoorMove& move, double t) noexcept {
  if (move.blended) return blended_move_sample(*move.blended, move.start_joints[3], move.end_joints[3], t);
  return door_move_sample(move.path, move.start_joints[3], move.end_joints[3], t);
}

pk::JointVector door_move_joints(const pk::ScaraParameters& robot, const DoorMove& move, double t) noexcept {
  return joints_at(robot, move, door_move_sample(move, t));
}

double TimelineEntry::phase_change() const noexcept {
  if (tracking && kind == MoveKind::PickMove) return start + (tracking->plan.meet_time - tracking_time);
  if (tracking && kind == MoveKind::PlaceMove) return start + (tracking->plan.leave_start - tracking_time);
  if (kind == MoveKind::PickMove) {
    if (!move || !move->blended) return start + hold_at + hold_duration;
    const double d = move->descent_start();
    return start + d + (d >= hold_at ? hold_duration : 0.0);
  }
  if (kind == MoveKind::PlaceMove && move) return start + move->rise_end();
  return end();
}

pk::TrajectorySample TrackingMotion::at(double t) const noexcept {
  t = std::clamp(t, 0.0, duration());
  pk::TrajectorySample out;
  out.t = t;
  out.rotation = start_joints[3];
  if (t <= plan.duration) {
    const path::TrackingSample s = plan.at(t);
    out.x = belt_sign * s.x;
    out.y = belt_sign * s.y;
    out.z = s.z;
  } else {
    const path::TrackingSample s = plan.at(plan.duration);
    out.x = belt_sign * s.x;
    out.y = belt_sign * s.y;
    out.z = plan.lift_z - place_descent.at(t - plan.duration).s;
  }
  return out;
}

double TimelineEntry::path_time(double tau) const noexcept {
  if (kind != MoveKind::PickMove || hold_duration <= 0.0 || tau < hold_at) return tau;
  if (tau < hold_at + hold_duration) return hold_at;
  return tau - hold_duration;
}

RobotSample evaluate(const pk::ScaraParameters& robot, const TimelineEntry& e, double t) noexcept {
  RobotSample out;
  t = std::clamp(t, e.start, e.end());
  out.t = t;
  out.move = e.kind;
  out.workpiece = e.workpiece;
  const double tau = t - e.start;
  const bool door = (e.kind == MoveKind::PickMove || e.kind == MoveKind::PlaceMove) && e.move;
  if (e.tracking) {
    const TrackingMotion& m = *e.tracking;
    const pk::TrajectorySample p = m.at(e.tracking_time + tau);
    const pk::Elbow elbow = m.start_joints[1] >= 0.0 ? pk::Elbow::Positive : pk::Elbow::Negative;
    const pk::IkResult ik = pk::inverse_with_elbow(robot, pk::Pose{p.x, p.y, p.z, 0.0}, elbow, m.start_joints);
    out.q = ik.q;  // reachable: the plan's joint check held every 1 ms sample
    out.q[3] = p.rotation;
    out.tcp = {p.x, p.y, p.z, tool_rotation(robot, out.q)};
  } else if (door) {
    const DoorMove& m = *e.move;
    const auto p = door_move_sample(m, e.path_time(tau));
    out.q = joints_at(robot, m, p);
    out.tcp = {p.x, p.y, p.z, tool_rotation(robot, out.q)};
  } else {
    out.q = e.joints;
    out.tcp = {e.point.x, e.point.y, e.point.z, tool_rotation(robot, e.joints)};
  }
  switch (e.kind) {
    case MoveKind::Wait:
      out.phase = RobotPhase::Idle;
      out.workpiece.reset();
      break;
    case MoveKind::PickMove:
      out.phase = t < e.phase_change() ? RobotPhase::ToPick : RobotPhase::Down;
      break;
    case MoveKind::GripDwell:
      out.phase = RobotPhase::Grip;
      break;
    case MoveKind::PlaceMove:
      out.phase = t < e.phase_change() ? RobotPhase::Up : RobotPhase::ToPlace;
      break;
    case MoveKind::ReleaseDwell:
      out.phase = RobotPhase::Release;
      break;
  }
  return out;
}

namespace {

// The state after the last entry: idle at its end pose.
RobotSample idle_after(const pk::ScaraParameters& robot, const TimelineEntry& last, double t) noexcept {
  RobotSample out = evaluate(robot, last, last.end());
  out.t = t;
  out.phase = RobotPhase::Idle;
  out.move = MoveKind::Wait;
  out.workpiece.reset();
  return out;
}

RobotSample initial_state(const MoveTimeline& tl, double t) noexcept {
  RobotSample out;
  out.t = t;
  out.q = tl.initial_joints;
  out.tcp = {tl.initial_point.x, tl.initial_point.y, tl.initial_point.z,
             tool_rotation(tl.robot, tl.initial_joints)};
  return out;
}

// Index of the last entry with start <= t (0 when t is before the first); size() when t is at
// or after the last entry's end.
std::size_t find_entry(const std::vector<TimelineEntry>& entries, double t) noexcept {
  const auto it = std::partition_point(entries.begin(), entries.end(),
                                       [t](const TimelineEntry& e) { return e.start <= t; });
  const auto n = static_cast<std::size_t>(it - entries.begin());
  if (n == 0) return 0;
  if (n == entries.size() && t >= entries.back().end()) return n;
  return n - 1;
}

RobotSample sample_index(const MoveTimeline& tl, std::size_t i, double t) noexcept {
  const auto& entries = tl.entries;
  if (i >= entries.size()) return idle_after(tl.robot, entries.back(), t);
  RobotSample out = evaluate(tl.robot, entries[i], t);
  out.t = t;
  return out;
}

}  // namespace

double MoveTimeline::start_time() const noexcept {
  return entries.empty() ? initial_time : entries.front().start;
}

double MoveTimeline::end_time() const noexcept { return entries.empty() ? initial_time : entries.back().end(); }

RobotSample MoveTimeline::at(double t) const noexcept {
  if (entries.empty()) return initial_state(*this, t);
  return sample_index(*this, find_entry(entries, t), t);
}

std::vector<RobotSample> MoveTimeline::sample(double period) const {
  std::vector<RobotSample> out;
  const double t0 = start_time();
  const double span = end_time() - t0;
  if (!motion::validate_sampling(span, period).ok()) return out;
  const auto n = static_cast<std::size_t>(std::floor(span / period));
  out.reserve(n + 1);
  TimelineSampler sampler(*this);
  for (std::size_t k = 0; k <= n; ++k) {
    const double t = t0 + static_cast<double>(k) * period;
    if (t > t0 + span) break;
    out.push_back(sampler.at(t));
  }
  return out;
}

RobotSample TimelineSampler::at(double t) noexcept {
  const auto& entries = timeline_->entries;
  if (entries.empty()) return timeline_->at(t);
  if (index_ >= entries.size()) index_ = entries.size() - 1;
  if (entries[index_].start > t) {
    index_ = std::min(find_entry(entries, t), entries.size() - 1);
  } else {
    while (index_ + 1 < entries.size() && entries[index_ + 1].start <= t) ++index_;
  }
  const bool after = index_ + 1 == entries.size() && t >= entries.back().end();
  return sample_index(*timeline_, after ? entries.size() : index_, t);
}

}  // namespace pickline::sim
