// Typed Dobot calls <-> request fields, with the spec's parameter types and ranges in one place.
// Error ids (spec section 6): -10000 unknown command, -20000 wrong parameter count, -3000n type
// of parameter n, -4000n range of parameter n (n is 1-based, counted over every parameter of the
// request including keyword parameters such as SpeedL=50).
#include <fmt/format.h>

#include <cmath>

#include "pickline/link/dobot_commands.hpp"
#include "pickline/link/dobot_status.hpp"

namespace pickline::link {

namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;
constexpr double kMaxCoordinate = 1.0e6;  // |x|, |y|, |z| [mm], |r| [deg] accepted by the codec

DobotCheck ok() { return {}; }
DobotCheck fail(int id, std::string message) { return {id, std::move(message)}; }

bool is_ratio_command(DobotCommand c) noexcept {
  return c == DobotCommand::SpeedFactor || c == DobotCommand::SpeedL || c == DobotCommand::AccL ||
         c == DobotCommand::SpeedJ || c == DobotCommand::AccJ || c == DobotCommand::CP;
}
bool is_plain_command(DobotCommand c) noexcept {
  return c == DobotCommand::DisableRobot || c == DobotCommand::ClearError || c == DobotCommand::ResetRobot ||
         c == DobotCommand::RobotMode || c == DobotCommand::GetAngle || c == DobotCommand::GetErrorID ||
         c == DobotCommand::EmergencyStop || c == DobotCommand::Continue || c == DobotCommand::Sync;
}
bool linear_kind(DobotCommand c) noexcept { return c == DobotCommand::MovL || c == DobotCommand::Jump; }

std::string name_of(DobotCommand c) { return std::string(command_name(c)); }

bool do_index_ok(int i, const DobotRules& r) noexcept {
  return (i >= 1 && i <= r.max_digital_output) || (i >= 100 && i <= 1000);
}
bool di_index_ok(int i, const DobotRules& r) noexcept {
  return (i >= 1 && i <= r.max_digital_input) || (i >= 100 && i <= 1000);
}

DobotCheck range_int(const DobotCall& call, int n, const char* what, int value, int lo, int hi) {
  if (value >= lo && value <= hi) return ok();
  return fail(parameter_range_error(n), fmt::format("{} parameter {} ({}) must be in [{}, {}], got {}",
                                                    name_of(call.command), n, what, lo, hi, value));
}

DobotCheck range_coordinate(const DobotCall& call, int n, const char* what, double wire_value,
                            const char* unit) {
  if (std::isfinite(wire_value) && std::abs(wire_value) <= kMaxCoordinate) return ok();
  return fail(parameter_range_error(n),
              fmt::format("{} parameter {} ({}) must be finite with |value| <= {:g} {}, got {}",
                          name_of(call.command), n, what, kMaxCoordinate, unit, format_number(wire_value)));
}

// Keyword names of a motion command in encoding order, with the option they fill.
struct Keyword {
  const char* name;
  std::optional<int> MotionOptions::*member;
  int lo;
  int hi;
};

std::vector<Keyword> keywords_of(DobotCommand c) {
  const bool lin = linear_kind(c);
  std::vector<Keyword> k;
  if (c != DobotCommand::JointMovJ) {
    k.push_back({"User", &MotionOptions::user, 0, 9});
    k.push_back({"Tool", &MotionOptions::tool, 0, 9});
  }
  k.push_back({lin ? "SpeedL" : "SpeedJ", &MotionOptions::speed, 1, 100});
  k.push_back({lin ? "AccL" : "AccJ", &MotionOptions::acc, 1, 100});
  if (c == DobotCommand::Jump)
    k.push_back({"Arch", &MotionOptions::arch, 0, 9});
  else if (c != DobotCommand::JointMovJ)
    k.push_back({"CP", &MotionOptions::cp, 1, 100});
  return k;
}

char lower(char c) noexcept { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }
bool iequals(std::string_view a, std::string_view b) noexcept {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (lower(a[i]) != lower(b[i])) return false;
  return true;
}

std::array<double, 4> target_to_wire(const CartesianPose& t) noexcept {
  return {t.x, t.y, t.z, t.r * kDegPerRad};
}

}  // namespace

