// JSON load/save of the cell (the edge of the core: nothing else sees JSON). Strict: every member
// is required, unknown members are rejected, and each error names the JSON pointer.
#include "pickline/cell/cell_json.hpp"
#include "pickline/common/atomic_file.hpp"

#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace pickline::cell {

namespace {

using ordered = nlohmann::ordered_json;
using json = nlohmann::json;

// Thrown inside this file only, caught by parse_cell_json(): carries the pointer and message.
struct ReadError {
  std::string pointer;
  std::string message;
};

[[noreturn]] void fail(const std::string& pointer, const std::string& message) {
  throw ReadError{pointer, message};
}

std::string type_name(const json& j) { return j.type_name(); }

// A read cursor on an object: checks the member set, reads typed members with their pointer.
class ObjectReader {
 public:
  ObjectReader(const json& j, std::string pointer, std::initializer_list<const char*> members)
      : j_(j), pointer_(std::move(pointer)) {
    if (!j_.is_object())
      fail(pointer_.empty() ? "/" : pointer_,
           fmt::format("{} must be an object, got {}", pointer_.empty() ? "/" : pointer_, type_name(j_)));
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      bool known = false;
      for (const char* m : members) known = known || it.key() == m;
      if (!known)
        fail(pointer_ + "/" + it.key(),
             fmt::format("{}/{} is not a member of {} (allowed: {})", pointer_, it.key(),
                         pointer_.empty() ? "/" : pointer_, join(members)));
    }
    for (const char* m : members)
      if (!j_.contains(m)) fail(pointer_ + "/" + m, fmt::format("{}/{} is missing", pointer_, m));
  }

  [[nodiscard]] const json& at(const char* member) const { return j_.at(member); }
  [[nodiscard]] std::string path(const char* member) const { return pointer_ + "/" + member; }

  [[nodiscard]] double number(const char* member) const { return read_number(at(member), path(member)); }

  [[nodiscard]] std::string text(const char* member) const {
    const json& v = at(member);
    if (!v.is_string())
      fail(path(member), fmt::format("{} must be a string, got {}", path(member), type_name(v)));
    return v.get<std::string>();
  }

  static double read_number(const json& v, const std::string& p) {
    if (!v.is_number()) fail(p, fmt::format("{} must be a number, got {}", p, type_name(v)));
    return v.get<double>();
  }

 private:
  static std::string join(std::initializer_list<const char*> members) {
    std::string out;
    for (const char* m : members) {
      if (!out.empty()) out += ", ";
      out += m;
    }
    return out;
  }
  const json& j_;
  std::string pointer_;
};

template <std::size_t N>
std::array<double, N> read_numbers(const json& v, const std::string& p) {
  if (!v.is_array() || v.size() != N)
    fail(p, fmt::format("{} must be an array of {} numbers, got {}", p, N,
                        v.is_array() ? fmt::format("{} elements", v.size()) : type_name(v)));
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = ObjectReader::read_number(v[i], fmt::format("{}/{}", p, i));
  return out;
}

template <typename Enum, std::size_t N>
Enum read_enum(const ObjectReader& r, const char* member,
               const std::array<std::pair<std::string_view, Enum>, N>& names) {
  const std::string value = r.text(member);
  std::string allowed;
  for (const auto& [name, e] : names) {
    if (value == name) return e;
    if (!allowed.empty()) allowed += ", ";
    allowed += fmt::format("\"{}\"", name);
  }
  fail(r.path(member), fmt::format("{} must be one of {}, got \"{}\"", r.path(member), allowed, value));
}

constexpr std::array<std::pair<std::string_view, BeltDirection>, 2> kDirections{
    {{"+x", BeltDirection::PositiveX}, {"-x", BeltDirection::NegativeX}}};
constexpr std::array<std::pair<std::string_view, pick::Method>, 3> kMethods{
    {{"proposed", pick::Method::Proposed}, {"ni", pick::Method::Ni}, {"exhaustive", pick::Method::Exhaustive}}};
constexpr std::array<std::pair<std::string_view, SchedulingPolicy>, 3> kPolicies{
    {{"fifo", SchedulingPolicy::Fifo},
     {"edf", SchedulingPolicy::EarliestDeadline},
     {"stf", SchedulingPolicy::ShortestTime}}};
