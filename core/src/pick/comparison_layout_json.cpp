// Loading the comparison layout (resources/comparison_layout.json): JSON at the edge, the study
// itself (comparison_study.cpp) only sees plain structs.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pickline/pick/comparison_study.hpp"

namespace pickline::pick {

namespace {

using nlohmann::json;

// Errors name the layout's own keys by JSON pointer ("/sets/3/v_c", "/place_points/2/0"), never
// the internal PredictionInput fields the values end up in.
struct LayoutError {
  std::string field, message;
};

std::string pointer_join(const std::string& parent, const std::string& key) {
  std::string out = parent + "/";
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out.push_back(c);
  }
  return out;
}
std::string pointer_join(const std::string& parent, std::size_t index) { return parent + "/" + std::to_string(index); }

double number(const json& j, const std::string& key, const std::string& where) {
  const std::string ptr = pointer_join(where, key);
  if (!j.contains(key)) throw LayoutError{ptr, fmt::format("{} is missing (a number is required)", ptr)};
  if (!j.at(key).is_number()) throw LayoutError{ptr, fmt::format("{} must be a number", ptr)};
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
  const std::string ptr = pointer_join("", key);
  if (!root.contains(key) || !root.at(key).is_array() || root.at(key).empty())
    throw LayoutError{ptr, fmt::format("{} must be a non-empty array of [x, y] points", ptr)};
  std::vector<Point2> out;
  for (std::size_t i = 0; i < root.at(key).size(); ++i) out.push_back(point(root.at(key)[i], pointer_join(ptr, i)));
  return out;
}

motion::MotionLimits limits(const json& j, const std::string& where) {
  motion::MotionLimits l;
  l.max_velocity = number(j, "F", where);
  l.max_acceleration = number(j, "a_max", where);
  l.max_jerk = number(j, "j_max", where);
  return l;
}

// Where each PredictionInput field comes from in the layout (longest names first).
struct FieldSource {
  const char* field;
  std::string pointer;
};

void replace_all(std::string& text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
}

// A PredictionInput validation error in the layout's vocabulary.
LayoutError layout_error(const Validation& v, const std::vector<FieldSource>& sources) {
  for (const FieldSource& s : sources) {
    if (v.field.rfind(s.field, 0) != 0) continue;
    // The message starts with the field's name (check_range / with_prefix): replace it, and the
    // internal names of other fields it quotes, by the layout's pointers.
    std::string rest = v.message.rfind(v.field, 0) == 0 ? v.message.substr(v.field.size()) : ": " + v.message;
    for (const FieldSource& o : sources) replace_all(rest, o.field, o.pointer);
    return {s.pointer, s.pointer + rest};
  }
  return {"layout", v.message};
}

std::vector<FieldSource> field_sources(const std::string& set, std::size_t place, std::size_t workpiece) {
  const std::string p = pointer_join("/place_points", place);
  const std::string w = pointer_join("/workpieces", workpiece);
  return {{"limits.level.max_velocity (F)", set + "/F"},
          {"limits.level.max_acceleration (a_max)", set + "/a_max"},
          {"limits.level.max_jerk (J_max)", set + "/j_max"},
          {"limits.vertical.max_velocity (F)", set + "/vertical/F"},
          {"limits.vertical.max_acceleration (a_max)", set + "/vertical/a_max"},
          {"limits.vertical.max_jerk (J_max)", set + "/vertical/j_max"},
          {"limits.level.max_velocity", set + "/F"},
          {"limits.vertical", set + "/vertical"},
          {"limits.level", set},
          {"area.base.x", "/area/base/0"},
          {"area.base.y", "/area/base/1"},
          {"area.r_min", "/area/r_min"},
          {"area.r_max", "/area/r_max"},
          {"area.x_min", "/area/x_min"},
          {"area.x_max", "/area/x_max"},
          {"effector.x", p + "/0"},
          {"effector.y", p + "/1"},
          {"workpiece.x", w + "/0"},
          {"workpiece.y", w + "/1"},
          {"conveyor_velocity", set + "/v_c"},
          {"blend_radius", "/blend_radius"},
          {"up_height", set + "/l_up"},
          {"down_height", set + "/l_down"}};
}

ComparisonLayout parse(const json& root) {
  if (!root.is_object()) throw LayoutError{"layout", "the layout must be a JSON object"};
  ComparisonLayout layout;
  if (root.contains("description") && root.at("description").is_string())
    layout.description = root.at("description").get<std::string>();
  if (!root.contains("area") || !root.at("area").is_object())
    throw LayoutError{"/area", "/area must be an object {base, r_min, r_max, x_min, x_max}"};
  const json& a = root.at("area");
  // The base is required: a default of (0, 0) would silently move the workspace of a layout
  // that forgot it.
  if (!a.contains("base")) throw LayoutError{"/area/base", "/area/base is missing (the robot base [x, y] in mm)"};
  layout.area.base = point(a.at("base"), "/area/base");
  layout.area.r_min = number(a, "r_min", "/area");
  layout.area.r_max = number(a, "r_max", "/area");
  layout.area.x_min = number(a, "x_min", "/area");
  layout.area.x_max = number(a, "x_max", "/area");
  if (Validation v = layout.area.validate(); !v.ok())
    throw layout_error(with_prefix("area.", v), field_sources("/sets/0", 0, 0));
  layout.blend_radius = number_or(root, "blend_radius", 0.0, "");
  layout.place_points = points(root, "place_points");
  layout.workpieces = points(root, "workpieces");
  if (!root.contains("sets") || !root.at("sets").is_array() || root.at("sets").empty())
    throw LayoutError{"/sets", "/sets must be a non-empty array of parameter sets"};
  for (std::size_t i = 0; i < root.at("sets").size(); ++i) {
    const json& s = root.at("sets")[i];
    const std::string where = pointer_join("/sets", i);
    if (!s.is_object()) throw LayoutError{where, where + " must be an object"};
    ComparisonSet set;
    if (s.contains("name") && !s.at("name").is_string())
      throw LayoutError{where + "/name", where + "/name must be a string"};
    set.name = s.contains("name") ? s.at("name").get<std::string>() : fmt::format("set{}", i + 1);
    // Summaries and tables are keyed by the name: two sets of one name would show one's means.
    for (std::size_t k = 0; k < layout.sets.size(); ++k)
      if (layout.sets[k].name == set.name)
        throw LayoutError{where + "/name", fmt::format("{}/name '{}' is the name of /sets/{} too (set names must be "
                                                       "unique)",
                                                       where, set.name, k)};
    set.group = s.contains("group") && s.at("group").is_string() ? s.at("group").get<std::string>() : "";
    set.limits.level = limits(s, where);
    if (s.contains("vertical")) set.limits.vertical = limits(s.at("vertical"), where + "/vertical");
    set.conveyor_velocity = number(s, "v_c", where);
    set.up_height = number(s, "l_up", where);
    set.down_height = number(s, "l_down", where);
    // Every case's input is validated here (place points x workpieces share the set's values),
    // so that a bad file fails as a whole, naming the value, not per case.
    PredictionInput probe;
    probe.area = layout.area;
    probe.conveyor_velocity = set.conveyor_velocity;
    probe.up_height = set.up_height;
    probe.down_height = set.down_height;
    probe.blend_radius = layout.blend_radius;
    probe.limits = set.limits;
    for (std::size_t pi = 0; pi < layout.place_points.size(); ++pi) {
      for (std::size_t wi = 0; wi < layout.workpieces.size(); ++wi) {
        probe.effector = layout.place_points[pi];
        probe.workpiece = layout.workpieces[wi];
        if (Validation v = probe.validate(); !v.ok()) throw layout_error(v, field_sources(where, pi, wi));
      }
    }
    layout.sets.push_back(std::move(set));
  }
  return layout;
}

// Parses JSON text refusing duplicate keys and absurd nesting, with the JSON pointer of the
// value being read when the text is malformed (e.g. a number overflow such as 1e400).
json parse_json(std::string_view text) {
  constexpr int kMaxDepth = 32;
  struct Frame {
    bool is_array{false};
    std::size_t count{0};  // completed elements (arrays)
    std::string key;       // current key (objects)
    std::vector<std::string> keys;
  };
  std::vector<Frame> stack;
  auto pointer = [&stack] {
    std::string p;
    for (const Frame& f : stack) p = f.is_array ? pointer_join(p, f.count) : (f.key.empty() ? p : pointer_join(p, f.key));
    return p.empty() ? std::string("layout") : p;
  };
  auto element_done = [&stack] {
    if (!stack.empty() && stack.back().is_array) ++stack.back().count;
  };
  auto callback = [&](int depth, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        if (depth >= kMaxDepth)
          throw LayoutError{pointer(), fmt::format("{}: nested deeper than {} levels", pointer(), kMaxDepth)};
        stack.push_back({event == json::parse_event_t::array_start, 0, {}, {}});
        break;
      case json::parse_event_t::key: {
        Frame& f = stack.back();
        f.key = parsed.get<std::string>();
        if (std::find(f.keys.begin(), f.keys.end(), f.key) != f.keys.end())
          throw LayoutError{pointer(), fmt::format("{}: the key '{}' appears twice in one object", pointer(), f.key)};
        f.keys.push_back(f.key);
        break;
      }
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        stack.pop_back();
        element_done();
        break;
      case json::parse_event_t::value:
        element_done();
        break;
    }
    return true;
  };
  try {
    return json::parse(text, callback);
  } catch (const json::exception& e) {
    std::string what = e.what();
    for (char& c : what)
      if (c == '\n' || c == '\r') c = ' ';
    throw LayoutError{pointer(), fmt::format("layout is not valid JSON at {}: {}", pointer(), what)};
  }
}

}  // namespace

LayoutLoadResult parse_comparison_layout(std::string_view json_text) {
  LayoutLoadResult result;
  try {
    result.layout = parse(parse_json(json_text));
  } catch (const LayoutError& e) {
    result.error = Validation::invalid(e.field.empty() ? "layout" : e.field, e.message);
  } catch (const json::exception& e) {
    result.error = Validation::invalid("layout", fmt::format("layout is not valid JSON: {}", e.what()));
  }
  return result;
}

LayoutLoadResult load_comparison_layout(const std::string& file_path) {
  std::error_code ec;
  std::ifstream file(file_path);
  if (std::filesystem::is_directory(file_path, ec) || !file) {
    LayoutLoadResult r;
    r.error = Validation::invalid("layout", fmt::format("cannot open layout file {}", file_path));
    return r;
  }
  std::stringstream buffer;
  buffer << file.rdbuf();
  return parse_comparison_layout(buffer.str());
}

}  // namespace pickline::pick
