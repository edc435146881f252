// The simulated Dobot controller (docs/robot-sim.md, sections 4 to 6).
#include "RobotController.h"

#include <cmath>

#include "DobotFrames.h"

namespace pickline::robotsim {

using link::DobotCommand;
using nlohmann::ordered_json;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;

ordered_json poseJson(const kinematics::Pose& p) {
  return {{"x", p.x}, {"y", p.y}, {"z", p.z}, {"r", p.rotation}};
}

std::uint8_t ratioByte(int r) { return static_cast<std::uint8_t>(std::clamp(r, 0, 255)); }

const char* itemName(const PlannedMove* move) { return move ? moveKindName(move->kind()) : "Wait"; }

}  // namespace

RobotController::RobotController(ControllerConfig config, GroundTruthLog& log, VacuumHandler& vacuum)
    : m_config(std::move(config)), m_log(log), m_vacuum(vacuum) {
  m_planner.cell = &m_config.cell;
  m_planner.limits = controllerLimits(m_config.cell, m_config.scales);
  m_planner.samplePeriod = 0.001;
  m_rules.max_digital_output = 16;
  m_rules.max_digital_input = 32;
  const auto ik = kinematics::inverse(m_config.cell.robot, m_config.home, m_config.cell.strategy.elbow_rule,
                                      kinematics::JointVector::Zero());
  m_set.q = literalRotation(m_config.cell.robot, ik.q, m_config.home.rotation);
  m_set.pose = kinematics::forward(m_config.cell.robot, m_set.q);
  m_queueEndJoints = m_set.q;
}

link::DobotReply RobotController::reply(int errorId, const link::DobotRequest& request, std::string values) const {
  return link::DobotReply{errorId, std::move(values), request.text.empty() ? link::encode_request(request) : request.text};
}

int RobotController::mode() const noexcept {
  if (alarmActive()) return static_cast<int>(link::RobotMode::Error);
  if (!m_enabled) return static_cast<int>(link::RobotMode::Disabled);
  if (m_paused) return static_cast<int>(link::RobotMode::Pause);
  if (busy()) return static_cast<int>(link::RobotMode::Running);
  return static_cast<int>(link::RobotMode::Enable);
}

void RobotController::logMode(double t) {
  const int m = mode();
  if (m == m_lastMode) return;
  m_log.write(t, "mode", {{"mode", m}, {"previous", m_lastMode}, {"text", link::robot_mode_text(m)}});
  m_lastMode = m;
}

std::uint64_t RobotController::digitalInputs() const noexcept {
  return m_vacuum.holding() ? (std::uint64_t{1} << (m_config.vacuumDi - 1)) : 0;
}

link::DobotReply RobotController::dashboard(const link::DobotRequest& request, double t) {
  const link::DobotCallParse parsed = link::parse_call(request, link::DobotPort::Dashboard, m_rules);
  if (!parsed.check.ok()) return reply(parsed.check.error_id, request);
  const link::DobotCall& call = parsed.call;
  link::DobotReply rep = reply(0, request);
  switch (call.command) {
    case DobotCommand::EnableRobot:
      if (alarmActive()) {
        rep.error_id = -1;
        break;
      }
      if (call.payload) m_payload = *call.payload;
      setEnabled(true, t, "EnableRobot");
      break;
    case DobotCommand::DisableRobot:
      setEnabled(false, t, "DisableRobot");
      break;
    case DobotCommand::ClearError:
      clearErrors(t, "ClearError");
      break;
    case DobotCommand::ResetRobot:
      stopAndClear(t, "ResetRobot");
      break;
    case DobotCommand::RobotMode:
      rep.values = std::to_string(mode());
      break;
    case DobotCommand::GetPose: {
      const int user = call.user_tool ? (*call.user_tool)[0] : 0;
      rep.values = link::format_pose_values(cellToUser(m_config.cell.robot.base, m_set.pose, user));
      break;
    }
    case DobotCommand::GetAngle: {
      link::JointPose j;
      for (int i = 0; i < 4; ++i) j.q[i] = m_set.q[i];
      rep.values = link::format_angle_values(j, link::ArmKind::Scara);
      break;
    }
    case DobotCommand::GetErrorID:
      rep.values = link::format_alarm_ids(m_alarms);
      break;
    case DobotCommand::EmergencyStop:
      emergencyStop(t, "EmergencyStop");
      break;
    case DobotCommand::SpeedFactor: m_speedFactor = call.ratio; break;
    case DobotCommand::SpeedL: m_speedL = call.ratio; break;
    case DobotCommand::AccL: m_accL = call.ratio; break;
    case DobotCommand::SpeedJ: m_speedJ = call.ratio; break;
    case DobotCommand::AccJ: m_accJ = call.ratio; break;
    case DobotCommand::CP: m_cp = call.ratio; break;
    case DobotCommand::Arch: m_archIndex = call.index; break;
    case DobotCommand::DI: {
      const bool high = call.index >= 1 && call.index <= 64 && ((digitalInputs() >> (call.index - 1)) & 1U);
      rep.values.assign(1, high ? '1' : '0');
      break;
    }
    case DobotCommand::DO: {
      if (!m_enabled || alarmActive()) {
        rep.error_id = -1;
        break;
      }
      QueueItem item;
      item.type = QueueItem::Type::DigitalOut;
      item.seq = m_nextSeq++;
      item.index = call.index;
      item.status = call.status;
      m_log.write(t, "queued", {{"seq", item.seq}, {"command", "DO"}, {"index", item.index}, {"status", item.status ? 1 : 0}});
      m_queue.push_back(std::move(item));
      break;
    }
    case DobotCommand::Continue:
      setPaused(false, t, "Continue");
      break;
    default:
      rep.error_id = link::kErrorUnknownCommand;  // motion commands are refused by parse_call already
      break;
  }
  logMode(t);
  return rep;
}

