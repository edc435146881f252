// Validation of the SCARA parameters and the names of the kinematics enums.
#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "pickline/kinematics/scara.hpp"

namespace pickline::kinematics {

namespace {
constexpr std::array<const char*, 4> kJointUnits{"rad", "rad", "mm", "rad"};
constexpr std::array<const char*, 4> kVelocityUnits{"rad/s", "rad/s", "mm/s", "rad/s"};
constexpr std::array<const char*, 4> kAccelerationUnits{"rad/s^2", "rad/s^2", "mm/s^2", "rad/s^2"};
}  // namespace

Validation ScaraParameters::validate() const {
  if (auto v = check_range("base.x", base.x, -kMaxBaseCoordinate, kMaxBaseCoordinate, "mm"); !v.ok())
    return v;
  if (auto v = check_range("base.y", base.y, -kMaxBaseCoordinate, kMaxBaseCoordinate, "mm"); !v.ok())
    return v;
  if (auto v = check_range("base.z", base.z, -kMaxBaseCoordinate, kMaxBaseCoordinate, "mm"); !v.ok())
    return v;
  if (auto v = check_range("base.yaw", base.yaw, -std::numbers::pi, std::numbers::pi, "rad"); !v.ok())
    return v;
  for (int i = 0; i < 2; ++i) {
    const std::string name = fmt::format("link_lengths[{}]", i);
    if (auto v = check_range_open_low(name.c_str(), link_lengths[i], 0.0, kMaxLinkLength, "mm"); !v.ok())
      return v;
  }
  for (int j = 0; j < kJointCount; ++j) {
    const double bound = j == kZJoint ? kMaxBaseCoordinate : kMaxRevoluteRange;
    const std::string lo = fmt::format("joint_limits[{}].min", j);
    const std::string hi = fmt::format("joint_limits[{}].max", j);
    if (auto v = check_range(lo.c_str(), joint_limits[j].min, -bound, bound, kJointUnits[j]); !v.ok())
      return v;
    if (auto v = check_range(hi.c_str(), joint_limits[j].max, -bound, bound, kJointUnits[j]); !v.ok())
      return v;
    if (!(joint_limits[j].max > joint_limits[j].min))
      return Validation::invalid(hi, fmt::format("{} must be greater than {} ({:g} {}), got {:g}", hi, lo,
                                                 joint_limits[j].min, kJointUnits[j], joint_limits[j].max));
    const std::string vel = fmt::format("joint_max_velocity[{}]", j);
    if (auto v = check_range_open_low(vel.c_str(), joint_max_velocity[j], 0.0, kMaxJointVelocity,
                                      kVelocityUnits[j]);
        !v.ok())
      return v;
    const std::string acc = fmt::format("joint_max_acceleration[{}]", j);
    if (auto v = check_range_open_low(acc.c_str(), joint_max_acceleration[j], 0.0, kMaxJointAcceleration,
                                      kAccelerationUnits[j]);
        !v.ok())
      return v;
  }
  return Validation::valid();
}

std::string_view to_string(Elbow elbow) noexcept {
  return elbow == Elbow::Positive ? "positive" : "negative";
}

std::string_view to_string(ElbowRule rule) noexcept {
  switch (rule) {
    case ElbowRule::Nearest:
      return "nearest";
    case ElbowRule::PreferPositive:
      return "prefer_positive";
    case ElbowRule::PreferNegative:
      return "prefer_negative";
  }
  return "nearest";
}

std::string_view to_string(IkStatus status) noexcept {
  switch (status) {
    case IkStatus::Ok:
      return "ok";
    case IkStatus::InvalidInput:
      return "invalid_input";
    case IkStatus::OutOfReach:
      return "out_of_reach";
    case IkStatus::JointLimit:
      return "joint_limit";
  }
  return "invalid_input";
}

double wrap_angle(double angle) noexcept {
  if (!std::isfinite(angle)) return angle;
  constexpr double two_pi = 2.0 * std::numbers::pi;
  double wrapped = std::fmod(angle + std::numbers::pi, two_pi);
  if (wrapped < 0.0) wrapped += two_pi;
  wrapped -= std::numbers::pi;
  if (wrapped >= std::numbers::pi) wrapped -= two_pi;
  return wrapped;
}

}  // namespace pickline::kinematics
