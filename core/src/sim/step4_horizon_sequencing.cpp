// Step 4a, horizon policy: the best pick sequence over the next K detections (after Han, Feng and
// Yu, arXiv 1912.08009): dynamic programming over (picked set, last piece) with the earliest
// finish per state, a bound on the picks still possible and a beam that bounds the work.
// docs/horizon-sequencing.md has the model and the measured figures.
#include "pickline/sim/horizon_sequencing.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <unordered_map>

#include "pickline/cell/pick_problem.hpp"
#include "sim_internal.hpp"

namespace pickline::sim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Node {
  std::uint32_t mask{0};
  std::uint8_t last{0};
  std::uint8_t first{0};
  double finish{0.0};
  int parent{-1};  // index into the node store
};

void init_per_first(HorizonSolution& s, std::size_t n) {
  s.best_picks_from.assign(n, 0);
  s.best_finish_from.assign(n, kInf);
}

void note_first(HorizonSolution& s, std::size_t first, std::size_t picks, double finish) {
  if (horizon_better(picks, finish, s.best_picks_from[first], s.best_finish_from[first])) {
    s.best_picks_from[first] = picks;
    s.best_finish_from[first] = finish;
  }
}

}  // namespace

HorizonSolution solve_horizon(std::size_t count, double start, const HorizonFinish& finish,
                              const HorizonOptions& options) {
  const std::size_t n = std::min(count, kMaxHorizonPieces);
  HorizonSolution out;
  out.finish = start;
  init_per_first(out, n);
  if (n == 0 || !finish) return out;
  const std::size_t beam = std::max<std::size_t>(options.beam, 1);
  const bool bounded = options.deadlines.size() >= n;

  std::vector<Node> nodes;
  nodes.push_back(Node{0, 0, 0, start, -1});
  std::vector<int> layer{0};
  std::size_t best_picks = 0;
  double best_finish = start;
  int best_node = -1;
  std::unordered_map<std::uint64_t, int> index;

  for (std::size_t depth = 0; depth < n && !layer.empty(); ++depth) {
    index.clear();
    std::vector<int> next;
    for (const int si : layer) {
      const Node s = nodes[static_cast<std::size_t>(si)];  // copy: nodes may grow
      if (bounded) {
        // Picks still possible: those made plus every piece not picked that has not left yet.
        std::size_t possible = depth;
        for (std::size_t i = 0; i < n; ++i)
          if (!(s.mask >> i & 1u) && options.deadlines[i] > s.finish) ++possible;
        if (possible < best_picks) continue;
      }
      for (std::size_t i = 0; i < n; ++i) {
        if (s.mask >> i & 1u) continue;
        const double f = finish(i, depth, s.finish);
        ++out.evaluations;
        if (!(f < kInf)) continue;  // also NaN
        const std::uint32_t mask = s.mask | (1u << i);
        const std::uint64_t key = (static_cast<std::uint64_t>(mask) << 5) | i;
        const std::uint8_t first = depth == 0 ? static_cast<std::uint8_t>(i) : s.first;
        note_first(out, first, depth + 1, f);
        const auto it = index.find(key);
        if (it == index.end()) {
          index.emplace(key, static_cast<int>(nodes.size()));
          next.push_back(static_cast<int>(nodes.size()));
          nodes.push_back(Node{mask, static_cast<std::uint8_t>(i), first, f, si});
        } else if (f < nodes[static_cast<std::size_t>(it->second)].finish) {
          nodes[static_cast<std::size_t>(it->second)] = Node{mask, static_cast<std::uint8_t>(i), first, f, si};
        }
      }
    }
    for (const int ni : next) {
      const Node& s = nodes[static_cast<std::size_t>(ni)];
      if (horizon_better(depth + 1, s.finish, best_picks, best_finish)) {
        best_picks = depth + 1;
        best_finish = s.finish;
        best_node = ni;
      }
    }
    if (next.size() > beam) {
      // The earliest-finishing states go on (ties by creation order: deterministic).
      std::stable_sort(next.begin(), next.end(), [&](int a, int b) {
        return nodes[static_cast<std::size_t>(a)].finish < nodes[static_cast<std::size_t>(b)].finish;
      });
      next.resize(beam);
      out.exact = false;
    }
    layer = std::move(next);
  }

  out.finish = best_finish;
  for (int k = best_node; k > 0; k = nodes[static_cast<std::size_t>(k)].parent)
    out.sequence.push_back(nodes[static_cast<std::size_t>(k)].last);
  std::reverse(out.sequence.begin(), out.sequence.end());
  return out;
}

