#pragma once
//! \file The closed loop of `pickline-cli run` (pickline::cellrun) on a worker thread of the GUI:
//! a live controller or pickline-robot-sim (RunConfig's hosts and ports), or a `run --record`
//! recording replayed through the same loop (RunReplayer). The loop's event lines, its status
//! (every statusPeriodMs) and its end come back as queued signals on the GUI thread; operator
//! requests go to the loop through cellrun::RunControl. docs/dashboard.md.

#include <QObject>
#include <QString>
#include <memory>
#include <thread>

#include "closed_loop_run.hpp"
#include "run_control.hpp"

namespace pickline::gui {

class CellRunner : public QObject {
  Q_OBJECT
 public:
  explicit CellRunner(QObject* parent = nullptr);
  ~CellRunner() override;  // stops a run and joins its thread

  //! Starts a run with `config` (its control, hooks, signal handling are set here); false if one runs.
  //! With `recordPath` the run is recorded there as `pickline-cli run --record` records it (the
  //! same RunRecorder, the same file format, docs/recording.md); a file that cannot be written
  //! ends the run at once (runFinished with the error).
  bool start(cellrun::RunConfig config, const QString& recordPath = {});
  //! Starts the replay of a `run --record` recording at `speed` (0.1..50); false with `error`.
  bool startReplay(const QString& path, double speed, QString* error);
  [[nodiscard]] bool isRunning() const { return m_running; }
  [[nodiscard]] bool isReplay() const { return m_replay; }
  //! An operator request to the running loop (ignored when none runs).
  void request(cellrun::RunRequest request);
  //! Stops a run (RunRequest::Stop) and waits for its thread; true when it ended within `timeoutMs`.
  bool stopAndWait(int timeoutMs = 5000);
  //! Status period of the runs started from now [ms, wall].
  void setStatusPeriodMs(double ms) { m_statusPeriodMs = ms; }
  //! Hooks added to every run started from now, live or replay (the Dashboard's move monitor).
  void setMonitorHooks(std::shared_ptr<cellrun::RunHooks> hooks) { m_monitor = std::move(hooks); }
  //! The cell of the running (or last) run: for a replay the recording's, from its header.
  [[nodiscard]] const cell::Cell& runCell() const { return m_cell; }
  //! The file the running (or last) run records to ("" when it does not record).
  [[nodiscard]] const QString& recordPath() const { return m_recordPath; }

 signals:
  void runStarted();
  //! One event line of the loop (the `--events` JSON).
  void eventLine(const QByteArray& json);
  void statusChanged(const pickline::cellrun::RunStatus& status);
  //! The run ended: its summary JSON (the text `run` prints), exit code and error line.
  void runFinished(const QString& summaryJson, int exitCode, const QString& error);

 private:
  bool launch(cellrun::RunConfig config, std::shared_ptr<cellrun::RunHooks> extra, const QString& recordPath);
  void joinThread();
  std::thread m_thread;
  std::shared_ptr<cellrun::RunControl> m_control;
  bool m_running{false};
  bool m_replay{false};
  double m_statusPeriodMs{50.0};
  std::shared_ptr<cellrun::RunHooks> m_monitor;
  QString m_recordPath;
  cell::Cell m_cell;
};

}  // namespace pickline::gui

Q_DECLARE_METATYPE(pickline::cellrun::RunStatus)
