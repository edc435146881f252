// The Dobot command subset: names (case-insensitive on input), ports and the unit conversions
// of joint values. Spec sections 3 (dashboard, port 29999) and 5 (motion, port 30003).
#include <array>
#include <cmath>

#include "pickline/link/dobot_commands.hpp"

namespace pickline::link {

namespace {

struct CommandInfo {
  DobotCommand command;
  std::string_view name;
  DobotPort port;
};

constexpr std::array<CommandInfo, kDobotCommandCount> kCommands{{
    {DobotCommand::EnableRobot, "EnableRobot", DobotPort::Dashboard},
    {DobotCommand::DisableRobot, "DisableRobot", DobotPort::Dashboard},
    {DobotCommand::ClearError, "ClearError", DobotPort::Dashboard},
    {DobotCommand::ResetRobot, "ResetRobot", DobotPort::Dashboard},
    {DobotCommand::RobotMode, "RobotMode", DobotPort::Dashboard},
    {DobotCommand::GetPose, "GetPose", DobotPort::Dashboard},
    {DobotCommand::GetAngle, "GetAngle", DobotPort::Dashboard},
    {DobotCommand::GetErrorID, "GetErrorID", DobotPort::Dashboard},
    {DobotCommand::EmergencyStop, "EmergencyStop", DobotPort::Dashboard},
    {DobotCommand::SpeedFactor, "SpeedFactor", DobotPort::Dashboard},
    {DobotCommand::SpeedL, "SpeedL", DobotPort::Dashboard},
    {DobotCommand::AccL, "AccL", DobotPort::Dashboard},
    {DobotCommand::SpeedJ, "SpeedJ", DobotPort::Dashboard},
    {DobotCommand::AccJ, "AccJ", DobotPort::Dashboard},
    {DobotCommand::Arch, "Arch", DobotPort::Dashboard},
    {DobotCommand::CP, "CP", DobotPort::Dashboard},
    {DobotCommand::DO, "DO", DobotPort::Dashboard},
    {DobotCommand::DI, "DI", DobotPort::Dashboard},
    {DobotCommand::Continue, "Continue", DobotPort::Dashboard},
    {DobotCommand::MovJ, "MovJ", DobotPort::Motion},
    {DobotCommand::MovL, "MovL", DobotPort::Motion},
    {DobotCommand::JointMovJ, "JointMovJ", DobotPort::Motion},
    {DobotCommand::Jump, "Jump", DobotPort::Motion},
    {DobotCommand::Sync, "Sync", DobotPort::Motion},
    {DobotCommand::Wait, "Wait", DobotPort::Motion},
}};

char lower(char c) noexcept { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

bool iequals(std::string_view a, std::string_view b) noexcept {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (lower(a[i]) != lower(b[i])) return false;
  return true;
}

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

}  // namespace

std::string_view command_name(DobotCommand command) noexcept {
  for (const auto& c : kCommands)
    if (c.command == command) return c.name;
  return "Unknown";
}

std::optional<DobotCommand> command_from_name(std::string_view name) noexcept {
  for (const auto& c : kCommands)
    if (iequals(c.name, name)) return c.command;
  return std::nullopt;
}

DobotPort command_port(DobotCommand command) noexcept {
  for (const auto& c : kCommands)
    if (c.command == command) return c.port;
  return DobotPort::Dashboard;
}

bool is_motion(DobotCommand command) noexcept {
  return command == DobotCommand::MovJ || command == DobotCommand::MovL ||
         command == DobotCommand::JointMovJ || command == DobotCommand::Jump;
}

std::array<double, 4> joints_to_wire(const JointPose& joints, ArmKind arm) noexcept {
  std::array<double, 4> w{};
  for (int i = 0; i < 4; ++i) {
    const bool linear = arm == ArmKind::Scara && i == 2;
    w[static_cast<std::size_t>(i)] =
        linear ? joints.q[static_cast<std::size_t>(i)] : joints.q[static_cast<std::size_t>(i)] * kDegPerRad;
  }
  return w;
}

JointPose joints_from_wire(const std::array<double, 4>& wire, ArmKind arm) noexcept {
  JointPose j;
  for (int i = 0; i < 4; ++i) {
    const bool linear = arm == ArmKind::Scara && i == 2;
    j.q[static_cast<std::size_t>(i)] =
        linear ? wire[static_cast<std::size_t>(i)] : wire[static_cast<std::size_t>(i)] / kDegPerRad;
  }
  return j;
}

}  // namespace pickline::link