constexpr std::array<std::pair<std::string_view, kinematics::JointLimitHandling>, 2> kHandlings{
    {{"reject", kinematics::JointLimitHandling::Reject},
     {"slow_down", kinematics::JointLimitHandling::SlowDown}}};
constexpr std::array<std::pair<std::string_view, kinematics::ElbowRule>, 3> kElbowRules{
    {{"nearest", kinematics::ElbowRule::Nearest},
     {"prefer_positive", kinematics::ElbowRule::PreferPositive},
     {"prefer_negative", kinematics::ElbowRule::PreferNegative}}};

motion::MotionLimits read_limits(const json& j, const std::string& p) {
  ObjectReader r(j, p, {"max_velocity", "max_acceleration", "max_jerk"});
  return {r.number("max_velocity"), r.number("max_acceleration"), r.number("max_jerk")};
}

kinematics::ScaraParameters read_robot(const json& j) {
  ObjectReader r(j, "/robot",
                 {"base", "link_lengths", "joint_limits", "joint_max_velocity", "joint_max_acceleration"});
  kinematics::ScaraParameters robot;
  ObjectReader b(r.at("base"), "/robot/base", {"x", "y", "z", "yaw"});
  robot.base = {b.number("x"), b.number("y"), b.number("z"), b.number("yaw")};
  robot.link_lengths = read_numbers<2>(r.at("link_lengths"), "/robot/link_lengths");
  const json& limits = r.at("joint_limits");
  if (!limits.is_array() || limits.size() != 4)
    fail("/robot/joint_limits",
         fmt::format("/robot/joint_limits must be an array of 4 {{min, max}} objects, got {}",
                     limits.is_array() ? fmt::format("{} elements", limits.size()) : type_name(limits)));
  for (std::size_t i = 0; i < 4; ++i) {
    ObjectReader l(limits[i], fmt::format("/robot/joint_limits/{}", i), {"min", "max"});
    robot.joint_limits[i] = {l.number("min"), l.number("max")};
  }
  robot.joint_max_velocity = read_numbers<4>(r.at("joint_max_velocity"), "/robot/joint_max_velocity");
  robot.joint_max_acceleration =
      read_numbers<4>(r.at("joint_max_acceleration"), "/robot/joint_max_acceleration");
  return robot;
}

