#include "SimulationRunner.h"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QFutureWatcher>
#include <QMetaObject>
#include <QtConcurrent/QtConcurrentRun>
#include <cmath>
#include <limits>

namespace pickline::gui {

QString sweepParameterName(SweepParameter p) {
  switch (p) {
    case SweepParameter::MaxVelocity:
      return QStringLiteral("F [mm/s]");
    case SweepParameter::MaxAcceleration:
      return QStringLiteral("a_max [mm/s²]");
    case SweepParameter::MaxJerk:
      return QStringLiteral("J_max [mm/s³]");
    case SweepParameter::ConveyorSpeed:
      return QStringLiteral("v_c [mm/s]");
  }
  return {};
}

void setSweepValue(sim::SweepPoint& point, SweepParameter p, double value) {
  switch (p) {
    case SweepParameter::MaxVelocity:
      point.max_velocity = value;
      break;
    case SweepParameter::MaxAcceleration:
      point.max_acceleration = value;
      break;
    case SweepParameter::MaxJerk:
      point.max_jerk = value;
      break;
    case SweepParameter::ConveyorSpeed:
      point.conveyor_speed = value;
      break;
  }
}

double SweepAxis::value(int i) const {
  if (steps <= 1) return min;
  return min + (max - min) * i / (steps - 1);
}

SimulationRunner::SimulationRunner(QObject* parent) : QObject(parent), m_watcher(new QFutureWatcher<void>(this)) {}

SimulationRunner::~SimulationRunner() {
  m_cancel = true;
  if (m_watcher->isRunning()) m_watcher->waitForFinished();
}

void SimulationRunner::cancel() { m_cancel = true; }

bool SimulationRunner::waitForDone(int timeoutMs) {
  QElapsedTimer t;
  t.start();
  while (m_running && t.elapsed() < timeoutMs) QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
  return !m_running;
}

bool SimulationRunner::start(const cell::Cell& cell, sim::SimulationConfig config) {
  if (m_running) return false;
  config.record_events = true;
  config.record_timeline = true;
  auto simulation = std::make_shared<sim::LineSimulation>(cell, config);
  if (!simulation->ok()) {
    m_error = simulation->error();
    return false;
  }
  m_error = {};
  m_cancel = false;
  m_running = true;
  const double slice = m_slice;
  disconnect(m_watcher, nullptr, this, nullptr);
  m_watcher->setFuture(QtConcurrent::run([this, simulation, cell, slice] {
    auto& s = *simulation;
    const double lastArrival = s.workpieces().empty() ? 0.0 : s.workpieces().back().arrival_time;
    QElapsedTimer wall;
    wall.start();
    qint64 lastReport = -1000;
    while (!s.finished()) {
      if (m_cancel) {
        QMetaObject::invokeMethod(this, [this] {
          m_running = false;
          emit cancelled();
        }, Qt::QueuedConnection);
        return;
      }
      const auto next = s.next_event_time();
      s.advance_to(std::max(s.time() + slice, next ? *next : s.time()));
      if (wall.elapsed() - lastReport >= 50) {
        lastReport = wall.elapsed();
        const double fraction = lastArrival > 0.0 ? std::min(0.99, s.time() / lastArrival) : 0.5;
        auto stats = s.result().stats;
        const double time = s.time();
        QMetaObject::invokeMethod(this, [this, fraction, stats, time] { emit progress(fraction, stats, time); },
                                  Qt::QueuedConnection);
      }
    }
    s.run_to_end();
    auto result = std::make_shared<sim::SimulationResult>(s.result());
    auto replay = std::make_shared<const sim::RunReplay>(sim::take_record(cell, std::move(s)));
    QMetaObject::invokeMethod(this, [this, result, replay] {
      m_result = std::move(*result);
      m_replay = replay;
      m_running = false;
      emit progress(1.0, m_result.stats, replay->end_time());
      emit finished();
    }, Qt::QueuedConnection);
  }));
  return true;
}

bool SimulationRunner::startSweep(const cell::Cell& base, const sim::SimulationConfig& config, const SweepAxis& x,
                                  const SweepAxis& y) {
  if (m_running) return false;
  m_error = {};
  m_cancel = false;
  m_running = true;
  const int n = std::max(1, x.steps) * std::max(1, y.steps);
  m_sweep = SweepGrid{x, y, std::vector<double>(static_cast<std::size_t>(n), std::numeric_limits<double>::quiet_NaN()),
                      std::vector<std::string>(static_cast<std::size_t>(n))};
  sim::SimulationConfig cfg = config;
  cfg.record_events = false;
  cfg.record_timeline = false;
  m_watcher->setFuture(QtConcurrent::run([this, base, cfg, x, y] {
    const sim::SweepPoint origin = sim::sweep_point_of(base);
    for (int iy = 0; iy < y.steps; ++iy)
      for (int ix = 0; ix < x.steps; ++ix) {
        if (m_cancel) {
          QMetaObject::invokeMethod(this, [this] {
            m_running = false;
            emit cancelled();
          }, Qt::QueuedConnection);
          return;
        }
        sim::SweepPoint p = origin;
        setSweepValue(p, x.parameter, x.value(ix));
        setSweepValue(p, y.parameter, y.value(iy));
        const auto r = sim::simulate_sweep_point(base, cfg, p);
        const double v = r.ok() ? r.stats.picks_per_minute : std::numeric_limits<double>::quiet_NaN();
        std::string err = r.ok() ? std::string() : r.error.message;
        QMetaObject::invokeMethod(this, [this, ix, iy, v, err] {
          const auto k = static_cast<std::size_t>(iy * m_sweep.x.steps + ix);
          m_sweep.picksPerMinute[k] = v;
          m_sweep.errors[k] = err;
          emit sweepPoint(ix, iy, v);
        }, Qt::QueuedConnection);
      }
    QMetaObject::invokeMethod(this, [this] {
      m_running = false;
      emit sweepFinished();
    }, Qt::QueuedConnection);
  }));
  return true;
}

}  // namespace pickline::gui
