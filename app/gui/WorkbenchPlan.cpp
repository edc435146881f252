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
        "sample_period (T_s)",
        QStringLiteral(
            "sample_period (T_s) must be at least %1 s to plot this %2 s profile (the plots show at most "
            "%3 samples), got %4")
            .arg(r.levelPlan.profile.duration / kMaxPlotSamples, 0, 'g', 3)
            .arg(r.levelPlan.profile.duration, 0, 'g', 4)
            .arg(static_cast<qlonglong>(kMaxPlotSamples))
            .arg(period, 0, 'g', 4)
            .toStdString());
  }
  if (v.ok() && checkPickProblem) v = predictionInput(r.cell, r.effector, r.workpiece).validate();
  return v;
}

std::size_t estimatedSamples(const PlanRequest& r) {
  const double period = r.parameters.samplePeriod;
  if (!(period > 0.0)) return 0;
  double samples = 0.0;
  if (!r.reuseLevelSamples) samples += r.levelPlan.profile.duration / period + 2.0;
  // The door path: up, the level move to the farthest point of the pick area (or E + L), down.
  const auto& c = r.cell;
  const auto& a = predictionInput(c, r.effector, r.workpiece).area;
  const double toArea = std::hypot(r.effector.x - a.base.x, r.effector.y - a.base.y) + a.r_max;
  const double level = std::max(toArea, std::max(r.parameters.level.distance, 1.0)) +
                       (std::numbers::pi - 2.0) * c.heights.arc_radius;
  const auto limits = cell::door_path_limits(c);
  const double door = motion::rest_to_rest_duration(c.heights.up_height, limits.vertical_limits()) +
                      motion::rest_to_rest_duration(c.heights.down_height, limits.vertical_limits()) +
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

  // The pick problem, its critical points and the three methods.
  plan.input = predictionInput(r.cell, r.effector, r.workpiece);
  plan.inputValidation = plan.input.validate();
  if (plan.inputValidation.ok()) {
    plan.critical = pick::find_critical_points(plan.input);
    for (auto m : {pick::Method::Proposed, pick::Method::Ni, pick::Method::Exhaustive})
      plan.predictions.push_back(pick::predict(plan.input, m));
  }

  // The door path of the pick cycle (or of a plain level move of length L from E).
  const auto& sel = plan.selectedPrediction();
  path::DoorPathInput door;
  if (sel.reachable) {
    door = pick::door_path_for(plan.input, sel);
  } else {
    door.start = {r.effector.x, r.effector.y, 0.0};
    door.target_x = r.effector.x + std::max(r.parameters.level.distance, 1.0);
    door.target_y = r.effector.y;
    door.up_height = r.cell.heights.up_height;
    door.down_height = r.cell.heights.down_height;
    door.blend_radius = r.cell.heights.arc_radius;
    door.shrink_blend_to_fit = true;
    door.limits.level = r.cell.motion;
    door.limits.vertical = r.cell.heights.vertical_limits;
  }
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