DobotCheck check_call(const DobotCall& call, const DobotRules& rules) {
  const DobotCommand c = call.command;
  if (is_plain_command(c)) return ok();
  if (is_ratio_command(c)) return range_int(call, 1, "ratio [%]", call.ratio, 1, 100);
  switch (c) {
    case DobotCommand::Arch:
      return range_int(call, 1, "index", call.index, 0, 9);
    case DobotCommand::DO:
      if (!do_index_ok(call.index, rules))
        return fail(parameter_range_error(1),
                    fmt::format("DO parameter 1 (index) must be in [1, {}] or [100, 1000], got {}",
                                rules.max_digital_output, call.index));
      return ok();
    case DobotCommand::DI:
      if (!di_index_ok(call.index, rules))
        return fail(parameter_range_error(1),
                    fmt::format("DI parameter 1 (index) must be in [1, {}] or [100, 1000], got {}",
                                rules.max_digital_input, call.index));
      return ok();
    case DobotCommand::EnableRobot:
      if (call.payload) {
        const double load = call.payload->load;
        if (!(std::isfinite(load) && load >= 0.0 && load <= rules.max_load))
          return fail(parameter_range_error(1),
                      fmt::format("EnableRobot parameter 1 (load) must be in [0, {:g}] kg, got {}",
                                  rules.max_load, format_number(load)));
        if (call.payload->center) {
          static const char* names[] = {"centerX", "centerY", "centerZ"};
          for (int i = 0; i < 3; ++i) {
            const double v = (*call.payload->center)[static_cast<std::size_t>(i)];
            if (!(std::isfinite(v) && v >= -500.0 && v <= 500.0))
              return fail(parameter_range_error(2 + i),
                          fmt::format("EnableRobot parameter {} ({}) must be in [-500, 500] mm, got {}",
                                      2 + i, names[i], format_number(v)));
          }
        }
      }
      return ok();
    case DobotCommand::Wait:
      if (!(std::isfinite(call.wait_ms) && call.wait_ms >= 0.0 && call.wait_ms <= kMaxWaitMs))
        return fail(parameter_range_error(1), fmt::format("Wait parameter 1 (duration) must be in [0, {:g}] ms, got {}",
                                                          kMaxWaitMs, format_number(call.wait_ms)));
      return ok();
    case DobotCommand::GetPose:
      if (call.user_tool) {
        if (auto r = range_int(call, 1, "user", (*call.user_tool)[0], 0, 9); !r.ok()) return r;
        return range_int(call, 2, "tool", (*call.user_tool)[1], 0, 9);
      }
      return ok();
    case DobotCommand::MovJ:
    case DobotCommand::MovL:
    case DobotCommand::Jump:
    case DobotCommand::JointMovJ: {
      std::array<double, 4> wire{};
      std::array<const char*, 4> names{"X", "Y", "Z", "R"};
      std::array<const char*, 4> units{"mm", "mm", "mm", "deg"};
      if (c == DobotCommand::JointMovJ) {
        wire = joints_to_wire(call.joints, rules.arm);
        names = {"J1", "J2", "J3", "J4"};
        units = {"deg", "deg", rules.arm == ArmKind::Scara ? "mm" : "deg", "deg"};
      } else {
        wire = target_to_wire(call.target);
      }
      for (int i = 0; i < 4; ++i)
        if (auto r = range_coordinate(call, i + 1, names[static_cast<std::size_t>(i)],
                                      wire[static_cast<std::size_t>(i)], units[static_cast<std::size_t>(i)]);
            !r.ok())
          return r;
      int n = 4;
      for (const Keyword& k : keywords_of(c)) {
        const auto& v = call.options.*(k.member);
        if (!v) continue;
        ++n;
        if (auto r = range_int(call, n, k.name, *v, k.lo, k.hi); !r.ok()) return r;
      }
      // Options the command does not take.
      const MotionOptions& o = call.options;
      const bool has_user_tool = o.user || o.tool;
      if ((c == DobotCommand::JointMovJ && (has_user_tool || o.cp || o.arch)) ||
          (c != DobotCommand::Jump && o.arch) || (c == DobotCommand::Jump && o.cp))
        return fail(parameter_type_error(n + 1),
                    fmt::format("{} does not take the option given (User/Tool/CP/Arch)", name_of(c)));
      return ok();
    }
    default:
      return ok();
  }
}

