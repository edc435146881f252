// `pickline-cli acquire`: receive frames from a source (GigE Vision camera, video, folder, USB) for a
// while and report what arrived: frames, lost frames, frame rate, link state (JSON). Exit 1 when the
// source cannot be opened or the link is lost.
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>

#include "command_registry.hpp"
#include "pickline/acquisition/frame_source.hpp"
#include "pickline/vision/image_io.hpp"

namespace pickline::cli {
namespace {

struct AcquireOptions {
  std::string source;
  double duration{5.0};
  std::size_t frames{0};
  double fps{0.0};
  std::string save;
  double lost_timeout{1.0};
  int packet_size{0};
  int socket_buffer{4 << 20};
};

void run_acquire(const AcquireOptions& o) {
  std::string why;
  auto spec = acquisition::SourceSpec::parse(o.source, &why);
  if (!spec) throw UsageError{"--source: " + why};
  spec->frame_rate = o.fps;
  spec->lost_timeout = o.lost_timeout;
  spec->packet_size = o.packet_size;
  spec->socket_buffer = o.socket_buffer;
  if (!o.save.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.save, ec);
    if (ec) throw UsageError{fmt::format("--save: cannot create '{}': {}", o.save, ec.message())};
  }
  auto source = acquisition::make_source(*spec);
  if (auto v = source->open(); !v.ok()) throw CommandFailure{"--source: " + v.message};

  nlohmann::ordered_json j;
  j["source"] = source->description();
  const auto start = std::chrono::steady_clock::now();
  std::int64_t first_ts = 0, last_ts = 0, first_sys = 0, last_sys = 0;
  std::uint64_t first_id = 0, last_id = 0;
  double max_gap_ms = 0.0;
  int width = 0, height = 0;
  std::string format, last_error;
  bool lost = false;
  std::size_t n = 0;
  while (true) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if ((o.frames > 0 && n >= o.frames) || (o.frames == 0 && elapsed >= o.duration)) break;
    const double left = o.frames > 0 ? 1.0 : std::max(0.01, o.duration - elapsed);
    auto r = source->grab(std::min(left, 0.5));
    if (r.status == acquisition::GrabStatus::Frame) {
      const auto& f = r.frame;
      if (n == 0) first_ts = f.timestamp_ns, first_sys = f.system_timestamp_ns, first_id = f.frame_id;
      else max_gap_ms = std::max(max_gap_ms, static_cast<double>(f.system_timestamp_ns - last_sys) * 1e-6);
      last_ts = f.timestamp_ns, last_sys = f.system_timestamp_ns, last_id = f.frame_id;
      width = f.image.width, height = f.image.height;
      format = std::string(camera::to_string(f.image.format));
      if (!o.save.empty()) {
        const auto path = std::filesystem::path(o.save) / fmt::format("frame_{:06d}.png", n);
        if (auto v = vision::save_image(path, f.image.view()); !v.ok()) throw CommandFailure{"--save: " + v.message};
      }
      ++n;
    } else if (r.status == acquisition::GrabStatus::Error) {
      last_error = r.error;
    } else if (r.status == acquisition::GrabStatus::Lost) {
      last_error = r.error;
      lost = true;
      break;
    } else if (r.status == acquisition::GrabStatus::EndOfStream) {
      break;
    }
  }
  const auto stats = source->stats();
  const std::string state(acquisition::to_string(source->state()));
  source->close();
  j["state"] = state;
  j["frames"] = stats.frames;
  j["lost"] = stats.lost;
  j["incomplete"] = stats.incomplete;
  j["unsupported"] = stats.unsupported;
  j["errors"] = stats.errors;
  const double span = n > 1 ? static_cast<double>(last_ts - first_ts) * 1e-9 : 0.0;
  j["camera_span_s"] = span;
  j["fps"] = span > 0 ? static_cast<double>(n - 1) / span : 0.0;
  j["host_span_s"] = n > 1 ? static_cast<double>(last_sys - first_sys) * 1e-9 : 0.0;
  j["max_gap_ms"] = max_gap_ms;
  j["first_frame_id"] = first_id;
  j["last_frame_id"] = last_id;
  j["width"] = width;
  j["height"] = height;
  j["pixel_format"] = format;
  j["error"] = last_error.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(last_error);
  fmt::print("{}\n", j.dump(2));
  if (lost) throw CommandFailure{"--source: link lost: " + last_error};
  if (n == 0 && !last_error.empty()) throw CommandFailure{"--source: no usable frame: " + last_error};
}

const CommandRegistration kAcquire{[](CLI::App& root) {
  auto o = std::make_shared<AcquireOptions>();
  auto* cmd = root.add_subcommand("acquire", "Receive frames from a camera, video or folder and report them (JSON)");
  cmd->add_option("--source", o->source, "gige:ADDRESS|DEVICE_ID, file:VIDEO, dir:FOLDER, usb:N")->required();
  cmd->add_option("--duration", o->duration, "seconds to receive")->check(CLI::Range(0.0, 86400.0));
  cmd->add_option("--frames", o->frames, "stop after this many frames (instead of --duration)");
  cmd->add_option("--fps", o->fps, "set the camera's frame rate [1/s] (GigE) / folder timestamp rate")->check(CLI::Range(0.0, 1000.0));
  cmd->add_option("--save", o->save, "write every frame as PNG into this folder");
  cmd->add_option("--lost-timeout", o->lost_timeout, "no frame for this long = link lost [s]")->check(CLI::Range(0.01, 3600.0));
  cmd->add_option("--packet-size", o->packet_size, "GigE Vision packet size [bytes] (default: the camera's)")
      ->check(CLI::Range(0, 65000));
  cmd->add_option("--socket-buffer", o->socket_buffer, "GigE Vision receive buffer [bytes] (0 = one payload)")
      ->check(CLI::Range(0, 1 << 30));
  cmd->callback([o] { run_acquire(*o); });
}};

}  // namespace
}  // namespace pickline::cli
