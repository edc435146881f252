#pragma once
//! \file The "Line simulation" tab: runs sim::LineSimulation for the workbench's cell (with the
//! panel's values) on a worker thread (SimulationRunner) with a progress bar and Cancel; live
//! counters (picked, missed, picks/min, simulated time); a chart of the miss causes and a
//! histogram of the cycle times; the event log as a table, exportable as CSV (the columns of
//! `pickline-cli simulate --events`); "Play in 3D" hands the finished run to the 3D cell. The
//! "Sweep" sub-tab evaluates picks/min over a grid of two parameters (heat map).

#include <QWidget>
#include <functional>
#include <memory>

#include "SimulationRunner.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTableView;
class QTabWidget;

namespace pickline::widgets {
class BarChartView;
class EventLogModel;
class HeatMapView;
}  // namespace pickline::widgets

namespace pickline::gui {

//! The event log as CSV, the columns of `pickline-cli simulate --events` (numbers as the
//! shortest text that reads back as the same double).
[[nodiscard]] std::string eventLogCsv(const cell::Cell& cell, const std::vector<sim::WorkpieceEvent>& events);

class SimulationPage : public QWidget {
  Q_OBJECT
 public:
  //! `cellSource` gives the cell to simulate at the moment Run is pressed.
  explicit SimulationPage(std::function<cell::Cell()> cellSource, QWidget* parent = nullptr);
  ~SimulationPage() override;

  [[nodiscard]] SimulationRunner* runner() const { return m_runner; }
  //! The run's configuration from the fields (count, seed, arrival rate).
  [[nodiscard]] sim::SimulationConfig config() const;
  void setCount(int count);
  void setSeed(int seed);
  void setArrivalRate(double perMinute);
  //! Starts a run / a sweep (as the buttons do); false when one runs or the input is invalid.
  bool run();
  bool runSweep();
  void cancel();
  //! Writes the event log of the last run; false with lastError() when it cannot.
  bool exportCsv(const QString& fileName);
  [[nodiscard]] QString lastError() const { return m_error; }
  void showSweep(bool sweep);

  [[nodiscard]] QProgressBar* progressBar() const { return m_progress; }
  [[nodiscard]] QLabel* countersLabel() const { return m_counters; }
  [[nodiscard]] widgets::BarChartView* missChart() const { return m_misses; }
  [[nodiscard]] widgets::BarChartView* cycleChart() const { return m_cycles; }
  [[nodiscard]] widgets::HeatMapView* heatMap() const { return m_heat; }
  [[nodiscard]] widgets::EventLogModel* eventLog() const { return m_log; }

  //! The sweep axes from the fields.
  [[nodiscard]] SweepAxis sweepX() const;
  [[nodiscard]] SweepAxis sweepY() const;
  void setSweepAxes(const SweepAxis& x, const SweepAxis& y);

 signals:
  void playRequested(std::shared_ptr<const sim::RunReplay> replay);
  void runFinished();
  void sweepFinished();

 private:
  void showStats(const sim::Statistics& s, double fraction, double time);
  void setBusy(bool busy, bool sweep);
  std::function<cell::Cell()> m_cellSource;
  cell::Cell m_runCell;
  SimulationRunner* m_runner{nullptr};
  QSpinBox* m_count{nullptr};
  QSpinBox* m_seed{nullptr};
  QDoubleSpinBox* m_rate{nullptr};
  QPushButton* m_run{nullptr};
  QPushButton* m_cancel{nullptr};
  QPushButton* m_play{nullptr};
  QPushButton* m_export{nullptr};
  QProgressBar* m_progress{nullptr};
  QLabel* m_counters{nullptr};
  QLabel* m_status{nullptr};
  widgets::BarChartView* m_misses{nullptr};
  widgets::BarChartView* m_cycles{nullptr};
  widgets::EventLogModel* m_log{nullptr};
  QTableView* m_table{nullptr};
  QTabWidget* m_tabs{nullptr};
  widgets::HeatMapView* m_heat{nullptr};
  struct AxisFields {
    QComboBox* parameter;
    QDoubleSpinBox* min;
    QDoubleSpinBox* max;
    QSpinBox* steps;
  };
  AxisFields m_x{}, m_y{};
  QPushButton* m_runSweep{nullptr};
  QPushButton* m_cancelSweep{nullptr};
  QProgressBar* m_sweepProgress{nullptr};
  QLabel* m_sweepStatus{nullptr};
  QString m_error;
  int m_sweepDone{0};
};

}  // namespace pickline::gui