DobotRequest encode_call(const DobotCall& call, const DobotRules& rules) {
  DobotRequest r;
  const DobotCommand c = call.command;
  r.name = name_of(c);
  if (is_ratio_command(c)) {
    r.params.push_back(std::to_string(call.ratio));
  } else if (c == DobotCommand::Arch || c == DobotCommand::DI) {
    r.params.push_back(std::to_string(call.index));
  } else if (c == DobotCommand::DO) {
    r.params.push_back(std::to_string(call.index));
    r.params.push_back(call.status ? "1" : "0");
  } else if (c == DobotCommand::Wait) {
    r.params.push_back(format_number(call.wait_ms));
  } else if (c == DobotCommand::EnableRobot) {
    if (call.payload) {
      r.params.push_back(format_number(call.payload->load));
      if (call.payload->center)
        for (double v : *call.payload->center) r.params.push_back(format_number(v));
    }
  } else if (c == DobotCommand::GetPose) {
    if (call.user_tool) {
      r.params.push_back(std::to_string((*call.user_tool)[0]));
      r.params.push_back(std::to_string((*call.user_tool)[1]));
    }
  } else if (is_motion(c)) {
    const auto wire =
        c == DobotCommand::JointMovJ ? joints_to_wire(call.joints, rules.arm) : target_to_wire(call.target);
    for (double v : wire) r.params.push_back(format_number(v));
    for (const Keyword& k : keywords_of(c))
      if (const auto& v = call.options.*(k.member)) r.params.push_back(fmt::format("{}={}", k.name, *v));
  }
  return r;
}