Cell read_cell(const json& j) {
  ObjectReader r(j, "",
                 {"format", "version", "name", "robot", "motion", "heights", "conveyor", "camera",
                  "pick_window", "output", "strategy"});
  if (r.text("format") != kCellFormatName)
    fail("/format", fmt::format("/format must be \"{}\", got \"{}\"", kCellFormatName, r.text("format")));
  const json& version = r.at("version");
  if (!version.is_number_integer())
    fail("/version", fmt::format("/version must be an integer, got {}", version.dump()));
  if (version.get<long long>() < 1 || version.get<long long>() > kCellFormatVersion)
    fail("/version", fmt::format("/version must be in [1, {}] (this build reads up to version {}), got {}",
                                 kCellFormatVersion, kCellFormatVersion, version.dump()));
  Cell cell;
  cell.version = version.get<int>();
  cell.name = r.text("name");
  cell.robot = read_robot(r.at("robot"));
  cell.motion = read_limits(r.at("motion"), "/motion");

  ObjectReader h(r.at("heights"), "/heights",
                 {"lift_height", "lower_height", "arc_radius", "vertical_limits"});
  cell.heights.up_height = h.number("lift_height");
  cell.heights.down_height = h.number("lower_height");
  cell.heights.arc_radius = h.number("arc_radius");
  if (h.at("vertical_limits").is_null())
    cell.heights.vertical_limits.reset();
  else
    cell.heights.vertical_limits = read_limits(h.at("vertical_limits"), "/heights/vertical_limits");

  ObjectReader c(r.at("conveyor"), "/conveyor",
                 {"speed", "belt_width", "center_y", "surface_z", "entry_x", "direction"});
  cell.conveyor.speed = c.number("speed");
  cell.conveyor.belt_width = c.number("belt_width");
  cell.conveyor.center_y = c.number("center_y");
  cell.conveyor.surface_z = c.number("surface_z");
  cell.conveyor.entry_x = c.number("entry_x");
  cell.conveyor.direction = read_enum(c, "direction", kDirections);

  ObjectReader cam(r.at("camera"), "/camera",
                   {"fov_x_min", "fov_x_max", "frame_rate", "detection_latency", "miss_probability"});
  cell.camera.fov_x_min = cam.number("fov_x_min");
  cell.camera.fov_x_max = cam.number("fov_x_max");
  cell.camera.frame_rate = cam.number("frame_rate");
  cell.camera.detection_latency = cam.number("detection_latency");
  cell.camera.miss_probability = cam.number("miss_probability");

  ObjectReader w(r.at("pick_window"), "/pick_window", {"x_min", "x_max"});
  cell.pick_window.x_min = w.number("x_min");
  cell.pick_window.x_max = w.number("x_max");

  ObjectReader o(r.at("output"), "/output", {"speed", "belt_width", "center_y", "direction", "place_points"});
  cell.output.speed = o.number("speed");
  cell.output.belt_width = o.number("belt_width");
  cell.output.center_y = o.number("center_y");
  cell.output.direction = read_enum(o, "direction", kDirections);
  const json& points = o.at("place_points");
  if (!points.is_array())
    fail("/output/place_points",
         fmt::format("/output/place_points must be an array, got {}", type_name(points)));
  if (points.size() > 1000)
    fail("/output/place_points",
         fmt::format("/output/place_points must hold 1 to 1000 points, got {}", points.size()));
  cell.output.place_points.clear();
  for (std::size_t i = 0; i < points.size(); ++i) {
    ObjectReader p(points[i], fmt::format("/output/place_points/{}", i), {"x", "y", "z"});
    cell.output.place_points.push_back({p.number("x"), p.number("y"), p.number("z")});
  }

  ObjectReader s(r.at("strategy"), "/strategy",
                 {"method", "policy", "joint_limit_handling", "elbow_rule", "grip_time", "release_time",
                  "sample_period"});
  cell.strategy.method = read_enum(s, "method", kMethods);
  cell.strategy.policy = read_enum(s, "policy", kPolicies);
  cell.strategy.joint_limit_handling = read_enum(s, "joint_limit_handling", kHandlings);
  cell.strategy.elbow_rule = read_enum(s, "elbow_rule", kElbowRules);
  cell.strategy.grip_time = s.number("grip_time");
  cell.strategy.release_time = s.number("release_time");
  cell.strategy.sample_period = s.number("sample_period");
  return cell;
}

ordered limits_json(const motion::MotionLimits& m) {
  ordered j = ordered::object();
  j["max_velocity"] = m.max_velocity;
  j["max_acceleration"] = m.max_acceleration;
  j["max_jerk"] = m.max_jerk;
  return j;
}

template <typename Enum, std::size_t N>
std::string enum_name(Enum e, const std::array<std::pair<std::string_view, Enum>, N>& names) {
  for (const auto& [name, value] : names)
    if (value == e) return std::string(name);
  return std::string(names.front().first);
}

