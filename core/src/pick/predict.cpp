// Dispatch, names and result assembly of the prediction methods.
#include <algorithm>
#include <cmath>

#include "result_assembly.hpp"

namespace pickline::pick {

std::string_view to_string(Method method) noexcept {
  switch (method) {
    case Method::Proposed: return "proposed";
    case Method::Ni: return "ni";
    case Method::Exhaustive: return "exhaustive";
  }
  return "?";
}

std::optional<Method> method_from_string(std::string_view name) noexcept {
  if (name == "proposed") return Method::Proposed;
  if (name == "ni") return Method::Ni;
  if (name == "exhaustive") return Method::Exhaustive;
  return std::nullopt;
}

std::string_view to_string(PredictionStatus status) noexcept {
  switch (status) {
    case PredictionStatus::Reachable: return "reachable";
    case PredictionStatus::InvalidInput: return "invalid input";
    case PredictionStatus::NoIntersection: return "path misses the pick area";
    case PredictionStatus::AlreadyPassed: return "workpiece has left the pick area";
    case PredictionStatus::TooLate: return "robot cannot reach the workpiece before it leaves the pick area";
    case PredictionStatus::NoConvergence: return "no convergence";
  }
  return "?";
}

namespace detail {

PredictionResult no_pick(const CriticalPoints& cp, Method method, PredictionStatus status, int evaluations) {
  PredictionResult r;
  r.status = status;
  r.method = method;
  r.reachable = false;
  r.iterations = evaluations;
  r.trajectory_case = cp.trajectory_case;
  return r;
}

PredictionResult pick_at(const PredictionInput& in, const DoorModel& m, const CriticalPoints& cp, Method method,
                         double x, bool at_entry, int evaluations) {
  PredictionResult r;
  r.status = PredictionStatus::Reachable;
  r.method = method;
  r.reachable = true;
  r.pick_point = {x, m.yd};
  r.pick_time = m.time_at(x);
  r.level_distance = m.dist(x);
  const path::DoorTimes t = path::door_times(r.level_distance, in.up_height, in.down_height, in.blend_radius,
                                             in.limits);
  r.t_up = t.t_up;
  r.t_level = t.t_level;
  r.t_down = t.t_down;
  r.t_total = t.t_total;
  r.wait_time = std::max(r.pick_time - r.t_total, 0.0);
  r.part = m.part_of_s(t.level_length);
  r.interval = interval_index_at(cp, x);
  r.at_entry = at_entry;
  r.iterations = evaluations;
  r.trajectory_case = cp.trajectory_case;
  return r;
}

PredictionStatus empty_status(const CriticalPoints& cp) noexcept {
  return cp.workpiece_passed ? PredictionStatus::AlreadyPassed : PredictionStatus::NoIntersection;
}

}  // namespace detail

PredictionResult predict(const PredictionInput& input, Method method) {
  if (Validation v = input.validate(); !v.ok()) {
    PredictionResult r;
    r.status = PredictionStatus::InvalidInput;
    r.method = method;
    r.error = std::move(v);
    return r;
  }
  switch (method) {
    case Method::Ni: return predict_ni(input);
    case Method::Exhaustive: return predict_exhaustive(input);
    case Method::Proposed: break;
  }
  return predict_proposed(input);
}

path::DoorPathInput door_path_for(const PredictionInput& input, const PredictionResult& result, double start_z) {
  return path::door_move_input({input.effector.x, input.effector.y, start_z}, result.pick_point.x,
                               result.pick_point.y, input.up_height, input.down_height, input.blend_radius,
                               input.limits);
}

}  // namespace pickline::pick
