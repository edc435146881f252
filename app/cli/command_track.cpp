// `pickline-cli track`: the live vision loop. Frames from a source, detection with a calibration,
// tracking across frames, one detection line per workpiece on stdout
// (`id,kind,x_mm,y_mm,angle_deg,encoder_count`: belt frame at exposure, count latched then), a
// JSON summary on stderr at the end. The encoder count comes from a belt model (constant speed)
// on the frames' camera clock: count = counts_per_mm * speed * ((timestamp - t0) + exposure / 2 +
// time_offset), which is how pickline-camera-sim's belt moves (its start line prints t0_ns).
// With --serve HOST:PORT the lines also go to every TCP client, as a smart camera sends them: the
// workbench's DetectionsSession (app/link) connects there, so the live cell's detections source is
// this vision pipeline instead of ground truth.
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>

#include "command_registry.hpp"
#include "detection_server.hpp"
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
  std::string serve;
  double wait_client{0.0};
};

// "HOST:PORT" of --serve.
std::pair<std::string, int> parse_serve(const std::string& text) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
    throw UsageError{fmt::format("--serve: expected HOST:PORT (e.g. 127.0.0.1:5030), got '{}'", text)};
  const std::string port_text = text.substr(colon + 1);
  int port = -1;
  if (port_text.size() > 5 || port_text.find_first_not_of("0123456789") != std::string::npos ||
      (port = std::stoi(port_text)) > 65535)
    throw UsageError{fmt::format("--serve: port must be an integer in [0, 65535], got '{}'", port_text)};
  return {text.substr(0, colon), port};
}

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
  DetectionLineServer server;
  if (!o.serve.empty()) {
    const auto [host, port] = parse_serve(o.serve);
    if (auto failed = server.listen(host, port); !failed.empty()) throw CommandFailure{"--serve: " + failed};
    fmt::print(stderr, "{}\n", nlohmann::ordered_json{{"serving", fmt::format("{}:{}", host, server.port())}}.dump());
    std::fflush(stderr);
    if (o.wait_client > 0.0) server.accept_clients(o.wait_client);
  }
  const vision::Detector detector({}, calibration);
  camera::Tracker tracker(tc);
  const camera::BeltEncoderModel encoder{o.counts_per_mm, o.belt_speed, 0.0, 0};
  auto source = acquisition::make_source(*spec);
  if (auto v = source->open(); !v.ok()) throw CommandFailure{"--source: " + v.message};

  std::size_t frames = 0, detections = 0, reports = 0, errors = 0;
  std::optional<std::int64_t> first_count, last_count;  // encoder counts of the first and last frame processed
  std::string last_error;
  bool lost = false;
  auto emit = [&](const std::vector<camera::TrackReport>& rs) {
    for (const auto& r : rs) {
      const std::string line = camera::format_detection_line(r);
      std::fputs(line.c_str(), out);
      if (!o.serve.empty()) server.send(line);
      ++reports;
    }
    std::fflush(out);
    if (!o.serve.empty()) server.accept_clients();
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
    if (!first_count) first_count = tf.encoder_count;
    last_count = tf.encoder_count;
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
  j["first_encoder_count"] = first_count ? nlohmann::ordered_json(*first_count) : nlohmann::ordered_json(nullptr);
  j["last_encoder_count"] = last_count ? nlohmann::ordered_json(*last_count) : nlohmann::ordered_json(nullptr);
  if (!o.serve.empty()) {
    j["connections"] = server.connections();
    j["clients_dropped"] = server.dropped();
  }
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
  cmd->add_option("--serve", o->serve, "also send the lines to every TCP client of HOST:PORT (a smart camera's "
                                       "detections port; the workbench's detections link connects there)");
  cmd->add_option("--wait-client", o->wait_client, "with --serve: wait up to this long for the first client "
                                                   "before opening the source [s]")->check(CLI::Range(0.0, 3600.0));
  cmd->callback([o] { run_track(*o); });
}};

}  // namespace
}  // namespace pickline::cli
