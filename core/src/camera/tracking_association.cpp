// Tracking across frames (tracker.hpp): detections are associated with open tracks in
// belt-material coordinates m = x - travel (travel = encoder count / counts per mm), so a piece
// riding on the belt stays put; greedy nearest-first assignment inside the gate; a track is
// reported once, after min_observations whole sightings, with the mean of its sightings carried to
// the reporting frame's exposure; reported workpieces are remembered so that a track lost and found
// again is never a second report.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "pickline/camera/tracker.hpp"
#include "pickline/camera/workpiece_geometry.hpp"

namespace pickline::camera {

Validation TrackerConfig::validate() const {
  if (auto v = check_range_open_low("counts_per_mm", counts_per_mm, 0.0, 1e6, "counts/mm"); !v.ok()) return v;
  if (min_observations < 1 || min_observations > 1000)
    return Validation::invalid("min_observations",
                               fmt::format("min_observations must be in [1, 1000], got {}", min_observations));
  if (max_missed < 0 || max_missed > 100000)
    return Validation::invalid("max_missed", fmt::format("max_missed must be in [0, 100000] frames, got {}", max_missed));
  if (auto v = check_range_open_low("gate", gate, 0.0, 1000.0, "mm"); !v.ok()) return v;
  if (auto v = check_range("duplicate_radius", duplicate_radius, 0.0, 1000.0, "mm"); !v.ok()) return v;
  return check_range_open_low("memory_length", memory_length, 0.0, 1e6, "mm");
}

Tracker::Tracker(TrackerConfig config) : config_(config), error_(config.validate()) {}

namespace {

std::optional<sim::WorkpieceKind> majority(const std::array<int, sim::kWorkpieceKindCount + 1>& votes) {
  // The kind seen most often; unknown only when it outnumbers every kind.
  std::size_t best = 0;
  for (std::size_t k = 1; k < sim::kWorkpieceKindCount; ++k)
    if (votes[k] > votes[best]) best = k;
  if (votes[best] == 0 || votes[sim::kWorkpieceKindCount] > votes[best]) return std::nullopt;
  return static_cast<sim::WorkpieceKind>(best);
}

double symmetry_of(std::optional<sim::WorkpieceKind> kind, Shape fallback) {
  if (kind) return sim::shape_of(*kind).symmetry;
  return shape_symmetry(fallback);
}

}  // namespace

TrackReport Tracker::make_report(const Track& t, const TrackerFrame& frame) const {
  TrackReport r;
  r.id = t.id;
  r.kind = majority(t.votes);
  const double travel = static_cast<double>(frame.encoder_count) / config_.counts_per_mm;
  r.position = {t.m + travel, t.y};
  // Circular mean of the angles, each multiplied by 2 pi / symmetry so that equivalent angles agree.
  const Shape shape = t.angles.empty() ? Shape::Other : t.angles.back().shape;
  const double sym = symmetry_of(r.kind, shape);
  if (sym > 0.0 && !t.angles.empty()) {
    const double k = 2.0 * std::numbers::pi / sym;
    double c = 0.0, s = 0.0;
    for (const auto& a : t.angles) c += std::cos(k * a.angle), s += std::sin(k * a.angle);
    r.angle = reduce_angle(std::atan2(s, c) / k, sym);
  }
  r.encoder_count = frame.encoder_count;
  r.frame_id = frame.frame_id;
  r.exposure_time = frame.exposure_time;
  r.observations = t.sightings;
  r.confidence = t.sightings > 0 ? t.sum_confidence / t.sightings : 0.0;
  return r;
}

std::optional<TrackReport> Tracker::close_track(Track& t) {
  std::optional<TrackReport> out;
  if (!t.reported && t.sightings >= 1 && config_.report_short_tracks) {
    TrackerFrame last;
    last.frame_id = t.last_frame_id;
    last.exposure_time = t.last_exposure;
    last.encoder_count = t.last_count;
    out = make_report(t, last);
    t.reported = true;
    ++reported_count_;
  }
  if (t.reported) memory_.push_back({t.m, t.y, t.id, travel_ + config_.memory_length});
  return out;
}

TrackerUpdate Tracker::update(const TrackerFrame& frame) {
  TrackerUpdate out;
  out.track_ids.assign(frame.detections.size(), std::nullopt);
  if (!error_.ok()) return out;
  last_frame_ = frame;
  travel_ = static_cast<double>(frame.encoder_count) / config_.counts_per_mm;

  // Whole, calibrated detections in material coordinates.
  struct Obs {
    std::size_t index;
    double m, y;
  };
  std::vector<Obs> obs;
  for (std::size_t i = 0; i < frame.detections.size(); ++i) {
    const Detection& d = frame.detections[i];
    if (!d.calibrated || d.partial) continue;
    obs.push_back({i, d.position.x - travel_, d.position.y});
  }

  // Greedy nearest-first assignment inside the gate.
  struct Pair {
    double distance;
    std::size_t track, obs;
  };
  std::vector<Pair> pairs;
  for (std::size_t t = 0; t < tracks_.size(); ++t)
    for (std::size_t o = 0; o < obs.size(); ++o) {
      const double d = std::hypot(obs[o].m - tracks_[t].m, obs[o].y - tracks_[t].y);
      if (d <= config_.gate) pairs.push_back({d, t, o});
    }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return a.distance < b.distance || (a.distance == b.distance && (a.track < b.track || (a.track == b.track && a.obs < b.obs)));
  });
  std::vector<int> track_of_obs(obs.size(), -1);
  std::vector<bool> track_taken(tracks_.size(), false);
  for (const auto& p : pairs) {
    if (track_taken[p.track] || track_of_obs[p.obs] >= 0) continue;
    track_taken[p.track] = true;
    track_of_obs[p.obs] = static_cast<int>(p.track);
  }

  auto add_sighting = [&](Track& t, const Obs& o) {
    const Detection& d = frame.detections[o.index];
    t.sum_m += o.m;
    t.sum_y += o.y;
    t.sum_confidence += d.confidence;
    ++t.sightings;
    t.m = t.sum_m / t.sightings;
    t.y = t.sum_y / t.sightings;
    t.votes[d.kind ? static_cast<std::size_t>(*d.kind) : sim::kWorkpieceKindCount] += 1;
    t.angles.push_back({d.angle, d.shape});
    t.missed = 0;
    t.last_frame_id = frame.frame_id;
    t.last_exposure = frame.exposure_time;
    t.last_count = frame.encoder_count;
  };

  const std::size_t existing = tracks_.size();
  for (std::size_t o = 0; o < obs.size(); ++o) {
    if (track_of_obs[o] >= 0) {
      Track& t = tracks_[static_cast<std::size_t>(track_of_obs[o])];
      add_sighting(t, obs[o]);
      out.track_ids[obs[o].index] = t.id;
      continue;
    }
    // Unmatched: a second blob of a piece already tracked (split), a workpiece reported before and
    // found again, or a new workpiece.
    // An open track within duplicate_radius: the same workpiece (taken as a sighting when that
    // track has none in this frame, else only labelled).
    std::optional<std::size_t> near_open;
    double nearest = config_.duplicate_radius;
    for (std::size_t t = 0; t < existing; ++t) {
      const double d = std::hypot(obs[o].m - tracks_[t].m, obs[o].y - tracks_[t].y);
      if (d <= nearest) nearest = d, near_open = t;
    }
    if (near_open) {
      Track& t = tracks_[*near_open];
      if (!track_taken[*near_open]) {
        track_taken[*near_open] = true;
        add_sighting(t, obs[o]);
      }
      out.track_ids[obs[o].index] = t.id;
      continue;
    }
    Track t;
    const Memory* remembered = nullptr;
    for (const auto& mem : memory_)
      if (std::hypot(obs[o].m - mem.m, obs[o].y - mem.y) <= config_.duplicate_radius) remembered = &mem;
    if (remembered != nullptr) {
      t.id = remembered->id;
      t.reported = true;
      const std::uint64_t id = remembered->id;
      memory_.erase(std::remove_if(memory_.begin(), memory_.end(), [id](const Memory& m) { return m.id == id; }),
                    memory_.end());
    } else {
      t.id = next_id_++;
    }
    add_sighting(t, obs[o]);
    out.track_ids[obs[o].index] = t.id;
    tracks_.push_back(std::move(t));
  }

  // Reports that are due, missed counts, closing.
  std::vector<Track> kept;
  kept.reserve(tracks_.size());
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    Track& t = tracks_[i];
    const bool seen = i >= existing || track_taken[i];
    if (!seen) ++t.missed;
    if (seen && !t.reported && t.sightings >= config_.min_observations) {
      out.reports.push_back(make_report(t, frame));
      t.reported = true;
      ++reported_count_;
    }
    if (t.missed > config_.max_missed) {
      if (auto r = close_track(t)) out.reports.push_back(*r);
      continue;
    }
    kept.push_back(std::move(t));
  }
  tracks_ = std::move(kept);
  memory_.erase(std::remove_if(memory_.begin(), memory_.end(),
                               [this](const Memory& m) { return travel_ > m.forget_after_travel; }),
                memory_.end());
  std::sort(out.reports.begin(), out.reports.end(),
            [](const TrackReport& a, const TrackReport& b) { return a.id < b.id; });
  return out;
}

std::vector<TrackReport> Tracker::finish() {
  std::vector<TrackReport> out;
  if (!error_.ok()) return out;
  for (auto& t : tracks_)
    if (auto r = close_track(t)) out.push_back(*r);
  tracks_.clear();
  std::sort(out.begin(), out.end(), [](const TrackReport& a, const TrackReport& b) { return a.id < b.id; });
  return out;
}

BeltPoint position_at(const TrackReport& report, std::int64_t encoder_count, double counts_per_mm) noexcept {
  return {report.position.x + static_cast<double>(encoder_count - report.encoder_count) / counts_per_mm,
          report.position.y};
}

}  // namespace pickline::camera
