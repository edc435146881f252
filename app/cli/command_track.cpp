// `pickline-cli track`: the live vision loop. Frames from a source, detection with a calibration,
// tracking across frames, one detection line per workpiece on stdout
// (`id,kind,x_mm,y_mm,angle_deg,encoder_count`: belt frame at exposure, count latched then), a
// JSON summary on stderr at the end. The encoder count comes from a belt model (constant speed)
// on the frames' camera clock: count = counts_per_mm * speed * ((timestamp - t0) + exposure / 2 +
// time_offset), which is how pickline-camera-sim's belt moves (its start line prints t0_ns).
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <memory>

#include "command_registry.hpp"
#include "pickline/acquisition/frame_source.hpp"
#include "pickline/camera/detection_line.hpp"
#include "pickline/camera/scene.hpp"
#include "pickline/camera/tracker.hpp"
#include "pickline/vision/detector.hpp"
#include "vision_common.hpp"

namespace pickline::cli {
namespace {

struct TrackOptions {
  std::string source;
  std::string calib;
  double duration{10.0};
  std::size_t frames{0};
  double counts_per_mm{10.0};
  double belt_speed{100.0};
  long long t0_ns{0};
  double time_offset{0.0};
  int min_observations{3};
  std::string out;
  double lost_timeout{1.0};
};

void run_track(const TrackOptions& o) {
  const camera::Calibration calibration = load_calibration_option(o.calib);
  std::string why;
  auto spec = acquisition::SourceSpec::parse(o.source, &why);
  if (!spec) throw UsageError{"--source: " + why};
  spec->lost_timeout = o.lost_timeout;
  camera::TrackerConfig tc;
  tc.counts_per_mm = o.counts_per_mm;
  tc.min_observations = o.min_observations;
  if (auto v = tc.validate(); !v.ok()) throw UsageError{"--" + v.field + ": " + v.message};
  std::FILE* out = stdout;
  if (!o.out.empty()) {
    out = std::fopen(o.out.c_str(), "w");
    if (out == nullptr) throw UsageError{fmt::format("--out: cannot write '{}'", o.out)};
  }
  const vision::Detector detector({}, calibration);
  camera::Tracker tracker(tc);
  const camera::BeltEncoderModel encoder{o.counts_per_mm, o.belt_speed, 0.0, 0};
  auto source = acquisition::make_source(*spec);
  if (auto v = source->open(); !v.ok()) throw CommandFailure{"--source: " + v.message};

  std::size_t frames = 0, detections = 0, reports = 0, errors = 0;
  std::string last_error;
  bool lost = false;
  auto emit = [&](const std::vector<camera::TrackReport>& rs) {
    for (const auto& r : rs) {
      std::fputs(camera::format_detection_line(r).c_str(), out);
      ++reports;
    }
    std::fflush(out);
  };
  const auto start = std::chrono::steady_clock::now();
  while (true) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if ((o.frames > 0 && frames >= o.frames) || (o.frames == 0 && elapsed >= o.duration)) break;
    auto g = source->grab(0.5);
    if (g.status == acquisition::GrabStatus::Lost) {
      lost = true;
      last_error = g.error;
      break;
    }
    if (g.status == acquisition::GrabStatus::EndOfStream) break;
    if (g.status == acquisition::GrabStatus::Error) {
      ++errors;
      last_error = g.error;
      continue;
    }
    if (g.status != acquisition::GrabStatus::Frame) continue;
    ++frames;
    const auto r = detector.detect(g.frame.image.view());
    if (!r.ok()) {
      ++errors;
      last_error = r.error.message;
      continue;
    }
    detections += r.detections.size();
    const double t = static_cast<double>(g.frame.timestamp_ns - o.t0_ns) * 1e-9 + 0.5 * g.frame.exposure + o.time_offset;
    camera::TrackerFrame tf;
    tf.frame_id = g.frame.frame_id;
    tf.exposure_time = t;
    tf.encoder_count = encoder.count_at(t);
    tf.detections = r.detections;
    emit(tracker.update(tf).reports);
  }
  emit(tracker.finish());
  const auto stats = source->stats();
  nlohmann::ordered_json j;
  j["source"] = source->description();
  j["state"] = std::string(acquisition::to_string(source->state()));
  source->close();
  j["frames"] = frames;
  j["lost"] = stats.lost;
  j["detections"] = detections;
  j["reports"] = reports;
  j["errors"] = errors;
  j["error"] = last_error.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(last_error);
  fmt::print(stderr, "{}\n", j.dump());
  if (out != stdout) std::fclose(out);
  if (lost) throw CommandFailure{"--source: link lost: " + last_error};
}

const CommandRegistration kTrack{[](CLI::App& root) {
  auto o = std::make_shared<TrackOptions>();
  auto* cmd = root.add_subcommand("track", "Live vision: detect and track workpieces, one detection line each "
                                           "(id,kind,x_mm,y_mm,angle_deg,encoder_count)");
  cmd->add_option("--source", o->source, "gige:ADDRESS|DEVICE_ID, file:VIDEO, dir:FOLDER, usb:N")->required();
  cmd->add_option("--calib", o->calib, "calibration file (positions in the belt frame need it)")->required();
  cmd->add_option("--duration", o->duration, "seconds to run")->check(CLI::Range(0.0, 86400.0 * 365));
  cmd->add_option("--frames", o->frames, "stop after this many frames");
  cmd->add_option("--counts-per-mm", o->counts_per_mm, "encoder resolution [counts/mm]");
  cmd->add_option("--belt-speed", o->belt_speed, "belt speed of the encoder model [mm/s]")->check(CLI::Range(0.0, 5000.0));
  cmd->add_option("--t0-ns", o->t0_ns, "camera-clock time of encoder count 0 [ns] (pickline-camera-sim prints t0_ns)");
  cmd->add_option("--time-offset", o->time_offset, "added to the belt model's time [s] (the simulator's --time-offset)");
  cmd->add_option("--min-observations", o->min_observations, "sightings before a workpiece is reported");
  cmd->add_option("--out", o->out, "write the detection lines here instead of stdout");
  cmd->add_option("--lost-timeout", o->lost_timeout, "no frame for this long = link lost [s]")->check(CLI::Range(0.01, 3600.0));
  cmd->callback([o] { run_track(*o); });
}};

}  // namespace
}  // namespace pickline::cli
