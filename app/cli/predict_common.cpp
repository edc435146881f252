// Rendering of pick predictions for the CLI (see predict_common.hpp).
#include "predict_common.hpp"

#include "pickline/cell/pick_problem.hpp"

#include <array>
#include <utility>

namespace pickline::cli {

namespace {
struct FieldName {
  const char* field;
  const char* option;
  const char* column;
};
// Longest prefixes first where one is a prefix of another.
constexpr std::array<FieldName, 23> kFields{{
    {"limits.level.max_velocity", "--vmax", "vmax"},
    {"limits.level.max_acceleration", "--amax", "amax"},
    {"limits.level.max_jerk", "--jmax", "jmax"},
    {"limits.vertical.max_velocity", "--vmax-z", "vmax_z"},
    {"limits.vertical.max_acceleration", "--amax-z", "amax_z"},
    {"limits.vertical.max_jerk", "--jmax-z", "jmax_z"},
    {"area.base.x", "--base", "base_x"},
    {"area.base.y", "--base", "base_y"},
    {"area.r_min", "--r-min", "r_min"},
    {"area.r_max", "--r-max", "r_max"},
    {"area.x_min", "--x-min", "x_min"},
    {"area.x_max", "--x-max", "x_max"},
    {"effector.x", "--effector", "xe"},
    {"effector.y", "--effector", "ye"},
    {"workpiece.x", "--workpiece", "xd"},
    {"workpiece.y", "--workpiece", "yd"},
    {"conveyor_velocity", "--vc", "vc"},
    {"up_height", "--lup", "lup"},
    {"down_height", "--ldown", "ldown"},
    {"blend_radius", "--radius", "radius"},
    {"method", "--method", "method"},
    {"cell", "--cell", "cell"},
    {"layout", "--layout", "layout"},
}};

const FieldName* lookup(const std::string& field) {
  for (const FieldName& f : kFields)
    if (field.rfind(f.field, 0) == 0) return &f;
  return nullptr;
}
}  // namespace

std::string predict_option_for_field(const std::string& field) {
  const FieldName* f = lookup(field);
  return f ? f->option : field;
}

std::string predict_column_for_field(const std::string& field) {
  const FieldName* f = lookup(field);
  return f ? f->column : field;
}

nlohmann::json prediction_json(const pick::PredictionInput& input, const pick::PredictionResult& result,
                               const cell::Cell* cell) {
  using nlohmann::json;
  const pick::PredictionResult r = cell ? cell::in_cell_frame(*cell, result) : result;
  json j;
  j["frame"] = cell ? "cell" : "problem";
  j["method"] = std::string(pick::to_string(r.method));
  j["reachable"] = r.reachable;
  j["reason"] = std::string(r.reason());
  if (r.reachable) {
    j["pick"] = {{"x", r.pick_point.x}, {"y", r.pick_point.y}};
    j["x_pick"] = r.pick_point.x;
    j["y_pick"] = r.pick_point.y;
    j["pick_time"] = r.pick_time;
    j["wait_time"] = r.wait_time;
    j["t_total"] = r.t_total;
    j["t_up"] = r.t_up;
    j["t_level"] = r.t_level;
    j["t_down"] = r.t_down;
    j["level_distance"] = r.level_distance;
    j["part"] = std::string(motion::to_string(r.part));
    j["at_entry"] = r.at_entry;
  } else {
    for (const char* k : {"pick", "x_pick", "y_pick", "pick_time", "wait_time", "t_total", "t_up", "t_level",
                          "t_down", "level_distance", "part"})
      j[k] = nullptr;
    j["at_entry"] = false;
  }
  j["interval"] = r.interval;
  j["iterations"] = r.iterations;
  j["trajectory_case"] = std::string(pick::to_string(r.trajectory_case));
  if (input.validate().ok()) {
    const pick::CriticalPoints found = pick::find_critical_points(input);
    const pick::CriticalPoints cp = cell ? cell::in_cell_frame(*cell, found) : found;
    json pts = json::array();
    for (std::size_t i = 0; i < cp.point_count; ++i) {
      const auto& p = cp.points[i];
      pts.push_back({{"label", std::string(1, p.label)},
                     {"kind", std::string(pick::to_string(p.kind))},
                     {"x", p.x},
                     {"y", p.y},
                     {"time", p.time},
                     {"distance", p.distance}});
    }
    json ivs = json::array();
    for (std::size_t i = 0; i < cp.interval_count; ++i) {
      const auto& iv = cp.intervals[i];
      ivs.push_back({{"from", std::string(1, iv.from)},
                     {"to", std::string(1, iv.to)},
                     {"x_begin", iv.x_begin},
                     {"x_end", iv.x_end},
                     {"part", std::string(motion::to_string(iv.part))},
                     {"approaching", iv.approaching},
                     {"stretch", iv.stretch}});
    }
    j["critical_points"] = std::move(pts);
    j["intervals"] = std::move(ivs);
    j["R2"] = cp.R2;
    j["R3"] = cp.R3;
  }
  return j;
}

}  // namespace pickline::cli
