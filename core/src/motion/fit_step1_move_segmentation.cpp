// Step 1 of the limit fit (docs/limit-fit.md, section 2): the feedback stream cut into
// rest-to-rest moves, one axis at a time.
//
// Why per axis: a Jump (door path, sequential or blended) moves x, y along the straight line P1P4
// with one rest-to-rest S-curve of the level limits while z rises and descends with S-curves of
// the vertical limits, possibly overlapping in time. Projected on its own axis each is a
// rest-to-rest move with rest samples around it, even when the 3D tool speed never reaches zero
// between the rise and the level motion.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "pickline/motion/limit_fit.hpp"

namespace pickline::motion {

std::string_view to_string(MoveAxis axis) noexcept {
  switch (axis) {
    case MoveAxis::Level: return "level";
    case MoveAxis::Vertical: return "vertical";
  }
  return "?";
}

Validation SegmentationOptions::validate() const {
  if (auto v = check_range({"rest_tolerance", "rest tolerance", "mm"}, rest_tolerance, {0.0, 100.0}); !v.ok()) return v;
  if (auto v = check_range({"min_distance", "shortest move", "mm"}, min_distance, {0.0, 1e6, true, false}); !v.ok()) return v;
  if (auto v = check_range({"pad_samples", "rest samples per side", ""}, static_cast<double>(pad_samples), {1.0, 1000.0});
      !v.ok())
    return v;
  if (auto v = check_range({"max_gap_factor", "gap factor", ""}, max_gap_factor, {1.0, 1000.0, true, false}); !v.ok())
    return v;
  return Validation::valid();
}

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

struct Piece {
  std::size_t begin{0};  // first sample
  std::size_t end{0};    // one past the last sample
};

// The step of interval k (samples k-1 -> k) on one axis [mm].
double stepOn(const std::vector<FeedbackSample>& s, std::size_t k, MoveAxis axis) {
  if (axis == MoveAxis::Vertical) return std::abs(s[k].z - s[k - 1].z);
  return std::hypot(s[k].x - s[k - 1].x, s[k].y - s[k - 1].y);
}

void segmentPiece(const std::vector<FeedbackSample>& s, const Piece& piece, MoveAxis axis,
                  const SegmentationOptions& o, std::vector<MeasuredMove>& out) {
  const MoveAxis other = axis == MoveAxis::Level ? MoveAxis::Vertical : MoveAxis::Level;
  // Runs of moving intervals [first, last] (interval k joins samples k-1 and k).
  struct Run {
    std::size_t first, last;
  };
  std::vector<Run> runs;
  for (std::size_t k = piece.begin + 1; k < piece.end; ++k) {
    if (stepOn(s, k, axis) <= o.rest_tolerance) continue;
    if (!runs.empty() && runs.back().last + 1 == k)
      runs.back().last = k;
    else
      runs.push_back({k, k});
  }
  // A run that goes nowhere (noise above the tolerance for an interval or two) is rest.
  const auto displacement = [&](std::size_t i, std::size_t j) {
    return axis == MoveAxis::Vertical ? std::abs(s[j].z - s[i].z) : std::hypot(s[j].x - s[i].x, s[j].y - s[i].y);
  };
  std::erase_if(runs, [&](const Run& r) { return displacement(r.first - 1, r.last) < o.min_distance; });
  // The rest position: the mean of the middle half of a rest run (at most 2 x pad samples).
  const auto restMean = [&](std::size_t from, std::size_t to) {
    const std::size_t mid = (from + to) / 2;
    const std::size_t q = std::min<std::size_t>((to - from) / 4, o.pad_samples);
    std::array<double, 3> m{0.0, 0.0, 0.0};
    for (std::size_t i = mid - q; i <= mid + q; ++i) {
      m[0] += s[i].x;
      m[1] += s[i].y;
      m[2] += s[i].z;
    }
    for (double& v : m) v /= static_cast<double>(2 * q + 1);
    return m;
  };
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const std::size_t lastRest = runs[r].first - 1;  // last rest sample before the motion
    const std::size_t firstRest = runs[r].last;      // first rest sample after
    // A move needs rest on both sides within the piece: at least one rest interval each.
    const std::size_t restBeginBefore = r == 0 ? piece.begin : runs[r - 1].last;
    const std::size_t restEndAfter = r + 1 < runs.size() ? runs[r + 1].first - 1 : piece.end - 1;
    if (lastRest <= restBeginBefore || firstRest >= restEndAfter) continue;
    // The rest positions: the middle sample of each rest run (away from sub-tolerance tails).
    const std::size_t before = (restBeginBefore + lastRest) / 2;
    const std::size_t after = (firstRest + restEndAfter + 1) / 2;
    const std::array<double, 3> p0 = restMean(restBeginBefore, lastRest);
    const std::array<double, 3> p1 = restMean(firstRest, restEndAfter);
    std::array<double, 3> d{p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
    if (axis == MoveAxis::Level) d[2] = 0.0; else d[0] = d[1] = 0.0;
    const double length = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(length >= o.min_distance)) continue;
    // The other axis must stay put over the motion's inner samples (a neighbouring move's tail
    // may show in the first and last interval: a door path's rise ends as the level motion
    // starts). A straight 3D move moves it by its direction cosine times L: not a move of one axis.
    if (firstRest >= lastRest + 2) {
      const FeedbackSample& a = s[lastRest + 1];
      const FeedbackSample& b = s[firstRest - 1];
      const double otherMoved =
          other == MoveAxis::Vertical ? std::abs(b.z - a.z) : std::hypot(b.x - a.x, b.y - a.y);
      if (otherMoved > std::max(10.0 * o.rest_tolerance, 0.01 * length)) continue;
    }
    MeasuredMove m;
    m.axis = axis;
    m.distance = length;
    m.direction = {d[0] / length, d[1] / length, d[2] / length};
    m.start = p0;
    m.t_last_rest = s[lastRest].t;
    m.t_first_rest = s[firstRest].t;
    // A level move must be straight: no sample further from the line than 1 % of L (and 10 tolerances).
    const double allowed = std::max(0.01 * length, 10.0 * o.rest_tolerance);
    bool straight = true;
    const std::size_t from = std::max(before, lastRest >= o.pad_samples ? lastRest - o.pad_samples : std::size_t{0});
    const std::size_t to = std::min(after, firstRest + o.pad_samples);
    std::vector<double> periods;
    for (std::size_t i = from; i <= to; ++i) {
      const double px = s[i].x - m.start[0], py = s[i].y - m.start[1], pz = s[i].z - m.start[2];
      const double along = px * m.direction[0] + py * m.direction[1] + pz * m.direction[2];
      if (axis == MoveAxis::Level) {
        const double across = std::abs(px * m.direction[1] - py * m.direction[0]);
        if (across > allowed) straight = false;
      }
      m.samples.push_back({s[i].t, along});
      if (i > from) periods.push_back(s[i].t - s[i - 1].t);
      if (i > lastRest && i < firstRest && s[i].speed_scaling > 0.0 && s[i].speed_scaling < 1.0 - 1e-6) m.slowed = true;
    }
    if (!straight) continue;
    m.sample_period = median(periods);
    for (std::size_t i = 1; i < m.samples.size(); ++i)
      m.peak_speed = std::max(m.peak_speed, (m.samples[i].s - m.samples[i - 1].s) / (m.samples[i].t - m.samples[i - 1].t));
    constexpr std::size_t k = 2;  // second differences over 2-period spans (noise / 4)
    for (std::size_t i = k; i + k < m.samples.size(); ++i) {
      const double h = 0.5 * (m.samples[i + k].t - m.samples[i - k].t);
      const double acc = (m.samples[i + k].s - 2.0 * m.samples[i].s + m.samples[i - k].s) / (h * h);
      m.peak_acceleration = std::max(m.peak_acceleration, std::abs(acc));
    }
    out.push_back(std::move(m));
  }
}

}  // namespace

