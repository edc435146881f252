#pragma once
// Operator control of a running closed loop from another thread (the GUI's Dashboard), and the
// loop's periodic state snapshot for it. The CLI passes neither: its run is unchanged.
// docs/dashboard.md.
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

namespace pickline::cellrun {

//! An operator request to the loop (taken at its next 1 ms tick).
enum class RunRequest {
  Stop,        //!< end the run now (end "stopped", exit 0), as SIGINT does in the CLI
  Pause,       //!< line pause: no new cycle is committed, the waiting workpieces are let go
  Continue,    //!< end a line pause: committing again
  ClearError,  //!< ClearError() on the controller; with holdOnAlarm the line restarts after it
  ResetRobot,  //!< ResetRobot() on the controller (stops the queue); the line re-enables and homes
};

//! "stop", "pause", "continue", "clear_error", "reset_robot".
[[nodiscard]] inline const char* requestName(RunRequest r) {
  switch (r) {
    case RunRequest::Stop: return "stop";
    case RunRequest::Pause: return "pause";
    case RunRequest::Continue: return "continue";
    case RunRequest::ClearError: return "clear_error";
    case RunRequest::ResetRobot: return "reset_robot";
  }
  return "?";
}

//! Thread-safe mailbox of operator requests (any thread posts, the loop's thread takes).
class RunControl {
 public:
  void post(RunRequest r) {
    std::lock_guard lock(m_mutex);
    m_requests.push_back(r);
  }
  [[nodiscard]] std::vector<RunRequest> take() {
    std::lock_guard lock(m_mutex);
    std::vector<RunRequest> out;
    out.swap(m_requests);
    return out;
  }

 private:
  std::mutex m_mutex;
  std::vector<RunRequest> m_requests;
};

//! The line's state as the loop sees it.
enum class LineState {
  Connecting,    //!< waiting for all links
  Preparing,     //!< links up: waiting for the time base, enabling, homing
  Running,       //!< committing cycles
  Paused,        //!< line pause (RunRequest::Pause)
  Alarm,         //!< an alarm stopped the line (held until ClearError with holdOnAlarm)
  Reconnecting,  //!< the robot link was lost
  Done,          //!< the run ended
};

//! "connecting", "preparing", "running", "paused", "alarm", "reconnecting", "done".
[[nodiscard]] inline const char* lineStateName(LineState s) {
  switch (s) {
    case LineState::Connecting: return "connecting";
    case LineState::Preparing: return "preparing";
    case LineState::Running: return "running";
    case LineState::Paused: return "paused";
    case LineState::Alarm: return "alarm";
    case LineState::Reconnecting: return "reconnecting";
    case LineState::Done: return "done";
  }
  return "?";
}

//! One link (robot = its three ports: the worst of them).
struct LinkHealth {
  bool connected{false};     //!< up now
  double lastMessageAgeMs{-1.0};  //!< age of the last received bytes [ms, wall]; -1 = never
  std::uint64_t messages{0};      //!< received chunks so far
};

//! An alarm active on the controller now (the session's GetErrorID list, texts from the tables).
struct ActiveAlarm {
  int id{0};         //!< alarm id
  int servo{0};      //!< 0 controller, 1..6 servo
  std::string text;  //!< the vendor table's text
};

//! The loop's state, sent to the hooks' status() every statusPeriodMs of wall time.
struct RunStatus {
  double wallS{0.0};        //!< the loop's monotonic clock [s]
  double controllerS{0.0};  //!< the controller's clock now [s] (0 while unknown)
  bool timeValid{false};    //!< controllerS and the belt model are known
  LineState line{LineState::Connecting};  //!< line state
  std::int64_t robotMode{0};  //!< the feedback's RobotMode (link::RobotMode), 0 = no feedback yet
  bool robotEnabled{false};   //!< mode is enabled, running or paused (not disabled, not in error)
  bool emergencyStop{false};  //!< an emergency stop is latched (alarm 1000 of the simulator / E-stop)
  LinkHealth robot;       //!< worst of dashboard, motion, feedback
  LinkHealth encoder;     //!< Modbus encoder
  LinkHealth detections;  //!< camera detections
  double beltSpeed{0.0};  //!< belt speed measured from the encoder [mm/s]; 0 = unknown
  std::size_t detectionsWaiting{0};  //!< detected, not yet committed or dropped (scheduler queue + before the time base)
  std::size_t cyclesOpen{0};         //!< committed cycles not yet resolved
  std::vector<ActiveAlarm> alarms;   //!< alarms active now
};

}  // namespace pickline::cellrun
