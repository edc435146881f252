#pragma once
//! \file The operator's Dashboard (issue 10, section 1): the cell's state at a glance (robot mode,
//! line state, link health per source with the age of its last message, a banner when a link is
//! lost), counters for the shift and a rolling window (picked, missed by cause, picks per minute,
//! cycle time with its trend, pick timing and position error trends, belt speed from the encoder,
//! detections waiting, workpieces that left the window unpicked), the alarms (code, text from the
//! vendor tables, raised / acknowledged / cleared) and the line control (Start, Stop, Pause,
//! Continue; Clear error and Reset robot ask to confirm). It runs the closed loop of `pickline-cli
//! run` on a worker thread (CellRunner) against the Connections dock's hosts and ports (a live
//! cell or pickline-robot-sim), or replays a `run --record` recording through the same loop.
//! It records the runs it starts (Record: the same RunRecorder and file as `run --record`, in the
//! recordings folder of the settings) and, at construction, offers back the recordings of that
//! folder that have no end record (orphaned by a crash): Replay / Keep / Delete, in a banner that
//! never blocks. Planned versus executed: every move of the 8 ms feedback against its plan, as a
//! trend (issue 10, section 4). docs/dashboard.md.

#include <QDateTime>
#include <QStringList>
#include <QWidget>
#include <deque>
#include <functional>
#include <memory>
#include <vector>

#include "ExecutedMoves.h"

#include "pickline/cell/cell.hpp"
#include "closed_loop_run.hpp"
#include "run_counters.hpp"

class QCheckBox;
class QDoubleSpinBox;
class QFrame;
class QLabel;
class QPushButton;
class QSpinBox;
class QTableWidget;
class QTimer;

namespace pickline::widgets {
class TrendChart;
}

namespace pickline::gui {

class CellRunner;
struct LiveSettings;

class DashboardPage : public QWidget {
  Q_OBJECT
 public:
  //! `cell`: the cell the loop plans with (the workbench's). `settings`: the hosts and ports to
  //! connect to (the Connections dock's edited settings), read at each Start.
  DashboardPage(std::function<cell::Cell()> cell, std::function<LiveSettings()> settings, QWidget* parent = nullptr);
  ~DashboardPage() override;

  //! What the buttons do, callable from code (tests, headless modes).
  //! Start with the settings and the page's time scale / count; false if a run is active.
  bool startLive();
  //! Start with a full configuration (its hooks are kept; the page adds its own).
  bool startRun(cellrun::RunConfig config);
  //! Replay a `run --record` file; false with an error shown in the status line.
  bool startReplay(const QString& path, double speed);
  void stopRun();
  void pauseLine();
  void continueLine();
  void acknowledgeAlarm();  //!< the selected alarm (or the oldest unacknowledged one)
  void clearError();        //!< asks to confirm, then ClearError()
  void resetRobot();        //!< asks to confirm, then ResetRobot()
  //! Replaces the confirmation dialog (tests): gets the question, returns the answer.
  void setConfirmHandler(std::function<bool(const QString& question)> confirm);
  //! A new shift: the counters restart.
  void resetShift();
  //! Loads vendor alarm texts (Dobot's alarm_controller.json / alarm_servo.json: a name with
  //! "servo" is the servo table) for the next runs; "" or an error naming the file.
  QString loadAlarmTables(const QStringList& files);

  [[nodiscard]] bool isRunning() const;
  [[nodiscard]] const cellrun::RunCounters& counters() const { return m_counters; }
  //! The summary JSON and exit code of the last run that ended ("" / -1 before).
  [[nodiscard]] const QString& lastSummary() const { return m_lastSummary; }
  [[nodiscard]] int lastExitCode() const { return m_lastExit; }
  [[nodiscard]] CellRunner* runner() const { return m_runner; }
  //! The banner's text ("" when hidden).
  [[nodiscard]] QString bannerText() const;
  //! Redraw period [ms] (status updates are coalesced to it), and the last redraws' durations.
  void setRedrawPeriodMs(int ms);
  //! Durations of every redraw so far (refresh of the texts + synchronous repaint) [ms].
  [[nodiscard]] const std::vector<double>& redrawTimesMs() const { return m_redrawMs; }
  //! The same redraws' CPU time of the GUI thread [ms] (on a loaded machine wall time includes waiting).
  [[nodiscard]] const std::vector<double>& redrawCpuMs() const { return m_redrawCpuMs; }
  //! Redraws now (what the refresh timer does); returns its duration [ms].
  double redraw();

  //! Time scale and count of the next live Start (the simulator's --time-scale, `run --count`).
  void setTimeScale(double k);
  void setCount(int count);