MoveSegmentation segment_moves(const std::vector<FeedbackSample>& samples, const SegmentationOptions& options) {
  MoveSegmentation result;
  if (auto v = options.validate(); !v.ok()) {
    result.error = with_prefix("options.", v);
    return result;
  }
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const FeedbackSample& p = samples[i];
    if (!std::isfinite(p.t) || !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      result.error = Validation::invalid(fmt::format("samples[{}]", i),
                                         fmt::format("samples[{}]: time and position must be finite, got t = {}, "
                                                     "(x, y, z) = ({}, {}, {})",
                                                     i, format_value(p.t), format_value(p.x), format_value(p.y),
                                                     format_value(p.z)));
      return result;
    }
    if (i > 0 && !(p.t > samples[i - 1].t)) {
      result.error = Validation::invalid(fmt::format("samples[{}].t", i),
                                         fmt::format("samples[{}].t: time stamps must increase strictly, got {} s "
                                                     "after {} s",
                                                     i, format_value(p.t), format_value(samples[i - 1].t)));
      return result;
    }
  }
  result.status = SegmentStatus::Ok;
  if (samples.size() < 3) return result;
  std::vector<double> periods;
  periods.reserve(samples.size());
  for (std::size_t i = 1; i < samples.size(); ++i) periods.push_back(samples[i].t - samples[i - 1].t);
  const double period = median(periods);
  // Gaps (a stalled stream, a reconnect) break the stream: no move spans one.
  std::vector<Piece> pieces;
  Piece cur{0, 1};
  for (std::size_t i = 1; i < samples.size(); ++i) {
    if (samples[i].t - samples[i - 1].t > options.max_gap_factor * period) {
      pieces.push_back(cur);
      cur = {i, i + 1};
    } else {
      cur.end = i + 1;
    }
  }
  pieces.push_back(cur);
  result.streams = pieces.size();
  for (const Piece& piece : pieces) {
    if (piece.end - piece.begin < 3) continue;
    segmentPiece(samples, piece, MoveAxis::Level, options, result.moves);
    segmentPiece(samples, piece, MoveAxis::Vertical, options, result.moves);
  }
  std::stable_sort(result.moves.begin(), result.moves.end(),
                   [](const MeasuredMove& a, const MeasuredMove& b) { return a.t_last_rest < b.t_last_rest; });
  return result;
}

}  // namespace pickline::motion
