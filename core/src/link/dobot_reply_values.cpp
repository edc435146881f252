// Typed return values of dashboard replies ({...} of `ErrorID,{...},Name(...);`), both ways.
#include <fmt/format.h>

#include "pickline/link/dobot_commands.hpp"
#include "pickline/link/dobot_status.hpp"

namespace pickline::link {

namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

template <class T>
Parsed<T> refuse_error(const DobotReply& reply) {
  return Parsed<T>::failure(fmt::format("reply to {} carries error id {} ({})", printable_excerpt(reply.echo),
                                        reply.error_id, describe_error_id(reply.error_id).text));
}

Parsed<std::vector<double>> numbers(const DobotReply& reply) {
  const auto parts = split_top_level(reply.values);
  if (!parts) return Parsed<std::vector<double>>::failure("reply values have unbalanced brackets");
  std::vector<double> v;
  for (std::size_t i = 0; i < parts->size(); ++i) {
    const auto x = parse_number((*parts)[i]);
    if (!x)
      return Parsed<std::vector<double>>::failure(
          fmt::format("reply value {} is not a number: '{}'", i + 1, printable_excerpt((*parts)[i])));
    v.push_back(*x);
  }
  return Parsed<std::vector<double>>::success(std::move(v));
}

}  // namespace

Parsed<int> parse_robot_mode_reply(const DobotReply& reply) {
  if (reply.error_id != 0) return refuse_error<int>(reply);
  const auto v = parse_int(reply.values);
  if (!v)
    return Parsed<int>::failure(
        fmt::format("RobotMode value must be an integer, got '{}'", printable_excerpt(reply.values)));
  return Parsed<int>::success(*v);
}

Parsed<CartesianPose> parse_pose_reply(const DobotReply& reply) {
  if (reply.error_id != 0) return refuse_error<CartesianPose>(reply);
  auto n = numbers(reply);
  if (!n.ok()) return Parsed<CartesianPose>::failure(n.error);
  const auto& v = *n.value;
  if (v.size() != 4 && v.size() != 6)
    return Parsed<CartesianPose>::failure(
        fmt::format("GetPose reply must hold 4 or 6 values, got {}", v.size()));
  const double r = v.size() == 4 ? v[3] : v[5];
  return Parsed<CartesianPose>::success(CartesianPose{v[0], v[1], v[2], r / kDegPerRad});
}

Parsed<JointPose> parse_angle_reply(const DobotReply& reply, ArmKind arm) {
  if (reply.error_id != 0) return refuse_error<JointPose>(reply);
  auto n = numbers(reply);
  if (!n.ok()) return Parsed<JointPose>::failure(n.error);
  const auto& v = *n.value;
  if (v.size() != 4 && v.size() != 6)
    return Parsed<JointPose>::failure(
        fmt::format("GetAngle reply must hold 4 or 6 values, got {}", v.size()));
  return Parsed<JointPose>::success(joints_from_wire({v[0], v[1], v[2], v[3]}, arm));
}

Parsed<bool> parse_di_reply(const DobotReply& reply) {
  if (reply.error_id != 0) return refuse_error<bool>(reply);
  const auto v = parse_int(reply.values);
  if (!v || (*v != 0 && *v != 1))
    return Parsed<bool>::failure(
        fmt::format("DI value must be 0 or 1, got '{}'", printable_excerpt(reply.values)));
  return Parsed<bool>::success(*v == 1);
}

std::string format_pose_values(const CartesianPose& pose) {
  return format_numbers({pose.x, pose.y, pose.z, pose.r * kDegPerRad});
}

std::string format_angle_values(const JointPose& joints, ArmKind arm) {
  const auto w = joints_to_wire(joints, arm);
  return format_numbers({w[0], w[1], w[2], w[3]});
}

}  // namespace pickline::link
