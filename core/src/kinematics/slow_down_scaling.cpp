// The slow-down option: time scaling of the S-curve limits until the joint limits hold.
#include <algorithm>
#include <cmath>

#include "pickline/kinematics/joint_feasibility.hpp"

namespace pickline::kinematics {

motion::MotionLimits scale_limits(const motion::MotionLimits& limits, double s) noexcept {
  // Rest-to-rest S-curves are time-optimal for their limits; p(s t) is the optimal profile for
  // (s F, s^2 a_max, s^3 J_max): the same path, traversed 1/s times slower.
  motion::MotionLimits scaled;
  scaled.max_velocity = limits.max_velocity * s;
  scaled.max_acceleration = limits.max_acceleration * s * s;
  scaled.max_jerk = limits.max_jerk * s * s * s;
  return scaled;
}

double required_time_scale(const ScaraParameters& robot, const FeasibilityReport& report,
                           const FeasibilityOptions& options) noexcept {
  if (report.status == FeasibilityStatus::InvalidInput) return 0.0;
  if (report.violation && (report.violation->kind == ViolationKind::Position ||
                           report.violation->kind == ViolationKind::Unreachable))
    return 0.0;
  const double rtol = 1.0 + options.rate_tolerance;
  double s = 1.0;
  for (int j = 0; j < kJointCount; ++j) {
    // Under time scaling by s: q' -> s q', q'' -> s^2 q''.
    if (report.peak_velocity[j] > 0.0)
      s = std::min(s, robot.joint_max_velocity[j] * rtol / report.peak_velocity[j]);
    if (report.peak_acceleration[j] > 0.0)
      s = std::min(s, std::sqrt(robot.joint_max_acceleration[j] * rtol / report.peak_acceleration[j]));
  }
  return std::clamp(s, 0.0, 1.0);
}

SlowDownResult slow_down_until_feasible(const ScaraParameters& robot, const TrajectoryBuilder& build,
                                        const motion::MotionLimits& limits, const FeasibilityOptions& options,
                                        double min_scale, int max_iterations) {
  SlowDownResult result;
  result.limits = limits;
  if (!build || !(min_scale > 0.0) || !(min_scale <= 1.0) || max_iterations < 1) {
    result.report.status = FeasibilityStatus::InvalidInput;
    result.report.error = Validation::invalid(
        "min_scale", "min_scale must be in (0, 1], max_iterations >= 1 and a builder given");
    return result;
  }
  double s = 1.0;
  for (int it = 0; it < max_iterations; ++it) {
    result.scale = s;
    result.limits = scale_limits(limits, s);
    result.report = check_joint_feasibility(robot, build(result.limits), options);
    result.iterations = it + 1;
    if (result.report.feasible()) {
      result.feasible = true;
      return result;
    }
    const double needed = required_time_scale(robot, result.report, options);
    if (needed <= 0.0) return result;  // a position limit or an unreachable sample: slowing cannot help
    // The closed form is exact for a continuous trajectory; finite differences and the
    // tolerance leave a little over, hence the margin and the repetition.
    const double next = s * std::min(needed, 1.0) * 0.99;
    if (next < min_scale) return result;
    s = next;
  }
  return result;
}

}  // namespace pickline::kinematics
