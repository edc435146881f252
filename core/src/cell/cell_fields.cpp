// The cell file's field table (see cell_fields.hpp). One row per value, in file order: the JSON
// reader/writer and Cell::validate() walk these rows, nothing else lists the members.
#include "pickline/cell/cell_fields.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <numbers>

namespace pickline::cell {

namespace {

namespace k = kinematics;

// Lower bounds of values that are divided by or multiplied together (docs/cell-format.md,
// "Lower bounds"): every accepted cell gives finite times and positions.
constexpr double kMinLength = 1.0e-3;        // [mm] links, heights, belt widths
constexpr double kMinSpeed = 1.0e-3;         // [mm/s] conveyor I
constexpr double kMinRate = 1.0e-3;          // [1/s] camera frames
constexpr double kMinJointRate = 1.0e-6;     // [rad/s, mm/s, rad/s^2, mm/s^2] joint limits
constexpr double kMaxCoordinate = 1.0e6;     // [mm]
constexpr double kMaxWidth = 5000.0;         // [mm] belt widths
constexpr double kMaxBeltSpeed = 5000.0;     // [mm/s]
constexpr double kMaxHeight = 1000.0;        // [mm] L_up, L_down, r

constexpr Range closed(double lo, double hi) { return {lo, hi, false, false}; }
constexpr Range coordinate() { return closed(-kMaxCoordinate, kMaxCoordinate); }
constexpr Range open_low(double lo, double hi) { return {lo, hi, true, false}; }

constexpr std::array<std::string_view, 1> kFormatNames{kCellFormatName};
constexpr std::array<std::string_view, 2> kDirectionNames{"+x", "-x"};
constexpr std::array<std::string_view, 3> kMethodNames{"proposed", "ni", "exhaustive"};
constexpr std::array<std::string_view, 2> kDoorNames{"sequential", "blended"};
constexpr std::array<std::string_view, 4> kPolicyNames{"fifo", "edf", "stf", "horizon"};
constexpr std::array<std::string_view, 2> kHandlingNames{"reject", "slow_down"};
constexpr std::array<std::string_view, 3> kElbowNames{"nearest", "prefer_positive", "prefer_negative"};
constexpr std::array<std::string_view, 2> kPickModeNames{"static", "tracking"};

// Accessors of a double member (`i` is the list index, used by place-point rows).
#define PL_NUMBER(member)                                                               \
  [](const Cell& c, std::size_t i) -> double { (void)i; return static_cast<double>(c.member); }, \
      [](Cell& c, std::size_t i, double v) { (void)i; c.member = v; }
// Accessors of an enum member, by its index in the names.
#define PL_CHOICE(member, Enum)                                                                   \
  [](const Cell& c, std::size_t) -> double { return static_cast<double>(static_cast<int>(c.member)); }, \
      [](Cell& c, std::size_t, double v) { c.member = static_cast<Enum>(static_cast<int>(v)); }

// Rows of one motion-limit set (level /motion or /heights/vertical_limits); `access` reaches the
// MotionLimits ("motion." or "heights.vertical_limits->").
#define PL_LIMITS(prefix, what, v_sym, a_sym, j_sym, access)                                             \
  CellField{prefix "/max_velocity", v_sym " (" what " max velocity)", "mm/s", FieldKind::Number,          \
            closed(motion::kMinLimit, motion::kMaxVelocityLimit), {}, 1, PL_NUMBER(access max_velocity)},   \
      CellField{prefix "/max_acceleration", a_sym " (" what " max acceleration)", "mm/s^2", FieldKind::Number, \
                closed(motion::kMinLimit, motion::kMaxAccelerationLimit), {}, 1,                           \
                PL_NUMBER(access max_acceleration)},                                                        \
      CellField {                                                                                           \
    prefix "/max_jerk", j_sym " (" what " max jerk)", "mm/s^3", FieldKind::Number,                          \
        closed(motion::kMinLimit, motion::kMaxJerkLimit), {}, 1, PL_NUMBER(access max_jerk)                 \
  }

constexpr Range kRevolute = closed(-k::kMaxRevoluteRange, k::kMaxRevoluteRange);
constexpr Range kStroke = closed(-k::kMaxBaseCoordinate, k::kMaxBaseCoordinate);
constexpr Range kJointVelocity = closed(kMinJointRate, k::kMaxJointVelocity);
constexpr Range kJointAcceleration = closed(kMinJointRate, k::kMaxJointAcceleration);

// clang-format off
const CellField kCellFields[] = {
    {"/format", "file format", "", FieldKind::Choice, {}, kFormatNames, 1,
     [](const Cell&, std::size_t) { return 0.0; }, [](Cell&, std::size_t, double) {}},
    {"/version", "format version", "", FieldKind::Integer, closed(1, kCellFormatVersion), {}, 1,
     [](const Cell& c, std::size_t) { return static_cast<double>(c.version); },
     [](Cell& c, std::size_t, double v) { c.version = static_cast<int>(v); }},
    {"/name", "cell name", "characters", FieldKind::Text, closed(0, 10000), {}, 1, nullptr, nullptr,
     [](const Cell& c) { return c.name; }, [](Cell& c, std::string v) { c.name = std::move(v); }},

    {"/robot/base/x", "robot base x", "mm", FieldKind::Number, kStroke, {}, 1, PL_NUMBER(robot.base.x)},
    {"/robot/base/y", "robot base y", "mm", FieldKind::Number, kStroke, {}, 1, PL_NUMBER(robot.base.y)},
    {"/robot/base/z", "robot base z (tool z at q3 = 0)", "mm", FieldKind::Number, kStroke, {}, 1, PL_NUMBER(robot.base.z)},
    {"/robot/base/yaw", "robot base yaw", "rad", FieldKind::Number, closed(-std::numbers::pi, std::numbers::pi), {}, 1,
     PL_NUMBER(robot.base.yaw)},
    {"/robot/link_lengths/0", "a1 (link 1 length)", "mm", FieldKind::Number, closed(kMinLength, k::kMaxLinkLength), {}, 1,
     PL_NUMBER(robot.link_lengths[0])},
    {"/robot/link_lengths/1", "a2 (link 2 length)", "mm", FieldKind::Number, closed(kMinLength, k::kMaxLinkLength), {}, 1,
     PL_NUMBER(robot.link_lengths[1])},
    {"/robot/joint_limits/0/min", "q1 min", "rad", FieldKind::Number, kRevolute, {}, 1, PL_NUMBER(robot.joint_limits[0].min)},
    {"/robot/joint_limits/0/max", "q1 max", "rad", FieldKind::Number, kRevolute, {}, 1, PL_NUMBER(robot.joint_limits[0].max)},
    {"/robot/joint_limits/1/min", "q2 min", "rad", FieldKind::Number, kRevolute, {}, 1, PL_NUMBER(robot.joint_limits[1].min)},
    {"/robot/joint_limits/1/max", "q2 max", "rad", FieldKind::Number, kRevolute, {}, 1, PL_NUMBER(robot.joint_limits[1].max)},
    {"/robot/joint_limits/2/min", "q3 min (Z stroke)", "mm", FieldKind::Number, kStroke, {}, 1, PL_NUMBER(robot.joint_limits[2].min)},
    {"/robot/joint_limits/2/max", "q3 max (Z stroke)", "mm", FieldKind::Number, kStroke, {}, 1, PL_NUMBER(robot.joint_limits[2].max)},
    {"/robot/joint_limits/3/min", "q4 min", "rad", FieldKind::Number, kRevolute, {}, 1, PL_NUMBER(robot.joint_limits[3].min)},
    {"/robot/joint_limits/3/max", "q4 max", "rad", FieldKind::Number, kRevolute, {}, 1, PL_NUMBER(robot.joint_limits[3].max)},
    {"/robot/joint_max_velocity/0", "q1 max velocity", "rad/s", FieldKind::Number, kJointVelocity, {}, 1, PL_NUMBER(robot.joint_max_velocity[0])},
    {"/robot/joint_max_velocity/1", "q2 max velocity", "rad/s", FieldKind::Number, kJointVelocity, {}, 1, PL_NUMBER(robot.joint_max_velocity[1])},
    {"/robot/joint_max_velocity/2", "q3 max velocity (Z)", "mm/s", FieldKind::Number, kJointVelocity, {}, 1, PL_NUMBER(robot.joint_max_velocity[2])},
    {"/robot/joint_max_velocity/3", "q4 max velocity", "rad/s", FieldKind::Number, kJointVelocity, {}, 1, PL_NUMBER(robot.joint_max_velocity[3])},
    {"/robot/joint_max_acceleration/0", "q1 max acceleration", "rad/s^2", FieldKind::Number, kJointAcceleration, {}, 1,
     PL_NUMBER(robot.joint_max_acceleration[0])},
    {"/robot/joint_max_acceleration/1", "q2 max acceleration", "rad/s^2", FieldKind::Number, kJointAcceleration, {}, 1,
     PL_NUMBER(robot.joint_max_acceleration[1])},
    {"/robot/joint_max_acceleration/2", "q3 max acceleration (Z)", "mm/s^2", FieldKind::Number, kJointAcceleration, {}, 1,
     PL_NUMBER(robot.joint_max_acceleration[2])},
    {"/robot/joint_max_acceleration/3", "q4 max acceleration", "rad/s^2", FieldKind::Number, kJointAcceleration, {}, 1,
     PL_NUMBER(robot.joint_max_acceleration[3])},

    PL_LIMITS("/motion", "level", "F", "a_max", "J_max", motion.),

    {"/heights/up_height", "L_up (up height)", "mm", FieldKind::Number, closed(kMinLength, kMaxHeight), {}, 1,
     PL_NUMBER(heights.up_height)},
    {"/heights/down_height", "L_down (down height)", "mm", FieldKind::Number, closed(kMinLength, kMaxHeight), {}, 1,
     PL_NUMBER(heights.down_height)},
    {"/heights/arc_radius", "r (corner arc radius)", "mm", FieldKind::Number, closed(0.0, kMaxHeight), {}, 1,
     PL_NUMBER(heights.arc_radius)},
    PL_LIMITS("/heights/vertical_limits", "vertical", "F_z", "a_z,max", "J_z,max", heights.vertical_limits->),
    {"/heights/door", "door path model", "", FieldKind::Choice, {}, kDoorNames, 4, PL_CHOICE(heights.door, path::DoorKind)},
    {"/heights/pick_arch/start_height", "pick move start height (above the place point)", "mm", FieldKind::Number,
     open_low(0.0, kMaxHeight), {}, 4, PL_NUMBER(heights.pick_arch.start_height)},
    {"/heights/pick_arch/end_height", "pick move end height (above the belt)", "mm", FieldKind::Number,
     open_low(0.0, kMaxHeight), {}, 4, PL_NUMBER(heights.pick_arch.end_height)},
    {"/heights/place_arch/start_height", "place move start height (above the belt)", "mm", FieldKind::Number,
     open_low(0.0, kMaxHeight), {}, 4, PL_NUMBER(heights.place_arch.start_height)},
    {"/heights/place_arch/end_height", "place move end height (above the place point)", "mm", FieldKind::Number,
     open_low(0.0, kMaxHeight), {}, 4, PL_NUMBER(heights.place_arch.end_height)},

    {"/conveyor/speed", "v_c (conveyor speed)", "mm/s", FieldKind::Number, closed(kMinSpeed, kMaxBeltSpeed), {}, 1,
     PL_NUMBER(conveyor.speed)},
    {"/conveyor/belt_width", "conveyor width", "mm", FieldKind::Number, closed(kMinLength, kMaxWidth), {}, 1,
     PL_NUMBER(conveyor.belt_width)},
    {"/conveyor/center_y", "conveyor centre-line y", "mm", FieldKind::Number, coordinate(), {}, 1, PL_NUMBER(conveyor.center_y)},
    {"/conveyor/surface_z", "conveyor surface z", "mm", FieldKind::Number, coordinate(), {}, 1, PL_NUMBER(conveyor.surface_z)},
    {"/conveyor/entry_x", "conveyor entry x", "mm", FieldKind::Number, coordinate(), {}, 1, PL_NUMBER(conveyor.entry_x)},
    {"/conveyor/direction", "conveyor direction", "", FieldKind::Choice, {}, kDirectionNames, 1,
     PL_CHOICE(conveyor.direction, BeltDirection)},

    {"/camera/fov_x_min", "camera view x min", "mm", FieldKind::Number, coordinate(), {}, 1, PL_NUMBER(camera.fov_x_min)},
    {"/camera/fov_x_max", "camera view x max", "mm", FieldKind::Number, coordinate(), {}, 1, PL_NUMBER(camera.fov_x_max)},
    {"/camera/frame_rate", "camera frame rate", "1/s", FieldKind::Number, closed(kMinRate, 10000.0), {}, 1,
     PL_NUMBER(camera.frame_rate)},
    {"/camera/detection_latency", "detection latency", "s", FieldKind::Number, closed(0.0, 10.0), {}, 1,
     PL_NUMBER(camera.detection_latency)},
    {"/camera/miss_probability", "miss probability", "(probability)", FieldKind::Number, closed(0.0, 1.0), {}, 1,
     PL_NUMBER(camera.miss_probability)},

    {"/pick_window/x_min", "pick window x min", "mm", FieldKind::Number, coordinate(), {}, 1, PL_NUMBER(pick_window.x_min)},
    {"/pick_window/x_max", "pick window x max", "mm", FieldKind::Number, coordinate(), {}, 1, PL_NUMBER(pick_window.x_max)},

    {"/output/speed", "conveyor II speed", "mm/s", FieldKind::Number, closed(0.0, kMaxBeltSpeed), {}, 1, PL_NUMBER(output.speed)},
    {"/output/belt_width", "conveyor II width", "mm", FieldKind::Number, closed(kMinLength, kMaxWidth), {}, 1,
     PL_NUMBER(output.belt_width)},
    {"/output/center_y", "conveyor II centre-line y", "mm", FieldKind::Number, coordinate(), {}, 1, PL_NUMBER(output.center_y)},
    {"/output/direction", "conveyor II direction", "", FieldKind::Choice, {}, kDirectionNames, 1,
     PL_CHOICE(output.direction, BeltDirection)},
    {"/output/place_points/*/x", "place point x", "mm", FieldKind::Number, coordinate(), {}, 1, PL_NUMBER(output.place_points[i].x)},
    {"/output/place_points/*/y", "place point y", "mm", FieldKind::Number, coordinate(), {}, 1, PL_NUMBER(output.place_points[i].y)},
    {"/output/place_points/*/z", "place point z (release height)", "mm", FieldKind::Number, coordinate(), {}, 1,
     PL_NUMBER(output.place_points[i].z)},

    {"/strategy/method", "pick method", "", FieldKind::Choice, {}, kMethodNames, 1, PL_CHOICE(strategy.method, pick::Method)},
    {"/strategy/policy", "scheduling policy", "", FieldKind::Choice, {}, kPolicyNames, 1,
     PL_CHOICE(strategy.policy, SchedulingPolicy)},
    {"/strategy/joint_limit_handling", "joint-limit handling", "", FieldKind::Choice, {}, kHandlingNames, 1,
     PL_CHOICE(strategy.joint_limit_handling, kinematics::JointLimitHandling)},
    {"/strategy/elbow_rule", "elbow rule", "", FieldKind::Choice, {}, kElbowNames, 1,
     PL_CHOICE(strategy.elbow_rule, kinematics::ElbowRule)},
    {"/strategy/grip_time", "grip time", "s", FieldKind::Number, closed(0.0, 10.0), {}, 1, PL_NUMBER(strategy.grip_time)},
    {"/strategy/release_time", "release time", "s", FieldKind::Number, closed(0.0, 10.0), {}, 1, PL_NUMBER(strategy.release_time)},
    {"/strategy/sample_period", "T_s (joint-check sample period)", "s", FieldKind::Number, closed(1e-5, 0.1), {}, 1,
     PL_NUMBER(strategy.sample_period)},
    {"/strategy/horizon", "horizon (detections per decision)", "", FieldKind::Integer, closed(1, kMaxHorizon), {}, 3,
     [](const Cell& c, std::size_t) { return static_cast<double>(c.strategy.horizon); },
     [](Cell& c, std::size_t, double v) { c.strategy.horizon = static_cast<int>(v); }},
    {"/strategy/pick_mode", "pick mode", "", FieldKind::Choice, {}, kPickModeNames, 4,
     PL_CHOICE(strategy.pick_mode, pick::PickMode)},

    {"/line/pitch", "robot pitch along the belt", "mm", FieldKind::Number, closed(1.0, 1.0e5), {}, 3, PL_NUMBER(line.pitch)},
    {"/line/robots/*/offset_x", "line robot offset along x", "mm", FieldKind::Number, coordinate(), {}, 3,
     PL_NUMBER(line.robots[i].offset_x)},
};
// clang-format on

#undef PL_LIMITS
#undef PL_CHOICE
#undef PL_NUMBER

const CellGroup kCellGroups[] = {
    {"/heights/vertical_limits", "vertical limits", CellGroup::Kind::Optional, 0, 1, 1,
     [](const Cell& c) -> std::size_t { return c.heights.vertical_limits ? 1 : 0; },
     [](Cell& c, std::size_t n) {
       if (n == 0)
         c.heights.vertical_limits.reset();
       else if (!c.heights.vertical_limits)
         c.heights.vertical_limits = c.motion;
     }},
    {"/output/place_points", "place points", CellGroup::Kind::List, 1, 1000, 1,
     [](const Cell& c) { return c.output.place_points.size(); },
     [](Cell& c, std::size_t n) { c.output.place_points.resize(n); }},
    {"/line/robots", "line robots", CellGroup::Kind::List, 0, 4, 3,
     [](const Cell& c) { return c.line.robots.size(); },
     [](Cell& c, std::size_t n) { c.line.robots.resize(n); }},
};

// Version 2 named the heights after the C++ members (L_up, L_down of the paper).
constexpr CellRename kCellRenames[] = {
    {2, "/heights/lift_height", "/heights/up_height"},
    {2, "/heights/lower_height", "/heights/down_height"},
};

}  // namespace

std::span<const CellField> cell_fields() noexcept { return kCellFields; }
std::span<const CellGroup> cell_groups() noexcept { return kCellGroups; }
std::span<const CellRename> cell_renames() noexcept { return kCellRenames; }

const CellField* find_cell_field(std::string_view pointer, std::size_t* index) noexcept {
  for (const CellField& f : kCellFields) {
    const std::size_t star = f.pointer.find('*');
    if (star == std::string_view::npos) {
      if (f.pointer == pointer) {
        if (index) *index = 0;
        return &f;
      }
      continue;
    }
    // "<head>*<tail>": the pointer must be <head><digits><tail>.
    const std::string_view head = f.pointer.substr(0, star), tail = f.pointer.substr(star + 1);
    if (pointer.size() <= head.size() + tail.size() || pointer.substr(0, head.size()) != head ||
        pointer.substr(pointer.size() - tail.size()) != tail)
      continue;
    const std::string_view digits = pointer.substr(head.size(), pointer.size() - head.size() - tail.size());
    std::size_t value = 0;
    bool ok = !digits.empty() && digits.size() < 10 && (digits.size() == 1 || digits[0] != '0');
    for (char ch : digits) {
      ok = ok && ch >= '0' && ch <= '9';
      value = value * 10 + static_cast<std::size_t>(ch - '0');
    }
    if (!ok) continue;
    if (index) *index = value;
    return &f;
  }
  return nullptr;
}

const CellGroup* find_cell_group(std::string_view pointer) noexcept {
  for (const CellGroup& g : kCellGroups)
    if (g.pointer == pointer) return &g;
  return nullptr;
}

std::string field_pointer(const CellField& field, std::size_t index) {
  std::string p(field.pointer);
  if (const auto star = p.find('*'); star != std::string::npos) p.replace(star, 1, std::to_string(index));
  return p;
}

namespace {
std::string value_text(const Cell& cell, const CellField& f, std::size_t index) {
  switch (f.kind) {
    case FieldKind::Number:
    case FieldKind::Integer:
      return format_value(f.get(cell, index));
    case FieldKind::Text:
      return fmt::format("\"{}\"", escape_text(f.get_text(cell)));
    case FieldKind::Choice: {
      const auto k = static_cast<std::size_t>(f.get(cell, index));
      return k < f.choices.size() ? fmt::format("\"{}\"", f.choices[k]) : format_value(f.get(cell, index));
    }
  }
  return {};
}
}  // namespace

Validation field_error(const Cell& cell, const CellField& f, std::size_t index, std::string rule) {
  const std::string pointer = field_pointer(f, index);
  return Validation::invalid(FieldName{pointer, f.label, f.unit}, value_text(cell, f, index), std::move(rule));
}

Validation check_field(const Cell& cell, const CellField& f, std::size_t index) {
  const std::string pointer = field_pointer(f, index);
  const FieldName name{pointer, f.label, f.unit};
  switch (f.kind) {
    case FieldKind::Number:
      return check_range(name, f.get(cell, index), f.range);
    case FieldKind::Integer: {
      const double v = f.get(cell, index);
      if (f.range.contains(v) && std::floor(v) == v) return Validation::valid();
      const std::string r = f.range.text();
      return Validation::invalid(name, format_value(v), fmt::format("an integer in {}", r), r);
    }
    case FieldKind::Text: {
      const std::string text = f.get_text(cell);
      const auto n = static_cast<double>(text.size());
      if (f.range.contains(n)) return Validation::valid();
      return Validation::invalid(FieldName{pointer, f.label, {}}, fmt::format("{} characters", text.size()),
                                 fmt::format("at most {:g} characters long", f.range.hi));
    }
    case FieldKind::Choice: {
      const double v = f.get(cell, index);
      if (v >= 0.0 && v < static_cast<double>(f.choices.size())) return Validation::valid();
      return field_error(cell, f, index, "a known choice");
    }
  }
  return Validation::valid();
}

}  // namespace pickline::cell
