// Loading the comparison layout (resources/comparison_layout.json): JSON at the edge, the study
// itself (comparison_study.cpp) only sees plain structs.
#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pickline/pick/comparison_study.hpp"

namespace pickline::pick {

namespace {

using nlohmann::json;

struct LayoutError {
  std::string field, message;
};

double number(const json& j, const std::string& key, const std::string& where) {
  if (!j.contains(key) || !j.at(key).is_number())
    throw LayoutError{where + key, fmt::format("{}{} must be a number", where, key)};
  return j.at(key).get<double>();
}

double number_or(const json& j, const std::string& key, double fallback, const std::string& where) {
  return j.contains(key) ? number(j, key, where) : fallback;
}

Point2 point(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number())
    throw LayoutError{where, fmt::format("{} must be an array [x, y] of two numbers (mm)", where)};
  return {j[0].get<double>(), j[1].get<double>()};
}

std::vector<Point2> points(const json& root, const std::string& key) {
  if (!root.contains(key) || !root.at(key).is_array() || root.at(key).empty())
    throw LayoutError{key, fmt::format("{} must be a non-empty array of [x, y] points", key)};
  std::vector<Point2> out;
  for (std::size_t i = 0; i < root.at(key).size(); ++i)
    out.push_back(point(root.at(key)[i], fmt::format("{}[{}]", key, i)));
  return out;
}

motion::MotionLimits limits(const json& j, const std::string& where) {
  motion::MotionLimits l;
  l.max_velocity = number(j, "F", where);
  l.max_acceleration = number(j, "a_max", where);
  l.max_jerk = number(j, "j_max", where);
  return l;
}

ComparisonLayout parse(const json& root) {
  if (!root.is_object()) throw LayoutError{"", "the layout must be a JSON object"};
  ComparisonLayout layout;
  if (root.contains("description") && root.at("description").is_string())
    layout.description = root.at("description").get<std::string>();
  if (!root.contains("area") || !root.at("area").is_object())
    throw LayoutError{"area", "area must be an object {base, r_min, r_max, x_min, x_max}"};
  const json& a = root.at("area");
  if (a.contains("base")) layout.area.base = point(a.at("base"), "area.base");
  layout.area.r_min = number(a, "r_min", "area.");
  layout.area.r_max = number(a, "r_max", "area.");
  layout.area.x_min = number(a, "x_min", "area.");
  layout.area.x_max = number(a, "x_max", "area.");
  if (Validation v = layout.area.validate(); !v.ok()) throw LayoutError{"area." + v.field, "area." + v.message};
  layout.blend_radius = number_or(root, "blend_radius", 0.0, "");
  layout.place_points = points(root, "place_points");
  layout.workpieces = points(root, "workpieces");
  if (!root.contains("sets") || !root.at("sets").is_array() || root.at("sets").empty())
    throw LayoutError{"sets", "sets must be a non-empty array of parameter sets"};
  for (std::size_t i = 0; i < root.at("sets").size(); ++i) {
    const json& s = root.at("sets")[i];
    const std::string where = fmt::format("sets[{}].", i);
    if (!s.is_object()) throw LayoutError{where, where + " must be an object"};
    ComparisonSet set;
    set.name = s.contains("name") && s.at("name").is_string() ? s.at("name").get<std::string>()
                                                               : fmt::format("set{}", i + 1);
    set.group = s.contains("group") && s.at("group").is_string() ? s.at("group").get<std::string>() : "";
    set.limits.level = limits(s, where);
    if (s.contains("vertical")) set.limits.vertical = limits(s.at("vertical"), where + "vertical.");
    set.conveyor_velocity = number(s, "v_c", where);
    set.up_height = number(s, "l_up", where);
    set.down_height = number(s, "l_down", where);
    // Validate the set on a representative case so that a bad file fails here, not per case.
    PredictionInput probe;
    probe.area = layout.area;
    probe.effector = layout.place_points.front();
    probe.workpiece = layout.workpieces.front();
    probe.conveyor_velocity = set.conveyor_velocity;
    probe.up_height = set.up_height;
    probe.down_height = set.down_height;
    probe.blend_radius = layout.blend_radius;
    probe.limits = set.limits;
    if (Validation v = probe.validate(); !v.ok()) throw LayoutError{where + v.field, where + v.message};
    layout.sets.push_back(std::move(set));
  }
  return layout;
}

}  // namespace

LayoutLoadResult parse_comparison_layout(std::string_view json_text) {
  LayoutLoadResult result;
  try {
    result.layout = parse(json::parse(json_text));
  } catch (const LayoutError& e) {
    result.error = Validation::invalid(e.field.empty() ? "layout" : e.field, e.message);
  } catch (const json::exception& e) {
    result.error = Validation::invalid("layout", fmt::format("layout is not valid JSON: {}", e.what()));
  }
  return result;
}

LayoutLoadResult load_comparison_layout(const std::string& file_path) {
  std::ifstream file(file_path);
  if (!file) {
    LayoutLoadResult r;
    r.error = Validation::invalid("layout", fmt::format("cannot open layout file {}", file_path));
    return r;
  }
  std::stringstream buffer;
  buffer << file.rdbuf();
  return parse_comparison_layout(buffer.str());
}

}  // namespace pickline::pick