std::optional<link::DobotReply> RobotController::motion(const link::DobotRequest& request, double t,
                                                        std::uint64_t token) {
  const link::DobotCallParse parsed = link::parse_call(request, link::DobotPort::Motion, m_rules);
  if (!parsed.check.ok()) return reply(parsed.check.error_id, request);
  const link::DobotCall& call = parsed.call;
  if (call.command == DobotCommand::Sync) {
    if (!busy()) return reply(0, request);
    QueueItem item;
    item.type = QueueItem::Type::Sync;
    item.seq = m_nextSeq++;
    item.token = token;
    m_queue.push_back(std::move(item));
    return std::nullopt;
  }
  if (call.command == DobotCommand::Wait) {
    if (!m_enabled || alarmActive()) {
      m_log.write(t, "refused", {{"text", request.text}, {"error_id", -1},
                                 {"reason", alarmActive() ? "an alarm is active" : "the robot is not enabled"}});
      return reply(-1, request);
    }
    QueueItem item;
    item.type = QueueItem::Type::Wait;
    item.seq = m_nextSeq++;
    item.wait = call.wait_ms * 1e-3;
    m_log.write(t, "queued", {{"seq", item.seq}, {"command", "Wait"}, {"duration", item.wait}});
    m_queue.push_back(std::move(item));
    logMode(t);
    return reply(0, request);
  }
  return queueMove(call, request, t);
}

std::optional<link::DobotReply> RobotController::queueMove(const link::DobotCall& call,
                                                           const link::DobotRequest& request, double t) {
  if (!m_enabled || alarmActive()) {
    m_log.write(t, "refused", {{"text", request.text}, {"error_id", -1},
                               {"reason", alarmActive() ? "an alarm is active" : "the robot is not enabled"}});
    return reply(-1, request);
  }
  MoveKind kind = MoveKind::MovL;
  if (call.command == DobotCommand::MovJ) kind = MoveKind::MovJ;
  else if (call.command == DobotCommand::Jump) kind = MoveKind::Jump;
  else if (call.command != DobotCommand::MovL) {
    m_log.write(t, "refused", {{"text", request.text}, {"error_id", -1}, {"reason", "command not executed by the simulator"}});
    return reply(-1, request);
  }
  const int user = call.options.user.value_or(0);
  const kinematics::Pose target = userToCell(m_config.cell.robot.base, call.target, user);
  MoveRatios ratios;
  ratios.speedFactor = m_speedFactor;
  if (kind == MoveKind::MovJ) {
    ratios.speed = call.options.speed.value_or(m_speedJ);
    ratios.acc = call.options.acc.value_or(m_accJ);
  } else {
    ratios.speed = call.options.speed.value_or(m_speedL);
    ratios.acc = call.options.acc.value_or(m_accL);
  }
  const int archIndex = call.options.arch.value_or(m_archIndex);
  const PlanOutcome outcome =
      m_planner.plan(kind, m_queueEndJoints, target, ratios, m_config.arch[static_cast<std::size_t>(archIndex)]);
  if (outcome.refusal) {
    m_log.write(t, "refused", {{"text", request.text}, {"command", moveKindName(kind)},
                               {"error_id", outcome.refusal->errorId}, {"reason", outcome.refusal->reason},
                               {"target", poseJson(target)}});
    return reply(outcome.refusal->errorId, request);
  }
  QueueItem item;
  item.type = QueueItem::Type::Move;
  item.seq = m_nextSeq++;
  item.move = *outcome.move;
  m_queueEndJoints = item.move->targetJoints();
  m_log.write(t, "queued", {{"seq", item.seq}, {"command", moveKindName(kind)}, {"target", poseJson(target)},
                            {"user", user}, {"arch", archIndex}, {"duration", item.move->duration()},
                            {"speed_scaling", item.move->speedScaling()},
                            {"ratios", {{"speed_factor", ratios.speedFactor}, {"speed", ratios.speed}, {"acc", ratios.acc}}}});
  m_queue.push_back(std::move(item));
  logMode(t);
  return reply(0, request);
}