HorizonSolution enumerate_horizon(std::size_t count, double start, const HorizonFinish& finish) {
  const std::size_t n = std::min<std::size_t>(count, 8);
  HorizonSolution out;
  out.finish = start;
  init_per_first(out, n);
  if (!finish) return out;
  std::vector<std::size_t> seq;
  std::vector<char> used(n, 0);
  std::size_t best_picks = 0;
  // Depth-first over every sequence of distinct, feasible picks.
  auto visit = [&](auto&& self, double t) -> void {
    for (std::size_t i = 0; i < n; ++i) {
      if (used[i]) continue;
      const double f = finish(i, seq.size(), t);
      ++out.evaluations;
      if (!(f < kInf)) continue;
      seq.push_back(i);
      used[i] = 1;
      note_first(out, seq.front(), seq.size(), f);
      if (horizon_better(seq.size(), f, best_picks, out.finish)) {
        best_picks = seq.size();
        out.finish = f;
        out.sequence = seq;
      }
      self(self, f);
      used[i] = 0;
      seq.pop_back();
    }
  };
  visit(visit, start);
  return out;
}

HorizonModel::HorizonModel(const cell::Cell& cell, std::vector<Workpiece> pieces, const path::Point3& point,
                           const kinematics::JointVector& joints, std::size_t next_place)
    : cell_(&cell),
      pieces_(std::move(pieces)),
      point_(point),
      joints_(joints),
      next_place_(next_place),
      limits_(cell::door_path_limits(cell)) {
  const auto frame = detail::belt_frame(cell);
  const auto area = detail::pick_area(cell, frame);
  deadlines_.reserve(pieces_.size());
  for (const auto& w : pieces_) deadlines_.push_back(detail::area_exit_time(area, frame, w));
  const std::size_t places = cell.output.place_points.size();
  place_joints_.reserve(places);
  for (std::size_t p = 0; p < places; ++p) place_joints_.push_back(detail::robot_at_place(cell, p).q);
}

double HorizonModel::finish(std::size_t piece, std::size_t picks_before, double start) const {
  if (piece >= pieces_.size() || !std::isfinite(start)) return kInf;
  const cell::Cell& cell = *cell_;
  const auto& places = cell.output.place_points;
  const std::size_t n_places = places.size();
  const Workpiece& w = pieces_[piece];
  if (!(deadlines_[piece] >= start)) return kInf;  // already gone (or never in the area)
  detail::RobotState robot;
  if (picks_before == 0) {
    robot.x = point_.x;
    robot.y = point_.y;
    robot.z = point_.z;
    robot.q = joints_;
  } else {
    const std::size_t at = (next_place_ + picks_before - 1) % n_places;
    robot.x = places[at].x;
    robot.y = places[at].y;
    robot.z = places[at].z;
    robot.q = place_joints_[at];
  }
  const auto frame = detail::belt_frame(cell);
  const pick::PredictionResult pr = detail::predict_pick(cell, frame, robot, w, start);
  if (!pr.reachable) return kInf;
  const cell::CellPoint pick = cell::pick_point_in_cell(cell, pr);
  const cell::PlacePoint& to = places[(next_place_ + picks_before) % n_places];
  const path::DoorPathInput in = cell::place_move_input(cell, {pick.x, pick.y, cell.conveyor.surface_z}, to, limits_);
  const double level = std::hypot(to.x - pick.x, to.y - pick.y);
  const double place = cell.heights.door == path::DoorKind::Blended
                           ? path::blended_door_times(level, in.up_height, in.down_height, cell::place_move_arch(cell, to),
                                                      in.limits)
                                 .t_total
                           : path::door_times(level, in.up_height, in.down_height, in.blend_radius, in.limits).t_total;
  return start + pr.pick_time + cell.strategy.grip_time + place + cell.strategy.release_time;
}

HorizonFinish HorizonModel::function() const {
  return [this](std::size_t piece, std::size_t picks_before, double start) {
    return finish(piece, picks_before, start);
  };
}

}  // namespace pickline::sim