  // ---- recording (issue 10, section 3; docs/recording.md "From the GUI") ----
  //! QStandardPaths::AppDataLocation + "/recordings".
  [[nodiscard]] static QString defaultRecordingsFolder();
  //! Where the runs are recorded and orphans are looked for (QSettings "dashboard/recordingsFolder").
  [[nodiscard]] QString recordingsFolder() const { return m_recordingsFolder; }
  void setRecordingsFolder(const QString& folder);
  //! Record the live runs started from now (the Record box; QSettings "dashboard/record").
  void setRecordRuns(bool on);
  [[nodiscard]] bool recordRuns() const;
  //! The file the running or last run was recorded to ("" when it was not).
  [[nodiscard]] QString lastRecording() const { return m_lastRecording; }
  //! Recordings of the folder without an end record, offered back (the first is in the banner).
  [[nodiscard]] const QStringList& offeredRecordings() const { return m_offered; }
  //! True while the folder is being scanned (started by the constructor, off the GUI thread).
  [[nodiscard]] bool isScanningRecordings() const { return m_scanning; }
  //! Scans the recordings folder again (what the constructor does).
  void scanRecordings();
  //! The banner's buttons, for the first offered recording: replay it at 1x (it is then not
  //! offered again), keep it (not offered again), delete it (asks to confirm).
  bool replayOffered();
  void keepOffered();
  bool deleteOffered();

  // ---- planned versus executed (issue 10, section 4) ----
  //! The moves of the rolling window (the last 5 min of line time), oldest first.
  [[nodiscard]] const std::deque<ExecutedMove>& executedMoves() const { return m_executed; }
  //! Moves compared since the run started (also those that left the window).
  [[nodiscard]] std::size_t executedMoveCount() const { return m_executedTotal; }

 signals:
  void runStarted();
  //! The scan of the recordings folder ended; `orphans` are offered (maybe none).
  void recordingsScanned(const QStringList& orphans);
  void runFinished(int exitCode);
  //! Counters or state changed (coalesced to the redraw period).
  void updated();

 private:
  void build();
  void onEvent(const QByteArray& json);
  void onStatus(const cellrun::RunStatus& status);
  void onFinished(const QString& summary, int exitCode, const QString& error);
  void refreshTexts();
  void refreshButtons();
  void refreshAlarms();
  bool confirm(const QString& question);
  void prepareCounters(const cell::Cell& cell);
  void takeFeedback();
  void showOffered();
  void dropOffered();
  [[nodiscard]] QString newRecordingPath() const;

  std::function<cell::Cell()> m_cell;
  std::function<LiveSettings()> m_settings;
  std::function<bool(const QString&)> m_confirm;
  CellRunner* m_runner{nullptr};
  cellrun::RunCounters m_counters;
  QTimer* m_refresh{nullptr};
  bool m_dirty{false};
  bool m_everConnected[3]{false, false, false};
  QString m_lastSummary;
  int m_lastExit{-1};
  QString m_message;
  std::vector<double> m_redrawMs;
  std::vector<double> m_redrawCpuMs;
  QString m_modeColor;
  std::uint64_t m_chartRevision{~std::uint64_t{0}};
  std::size_t m_alarmRows{0};
  link::DobotAlarmTable m_alarmTable;
  QStringList m_alarmFiles;
  QString m_recordingsFolder;
  QString m_lastRecording;
  QStringList m_offered;
  QStringList m_offeredInfo;  // what the banner says about each
  bool m_scanning{false};
  std::shared_ptr<FeedbackTap> m_tap;
  ExecutedMoveTracker m_tracker;
  std::deque<ExecutedMove> m_executed;
  std::size_t m_executedTotal{0};
  std::uint64_t m_movesRevision{0};
  std::uint64_t m_movesDrawn{~std::uint64_t{0}};

  QLabel* m_banner{nullptr};
  QLabel* m_robotMode{nullptr};
  QLabel* m_lineState{nullptr};
  QLabel* m_source{nullptr};
  QTableWidget* m_links{nullptr};
  QTableWidget* m_countTable{nullptr};
  widgets::TrendChart* m_cycleChart{nullptr};
  widgets::TrendChart* m_timingChart{nullptr};
  widgets::TrendChart* m_positionChart{nullptr};
  widgets::TrendChart* m_moveChart{nullptr};
  QFrame* m_orphanBanner{nullptr};
  QLabel* m_orphanText{nullptr};
  QPushButton* m_orphanReplay{nullptr};
  QPushButton* m_orphanKeep{nullptr};
  QPushButton* m_orphanDelete{nullptr};
  QCheckBox* m_record{nullptr};
  QPushButton* m_recordFolder{nullptr};
  QTableWidget* m_alarms{nullptr};
  QPushButton* m_start{nullptr};
  QPushButton* m_stop{nullptr};
  QPushButton* m_pause{nullptr};
  QPushButton* m_continue{nullptr};
  QPushButton* m_replay{nullptr};
  QPushButton* m_ack{nullptr};
  QPushButton* m_clear{nullptr};
  QPushButton* m_reset{nullptr};
  QPushButton* m_newShift{nullptr};
  QPushButton* m_tables{nullptr};
  QDoubleSpinBox* m_timeScale{nullptr};
  QSpinBox* m_count{nullptr};
  QLabel* m_status{nullptr};
};

}  // namespace pickline::gui
