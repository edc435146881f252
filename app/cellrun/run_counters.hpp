#pragma once
// The operator's counters of a closed-loop run, from the loop's own event lines (the `--events`
// JSON of `pickline-cli run`, RunHooks::event) and its status (RunStatus): for the shift (since
// reset()) and a rolling window of line time; the trends of cycle time, pick timing and position
// error; workpieces that left the pick window unpicked; and the alarm log with the operator's
// acknowledgements. Plain C++ (no Qt): the Dashboard shows it, tests read it. docs/dashboard.md.
#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <string_view>
#include <vector>

#include "pickline/sim/closed_loop.hpp"
#include "run_control.hpp"

namespace pickline::cellrun {

//! Counts over a span of line time.
struct PickCounts {
  std::size_t picked{0};  //!< picked and placed
  std::size_t missed{0};  //!< decided not picked (every cause)
  std::array<std::size_t, sim::kRunMissCauseCount> missCauses{};  //!< per sim::RunMissCause
  double spanS{0.0};            //!< line time the counts cover [s, controller clock]
  double picksPerMinute{0.0};   //!< picked / spanS * 60 (0 while spanS is 0)
};

//! One point of a trend.
struct TrendPoint {
  double t{0.0};      //!< controller time [s]
  double value{0.0};  //!< [s] cycle time, [ms] timing error, [mm] position error
};

//! An alarm as the operator sees it.
struct AlarmEntry {
  int id{0};                //!< alarm id
  int servo{0};             //!< 0 controller, 1..6 servo
  std::string text;         //!< text from the vendor tables (link::DobotAlarmTable)
  double raisedUtc{0.0};    //!< first seen active [s since 1970]
  double acknowledgedUtc{0.0};  //!< acknowledged by the operator [s since 1970]; 0 = not yet
  double clearedUtc{0.0};       //!< no longer active on the controller [s since 1970]; 0 = active
  [[nodiscard]] bool acknowledged() const { return acknowledgedUtc > 0.0; }
  [[nodiscard]] bool cleared() const { return clearedUtc > 0.0; }
};

class RunCounters {
 public:
  //! `windowS`: length of the rolling window [s of line time], (0, 1e6]; `trendPoints`: points
  //! kept per trend.
  explicit RunCounters(double windowS = 300.0, std::size_t trendPoints = 600);

  //! Where a workpiece leaves the pick window: `exitDistance` from the belt entry along the belt
  //! [mm] at the belt speed [mm/s] (from the cell: cell::Cell's pick_window and conveyor).
  void setWindowExit(double exitDistanceMm, double beltSpeed);
  //! A new run (a new controller clock): the rolling window and the pending exits restart; the
  //! shift counts and the alarm log stay.
  void beginRun();
  //! A new shift: everything restarts (the alarm log keeps the alarms still active).
  void resetShift();

  //! One event line of the loop; unknown events are ignored; false for text that is not JSON.
  bool addEvent(std::string_view json);
  //! The loop's status at `utc` [s since 1970]: line time, alarms raised and cleared, link state.
  void addStatus(const RunStatus& status, double utc);
  //! The operator acknowledged alarm `index` of alarms() at `utc`; false if out of range or already.
  bool acknowledge(std::size_t index, double utc);

  [[nodiscard]] const PickCounts& shift() const { return m_shift; }
  //! The counts of the last windowS of line time (up to the last status).
  [[nodiscard]] PickCounts window() const;
  [[nodiscard]] double windowS() const { return m_windowS; }
  [[nodiscard]] std::size_t leftUnpicked() const { return m_left; }  //!< missed pieces past the window exit
  [[nodiscard]] std::size_t detected() const { return m_detected; }  //!< records with a detection
  [[nodiscard]] const std::deque<TrendPoint>& cycleTimes() const { return m_cycle; }  //!< [s]
  [[nodiscard]] const std::deque<TrendPoint>& timingErrors() const { return m_timing; }  //!< signed [ms]
  [[nodiscard]] const std::deque<TrendPoint>& positionErrors() const { return m_position; }  //!< [mm]
  [[nodiscard]] double lastCycleTime() const { return m_cycle.empty() ? 0.0 : m_cycle.back().value; }
  [[nodiscard]] const std::vector<AlarmEntry>& alarms() const { return m_alarms; }
  [[nodiscard]] const RunStatus& status() const { return m_status; }
  [[nodiscard]] bool hasStatus() const { return m_hasStatus; }
  [[nodiscard]] double lineTime() const { return m_now; }  //!< controller time of the last status [s]
  [[nodiscard]] std::uint64_t events() const { return m_events; }  //!< event lines taken
  [[nodiscard]] const std::string& end() const { return m_end; }   //!< the run's end ("" while running)

 private:
  struct Outcome {
    double t;
    bool picked;
    sim::RunMissCause cause;
  };
  void push(std::deque<TrendPoint>& trend, TrendPoint p);
  void advance(double now);
  double m_windowS;
  std::size_t m_trendPoints;
  double m_exitDistance{0.0};
  double m_beltSpeed{0.0};
  PickCounts m_shift;
  double m_shiftStart{-1.0};  // line time of the shift's first record, per run summed into m_shiftSpanBefore
  double m_shiftSpanBefore{0.0};
  std::deque<Outcome> m_recent;  // this run's outcomes within the window
  std::vector<double> m_exits;   // missed pieces' window exits [controller s], a min-heap
  std::size_t m_left{0};
  std::size_t m_detected{0};
  double m_lastPick{-1.0};
  std::deque<TrendPoint> m_cycle, m_timing, m_position;
  std::vector<AlarmEntry> m_alarms;
  RunStatus m_status;
  bool m_hasStatus{false};
  double m_now{0.0};
  std::uint64_t m_events{0};
  std::string m_end;
};

}  // namespace pickline::cellrun
