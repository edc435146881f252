#include "WorkbenchModel.h"

#include <QEventLoop>
#include <QTimer>

#include "CellMapping.h"
#include "pickline/camera/cell_calibration.hpp"

namespace pickline::gui {

//! Lives on the planning thread: computes a plan per request and sends it back (queued).
class PlanWorker : public QObject {
  Q_OBJECT
 public:
  explicit PlanWorker(std::function<void(std::uint64_t)> beforeCompute)
      : m_beforeCompute(std::move(beforeCompute)) {}

  void compute(const pickline::gui::PlanRequest& request) {
    if (m_beforeCompute) m_beforeCompute(request.generation);
    emit computed(std::make_shared<const WorkbenchPlan>(computePlan(request)));
  }

 signals:
  void computed(const std::shared_ptr<const pickline::gui::WorkbenchPlan>& plan);

 private:
  std::function<void(std::uint64_t)> m_beforeCompute;
};

WorkbenchModel::WorkbenchModel(QObject* parent) : WorkbenchModel(Options{}, parent) {}

WorkbenchModel::WorkbenchModel(const Options& options, QObject* parent)
    : QObject(parent), m_options(options) {
  qRegisterMetaType<pickline::gui::PlanRequest>();
  qRegisterMetaType<std::shared_ptr<const pickline::gui::WorkbenchPlan>>();
  auto empty = std::make_shared<WorkbenchPlan>();
  empty->levelSamples = std::make_shared<const std::vector<motion::ProfileState>>();
  empty->doorSamples = empty->levelSamples;
  m_plan = std::move(empty);

  m_worker = new PlanWorker(m_options.beforeCompute);
  m_worker->moveToThread(&m_thread);
  connect(&m_thread, &QThread::finished, m_worker, &QObject::deleteLater);
  connect(this, &WorkbenchModel::computeRequested, m_worker, &PlanWorker::compute, Qt::QueuedConnection);
  connect(m_worker, &PlanWorker::computed, this, &WorkbenchModel::onComputed, Qt::QueuedConnection);
  m_thread.setObjectName(QStringLiteral("pickline-planning"));
  m_thread.start();

  m_requested = parametersFromCell(m_cell, defaultLevelMove(m_cell));
  setCell(cell::default_cell());
}

WorkbenchModel::~WorkbenchModel() {
  // A running computation finishes (they are bounded: kMaxPlotSamples); its result is dropped.
  m_thread.quit();
  m_thread.wait();
}

bool WorkbenchModel::setCell(const cell::Cell& c) {
  const Validation v = c.validate();
  if (!v.ok()) {
    setValidation(v);
    return false;
  }
  const bool calibrationChanged = c.camera.calibration != m_cell.camera.calibration;
  m_cell = c;
  m_method = c.strategy.method;
  if (calibrationChanged) emit cameraCalibrationChanged(false);
  auto params = parametersFromCell(c, defaultLevelMove(c));
  params.effector = defaultEffector(c);
  params.workpiece = defaultWorkpiece(c);
  return setParameters(params);
}

motion::ScurveInput WorkbenchModel::defaultLevelMove(const cell::Cell& c) {
  motion::ScurveInput level;
  level.distance = 300.0;
  level.start_velocity = 0.0;
  level.end_velocity = 0.0;
  level.limits = c.motion;
  return level;
}

bool WorkbenchModel::setParameters(const widgets::ParameterSet& p) {
  const bool requestChanged = !(p == m_requested);
  m_requested = p;
  if (requestChanged) emit parametersChanged();

  PlanRequest r;
  r.cell = m_cell;
  applyParameters(p, r.cell);
  r.parameters = p;
  r.effector = p.effector;
  r.workpiece = p.workpiece;
  r.method = m_method;
  const Validation v = validateRequest(r);
  if (!v.ok()) {
    setValidation(v);  // the last valid plan stays
    return false;
  }
  m_cell = r.cell;
  m_parameters = p;
  setValidation(Validation::valid());
  submit(std::move(r));
  return true;
}

void WorkbenchModel::submit(PlanRequest r) {
  r.generation = ++m_generation;
  m_latestValid = r.generation;
  // The level samples depend only on the level move and T_s: a pick replan (dragging E or D)
  // shares them with the shown plan.
  if (m_plan->levelSamples && m_plan->levelPlan.ok() &&
      m_plan->levelPlan.profile.input == r.levelPlan.profile.input &&
      m_plan->parameters.samplePeriod == r.parameters.samplePeriod)
    r.reuseLevelSamples = m_plan->levelSamples;
  if (estimatedSamples(r) <= m_options.inlineSampleBudget) {
    accept(std::make_shared<const WorkbenchPlan>(computePlan(r)));
    if (m_pending) {  // an older request waiting for the planning thread is superseded
      m_pending.reset();
      ++m_skipped;
    }
    return;
  }
  if (m_inFlight) {
    if (m_pending) ++m_skipped;
    m_pending = std::move(r);  // only the newest waits
    return;
  }
  startAsync(r);
}

void WorkbenchModel::startAsync(const PlanRequest& r) {
  const bool was = m_inFlight;
  m_inFlight = true;
  emit computeRequested(r);
  if (!was) emit planningChanged(true);
}

void WorkbenchModel::onComputed(const std::shared_ptr<const WorkbenchPlan>& plan) {
  m_inFlight = false;
  accept(plan);
  if (m_pending) {
    const PlanRequest next = std::move(*m_pending);
    m_pending.reset();
    m_inFlight = true;
    emit computeRequested(next);  // still planning: no planningChanged
    return;
  }
  emit planningChanged(false);
}

void WorkbenchModel::accept(std::shared_ptr<const WorkbenchPlan> plan) {
  if (plan->generation != m_latestValid) {  // superseded by a newer valid request
    ++m_discarded;
    return;
  }
  if (!plan->doorPathValid && m_plan->doorPathValid) {
    // The door path could not be planned: the last valid one stays.
    auto copy = std::make_shared<WorkbenchPlan>(*plan);
    copy->doorPath = m_plan->doorPath;
    copy->doorPathValid = true;
    copy->doorIsPickCycle = m_plan->doorIsPickCycle;
    copy->doorSamples = m_plan->doorSamples;
    plan = std::move(copy);
  }
  m_plan = std::move(plan);
  emit planChanged();
}

bool WorkbenchModel::waitForPlan(int timeoutMs) {
  if (!m_inFlight) return true;
  QEventLoop loop;
  connect(this, &WorkbenchModel::planningChanged, &loop, [&loop](bool planning) {
    if (!planning) loop.quit();
  });
  QTimer::singleShot(timeoutMs, &loop, &QEventLoop::quit);
  loop.exec();
  return !m_inFlight;
}

void WorkbenchModel::setValidation(const Validation& v) {
  const bool changed = v.field != m_validation.field || v.message != m_validation.message;
  m_validation = v;
  if (changed) emit validationChanged(v);
}

void WorkbenchModel::setEffector(pick::Point2 p) {
  auto next = m_requested;
  next.effector = p;
  setParameters(next);
}

void WorkbenchModel::setWorkpiece(pick::Point2 p) {
  auto next = m_requested;
  next.workpiece = p;
  setParameters(next);
}

Validation WorkbenchModel::setCameraCalibration(const std::optional<camera::Calibration>& calibration) {
  if (calibration)
    if (Validation v = camera::check_cell_calibration(m_cell, *calibration); !v.ok()) return v;
  if (calibration == m_cell.camera.calibration) return Validation::valid();
  // The last valid cell takes it; a pending invalid edit in the panel does not touch it (the
  // request's cell is built from m_cell on the next setParameters()).
  m_cell.camera.calibration = calibration;
  emit cameraCalibrationChanged(true);
  return Validation::valid();
}

void WorkbenchModel::setMethod(pick::Method m) {
  if (m == m_method) return;
  m_method = m;
  // The method is a cell setting (pick strategy): File > Save keeps it.
  m_cell.strategy.method = m;
  setParameters(m_requested);
}

}  // namespace pickline::gui

#include "WorkbenchModel.moc"
