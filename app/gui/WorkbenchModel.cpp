#include "WorkbenchModel.h"

#include "CellMapping.h"
#include "pickline/pick/critical_points.hpp"

#include <QElapsedTimer>

#include <cmath>

namespace {
//! Most samples per plot the GUI draws (a 3 s profile at 1 ms has 3,001).
constexpr double kMaxPlotSamples = 2.0e6;
}  // namespace

namespace pickline::gui {

widgets::ProfilePlotData scurvePlotData(const motion::ScurveProfile& profile, double period) {
  widgets::ProfilePlotData d;
  d.moves.push_back({"level", 0.0, 0.0, profile});
  d.samples = profile.sample(period);
  return d;
}

widgets::ProfilePlotData doorPlotData(const path::DoorPath& path, double period) {
  widgets::ProfilePlotData d;
  const double tUp = path.up_profile.duration, tLevel = path.level_profile.duration;
  const double sUp = path.up_profile.input.distance, sLevel = path.level_profile.input.distance;
  d.moves.push_back({"up", 0.0, 0.0, path.up_profile});
  d.moves.push_back({"level", tUp, sUp, path.level_profile});
  d.moves.push_back({"down", tUp + tLevel, sUp + sLevel, path.down_profile});
  const double total = tUp + tLevel + path.down_profile.duration;
  if (motion::validate_sampling(total, period).ok()) {
    const auto n = static_cast<std::size_t>(std::floor(total / period));
    d.samples.reserve(n + 2);
    const auto stateAt = [&](double t) {
      const widgets::PlotMove* m = &d.moves[0];
      for (const auto& mv : d.moves)
        if (t >= mv.timeOffset) m = &mv;
      motion::ProfileState s = m->profile.at(t - m->timeOffset);
      s.t = t;
      s.s += m->positionOffset;
      return s;
    };
    for (std::size_t k = 0; k <= n; ++k) d.samples.push_back(stateAt(static_cast<double>(k) * period));
    if (d.samples.back().t < total) d.samples.push_back(stateAt(total));
  }
  return d;
}

WorkbenchModel::WorkbenchModel(QObject* parent) : QObject(parent) {
  m_noPrediction.status = pick::PredictionStatus::InvalidInput;
  motion::ScurveInput level;
  level.distance = 300.0;
  m_requested = parametersFromCell(m_cell, level);
  setCell(cell::default_cell());
}

bool WorkbenchModel::setCell(const cell::Cell& c) {
  const Validation v = c.validate();
  if (!v.ok()) {
    setValidation(v);
    return false;
  }
  m_cell = c;
  m_effector = defaultEffector(c);
  m_workpiece = defaultWorkpiece(c);
  m_method = c.strategy.method;
  auto params = parametersFromCell(c, m_requested.level);
  params.level.start_velocity = std::min(params.level.start_velocity, c.motion.max_velocity);
  params.level.end_velocity = std::min(params.level.end_velocity, c.motion.max_velocity);
  m_parameters = {};  // force a replan
  return setParameters(params);
}

bool WorkbenchModel::setParameters(const widgets::ParameterSet& p) {
  QElapsedTimer timer;
  timer.start();
  const bool requestChanged = !(p == m_requested);
  m_requested = p;
  if (requestChanged) emit parametersChanged();

  cell::Cell candidate = m_cell;
  applyParameters(p, candidate);
  Validation v = candidate.validate();
  motion::PlanResult plan;
  if (v.ok()) {
    plan = motion::plan_scurve(p.level);
    if (!plan.ok()) v = plan.error;
  }
  if (v.ok()) v = motion::validate_sampling(plan.profile.duration, p.samplePeriod);
  if (v.ok() && plan.profile.duration / p.samplePeriod > kMaxPlotSamples) {
    // The core allows 50 million samples (for files); four plots of that many points would stall
    // the window, so the GUI asks for a coarser T_s instead.
    v = Validation::invalid(
        FieldName{"sample_period", "T_s (sample period)", "s"}, format_value(p.samplePeriod),
        QStringLiteral("at least %1 s to plot this %2 s profile (the plots show at most %3 samples)")
            .arg(plan.profile.duration / kMaxPlotSamples, 0, 'g', 3)
            .arg(plan.profile.duration, 0, 'g', 4)
            .arg(static_cast<qlonglong>(kMaxPlotSamples))
            .toStdString());
  }
  if (v.ok())
    v = cell::validate_pick_problem(candidate, effectorState(candidate, m_effector),
                                    workpieceState(candidate, m_workpiece));
  if (!v.ok()) {
    setValidation(v);  // the last valid plan stays
    return false;
  }
  m_cell = candidate;
  m_parameters = p;
  m_levelPlan = plan;
  m_scurvePlot = scurvePlotData(plan.profile, p.samplePeriod);
  setValidation(Validation::valid());
  replanPicks();
  m_planUs = static_cast<double>(timer.nsecsElapsed()) / 1000.0;
  emit planChanged();
  emit sceneChanged();
  return true;
}

void WorkbenchModel::setValidation(const Validation& v) {
  const bool changed = v.field != m_validation.field || v.message != m_validation.message;
  m_validation = v;
  if (changed) emit validationChanged(v);
}

void WorkbenchModel::replanPicks() {
  // The one mapping (cell/pick_problem.hpp): the problem in the belt frame; the scene and the
  // door path in the cell frame.
  const cell::EffectorState effector = effectorState(m_cell, m_effector);
  m_problem = cell::prediction_input(m_cell, effector, workpieceState(m_cell, m_workpiece));
  widgets::WorkspaceScene scene;
  scene.cell = m_cell;
  scene.input = cell::in_cell_frame(m_cell, m_problem);
  scene.selected = m_method;
  const Validation v = m_problem.validate();
  if (v.ok()) {
    scene.criticalValid = true;
    scene.critical = cell::in_cell_frame(m_cell, pick::find_critical_points(m_problem));
    for (auto m : {pick::Method::Proposed, pick::Method::Ni, pick::Method::Exhaustive})
      scene.predictions.push_back(cell::in_cell_frame(m_cell, pick::predict(m_problem, m)));
  } else {
    scene.message = v.message;
  }
  m_scene = std::move(scene);

  // The door path of the pick cycle (or of a plain pick-height move of length L from E along x).
  const auto& sel = selectedPrediction();
  const cell::CellPoint target = sel.reachable
                                     ? cell::CellPoint{sel.pick_point.x, sel.pick_point.y, m_cell.conveyor.surface_z}
                                     : cell::CellPoint{m_effector.x + std::max(m_parameters.level.distance, 1.0),
                                                       m_effector.y, m_cell.conveyor.surface_z};
  const auto result = path::plan_door_path(cell::pick_move_input(m_cell, effector, target, cell::door_path_limits(m_cell)));
  if (result.ok()) {
    m_doorPath = result.path;
    m_doorIsPick = sel.reachable;
    m_doorPlot = doorPlotData(result.path, m_parameters.samplePeriod);
  }
}

void WorkbenchModel::setEffector(pick::Point2 p) {
  if (p == m_effector) return;
  m_effector = p;
  replanPicks();
  emit planChanged();
  emit sceneChanged();
}

void WorkbenchModel::setWorkpiece(pick::Point2 p) {
  if (p == m_workpiece) return;
  m_workpiece = p;
  replanPicks();
  emit planChanged();
  emit sceneChanged();
}

void WorkbenchModel::setMethod(pick::Method m) {
  if (m == m_method) return;
  m_method = m;
  // The method is a cell setting (pick strategy): File > Save keeps it.
  m_cell.strategy.method = m;
  replanPicks();
  emit planChanged();
  emit sceneChanged();
}

const pick::PredictionResult& WorkbenchModel::selectedPrediction() const {
  for (const auto& p : m_scene.predictions)
    if (p.method == m_method) return p;
  return m_noPrediction;
}

}  // namespace pickline::gui
