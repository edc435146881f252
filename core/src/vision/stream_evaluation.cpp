// The pipeline against simulated ground truth (stream_evaluation.hpp).
#include "pickline/vision/stream_evaluation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <map>
#include <numbers>

#include "pickline/camera/camera_model.hpp"
#include "pickline/camera/scene.hpp"
#include "pickline/camera/workpiece_geometry.hpp"
#include "pickline/vision/calibrate.hpp"

namespace pickline::vision {

namespace {
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}
}  // namespace

Validation StreamEvaluationConfig::validate() const {
  if (frames < 1 || frames > 10'000'000)
    return Validation::invalid("frames", fmt::format("frames must be in [1, 10000000], got {}", frames));
  if (auto v = render.validate(); !v.ok()) return with_prefix("render.", v);
  if (auto v = check_range_open_low("belt_speed", belt_speed, 0.0, 5000.0, "mm/s"); !v.ok()) return v;
  if (auto v = check_range("gap", gap, 0.0, 1e4, "mm"); !v.ok()) return v;
  if (auto v = pattern.validate(); !v.ok()) return with_prefix("pattern.", v);
  if (auto v = detector.validate(); !v.ok()) return with_prefix("detector.", v);
  if (auto v = tracker.validate(); !v.ok()) return with_prefix("tracker.", v);
  return check_range_open_low("match_radius", match_radius, 0.0, 100.0, "mm");
}

