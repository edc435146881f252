#pragma once
//! \file The workbench's state and the planning behind every view: the cell, the level move,
//! E and D, the selected method; from them the S-curve, the door path of the pick cycle, the
//! critical points and the three predictions. Invalid input leaves the last valid plan in place.

#include "pickline/cell/cell.hpp"
#include "pickline/motion/scurve.hpp"
#include "pickline/path/door_path.hpp"
#include "pickline/pick/prediction.hpp"
#include "pickline/widgets/ParameterSet.h"
#include "pickline/widgets/ProfilePlotWidget.h"
#include "pickline/widgets/WorkspaceView.h"

#include <QObject>

namespace pickline::gui {

class WorkbenchModel : public QObject {
  Q_OBJECT
 public:
  explicit WorkbenchModel(QObject* parent = nullptr);

  //! Applies the panel's numbers. Returns false (and keeps the last valid plan) when the cell,
  //! the level move or the prediction problem is invalid; validation() then says why.
  bool setParameters(const widgets::ParameterSet& parameters);
  //! The numbers as last requested (may be invalid) and as last planned (valid).
  [[nodiscard]] const widgets::ParameterSet& requestedParameters() const { return m_requested; }
  [[nodiscard]] const widgets::ParameterSet& parameters() const { return m_parameters; }
  [[nodiscard]] const Validation& validation() const { return m_validation; }

  //! Replaces the cell (File New / Open). E and D go to the cell's default positions.
  bool setCell(const cell::Cell& cell);
  //! The last valid cell (what File Save writes).
  [[nodiscard]] const cell::Cell& cell() const { return m_cell; }

  //! E and D [mm] in the cell frame (E at the first place point's height, D on conveyor I).
  void setEffector(pick::Point2 position);
  void setWorkpiece(pick::Point2 position);
  void setMethod(pick::Method method);
  [[nodiscard]] pick::Point2 effector() const { return m_effector; }
  [[nodiscard]] pick::Point2 workpiece() const { return m_workpiece; }
  [[nodiscard]] pick::Method method() const { return m_method; }

  //! The level S-curve (v_s -> v_e over L) of the last valid parameters.
  [[nodiscard]] const motion::PlanResult& levelPlan() const { return m_levelPlan; }
  [[nodiscard]] const widgets::ProfilePlotData& scurvePlot() const { return m_scurvePlot; }
  //! The door path of one pick cycle in the cell frame (cell::pick_move_input): E -> pick point of
  //! the selected method, or E -> E + (L, 0) when the selected method has no pick.
  [[nodiscard]] const widgets::ProfilePlotData& doorPlot() const { return m_doorPlot; }
  [[nodiscard]] const path::DoorPath& doorPath() const { return m_doorPath; }
  [[nodiscard]] bool doorPathIsPickCycle() const { return m_doorIsPick; }
  //! What the workspace view draws, in the cell frame (E, D, area, critical points, pick points).
  [[nodiscard]] const widgets::WorkspaceScene& scene() const { return m_scene; }
  //! The prediction problem of the cell for E and D: cell::prediction_input, in the belt frame.
  [[nodiscard]] const pick::PredictionInput& problem() const { return m_problem; }
  //! The prediction of the selected method, its pick point in the cell frame.
  [[nodiscard]] const pick::PredictionResult& selectedPrediction() const;
  //! Wall time of the last full replan [us].
  [[nodiscard]] double lastPlanMicroseconds() const { return m_planUs; }

 signals:
  void parametersChanged();  //!< requestedParameters() changed
  void planChanged();        //!< scurvePlot()/doorPlot() changed
  void sceneChanged();       //!< scene() changed
  void validationChanged(const pickline::Validation& validation);

 private:
  void replanPicks();
  void setValidation(const Validation& v);

  cell::Cell m_cell;
  widgets::ParameterSet m_requested;
  widgets::ParameterSet m_parameters;
  Validation m_validation;
  pick::Point2 m_effector;
  pick::Point2 m_workpiece;
  pick::Method m_method{pick::Method::Proposed};
  motion::PlanResult m_levelPlan;
  widgets::ProfilePlotData m_scurvePlot;
  widgets::ProfilePlotData m_doorPlot;
  path::DoorPath m_doorPath;
  bool m_doorIsPick{false};
  pick::PredictionInput m_problem;
  widgets::WorkspaceScene m_scene;
  pick::PredictionResult m_noPrediction;
  double m_planUs{0.0};
};

//! Plot data of a single S-curve sampled at `period` [s].
[[nodiscard]] widgets::ProfilePlotData scurvePlotData(const motion::ScurveProfile& profile, double period);
//! Plot data of a door path: up, level, down on one time axis, sampled at `period` [s].
[[nodiscard]] widgets::ProfilePlotData doorPlotData(const path::DoorPath& path, double period);

}  // namespace pickline::gui
