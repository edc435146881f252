#pragma once
// `pickline-cli run`: closed-loop picking against a live controller (or pickline-robot-sim).
// The decision logic is core's (sim::PickScheduler, the same as the offline simulation's); this
// layer does the I/O and the timing: it connects the Dobot, encoder and detection sessions of
// app/link, keeps the controller's clock (feedback TimeStamp) and the belt (encoder) in one time
// base, turns each committed PickCycle into queued controller commands, measures every pick
// from the 8 ms feedback and accounts for every workpiece. docs/closed-loop.md.
#include <QString>
#include <cstdint>
#include <memory>
#include <string>

#include "pickline/cell/cell.hpp"
#include "pickline/link/dobot_status.hpp"
#include "pickline/sim/closed_loop.hpp"
#include "run_control.hpp"

namespace pickline::cellrun {

class RunHooks;

//! How the client times the moves on the controller.
enum class RunTiming {
  Queue,  //!< timed rests (`Wait(ms)`) keep the controller's queue ahead: its own clock times every move
  Send,   //!< no rests: a move that must start at an instant is sent then (latency compensated)
};

//! Settings of one closed-loop run (the `run` flags; docs/closed-loop.md).
struct RunConfig {
  QString robotHost{QStringLiteral("127.0.0.1")};  //!< controller address (--robot)
  quint16 dashboardPort{29999};                    //!< --dashboard-port
  quint16 motionPort{30003};                       //!< --motion-port
  quint16 feedbackPort{30004};                     //!< --feedback-port
  QString encoderHost{QStringLiteral("127.0.0.1")};  //!< --encoder HOST:PORT
  quint16 encoderPort{5020};
  QString detectionsHost{QStringLiteral("127.0.0.1")};  //!< --detections HOST:PORT
  quint16 detectionsPort{5030};
  cell::Cell cell;              //!< --cell (default: the built-in cell)
  std::uint64_t count{0};       //!< --count: complete once id count-1 is seen and all decided; 0 = no limit
  double timeScale{1.0};        //!< --time-scale: the controller's clock runs this much faster than the wall clock
  double timeoutS{0.0};         //!< --timeout: wall-clock limit of the whole run [s]; 0 = none
  double linkTimeoutS{10.0};    //!< --link-timeout: a link down this long has failed for good [s, wall]
  double leadMs{100.0};         //!< --lead-ms: decide and send this much wall time before the robot is free [ms]
  RunTiming timing{RunTiming::Queue};  //!< --timing queue|send
  int vacuumDo{1};              //!< --vacuum-do
  int heldDi{1};                //!< --held-di
  //! --pick-arch: Arch index of the pick Jumps. The controller's entry must hold the cell's pick
  //! arch: zLimit = surface + L_down, StartHeight/EndHeight = /heights/pick_arch (blended door) or
  //! >= the heights (sequential). pickline-robot-sim sets index 1 so from its cell.
  int pickArch{1};
  //! --place-arch: Arch index of the place Jumps: zLimit = surface + L_up, /heights/place_arch
  //! (pickline-robot-sim: index 2).
  int placeArch{2};
  double countsPerMm{100.0};    //!< --counts-per-mm of the encoder
  std::string eventsPath;       //!< --events FILE: one JSON line per event (flushed)
  std::shared_ptr<RunHooks> hooks;  //!< issue 10: --history, --record, replay (run_hooks.hpp); may be null
  // The GUI's Dashboard (docs/dashboard.md); the CLI keeps the defaults.
  std::shared_ptr<RunControl> control;  //!< operator requests (Stop, Pause, ...); may be null
  bool holdOnAlarm{false};      //!< an alarm holds the line until ClearError instead of ending the run
  bool installSignalHandlers{true};  //!< SIGINT/SIGTERM end the run (the CLI); false on a GUI thread
  double statusPeriodMs{0.0};   //!< hooks' status() period [ms, wall]; 0 = never
  link::DobotAlarmTable alarmTable;  //!< alarm texts (the built-in ones plus the vendor files the user loaded)
};

//! Result of a run: the summary and the exit code (0 completed, 1 link failed / alarm / timeout).
struct RunOutcome {
  sim::RunSummary summary;
  int exitCode{0};
  std::string error;  //!< the `error:` line for exit 1
};

//! Runs the closed loop to its end in its own Qt event loop on the calling thread (a
//! QCoreApplication must exist; any thread with no other event loop running on it).
[[nodiscard]] RunOutcome runClosedLoop(const RunConfig& config);

}  // namespace pickline::cellrun

namespace pickline::cli {
using cellrun::RunConfig;
using cellrun::runClosedLoop;
using cellrun::RunOutcome;
using cellrun::RunTiming;
}  // namespace pickline::cli