StreamEvaluation evaluate_stream(const StreamEvaluationConfig& config) {
  StreamEvaluation out;
  if (auto v = config.validate(); !v.ok()) {
    out.error = v;
    return out;
  }
  const auto& shape = sim::shape_of(config.kind);
  const camera::CameraModel& cam = config.render.camera;
  const BeltRenderer renderer(config.render);

  // Calibration: a checkerboard centred in the view, lying still on the belt.
  CheckerboardScene board;
  board.pattern = config.pattern;
  board.pose = {cam.center.x - 0.5 * (config.pattern.corners_x() - 1) * config.pattern.square,
                cam.center.y + 0.5 * (config.pattern.corners_y() - 1) * config.pattern.square, cam.yaw};
  if (config.calibrate) {
    const camera::Image img = renderer.render_checkerboard(board, 0);
    CalibrationOptions co;
    co.pattern = config.pattern;
    co.board_pose = board.pose;
    const auto r = calibrate({{"rendered checkerboard", img.view()}}, co);
    if (!r.ok()) {
      out.error = r.error;
      return out;
    }
    out.calibration = r.calibration;
  } else {
    out.calibration = camera::ideal_calibration(cam, config.pattern, board.pose);
  }

  // The stream: the line simulation's regular stream of this kind, spaced by 2R + gap on the belt.
  cell::Cell cell;
  cell.conveyor.speed = config.belt_speed;
  sim::SimulationConfig sc;
  sc.seed = config.seed;
  sc.stream.kind = sim::StreamKind::Regular;
  sc.stream.kinds = {config.kind};
  const double spacing = 2.0 * shape.circumradius + config.gap;
  sc.stream.rate = std::min(60000.0, 60.0 * config.belt_speed / spacing);
  const double half_view = 0.5 * std::hypot(cam.width, cam.height) * cam.mm_per_px;
  const double view_lo = cam.center.x - half_view, view_hi = cam.center.x + half_view;
  const double t_first = (view_lo - shape.circumradius) / config.belt_speed;  // first piece reaches the view
  const double period = 1.0 / cam.frame_rate;
  const double t_last = t_first + static_cast<double>(config.frames) * period;
  sc.count = static_cast<std::size_t>(std::ceil(t_last * config.belt_speed / spacing)) + 10;
  const camera::StreamScene scene(camera::line_stream(cell, sc), config.belt_speed);
  const camera::BeltEncoderModel encoder{config.tracker.counts_per_mm, config.belt_speed, 0.0, 0};

  const Detector detector(config.detector, out.calibration);
  camera::Tracker tracker(config.tracker);
  std::vector<int> full_frames;  // per stream id: frames in which the piece was wholly visible
  std::vector<int> times_reported;
  camera::Image img = camera::Image::zeros(cam.width, cam.height, config.render.format);
  const double sym = shape.symmetry;
  // A piece counts as wholly inside a frame when its outline, smeared by the motion blur, stays
  // 3 px inside the edges: closer, the detector cannot tell it from a piece cut by the edge.
  const double whole_margin = 0.5 * config.belt_speed * cam.exposure / cam.mm_per_px + 3.0;

  auto match_report = [&](const camera::TrackReport& rep) {
    const auto truth = scene.pieces_at(rep.exposure_time, view_lo, view_hi);
    const camera::ScenePiece* best = nullptr;
    double best_d = config.match_radius;
    for (const auto& p : truth) {
      const double d = std::hypot(p.position.x - rep.position.x, p.position.y - rep.position.y);
      if (d <= best_d) best_d = d, best = &p;
    }
    ++out.reported;
    if (best == nullptr) {
      ++out.unmatched_reports;
      return;
    }
    if (times_reported.size() <= best->id) times_reported.resize(best->id + 1, 0);
    if (times_reported[best->id]++ > 0) ++out.duplicates;
    else ++out.reported_pieces;
    if (rep.kind != config.kind) ++out.wrong_kind_reports;
    out.report_errors.push_back(best_d);
  };

  for (std::size_t k = 0; k < config.frames; ++k) {
    const double t = t_first + static_cast<double>(k) * period;  // exposure instant
    const auto pieces = scene.pieces_at(t, view_lo, view_hi);
    (void)renderer.render(pieces, scene.belt_travel(t), config.belt_speed, cam.exposure, k + 1, img.mutable_view());
    const auto w0 = std::chrono::steady_clock::now();
    const double c0 = thread_cpu_ms();
    const auto result = detector.detect(img.view());
    out.cpu_ms.push_back(thread_cpu_ms() - c0);
    out.wall_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0).count());
    ++out.frames;

    // Detection and classification against the pieces wholly inside the frame.
    std::vector<bool> used(result.detections.size(), false);
    for (const auto& p : pieces) {
      if (!cam.contains(camera::workpiece_outline(p.kind, p.position, p.angle), whole_margin)) continue;
      ++out.instances;
      if (full_frames.size() <= p.id) full_frames.resize(p.id + 1, 0);
      ++full_frames[p.id];
      std::size_t best = result.detections.size();
      double best_d = config.match_radius;
      for (std::size_t i = 0; i < result.detections.size(); ++i) {
        const auto& d = result.detections[i];
        if (used[i] || d.partial || !d.calibrated) continue;
        const double dist = std::hypot(d.position.x - p.position.x, d.position.y - p.position.y);
        if (dist <= best_d) best_d = dist, best = i;
      }
      if (best == result.detections.size()) continue;
      used[best] = true;
      ++out.detected;
      const auto& d = result.detections[best];
      if (d.kind == p.kind) ++out.classified;
      out.position_errors.push_back(best_d);
      if (sym > 0.0) out.angle_errors.push_back(camera::angle_distance(d.angle, p.angle, sym));
    }
    for (std::size_t i = 0; i < result.detections.size(); ++i) {
      const auto& d = result.detections[i];
      if (used[i] || d.partial) continue;
      // A whole detection near a piece that is only partly inside the frame is not a false positive.
      bool near_partial = false;
      for (const auto& p : pieces)
        near_partial = near_partial || std::hypot(d.position.x - p.position.x, d.position.y - p.position.y) <= shape.circumradius;
      if (!near_partial) ++out.false_positives;
    }

    camera::TrackerFrame tf;
    tf.frame_id = k + 1;
    tf.exposure_time = t;
    tf.encoder_count = encoder.count_at(t);
    tf.detections = result.detections;
    for (const auto& rep : tracker.update(tf).reports) match_report(rep);
  }
  for (const auto& rep : tracker.finish()) match_report(rep);
  times_reported.resize(std::max(times_reported.size(), full_frames.size()), 0);
  for (std::size_t id = 0; id < full_frames.size(); ++id)
    if (full_frames[id] >= config.tracker.min_observations) {
      ++out.pieces;
      if (times_reported[id] == 0) ++out.missed_pieces;
    }
  return out;
}

