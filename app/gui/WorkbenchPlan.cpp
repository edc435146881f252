#include "WorkbenchPlan.h"

#include <QString>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "CellMapping.h"
#include "pickline/widgets/ProfilePlotData.h"

namespace pickline::gui {

const pick::PredictionResult& WorkbenchPlan::selectedPrediction() const {
  static const pick::PredictionResult none = [] {
    pick::PredictionResult r;
    r.status = pick::PredictionStatus::InvalidInput;
    return r;
  }();
  for (const auto& p : predictions)
    if (p.method == method) return p;
  return none;
}

Validation validateRequest(PlanRequest& r, bool checkPickProblem) {
  Validation v = r.cell.validate();
  if (v.ok()) {
    r.levelPlan = motion::plan_scurve(r.parameters.level);
    if (!r.levelPlan.ok()) v = r.levelPlan.error;
  }
  const double period = r.parameters.samplePeriod;
  if (v.ok()) v = motion::validate_sampling(r.levelPlan.profile.duration, period);
  if (v.ok() && r.levelPlan.profile.duration / period > kMaxPlotSamples) {
    // The core allows 50 million samples (for files); four plots of that many points would stall
    // the window, so the GUI asks for a coarser T_s instead.
    v = Validation::invalid(
        FieldName{"sample_period", "T_s (sample period)", "s"}, format_value(period),
        QStringLiteral("at least %1 s to plot this %2 s profile (the plots show at most %3 samples)")
            .arg(r.levelPlan.profile.duration / kMaxPlotSamples, 0, 'g', 3)
            .arg(r.levelPlan.profile.duration, 0, 'g', 4)
            .arg(static_cast<qlonglong>(kMaxPlotSamples))
            .toStdString());
  }
  if (v.ok() && checkPickProblem)
    v = cell::validate_pick_problem(r.cell, effectorState(r.cell, r.effector), workpieceState(r.cell, r.workpiece));
  return v;
}

std::size_t estimatedSamples(const PlanRequest& r) {
  const double period = r.parameters.samplePeriod;
  if (!(period > 0.0)) return 0;
  double samples = 0.0;
  if (!r.reuseLevelSamples) samples += r.levelPlan.profile.duration / period + 2.0;
  // The door path: up, the level move to the farthest point of the pick area (or E + L), down,
  // with the pick move's heights of the one mapping.
  const auto& c = r.cell;
  const pick::PredictionInput in =
      cell::prediction_input(c, effectorState(c, r.effector), workpieceState(c, r.workpiece));
  const double toArea = std::hypot(r.effector.x - c.robot.base.x, r.effector.y - c.robot.base.y) + in.area.r_max;
  const double level = std::max(toArea, std::max(r.parameters.level.distance, 1.0)) +
                       (std::numbers::pi - 2.0) * c.heights.arc_radius;
  const auto& limits = in.limits;
  const double door = motion::rest_to_rest_duration(in.up_height, limits.vertical_limits()) +
                      motion::rest_to_rest_duration(in.down_height, limits.vertical_limits()) +
                      motion::rest_to_rest_duration(level, limits.level);
  if (std::isfinite(door)) samples += door / period + 2.0;
  return static_cast<std::size_t>(std::min(samples, 1e15));
}

WorkbenchPlan computePlan(const PlanRequest& r) {
  const auto start = std::chrono::steady_clock::now();
  WorkbenchPlan plan;
  plan.generation = r.generation;
  plan.cell = r.cell;
  plan.parameters = r.parameters;
  plan.effector = r.effector;
  plan.workpiece = r.workpiece;
  plan.method = r.method;
  plan.levelPlan = r.levelPlan;
  const double period = r.parameters.samplePeriod;
  plan.levelSamples =
      r.reuseLevelSamples
          ? r.reuseLevelSamples
          : std::make_shared<const std::vector<motion::ProfileState>>(r.levelPlan.profile.sample(period));

  // The one mapping (cell/pick_problem.hpp): the problem in the belt frame; what the GUI shows
  // (critical points, picks, door path) in the cell frame.
  const cell::EffectorState effector = effectorState(r.cell, r.effector);
  plan.input = cell::prediction_input(r.cell, effector, workpieceState(r.cell, r.workpiece));
  plan.inputValidation = plan.input.validate();
  if (plan.inputValidation.ok()) {
    plan.critical = cell::in_cell_frame(r.cell, pick::find_critical_points(plan.input));
    for (auto m : {pick::Method::Proposed, pick::Method::Ni, pick::Method::Exhaustive})
      plan.predictions.push_back(cell::in_cell_frame(r.cell, pick::predict(plan.input, m)));
  }

  // The door path of the pick cycle (or of a plain pick-height move of length L from E along x).
  const auto& sel = plan.selectedPrediction();
  const double z = r.cell.conveyor.surface_z;
  const cell::CellPoint target =
      sel.reachable ? cell::CellPoint{sel.pick_point.x, sel.pick_point.y, z}
                    : cell::CellPoint{r.effector.x + std::max(r.parameters.level.distance, 1.0), r.effector.y, z};
  const path::DoorPathInput door = cell::pick_move_input(r.cell, effector, target, plan.input.limits);
  const auto result = path::plan_door_path(door);
  if (result.ok()) {
    plan.doorPath = result.path;
    plan.doorPathValid = true;
    plan.doorIsPickCycle = sel.reachable;
    plan.doorSamples = std::make_shared<const std::vector<motion::ProfileState>>(
        widgets::doorPathSamples(result.path, period));
  } else {
    plan.doorSamples = std::make_shared<const std::vector<motion::ProfileState>>();
  }
  plan.computeMicroseconds =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  return plan;
}

}  // namespace pickline::gui
