#pragma once
//! \file The workbench's state and the planning behind every view: the cell, the level move,
//! E and D, the selected method; from them one WorkbenchPlan of core results (the S-curve and its
//! samples, the critical points, the three predictions, the door path of the pick cycle).
//!
//! Validation is synchronous: an invalid input is reported at once and the last valid plan stays.
//! Planning runs on the GUI thread when it is cheap (estimatedSamples() within the inline budget:
//! the new plan is there before the next paint) and on a planning thread otherwise; its result
//! comes back by a queued signal. A result superseded by a newer valid request is dropped, so
//! what is shown is always the newest valid state or, while that is being planned, the last one.

#include <QObject>
#include <QThread>
#include <functional>
#include <memory>
#include <optional>

#include "WorkbenchPlan.h"

namespace pickline::gui {

class PlanWorker;

class WorkbenchModel : public QObject {
  Q_OBJECT
 public:
  //! Replans up to this many samples (level + door plots) run inline: about 1-2 ms of sampling.
  static constexpr std::size_t kDefaultInlineSampleBudget = 200'000;

  struct Options {
    //! Requests whose estimatedSamples() exceed this are planned on the planning thread.
    std::size_t inlineSampleBudget{kDefaultInlineSampleBudget};
    //! Test hook: runs on the planning thread before each computation (e.g. to hold it).
    std::function<void(std::uint64_t generation)> beforeCompute;
  };

  explicit WorkbenchModel(QObject* parent = nullptr);
  explicit WorkbenchModel(const Options& options, QObject* parent = nullptr);
  ~WorkbenchModel() override;

  //! Applies the panel's numbers. Returns false (and keeps the last valid plan) when the cell,
  //! the level move or the prediction problem is invalid; validation() then says why.
  bool setParameters(const widgets::ParameterSet& parameters);
  //! The numbers as last requested (may be invalid) and as last accepted (valid: what is being or
  //! has been planned; plan().parameters is what is shown).
  [[nodiscard]] const widgets::ParameterSet& requestedParameters() const { return m_requested; }
  [[nodiscard]] const widgets::ParameterSet& parameters() const { return m_parameters; }
  [[nodiscard]] const Validation& validation() const { return m_validation; }

  //! Replaces the cell (File New / Open). E and D go to the cell's default positions and the
  //! level move (L, v_s, v_e) to defaultLevelMove(): a new document starts from the defaults.
  bool setCell(const cell::Cell& cell);
  //! L = 300 mm, v_s = v_e = 0 (clamped to F), with the cell's limits.
  [[nodiscard]] static motion::ScurveInput defaultLevelMove(const cell::Cell& cell);
  //! The last valid cell (what File Save writes).
  [[nodiscard]] const cell::Cell& cell() const { return m_cell; }

  //! The cell's camera calibration (/camera/calibration) is document state: this sets it without
  //! an undo step (the window pushes a CalibrationCommand) and without a replan (no plan uses it).
  //! A calibration that camera::check_cell_calibration() refuses for this cell (its fields, its
  //! image size against the cell's camera) is not set; the result says why. nullopt removes it.
  Validation setCameraCalibration(const std::optional<camera::Calibration>& calibration);

  //! E and D are document state (ParameterSet::effector / workpiece): these set them without an
  //! undo step (the window pushes a ParameterCommand instead).
  void setEffector(pick::Point2 position);
  void setWorkpiece(pick::Point2 position);
  void setMethod(pick::Method method);
  [[nodiscard]] pick::Point2 effector() const { return m_parameters.effector; }
  [[nodiscard]] pick::Point2 workpiece() const { return m_parameters.workpiece; }
  [[nodiscard]] pick::Method method() const { return m_method; }

  //! The plan shown: the newest valid request's once it is planned.
  [[nodiscard]] const WorkbenchPlan& plan() const { return *m_plan; }
  //! The plan shown, shared (it is never modified).
  [[nodiscard]] std::shared_ptr<const WorkbenchPlan> sharedPlan() const { return m_plan; }
  //! Shortcuts into plan().
  [[nodiscard]] const motion::PlanResult& levelPlan() const { return m_plan->levelPlan; }
  [[nodiscard]] const path::DoorPath& doorPath() const { return m_plan->doorPath; }
  [[nodiscard]] bool doorPathIsPickCycle() const { return m_plan->doorIsPickCycle; }
  [[nodiscard]] const pick::PredictionResult& selectedPrediction() const {
    return m_plan->selectedPrediction();
  }
  //! Wall time of the shown plan's computation [us].
  [[nodiscard]] double lastPlanMicroseconds() const { return m_plan->computeMicroseconds; }

  //! A replan is running on the planning thread (the shown plan is older than the request).
  [[nodiscard]] bool isPlanning() const { return m_inFlight; }
  //! Generation of the newest valid request (plan().generation once it is shown).
  [[nodiscard]] std::uint64_t latestGeneration() const { return m_latestValid; }
  //! Results that arrived after a newer valid request and were dropped.
  [[nodiscard]] std::uint64_t discardedPlans() const { return m_discarded; }
  //! Requests that waited for the planning thread and were replaced by a newer one unplanned.
  [[nodiscard]] std::uint64_t skippedRequests() const { return m_skipped; }
  //! Processes events until no replan is running or `timeoutMs` passed; true when idle.
  bool waitForPlan(int timeoutMs = 30000);
  [[nodiscard]] const Options& options() const { return m_options; }

 signals:
  void parametersChanged();             //!< requestedParameters() changed
  void planChanged();                   //!< plan() was replaced
  void planningChanged(bool planning);  //!< isPlanning() changed
  void validationChanged(const pickline::Validation& validation);
  //! cell().camera.calibration changed: by setCameraCalibration() (`edited`, an edit of this
  //! document or its undo) or by setCell() (a new document: File New, Open).
  void cameraCalibrationChanged(bool edited);
  //! Internal: hands a request to the planning thread.
  void computeRequested(const pickline::gui::PlanRequest& request);

 private:
  void submit(PlanRequest request);
  void startAsync(const PlanRequest& request);
  void accept(std::shared_ptr<const WorkbenchPlan> plan);
  void onComputed(const std::shared_ptr<const pickline::gui::WorkbenchPlan>& plan);
  void setValidation(const Validation& v);

  Options m_options;
  cell::Cell m_cell;
  widgets::ParameterSet m_requested;
  widgets::ParameterSet m_parameters;
  Validation m_validation;
  pick::Method m_method{pick::Method::Proposed};
  std::shared_ptr<const WorkbenchPlan> m_plan;
  std::uint64_t m_generation{0};
  std::uint64_t m_latestValid{0};
  std::uint64_t m_discarded{0};
  std::uint64_t m_skipped{0};
  bool m_inFlight{false};
  std::optional<PlanRequest> m_pending;
  QThread m_thread;
  PlanWorker* m_worker{nullptr};
};

}  // namespace pickline::gui
