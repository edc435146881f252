#pragma once
// The simulated Dobot controller: robot state (enabled, alarms, ratios, digital I/O), the motion
// queue and its 1 ms executor, the dashboard and motion-port command semantics, and the feedback
// packet. Plain C++ (no Qt, no sockets): the servers (SimServer) feed it parsed requests and the
// clock. docs/robot-sim.md, sections 4 to 6.
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "ControllerMotion.h"
#include "GroundTruthLog.h"
#include "pickline/link/dobot_commands.hpp"
#include "pickline/link/dobot_feedback.hpp"
#include "pickline/link/dobot_status.hpp"
#include "pickline/link/dobot_text.hpp"

namespace pickline::robotsim {

//! Who is told about the vacuum (the belt world judges picks and places).
class VacuumHandler {
 public:
  virtual ~VacuumHandler() = default;
  //! The vacuum output changed at simulated time t [s] with the tool at `tool` (cell frame);
  //! `atRest`: no move is being executed.
  virtual void vacuumChanged(bool on, const kinematics::Pose& tool, bool atRest, double t) = 0;
  //! The tool moved (the held workpiece follows it).
  virtual void toolMoved(const kinematics::Pose& tool, double t) = 0;
  //! True while a workpiece is held (the vacuum sensor input).
  [[nodiscard]] virtual bool holding() const = 0;
};

//! Settings of the controller.
struct ControllerConfig {
  cell::Cell cell;                          //!< robot, limits, heights
  ModelScales scales;                       //!< --speed-scale, --accel-scale, --jerk-scale
  std::array<ArchParameters, 10> arch{};    //!< Jump arch table (cell-frame zLimit)
  kinematics::Pose home;                    //!< start pose, cell frame
  int vacuumDo{1};                          //!< DO index of the vacuum, 1..16
  int vacuumDi{1};                          //!< DI index of the "held" sensor, 1..32
  int estopAlarmId{1000};                   //!< controller alarm id latched by an emergency stop
};

//! A Sync() that completed (or failed when the queue was cleared).
struct SyncDone {
  std::uint64_t token{0};  //!< what the server passed with the request
  int errorId{0};          //!< 0 or -1
};

class RobotController {
 public:
  RobotController(ControllerConfig config, GroundTruthLog& log, VacuumHandler& vacuum);

  //! A dashboard request at simulated time t [s] (SimFault / SimTime are the server's).
  [[nodiscard]] link::DobotReply dashboard(const link::DobotRequest& request, double t);
  //! A motion-port request. Returns the reply now, or nothing for a Sync that waits for the
  //! queue (it completes later in takeSyncDone() with `token`).
  [[nodiscard]] std::optional<link::DobotReply> motion(const link::DobotRequest& request, double t,
                                                       std::uint64_t token);
  //! One 1 ms step at simulated time t [s] (t = step * 0.001).
  void step(double t);
  //! Syncs completed since the last call.
  [[nodiscard]] std::vector<SyncDone> takeSyncDone();
  //! The feedback packet of the present state (TimeStamp = t in ms).
  [[nodiscard]] link::FeedbackPacket feedback(double t) const;

  // Faults and the Epson front end.
  void raiseAlarm(int id, int servo, const std::string& text, double t);
  void emergencyStop(double t, const char* source);
  void setPaused(bool paused, double t, const char* source);
  void clearErrors(double t, const char* source);
  void setEnabled(bool enabled, double t, const char* source);
  void stopAndClear(double t, const char* why);

  [[nodiscard]] int mode() const noexcept;
  [[nodiscard]] bool enabled() const noexcept { return m_enabled; }
  [[nodiscard]] bool alarmActive() const noexcept { return m_alarms.any() || m_estop; }
  [[nodiscard]] bool estopLatched() const noexcept { return m_estop; }
  [[nodiscard]] bool paused() const noexcept { return m_paused; }
  [[nodiscard]] bool busy() const noexcept { return m_current.has_value() || !m_queue.empty(); }
  [[nodiscard]] const link::DobotAlarmIds& alarms() const noexcept { return m_alarms; }
  //! Text of the most recent active alarm ("" when none).
  [[nodiscard]] const std::string& alarmText() const noexcept { return m_alarmText; }
  [[nodiscard]] const Setpoint& setpoint() const noexcept { return m_set; }
  [[nodiscard]] std::uint64_t digitalOutputs() const noexcept { return m_do; }
  [[nodiscard]] std::uint64_t digitalInputs() const noexcept;
  //! True once EnableRobot has succeeded (the stream start trigger).
  [[nodiscard]] bool everEnabled() const noexcept { return m_everEnabled; }
  [[nodiscard]] const ControllerConfig& config() const noexcept { return m_config; }

 private:
  struct QueueItem {
    enum class Type { Move, DigitalOut, Sync, Wait } type{Type::Move};
    std::uint64_t seq{0};
    std::optional<PlannedMove> move;
    double wait{0.0};  // Wait: rest [s]
    [[nodiscard]] double duration() const { return type == Type::Wait ? wait : move ? move->duration() : 0.0; }
    int index{0};
    bool status{false};
    std::uint64_t token{0};
  };
  std::optional<link::DobotReply> queueMove(const link::DobotCall& call, const link::DobotRequest& request, double t);
  void logMode(double t);
  void executeDigitalOut(const QueueItem& item, double t);
  void logEnd(const QueueItem& item, double end, bool aborted, const char* why = nullptr);
  link::DobotReply reply(int errorId, const link::DobotRequest& request, std::string values = {}) const;

  ControllerConfig m_config;
  GroundTruthLog& m_log;
  VacuumHandler& m_vacuum;
  MovePlanner m_planner;

  bool m_enabled{false};
  bool m_everEnabled{false};
  bool m_paused{false};
  bool m_estop{false};
  link::DobotAlarmIds m_alarms;
  std::string m_alarmText;
  int m_lastMode{4};

  int m_speedFactor{100}, m_speedL{100}, m_accL{100}, m_speedJ{100}, m_accJ{100}, m_cp{0}, m_archIndex{0};
  link::EnablePayload m_payload;
  std::uint64_t m_do{0};

  std::deque<QueueItem> m_queue;
  std::uint64_t m_nextSeq{1};
  kinematics::JointVector m_queueEndJoints{kinematics::JointVector::Zero()};
  std::optional<QueueItem> m_current;  // the move or rest being executed
  double m_currentStart{0.0};          // its exact start [s] (the previous item's end, or the step it was taken)
  Setpoint m_set;
  kinematics::JointVector m_qdd{kinematics::JointVector::Zero()};
  std::vector<SyncDone> m_syncDone;
  link::DobotRules m_rules;
};

}  // namespace pickline::robotsim