void RobotController::executeDigitalOut(const QueueItem& item, double t) {
  // Indices above 64 (extension modules, 100..1000) are accepted and logged; the feedback's
  // DigitalOutputs holds bits 1..64 only.
  const std::uint64_t bit = item.index <= 64 ? std::uint64_t{1} << (item.index - 1) : 0;
  const bool before = (m_do & bit) != 0;
  m_do = item.status ? (m_do | bit) : (m_do & ~bit);
  m_log.write(t, "do", {{"seq", item.seq}, {"index", item.index}, {"status", item.status ? 1 : 0}});
  if (item.index == m_config.vacuumDo && before != item.status)
    m_vacuum.vacuumChanged(item.status, m_set.pose, !(m_current && m_current->move), t);
}

void RobotController::logEnd(const QueueItem& item, double end, bool aborted, const char* why) {
  ordered_json f{{"seq", item.seq},
                 {"command", itemName(item.move ? &*item.move : nullptr)},
                 {"pose", poseJson(m_set.pose)},
                 {"duration", aborted ? end - m_currentStart : item.duration()},
                 {"started", m_currentStart},
                 {"aborted", aborted}};
  if (why) f["why"] = why;
  m_log.write(end, "move_end", f);
}

// One 1 ms step. Queued items run back to back in exact simulated time: an item starts at the
// previous one's end (not at the next step), a DO executes at the end of the move before it, so
// the controller's schedule is the sum of the durations (docs/robot-sim.md, section 5).
void RobotController::step(double t) {
  const kinematics::JointVector qdPrev = m_set.qd;
  double free = t;  // when the executor can take the next item
  if (m_current) {
    const double end = m_currentStart + m_current->duration();
    if (t >= end) {
      if (m_current->move) m_set = m_current->move->at(m_current->move->duration(), m_set.q);
      logEnd(*m_current, end, false);
      m_current.reset();
      free = end;
    } else if (m_current->move) {
      m_set = m_current->move->at(t - m_currentStart, m_set.q);
    }
  }
  while (!m_current && !m_queue.empty() && !m_paused && m_enabled && !alarmActive()) {
    QueueItem item = std::move(m_queue.front());
    m_queue.pop_front();
    if (item.type == QueueItem::Type::DigitalOut) {
      executeDigitalOut(item, free);
      continue;
    }
    if (item.type == QueueItem::Type::Sync) {
      m_syncDone.push_back({item.token, 0});
      continue;
    }
    m_currentStart = free;
    if (item.move) {
      const PlannedMove& move = *item.move;
      m_log.write(free, "move_start", {{"seq", item.seq}, {"command", moveKindName(move.kind())},
                                       {"start", poseJson(move.start())}, {"target", poseJson(move.target())},
                                       {"duration", move.duration()}, {"speed_scaling", move.speedScaling()}});
    } else {
      m_log.write(free, "move_start", {{"seq", item.seq}, {"command", "Wait"}, {"duration", item.wait}, {"speed_scaling", 1.0}});
    }
    const double end = free + item.duration();
    if (end <= t) {
      // Over before this step: done, the next item starts at its end.
      if (item.move) m_set = item.move->at(item.move->duration(), m_set.q);
      logEnd(item, end, false);
      free = end;
      continue;
    }
    if (item.move) m_set = item.move->at(t - free, m_set.q);
    m_current = std::move(item);
  }
  if (!m_current) {
    m_set.qd.setZero();
    m_set.velocity = {0.0, 0.0, 0.0, 0.0};
  }
  m_qdd = (m_set.qd - qdPrev) / 0.001;
  m_vacuum.toolMoved(m_set.pose, t);
  logMode(t);
}

std::vector<SyncDone> RobotController::takeSyncDone() {
  std::vector<SyncDone> out;
  out.swap(m_syncDone);
  return out;
}

