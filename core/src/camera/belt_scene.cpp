// The scene on the belt: a stream of workpieces moving at constant belt speed, looked up by time,
// and the line simulation's own stream in the belt frame (one seed, one stream).
#include <algorithm>
#include <cmath>

#include "pickline/camera/scene.hpp"
#include "pickline/sim/workpiece_stream.hpp"

namespace pickline::camera {

StreamScene::StreamScene(std::vector<StreamPiece> pieces, double speed) : pieces_(std::move(pieces)), speed_(speed) {
  std::stable_sort(pieces_.begin(), pieces_.end(),
                   [](const StreamPiece& a, const StreamPiece& b) { return a.entry_time < b.entry_time; });
}

std::vector<ScenePiece> StreamScene::pieces_at(double t, double x_min, double x_max) const {
  std::vector<ScenePiece> out;
  if (!(speed_ > 0.0)) return out;
  // x = speed (t - entry) in [x_min - R, x_max + R]  <=>  entry in [t - (x_max + R) / v, t - (x_min - R) / v].
  constexpr double kLargestRadius = 51.0;  // [mm] above every kind's circumradius (cable 50.36)
  const double earliest = t - (x_max + kLargestRadius) / speed_;
  const double latest = t - (x_min - kLargestRadius) / speed_;
  auto it = std::lower_bound(pieces_.begin(), pieces_.end(), earliest,
                             [](const StreamPiece& p, double e) { return p.entry_time < e; });
  for (; it != pieces_.end() && it->entry_time <= latest; ++it) {
    const double x = speed_ * (t - it->entry_time);
    const double r = sim::shape_of(it->kind).circumradius;
    if (x + r < x_min || x - r > x_max) continue;
    out.push_back({it->id, it->kind, {x, it->y}, it->angle});
  }
  std::sort(out.begin(), out.end(), [](const ScenePiece& a, const ScenePiece& b) { return a.id < b.id; });
  return out;
}

std::vector<StreamPiece> line_stream(const cell::Cell& cell, const sim::SimulationConfig& config) {
  if (!config.validate().ok() || !cell.validate().ok()) return {};
  // The line simulation's public generator (sim/workpiece_stream.hpp, step 1 of sim::simulate):
  // the same seed gives the same kinds, arrival times, y and orientations as `pickline-cli simulate`.
  const auto stream = sim::generate_workpieces(cell, config.stream, config.count, config.seed);
  if (!stream.ok()) return {};
  const auto& generated = stream.workpieces;
  const double dir = cell.conveyor.direction == cell::BeltDirection::PositiveX ? 1.0 : -1.0;
  std::vector<StreamPiece> out;
  out.reserve(generated.size());
  for (std::size_t i = 0; i < generated.size(); ++i) {
    const auto& w = generated[i];
    out.push_back({i, w.kind, w.arrival_time, dir * (w.y - cell.conveyor.center_y), w.orientation});
  }
  return out;
}

std::int64_t BeltEncoderModel::count_at(double t) const noexcept {
  return count0 + static_cast<std::int64_t>(std::llround(counts_per_mm * speed * (t - t0)));
}

}  // namespace pickline::camera