DobotCallParse parse_call(const DobotRequest& request, DobotPort port, const DobotRules& rules) {
  DobotCallParse out;
  const auto cmd = command_from_name(request.name);
  if (!cmd) {
    out.check =
        fail(kErrorUnknownCommand, fmt::format("'{}' is not a command", printable_excerpt(request.name)));
    return out;
  }
  const DobotCommand c = *cmd;
  if (command_port(c) != port) {
    out.check =
        fail(kErrorUnknownCommand,
             fmt::format("{} is a {} port command, not accepted on the {} port", name_of(c),
                         command_port(c) == DobotPort::Motion ? "motion (30003)" : "dashboard (29999)",
                         port == DobotPort::Motion ? "motion" : "dashboard"));
    return out;
  }
  DobotCall& call = out.call;
  call.command = c;
  const auto& p = request.params;
  auto count_error = [&](const char* expected) {
    return fail(kErrorParameterCount,
                fmt::format("{} takes {} parameter(s), got {}", name_of(c), expected, p.size()));
  };
  auto get_int = [&](std::size_t i, int& value) -> DobotCheck {
    const auto v = parse_int(p[i]);
    if (!v)
      return fail(parameter_type_error(static_cast<int>(i) + 1),
                  fmt::format("{} parameter {} must be an integer, got '{}'", name_of(c), i + 1,
                              printable_excerpt(p[i])));
    value = *v;
    return ok();
  };
  auto get_number = [&](std::size_t i, double& value) -> DobotCheck {
    const auto v = parse_number(p[i]);
    if (!v)
      return fail(parameter_type_error(static_cast<int>(i) + 1),
                  fmt::format("{} parameter {} must be a number, got '{}'", name_of(c), i + 1,
                              printable_excerpt(p[i])));
    value = *v;
    return ok();
  };

  if (is_plain_command(c)) {
    if (!p.empty()) out.check = count_error("no");
    return out;
  }
  if (is_ratio_command(c) || c == DobotCommand::Arch || c == DobotCommand::DI) {
    if (p.size() != 1) {
      out.check = count_error("1");
      return out;
    }
    int v = 0;
    if (auto r = get_int(0, v); !r.ok()) {
      out.check = r;
      return out;
    }
    (is_ratio_command(c) ? call.ratio : call.index) = v;
    out.check = check_call(call, rules);
    return out;
  }
  if (c == DobotCommand::DO) {
    if (p.size() != 2) {
      out.check = count_error("2");
      return out;
    }
    int index = 0;
    int status = 0;
    if (auto r = get_int(0, index); !r.ok()) return out.check = r, out;
    if (auto r = get_int(1, status); !r.ok()) return out.check = r, out;
    call.index = index;
    if (status != 0 && status != 1) {
      out.check = fail(parameter_range_error(2),
                       fmt::format("DO parameter 2 (status) must be 0 or 1, got {}", status));
      return out;
    }
    call.status = status == 1;
    out.check = check_call(call, rules);
    return out;
  }
  if (c == DobotCommand::Wait) {
    if (p.size() != 1) {
      out.check = count_error("1");
      return out;
    }
    if (auto r = get_number(0, call.wait_ms); !r.ok()) return out.check = r, out;
    out.check = check_call(call, rules);
    return out;
  }
  if (c == DobotCommand::EnableRobot) {
    if (p.size() != 0 && p.size() != 1 && p.size() != 4) {
      out.check = count_error("0, 1 or 4");
      return out;
    }
    if (!p.empty()) {
      EnablePayload payload;
      if (auto r = get_number(0, payload.load); !r.ok()) return out.check = r, out;
      if (p.size() == 4) {
        std::array<double, 3> center{};
        for (std::size_t i = 0; i < 3; ++i)
          if (auto r = get_number(i + 1, center[i]); !r.ok()) return out.check = r, out;
        payload.center = center;
      }
      call.payload = payload;
    }
    out.check = check_call(call, rules);
    return out;
  }
  if (c == DobotCommand::GetPose) {
    if (p.size() != 0 && p.size() != 2) {
      out.check = count_error("0 or 2");
      return out;
    }
    if (p.size() == 2) {
      std::array<int, 2> ut{};
      if (auto r = get_int(0, ut[0]); !r.ok()) return out.check = r, out;
      if (auto r = get_int(1, ut[1]); !r.ok()) return out.check = r, out;
      call.user_tool = ut;
    }
    out.check = check_call(call, rules);
    return out;
  }
  // Motion commands: four positional numbers, then keyword parameters.
  std::size_t positional = 0;
  while (positional < p.size() && p[positional].find('=') == std::string::npos) ++positional;
  if (positional != 4) {
    out.check = fail(
        kErrorParameterCount,
        fmt::format("{} takes 4 coordinates before its keyword parameters, got {}", name_of(c), positional));
    return out;
  }
  std::array<double, 4> wire{};
  for (std::size_t i = 0; i < 4; ++i)
    if (auto r = get_number(i, wire[i]); !r.ok()) return out.check = r, out;
  for (int i = 0; i < 4; ++i) {
    static const char* cart[] = {"X", "Y", "Z", "R"};
    static const char* joint[] = {"J1", "J2", "J3", "J4"};
    const bool angle = c == DobotCommand::JointMovJ ? !(rules.arm == ArmKind::Scara && i == 2) : i == 3;
    if (auto r = range_coordinate(call, i + 1, c == DobotCommand::JointMovJ ? joint[i] : cart[i],
                                  wire[static_cast<std::size_t>(i)], angle ? "deg" : "mm");
        !r.ok())
      return out.check = r, out;
  }
  const auto keywords = keywords_of(c);
  for (std::size_t i = 4; i < p.size(); ++i) {
    const int n = static_cast<int>(i) + 1;
    const std::string_view text = p[i];
    const std::size_t eq = text.find('=');
    if (eq == std::string_view::npos) {
      out.check = fail(parameter_type_error(n),
                       fmt::format("{} parameter {} must be Key=value after the coordinates, got '{}'",
                                   name_of(c), n, printable_excerpt(text)));
      return out;
    }
    std::string_view key = text.substr(0, eq);
    while (!key.empty() && key.back() == ' ') key.remove_suffix(1);
    std::string_view value = text.substr(eq + 1);
    while (!value.empty() && value.front() == ' ') value.remove_prefix(1);
    const Keyword* k = nullptr;
    for (const Keyword& candidate : keywords)
      if (iequals(candidate.name, key)) k = &candidate;
    if (k == nullptr) {
      std::string allowed;
      for (const Keyword& candidate : keywords)
        allowed += (allowed.empty() ? "" : ", ") + std::string(candidate.name);
      out.check = fail(parameter_type_error(n),
                       fmt::format("{} parameter {}: '{}' is not an option of {} (allowed: {})", name_of(c),
                                   n, printable_excerpt(key), name_of(c), allowed));
      return out;
    }
    const auto v = parse_int(value);
    if (!v) {
      out.check =
          fail(parameter_type_error(n), fmt::format("{} parameter {} ({}) must be an integer, got '{}'",
                                                    name_of(c), n, k->name, printable_excerpt(value)));
      return out;
    }
    auto& slot = call.options.*(k->member);
    if (slot) {
      out.check = fail(parameter_type_error(n),
                       fmt::format("{} parameter {}: {} is given twice", name_of(c), n, k->name));
      return out;
    }
    if (*v < k->lo || *v > k->hi) {
      out.check =
          fail(parameter_range_error(n), fmt::format("{} parameter {} ({}) must be in [{}, {}], got {}",
                                                     name_of(c), n, k->name, k->lo, k->hi, *v));
      return out;
    }
    slot = *v;
  }
  if (c == DobotCommand::JointMovJ) {
    call.joints = joints_from_wire(wire, rules.arm);
  } else {
    call.target = CartesianPose{wire[0], wire[1], wire[2], wire[3] / kDegPerRad};
  }
  return out;
}

}  // namespace pickline::link