Validation StreamObservationConfig::validate() const {
  if (auto v = render.validate(); !v.ok()) return with_prefix("render.", v);
  if (auto v = detector.validate(); !v.ok()) return with_prefix("detector.", v);
  if (auto v = tracker.validate(); !v.ok()) return with_prefix("tracker.", v);
  if (auto v = check_range("t_begin", t_begin, -1e9, 1e9, "s"); !v.ok()) return v;
  if (!(t_end > t_begin) || (t_end - t_begin) * render.camera.frame_rate > 1e6)
    return Validation::invalid("t_end", fmt::format("t_end must be after t_begin ({}) and at most 1e6 frames later, got {}",
                                                    t_begin, t_end));
  return check_range_open_low("match_radius", match_radius, 0.0, 100.0, "mm");
}

std::vector<PieceObservation> observe_stream(const camera::StreamScene& scene, const StreamObservationConfig& config,
                                             Validation* error) {
  std::vector<PieceObservation> out;
  if (auto v = config.validate(); !v.ok()) {
    if (error) *error = v;
    return out;
  }
  if (error) *error = Validation::valid();
  const camera::CameraModel& cam = config.render.camera;
  const BeltRenderer renderer(config.render);
  const Detector detector(config.detector, camera::ideal_calibration(cam, {9, 7, 20.0}, {cam.center.x, cam.center.y, cam.yaw}));
  camera::Tracker tracker(config.tracker);
  const double half_view = 0.5 * std::hypot(cam.width, cam.height) * cam.mm_per_px;
  const double view_lo = cam.center.x - half_view, view_hi = cam.center.x + half_view;
  std::map<std::uint64_t, PieceObservation> by_id;
  camera::Image img = camera::Image::zeros(cam.width, cam.height, config.render.format);
  const double period = 1.0 / cam.frame_rate;
  auto match = [&](const camera::TrackReport& rep) {
    const auto truth = scene.pieces_at(rep.exposure_time, view_lo, view_hi);
    const camera::ScenePiece* best = nullptr;
    double bd = config.match_radius;
    for (const auto& p : truth) {
      const double d = std::hypot(p.position.x - rep.position.x, p.position.y - rep.position.y);
      if (d <= bd) bd = d, best = &p;
    }
    if (best == nullptr) return;
    auto& o = by_id[best->id];
    if (o.reported) return;  // the tracker never reports twice; a second match would be another piece's report
    o.reported = true;
    o.kind = rep.kind;
    o.position = rep.position;
    o.exposure_time = rep.exposure_time;
    o.encoder_count = rep.encoder_count;
  };
  const auto frames = static_cast<std::size_t>(std::floor((config.t_end - config.t_begin) / period)) + 1;
  for (std::size_t k = 0; k < frames; ++k) {
    const double t = config.t_begin + static_cast<double>(k) * period;
    const auto pieces = scene.pieces_at(t, view_lo, view_hi);
    camera::TrackerFrame tf;
    tf.frame_id = k + 1;
    tf.exposure_time = t;
    tf.encoder_count = static_cast<std::int64_t>(std::llround(config.tracker.counts_per_mm * scene.belt_travel(t)));
    std::vector<camera::ScenePiece> visible;
    for (const auto& p : pieces)
      if (cam.touches(camera::workpiece_outline(p.kind, p.position, p.angle))) {
        visible.push_back(p);
        if (!by_id.count(p.id)) by_id[p.id].id = p.id;
      }
    if (!visible.empty()) {
      (void)renderer.render(visible, scene.belt_travel(t), scene.belt_speed(t), cam.exposure, k + 1, img.mutable_view());
      const auto r = detector.detect(img.view());
      if (r.ok()) tf.detections = r.detections;
    }
    for (const auto& rep : tracker.update(tf).reports) match(rep);
  }
  for (const auto& rep : tracker.finish()) match(rep);
  for (auto& [id, o] : by_id) out.push_back(o);
  return out;
}

}  // namespace pickline::vision
