// Steps 1 and 2 of the line simulation: the workpiece stream (regular, Poisson, burst arrivals;
// Table 3 kinds; y across the belt; orientation) and the camera's detection of each workpiece.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sim_internal.hpp"

namespace pickline::sim {

namespace {
// Table 3 of the paper. Circumradius: round d/2; cable sqrt(l^2 + w^2)/2; square s/sqrt(2);
// equilateral triangle s/sqrt(3). Symmetry: the rotation mapping the piece onto itself.
const std::array<WorkpieceShape, kWorkpieceKindCount> kShapes{{
    {WorkpieceKind::WhiteRound, "white_round", "White round sheet", 70.0, 70.0, 35.0, 0.0},
    {WorkpieceKind::GreenRound, "green_round", "Green round sheet", 20.0, 20.0, 10.0, 0.0},
    {WorkpieceKind::PcbCable, "pcb_cable", "Soft PCB cable", 100.0, 12.0, 50.35871324805669,
     std::numbers::pi},
    {WorkpieceKind::RedSquare, "red_square", "Red square sheet", 20.0, 20.0, 14.142135623730951,
     std::numbers::pi / 2},
    {WorkpieceKind::BlueTriangle, "blue_triangle", "Blue triangle sheet", 35.0, 35.0, 20.207259421636902,
     2.0 * std::numbers::pi / 3},
}};
}  // namespace

const std::array<WorkpieceShape, kWorkpieceKindCount>& workpiece_shapes() noexcept { return kShapes; }

const WorkpieceShape& shape_of(WorkpieceKind kind) noexcept {
  return kShapes[static_cast<std::size_t>(kind)];
}

std::optional<WorkpieceKind> workpiece_kind_from_string(std::string_view name) noexcept {
  for (const auto& s : kShapes)
    if (s.name == name) return s.kind;
  return std::nullopt;
}

std::string_view to_string(StreamKind kind) noexcept {
  switch (kind) {
    case StreamKind::Regular:
      return "regular";
    case StreamKind::Poisson:
      return "poisson";
    case StreamKind::Burst:
      return "burst";
  }
  return "regular";
}

std::optional<StreamKind> stream_kind_from_string(std::string_view name) noexcept {
  for (StreamKind k : {StreamKind::Regular, StreamKind::Poisson, StreamKind::Burst})
    if (to_string(k) == name) return k;
  return std::nullopt;
}

std::string_view to_string(MissCause cause) noexcept {
  switch (cause) {
    case MissCause::NotDetected:
      return "not_detected";
    case MissCause::UnreachableInTime:
      return "unreachable";
    case MissCause::JointLimit:
      return "joint_limit";
    case MissCause::LeftWhileBusy:
      return "left_while_busy";
  }
  return "not_detected";
}

Validation StreamConfig::validate() const {
  if (auto v = check_range_open_low("stream.rate", rate, 0.0, 60000.0, "workpieces/min"); !v.ok()) return v;
  if (burst_size < 1 || burst_size > 1000)
    return Validation::invalid(FieldName{"stream.burst_size", "burst size", ""}, std::to_string(burst_size),
                               "an integer in [1, 1000]", "[1, 1000]");
  if (auto v = check_range("stream.burst_spacing", burst_spacing, 0.0, 60.0, "s"); !v.ok()) return v;
  if (kinds.empty())
    return Validation::invalid("stream.kinds", "stream.kinds must name at least one workpiece kind");
  for (auto k : kinds)
    if (static_cast<std::size_t>(k) >= kWorkpieceKindCount)
      return Validation::invalid("stream.kinds", "stream.kinds holds an unknown workpiece kind");
  return Validation::valid();
}

Validation SimulationConfig::validate() const {
  if (count < 1 || count > kMaxWorkpieces)
    return Validation::invalid("count", fmt::format("count must be in [1, {}], got {}", kMaxWorkpieces, count));
  return stream.validate();
}

namespace detail {

std::uint64_t random_bits(std::uint64_t seed, std::uint64_t stream, std::uint64_t k) noexcept {
  // splitmix64 finaliser over a key mixing the three inputs with odd constants.
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ULL + stream * 0xD1B54A32D192ED03ULL + k * 0xBF58476D1CE4E5B9ULL;
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double random_unit(std::uint64_t seed, std::uint64_t stream, std::uint64_t k) noexcept {
  return static_cast<double>(random_bits(seed, stream, k) >> 11) * 0x1.0p-53;
}

BeltFrame belt_frame(const cell::Cell& cell) noexcept {
  BeltFrame f;
  f.frame = cell::belt_frame(cell.conveyor);
  f.entry_x = f.frame.x_to_belt(cell.conveyor.entry_x);
  f.speed = cell.conveyor.speed;
  f.surface_z = cell.conveyor.surface_z;
  return f;
}

namespace {
// Random streams (one per attribute), so that e.g. changing the arrival process leaves the
// kinds and positions of the workpieces unchanged.
enum Stream : std::uint64_t { kGap = 1, kBurst, kKind, kY, kOrientation, kMiss };

double exponential(std::uint64_t seed, std::uint64_t stream, std::uint64_t k, double mean) noexcept {
  return -mean * std::log1p(-random_unit(seed, stream, k));
}

// Step 1: the arrival times, kinds, y, orientation; step 2: the camera. Inputs are valid.
std::vector<Workpiece> generate_valid(const cell::Cell& cell, const StreamConfig& st, std::size_t count,
                                      std::uint64_t seed) {
  const BeltFrame frame = belt_frame(cell);
  const cell::BeltSpan span = cell::belt_span(cell.conveyor);
  const double mean_gap = 60.0 / st.rate;
  std::vector<Workpiece> out(count);

  // Arrival times (sorted at the end: bursts may overlap).
  double t = 0.0;
  double burst_start = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    switch (st.kind) {
      case StreamKind::Regular:
        t = static_cast<double>(i) * mean_gap;
        break;
      case StreamKind::Poisson:
        if (i > 0) t += exponential(seed, kGap, i, mean_gap);
        break;
      case StreamKind::Burst: {
        // Burst starts form a Poisson process with mean gap burst_size * 60 / rate, so the
        // mean rate is `rate` whatever the spacing inside a burst.
        const auto n = static_cast<std::size_t>(st.burst_size);
        if (i % n == 0 && i > 0)
          burst_start += exponential(seed, kBurst, i / n, mean_gap * static_cast<double>(n));
        t = burst_start + static_cast<double>(i % n) * st.burst_spacing;
        break;
      }
    }
    out[i].arrival_time = t;
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Workpiece& a, const Workpiece& b) { return a.arrival_time < b.arrival_time; });

  // Camera: the piece is reported at the first frame at which it lies wholly in the field of
  // view (centre in [fov_lo + R, fov_hi - R]); if the view is narrower than the piece, at the
  // first frame with its centre in the view. A fast belt can carry it through between frames.
  const cell::AxisInterval fov = frame.frame.x_range_to_belt(cell.camera.fov_x_min, cell.camera.fov_x_max);
  const double fov_lo = fov.lo;
  const double fov_hi = fov.hi;
  const double frame_period = 1.0 / cell.camera.frame_rate;

  for (std::size_t i = 0; i < count; ++i) {
    Workpiece& w = out[i];
    const auto kinds = static_cast<double>(st.kinds.size());
    const auto k = std::min(st.kinds.size() - 1,
                            static_cast<std::size_t>(std::floor(random_unit(seed, kKind, i) * kinds)));
    w.kind = st.kinds[k];
    const WorkpieceShape& shape = shape_of(w.kind);
    // y uniformly across the belt, the whole piece on the belt (centre line if it is wider).
    const double margin = std::min(shape.circumradius, 0.5 * cell.conveyor.belt_width);
    w.y = span.y_min + margin + (span.y_max - span.y_min - 2.0 * margin) * random_unit(seed, kY, i);
    w.orientation = -std::numbers::pi + 2.0 * std::numbers::pi * random_unit(seed, kOrientation, i);

    const bool camera_miss = random_unit(seed, kMiss, i) < cell.camera.miss_probability;
    double lo = fov_lo + shape.circumradius;
    double hi = fov_hi - shape.circumradius;
    if (lo > hi) {
      lo = fov_lo;
      hi = fov_hi;
    }
    const double t_enter = w.arrival_time + (lo - frame.entry_x) / frame.speed;
    const double frame_time = std::ceil(t_enter / frame_period - 1e-12) * frame_period;
    const bool in_view = frame.u_at(w, frame_time) <= hi + 1e-9;
    w.detected = !camera_miss && in_view;
    w.detection_time = frame_time + cell.camera.detection_latency;
  }
  for (std::size_t i = 0; i < count; ++i) out[i].id = i;
  return out;
}
}  // namespace

}  // namespace detail