void RobotController::stopAndClear(double t, const char* why) {
  if (m_current) {
    logEnd(*m_current, t, true, why);
    m_current.reset();
  }
  std::size_t dropped = 0;
  for (const auto& item : m_queue) {
    if (item.type == QueueItem::Type::Sync) m_syncDone.push_back({item.token, -1});
    else ++dropped;
  }
  if (dropped > 0 || !m_queue.empty()) m_log.write(t, "queue_cleared", {{"dropped", dropped}, {"why", why}});
  m_queue.clear();
  // Stop at once (no deceleration): the setpoint stays where it is, at rest.
  m_set.qd.setZero();
  m_set.velocity = {0.0, 0.0, 0.0, 0.0};
  m_queueEndJoints = m_set.q;
  logMode(t);
}

void RobotController::setEnabled(bool enabled, double t, const char* source) {
  if (!enabled) stopAndClear(t, source);
  if (enabled && !m_enabled) m_everEnabled = true;
  m_enabled = enabled;
  m_log.write(t, enabled ? "enabled" : "disabled", {{"source", source}});
  logMode(t);
}

void RobotController::raiseAlarm(int id, int servo, const std::string& text, double t) {
  if (servo >= 1 && servo <= 6) {
    if (m_alarms.servos.size() < 6) m_alarms.servos.resize(6);
    m_alarms.servos[static_cast<std::size_t>(servo - 1)].push_back(id);
  } else {
    m_alarms.controller.push_back(id);
  }
  m_alarmText = text;
  m_log.write(t, "alarm", {{"id", id}, {"servo", servo}, {"text", text}, {"cleared", false}});
  stopAndClear(t, "alarm");
}

void RobotController::emergencyStop(double t, const char* source) {
  m_log.write(t, "emergency_stop", {{"source", source}});
  m_estop = true;
  raiseAlarm(m_config.estopAlarmId, 0, "emergency stop (simulator alarm)", t);
  m_enabled = false;
  logMode(t);
}

void RobotController::clearErrors(double t, const char* source) {
  const bool had = alarmActive();
  m_alarms = {};
  m_alarmText.clear();
  if (m_estop) m_enabled = false;  // drives stay off after an emergency stop: EnableRobot again
  m_estop = false;
  if (had) m_log.write(t, "alarm", {{"cleared", true}, {"source", source}});
  logMode(t);
}

void RobotController::setPaused(bool paused, double t, const char* source) {
  if (paused == m_paused) return;
  m_paused = paused;
  m_log.write(t, paused ? "paused" : "resumed", {{"source", source}});
  logMode(t);
}

link::FeedbackPacket RobotController::feedback(double t) const {
  link::FeedbackPacket p;
  const auto& base = m_config.cell.robot.base;
  p.digital_inputs = digitalInputs();
  p.digital_outputs = m_do;
  p.robot_mode = static_cast<std::uint64_t>(mode());
  p.time_stamp = static_cast<std::uint64_t>(std::llround(t * 1000.0));
  p.speed_scaling = m_current && m_current->move ? m_current->move->speedScaling() : 1.0;
  const auto wire = [](const kinematics::JointVector& q) {
    return link::Double6{q[0] * kDeg, q[1] * kDeg, q[2], q[3] * kDeg, 0.0, 0.0};
  };
  p.q_actual = p.q_target = wire(m_set.q);
  p.qd_actual = p.qd_target = wire(m_set.qd);
  p.qdd_target = wire(m_qdd);
  const link::CartesianPose tool = cellToUser(base, m_set.pose, 0);
  p.tool_vector_actual = p.tool_vector_target = {tool.x, tool.y, tool.z, tool.r * kDeg, 0.0, 0.0};
  const auto v = cellVelocityToBase(base, m_set.velocity);
  p.tcp_speed_actual = p.tcp_speed_target = {v[0], v[1], v[2], v[3] * kDeg, 0.0, 0.0};
  p.load = m_payload.load;
  if (m_payload.center) {
    p.center_x = (*m_payload.center)[0];
    p.center_y = (*m_payload.center)[1];
    p.center_z = (*m_payload.center)[2];
  }
  p.robot_type = 2;  // M1 Pro
  p.run_queued_cmd = busy() && !m_paused ? 1 : 0;
  p.pause_cmd_flag = m_paused ? 1 : 0;
  p.velocity_ratio = ratioByte(m_speedJ);
  p.acceleration_ratio = ratioByte(m_accJ);
  p.xyz_velocity_ratio = ratioByte(m_speedL);
  p.xyz_acceleration_ratio = ratioByte(m_accL);
  p.enable_status = m_enabled ? 1 : 0;
  p.running_status = m_current && m_current->move ? 1 : 0;
  p.error_status = alarmActive() ? 1 : 0;
  return p;
}

}  // namespace pickline::robotsim