ordered cell_json(const Cell& cell) {
  ordered j = ordered::object();
  j["format"] = kCellFormatName;
  j["version"] = cell.version;
  j["name"] = cell.name;
  ordered robot = ordered::object();
  robot["base"] = ordered{{"x", cell.robot.base.x},
                          {"y", cell.robot.base.y},
                          {"z", cell.robot.base.z},
                          {"yaw", cell.robot.base.yaw}};
  robot["link_lengths"] = ordered::array({cell.robot.link_lengths[0], cell.robot.link_lengths[1]});
  ordered limits = ordered::array();
  for (const auto& l : cell.robot.joint_limits) limits.push_back(ordered{{"min", l.min}, {"max", l.max}});
  robot["joint_limits"] = limits;
  robot["joint_max_velocity"] = cell.robot.joint_max_velocity;
  robot["joint_max_acceleration"] = cell.robot.joint_max_acceleration;
  j["robot"] = robot;
  j["motion"] = limits_json(cell.motion);
  ordered heights = ordered::object();
  heights["lift_height"] = cell.heights.up_height;
  heights["lower_height"] = cell.heights.down_height;
  heights["arc_radius"] = cell.heights.arc_radius;
  heights["vertical_limits"] =
      cell.heights.vertical_limits ? limits_json(*cell.heights.vertical_limits) : ordered();
  j["heights"] = heights;
  ordered conveyor = ordered::object();
  conveyor["speed"] = cell.conveyor.speed;
  conveyor["belt_width"] = cell.conveyor.belt_width;
  conveyor["center_y"] = cell.conveyor.center_y;
  conveyor["surface_z"] = cell.conveyor.surface_z;
  conveyor["entry_x"] = cell.conveyor.entry_x;
  conveyor["direction"] = enum_name(cell.conveyor.direction, kDirections);
  j["conveyor"] = conveyor;
  ordered camera = ordered::object();
  camera["fov_x_min"] = cell.camera.fov_x_min;
  camera["fov_x_max"] = cell.camera.fov_x_max;
  camera["frame_rate"] = cell.camera.frame_rate;
  camera["detection_latency"] = cell.camera.detection_latency;
  camera["miss_probability"] = cell.camera.miss_probability;
  j["camera"] = camera;
  j["pick_window"] = ordered{{"x_min", cell.pick_window.x_min}, {"x_max", cell.pick_window.x_max}};
  ordered output = ordered::object();
  output["speed"] = cell.output.speed;
  output["belt_width"] = cell.output.belt_width;
  output["center_y"] = cell.output.center_y;
  output["direction"] = enum_name(cell.output.direction, kDirections);
  ordered points = ordered::array();
  for (const auto& p : cell.output.place_points)
    points.push_back(ordered{{"x", p.x}, {"y", p.y}, {"z", p.z}});
  output["place_points"] = points;
  j["output"] = output;
  ordered strategy = ordered::object();
  strategy["method"] = enum_name(cell.strategy.method, kMethods);
  strategy["policy"] = enum_name(cell.strategy.policy, kPolicies);
  strategy["joint_limit_handling"] = enum_name(cell.strategy.joint_limit_handling, kHandlings);
  strategy["elbow_rule"] = enum_name(cell.strategy.elbow_rule, kElbowRules);
  strategy["grip_time"] = cell.strategy.grip_time;
  strategy["release_time"] = cell.strategy.release_time;
  strategy["sample_period"] = cell.strategy.sample_period;
  j["strategy"] = strategy;
  return j;
}

}  // namespace

CellLoadResult parse_cell_json(std::string_view text) {
  CellLoadResult result;
  json j;
  try {
    j = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    result.error = Validation::invalid("/", fmt::format("not valid JSON: {}", e.what()));
    return result;
  }
  try {
    Cell cell = read_cell(j);
    if (auto v = cell.validate(); !v.ok()) {
      result.error = v;
      return result;
    }
    result.cell = std::move(cell);
  } catch (const ReadError& e) {
    result.error = Validation::invalid(e.pointer, e.message);
  } catch (const json::exception& e) {
    // Out-of-range integers and the like: report at the root rather than crash.
    result.error = Validation::invalid("/", fmt::format("invalid cell: {}", e.what()));
  }
  return result;
}

CellLoadResult load_cell_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    CellLoadResult result;
    result.error = Validation::invalid("file", fmt::format("cannot read cell file '{}'", path.string()));
    return result;
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  CellLoadResult result = parse_cell_json(buffer.str());
  if (!result.ok()) result.error.message = fmt::format("{}: {}", path.string(), result.error.message);
  return result;
}

std::string to_json_text(const Cell& cell) { return cell_json(cell).dump(2) + "\n"; }

Validation save_cell_file(const Cell& cell, const std::filesystem::path& path) {
  if (auto v = cell.validate(); !v.ok()) return v;
  // Atomic (temporary + fsync + rename): a failed save keeps the old cell file.
  const WriteResult written = write_file_atomic(path, to_json_text(cell));
  if (!written.ok()) return Validation::invalid("file", "cell file: " + written.message);
  return Validation::valid();
}

std::string default_cell_json() { return to_json_text(default_cell()); }

}  // namespace pickline::cell