WorkpieceStream generate_workpieces(const cell::Cell& cell, const StreamConfig& stream, std::size_t count,
                                    std::uint64_t seed) {
  WorkpieceStream result;
  if (auto v = cell.validate(); !v.ok()) {
    result.error = v;  // the cell file's pointer, as every cell error
    return result;
  }
  if (count < 1 || count > kMaxWorkpieces) {
    result.error = Validation::invalid(FieldName{"count", "workpiece count", ""}, std::to_string(count),
                                       fmt::format("an integer in [1, {}]", kMaxWorkpieces),
                                       fmt::format("[1, {}]", kMaxWorkpieces));
    return result;
  }
  if (auto v = stream.validate(); !v.ok()) {
    result.error = v;
    return result;
  }
  result.workpieces = detail::generate_valid(cell, stream, count, seed);
  return result;
}

path::Point3 belt_position(const cell::ConveyorIn& conveyor, const Workpiece& workpiece, double t) noexcept {
  // Along the belt frame's +x (cell/frames.hpp), back to the cell frame.
  const cell::BeltFrame frame = cell::belt_frame(conveyor);
  const double x = frame.x_to_cell(frame.x_to_belt(conveyor.entry_x) + conveyor.speed * (t - workpiece.arrival_time));
  return {x, workpiece.y, conveyor.surface_z};
}
}  // namespace pickline::sim
