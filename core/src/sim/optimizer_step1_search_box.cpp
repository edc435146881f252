// Throughput optimizer, step 1: the search box of (F, a_max, J_max) from the robot's joint limits,
// the wear index that orders designs, the grid levels and the design applied to a cell
// (docs/optimizer.md, "Search box" and "Wear").
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "pickline/sim/throughput_optimizer.hpp"

namespace pickline::sim {

std::string_view to_string(DoorModel door) noexcept {
  switch (door) {
    case DoorModel::Sequential:
      return "sequential";
    case DoorModel::Blended:
      return "blended";
  }
  return "sequential";
}

std::optional<DoorModel> door_model_from_string(std::string_view name) noexcept {
  if (name == "sequential") return DoorModel::Sequential;
  if (name == "blended") return DoorModel::Blended;
  return std::nullopt;
}

std::vector<DoorModel> door_models(const cell::Cell& /*cell*/) {
  // Both door models of the cell (/heights/door); the blended one keeps the cell's arch heights.
  return {DoorModel::Sequential, DoorModel::Blended};
}

Validation LimitBox::validate() const {
  struct Item {
    const char* name;
    const char* unit;
    double lo, hi;
  };
  const Item items[3] = {{"F", "mm/s", lower.max_velocity, upper.max_velocity},
                         {"a_max", "mm/s^2", lower.max_acceleration, upper.max_acceleration},
                         {"J_max", "mm/s^3", lower.max_jerk, upper.max_jerk}};
  for (const Item& i : items) {
    if (!(std::isfinite(i.lo) && std::isfinite(i.hi) && i.lo >= motion::kMinLimit && i.lo <= i.hi))
      return Validation::invalid(
          fmt::format("box.{}", i.name),
          fmt::format("box.{}: the search range of {} must be finite with {:g} <= lower <= upper [{}], got [{:g}, {:g}]",
                      i.name, i.name, motion::kMinLimit, i.unit, i.lo, i.hi));
  }
  return Validation::valid();
}

JointBoundReason joint_bound_reason(const cell::Cell& cell) {
  const auto& r = cell.robot;
  const double reach = r.link_lengths[0] + r.link_lengths[1];
  JointBoundReason b;
  // Tool velocity of the arm = qd1 x (base axis -> tool) + qd2 x (elbow -> tool); the triangle
  // inequality bounds its length by |qd1| (a1 + a2) + |qd2| a2. From rest the same holds for
  // the acceleration with qdd1, qdd2 (the centripetal terms vanish at zero joint speed).
  b.horizontal_velocity = r.joint_max_velocity[0] * reach + r.joint_max_velocity[1] * r.link_lengths[1];
  b.horizontal_acceleration = r.joint_max_acceleration[0] * reach + r.joint_max_acceleration[1] * r.link_lengths[1];
  b.vertical_uses_level = !cell.heights.vertical_limits.has_value();
  b.vertical_velocity = r.joint_max_velocity[kinematics::kZJoint];
  b.vertical_acceleration = r.joint_max_acceleration[kinematics::kZJoint];
  b.sample_period = cell.strategy.sample_period;
  return b;
}

double lowest_velocity(const cell::Cell& cell) noexcept { return cell.conveyor.speed * 11.0 / 10.0; }

LimitBox joint_limit_box(const cell::Cell& cell) {
  const JointBoundReason b = joint_bound_reason(cell);
  LimitBox box;
  double v_hi = b.horizontal_velocity;
  double a_hi = b.horizontal_acceleration;
  if (b.vertical_uses_level) {
    v_hi = std::min(v_hi, b.vertical_velocity);
    a_hi = std::min(a_hi, b.vertical_acceleration);
  }
  box.upper.max_velocity = v_hi;
  box.upper.max_acceleration = a_hi;
  box.upper.max_jerk = a_hi / (kMinJerkPhaseSamples * b.sample_period);
  box.lower.max_velocity = std::min(v_hi, std::max(v_hi / kBoxRatio, lowest_velocity(cell)));
  box.lower.max_acceleration = a_hi / kBoxRatio;
  box.lower.max_jerk = std::min(box.upper.max_jerk, box.lower.max_acceleration / kMaxJerkPhase);
  return box;
}

double wear_index(const motion::MotionLimits& limits, const LimitBox& box) noexcept {
  return (limits.max_velocity / box.upper.max_velocity + limits.max_acceleration / box.upper.max_acceleration +
          limits.max_jerk / box.upper.max_jerk) /
         3.0;
}

double round_3_digits(double value) noexcept {
  if (!(value > 0.0) || !std::isfinite(value)) return value;
  const double unit = std::pow(10.0, std::floor(std::log10(value)) - 2.0);
  return std::round(value / unit) * unit;
}

std::vector<double> geometric_levels(double lo, double hi, int n) {
  if (n <= 1) return {hi};
  std::vector<double> v;
  v.reserve(static_cast<std::size_t>(n));
  const double ratio = std::log(hi / lo) / static_cast<double>(n - 1);
  for (int i = 0; i < n; ++i) {
    if (i == 0) v.push_back(lo);
    else if (i == n - 1) v.push_back(hi);
    else v.push_back(round_3_digits(lo * std::exp(ratio * static_cast<double>(i))));
  }
  return v;
}

cell::Cell apply_design(const cell::Cell& cell, const Design& design) {
  cell::Cell c = cell;
  c.motion = design.limits;
  c.strategy.policy = design.policy;
  c.heights.door = design.door == DoorModel::Blended ? path::DoorKind::Blended : path::DoorKind::Sequential;
  return c;
}

}  // namespace pickline::sim
