#pragma once
//! \file The line simulation and the parameter sweep of the GUI, off the GUI thread. A run is a
//! sim::LineSimulation advanced in slices of simulation time on a worker thread; between slices
//! it checks for cancel and reports its progress with the statistics of what is decided so far
//! (live counters: picked, missed, picks/min) at most every 50 ms. A finished run is kept as a
//! sim::RunReplay for playback. A sweep evaluates sim::simulate_sweep_point() on a grid of two
//! parameters, one point after the other, reporting each point.

#include <QObject>
#include <QString>
#include <atomic>
#include <memory>
#include <vector>

#include "pickline/cell/cell.hpp"
#include "pickline/sim/line_simulation.hpp"
#include "pickline/sim/parameter_sweep.hpp"
#include "pickline/sim/run_replay.hpp"

template <typename T>
class QFutureWatcher;

namespace pickline::gui {

//! A swept parameter of the sweep view.
enum class SweepParameter { MaxVelocity = 0, MaxAcceleration = 1, MaxJerk = 2, ConveyorSpeed = 3 };

//! "F [mm/s]", "a_max [mm/s²]", "J_max [mm/s³]", "v_c [mm/s]".
[[nodiscard]] QString sweepParameterName(SweepParameter p);
//! The point with parameter p set to value.
void setSweepValue(sim::SweepPoint& point, SweepParameter p, double value);

//! One axis of a sweep grid: `steps` values from `min` to `max` (linear; steps >= 2, or 1: min).
struct SweepAxis {
  SweepParameter parameter{SweepParameter::MaxVelocity};
  double min{0.0};
  double max{0.0};
  int steps{5};
  [[nodiscard]] double value(int i) const;
};

//! A finished (or cancelled) sweep: picks/min per grid point, row-major over (y, x); NaN for a
//! point not evaluated (cancelled) and for an invalid one (its error is in `errors`).
struct SweepGrid {
  SweepAxis x;
  SweepAxis y;
  std::vector<double> picksPerMinute;
  std::vector<std::string> errors;  //!< per point, empty when it ran
  [[nodiscard]] double at(int ix, int iy) const { return picksPerMinute[static_cast<std::size_t>(iy * x.steps + ix)]; }
};

class SimulationRunner : public QObject {
  Q_OBJECT
 public:
  explicit SimulationRunner(QObject* parent = nullptr);
  ~SimulationRunner() override;

  //! Starts a run (record_events and record_timeline are forced on: the run is played back).
  //! False when one runs already or the cell / config is invalid (error() says why).
  bool start(const cell::Cell& cell, sim::SimulationConfig config);
  //! Starts a sweep of `base` over the grid; false when something runs already.
  bool startSweep(const cell::Cell& base, const sim::SimulationConfig& config, const SweepAxis& x, const SweepAxis& y);
  //! Asks the worker to stop; the run then ends with cancelled() (finished() is not emitted).
  void cancel();
  [[nodiscard]] bool isRunning() const { return m_running; }
  [[nodiscard]] const Validation& error() const { return m_error; }
  //! Blocks (processing events) until the worker is done or timeoutMs passed; true when done.
  bool waitForDone(int timeoutMs = 60000);

  //! The last finished run.
  [[nodiscard]] std::shared_ptr<const sim::RunReplay> replay() const { return m_replay; }
  [[nodiscard]] const sim::SimulationResult& result() const { return m_result; }
  [[nodiscard]] const SweepGrid& sweep() const { return m_sweep; }

  //! Simulation time between two progress checks [s] (test hook; default 2 s).
  void setSliceSeconds(double s) { m_slice = s; }

 signals:
  //! fraction in [0, 1]; stats over what is decided so far; time = simulation time [s].
  void progress(double fraction, const pickline::sim::Statistics& stats, double time);
  void finished();
  void cancelled();
  //! A sweep point is done (value NaN when invalid).
  void sweepPoint(int ix, int iy, double picksPerMinute);
  void sweepFinished();

 private:
  struct Outcome;
  std::atomic<bool> m_cancel{false};
  bool m_running{false};
  double m_slice{2.0};
  Validation m_error;
  std::shared_ptr<const sim::RunReplay> m_replay;
  sim::SimulationResult m_result;
  SweepGrid m_sweep;
  QFutureWatcher<void>* m_watcher{nullptr};
};

}  // namespace pickline::gui
