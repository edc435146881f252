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
    case PredictionStatus::LevelMoveEntersInnerCircle:
      return "level move to every pick in time enters the inner workspace circle (r_min)";
    case PredictionStatus::LevelMoveBreaksQ2Limit:
      return "level move to every pick in time breaks joint q2's limit (elbow held)";
    case PredictionStatus::LevelMoveBreaksQ1Limit:
      return "level move to every pick in time breaks joint q1's limit (elbow held)";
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
  r.door = in.door;
  if (in.door == path::DoorKind::Blended) {
    const path::BlendedDoorTimes t = path::blended_door_times(r.level_distance, m.bm);
    r.t_up = t.t_up;
    r.t_level = t.t_level;
    r.t_down = t.t_down;
    r.t_total = t.t_total;
    r.regime = t.regime;
    r.level_breakpoint = t.level_breakpoint;
    r.part = m.level.part(r.level_distance);
  } else {
    const path::DoorTimes t = path::door_times(r.level_distance, in.up_height, in.down_height, in.blend_radius,
                                               in.limits);
    r.t_up = t.t_up;
    r.t_level = t.t_level;
    r.t_down = t.t_down;
    r.t_total = t.t_total;
    r.part = m.level.part(t.level_length);
  }
  r.wait_time = std::max(r.pick_time - r.t_total, 0.0);
  r.interval = interval_index_at(cp, x);
  r.at_entry = at_entry;
  r.iterations = evaluations;
  r.trajectory_case = cp.trajectory_case;
  return r;
}

PredictionStatus blocked_status(LevelMoveBlock block) noexcept {
  switch (block) {
    case LevelMoveBlock::InnerCircle: return PredictionStatus::LevelMoveEntersInnerCircle;
    case LevelMoveBlock::JointQ2: return PredictionStatus::LevelMoveBreaksQ2Limit;
    case LevelMoveBlock::JointQ1: return PredictionStatus::LevelMoveBreaksQ1Limit;
    case LevelMoveBlock::None: break;
  }
  return PredictionStatus::TooLate;
}

PredictionStatus empty_status(const CriticalPoints& cp) noexcept {
  return cp.workpiece_passed ? PredictionStatus::AlreadyPassed : PredictionStatus::NoIntersection;
}

}  // namespace detail

PredictionResult predict(const PredictionInput& input, Method method) {
  auto invalid = [&](Validation v) {
    PredictionResult r;
    r.status = PredictionStatus::InvalidInput;
    r.method = method;
    r.error = std::move(v);
    return r;
  };
  // PredictionInput::validate(), with the level-move model built once for the check and the method.
  if (Validation v = detail::validate_fields(input); !v.ok()) return invalid(std::move(v));
  const detail::LevelMoveModel level(input.area, input.arm, input.effector);
  if (Validation v = detail::start_validation(level, input.area, input.arm, input.effector, "effector"); !v.ok())
    return invalid(std::move(v));
  PredictionResult r;
  switch (method) {
    case Method::Ni: r = detail::predict_ni(input, level); break;
    case Method::Exhaustive: r = detail::predict_exhaustive(input, level); break;
    case Method::Proposed: r = detail::predict_proposed(input, level); break;
  }
  r.door = input.door;
  return r;
}

path::DoorPathInput door_path_for(const PredictionInput& input, const PredictionResult& result, double start_z) {
  return path::door_move_input({input.effector.x, input.effector.y, start_z}, result.pick_point.x,
                               result.pick_point.y, input.up_height, input.down_height, input.blend_radius,
                               input.limits);
}

path::BlendedDoorInput blended_door_path_for(const PredictionInput& input, const PredictionResult& result,
                                             double start_z) {
  path::BlendedDoorInput b;
  b.start = {input.effector.x, input.effector.y, start_z};
  b.target_x = result.pick_point.x;
  b.target_y = result.pick_point.y;
  b.up_height = input.up_height;
  b.down_height = input.down_height;
  b.arch = input.arch;
  b.limits = input.limits;
  return b;
}

}  // namespace pickline::pick
