// `pickline-cli simulate-vision`: the line simulation with the vision pipeline as its camera. The
// seed's workpieces (the simulation's own stream) are rendered at the camera's frame rate as the
// camera simulator renders them, detected and tracked (vision::observe_stream); a workpiece the
// tracker never reports is "not detected" in the simulation, a reported one reaches the
// controller at its reporting frame's exposure + the cell's detection latency. Output: the
// simulation's statistics (like `simulate`) and a "vision" object with what vision saw.
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <memory>
#include <optional>

#include "cli_limits.hpp"
#include "command_registry.hpp"
#include "option_values.hpp"
#include "pickline/camera/camera_model.hpp"
#include "pickline/camera/scene.hpp"
#include "pickline/camera/workpiece_geometry.hpp"
#include "pickline/sim/line_simulation.hpp"
#include "pickline/sim/workpiece_stream.hpp"
#include "pickline/vision/runtime.hpp"
#include "pickline/vision/stream_evaluation.hpp"
#include "sim_common.hpp"

namespace pickline::cli {
namespace {

struct SimulateVisionOptions {
  SimOptions sim;
  std::string format{"mono"};
  std::optional<std::string> exposure_text;  // [ms], (0.01, 33)
  std::optional<std::string> noise_text;     // [DN], [0, 50]
  double exposure_ms{5.0};
  double noise{2.0};
};

void run_simulate_vision(SimulateVisionOptions& o) {
  parse_sim_numbers(o.sim, limits::kMaxSimulateVisionCount);
  if (o.exposure_text) o.exposure_ms = real_option("--exposure-ms", *o.exposure_text, 0.01, 33.0, "ms");
  if (o.noise_text) o.noise = real_option("--noise", *o.noise_text, 0.0, 50.0, "DN");
  cell::Cell c = load_cell_option(o.sim.cell_path);
  sim::SimulationConfig config;
  apply_sim_options(o.sim, c, config);
  config.record_events = false;
  auto stream = sim::generate_workpieces(c, config.stream, config.count, config.seed);
  if (!stream.ok()) throw UsageError{stream.error.message};
  const camera::StreamScene scene(camera::line_stream(c, config), c.conveyor.speed);

  vision::set_thread_count(1);  // the detection figures are one-core figures
  vision::StreamObservationConfig vc;
  vc.render.camera = camera::camera_model_for(c);
  vc.render.camera.exposure = o.exposure_ms * 1e-3;
  vc.render.format = o.format == "color" ? camera::PixelFormat::Rgb8 : camera::PixelFormat::Mono8;
  vc.render.seed = config.seed;
  vc.render.noise_sigma = o.noise;
  const auto& cam = vc.render.camera;
  if (auto v = cam.validate(); !v.ok()) throw UsageError{"--exposure-ms: " + v.message};
  // From the first arrival until the last workpiece has left the view.
  const double half_view = 0.5 * std::hypot(cam.width, cam.height) * cam.mm_per_px;
  vc.t_begin = 0.0;
  vc.t_end = stream.workpieces.back().arrival_time + (cam.center.x + half_view + 60.0) / c.conveyor.speed;
  const double frames = std::floor((vc.t_end - vc.t_begin) * cam.frame_rate) + 1.0;
  if (!(frames <= static_cast<double>(limits::kMaxSimulateVisionFrames)))
    throw UsageError{fmt::format(
        "--count: {} workpieces at {} /min make {} camera frames at {} frames/s; at most {} frames are rendered "
        "(fewer workpieces or a higher --rate)",
        config.count, config.stream.rate, frames, cam.frame_rate, limits::kMaxSimulateVisionFrames)};
  Validation error;
  const auto seen = vision::observe_stream(scene, vc, &error);
  if (!error.ok()) throw UsageError{"vision: " + error.message};

  std::size_t reported = 0, wrong_kind = 0, unknown_kind = 0, entered = 0;
  std::vector<double> errors;
  for (auto& w : stream.workpieces) w.detected = false;
  for (const auto& s : seen) {
    if (s.id >= stream.workpieces.size()) continue;
    ++entered;
    auto& w = stream.workpieces[s.id];
    if (!s.reported) continue;
    ++reported;
    w.detected = true;
    w.detection_time = s.exposure_time + c.camera.detection_latency;
    if (!s.kind) ++unknown_kind;
    else if (*s.kind != w.kind) ++wrong_kind;
    // Truth at the reporting exposure (belt frame): x = speed (t - entry), y = dir (y_cell - centre).
    const double dir = c.conveyor.direction == cell::BeltDirection::PositiveX ? 1.0 : -1.0;
    const double x = c.conveyor.speed * (s.exposure_time - w.arrival_time);
    const double y = dir * (w.y - c.conveyor.center_y);
    errors.push_back(std::hypot(s.position.x - x, s.position.y - y));
  }
  // A workpiece that never entered the view (observe_stream lists every piece that did) is not detected.
  const auto r = sim::simulate(c, config, std::move(stream.workpieces));
  if (!r.ok()) throw UsageError{r.error.message};
  nlohmann::ordered_json j = statistics_json(r.stats);
  j["method"] = std::string(pick::to_string(c.strategy.method));
  j["policy"] = std::string(cell::to_string(c.strategy.policy));
  j["stream"] = std::string(sim::to_string(config.stream.kind));
  j["rate_per_min"] = config.stream.rate;
  j["seed"] = config.seed;
  j["cell"] = c.name;
  nlohmann::ordered_json v;
  v["format"] = o.format == "color" ? "RGB8" : "Mono8";
  v["frames"] = static_cast<std::size_t>(std::floor((vc.t_end - vc.t_begin) * cam.frame_rate)) + 1;
  v["entered_view"] = entered;
  v["reported"] = reported;
  v["not_reported"] = r.stats.generated - reported;
  v["wrong_kind"] = wrong_kind;
  v["unknown_kind"] = unknown_kind;
  v["position_error_mm"] = {{"median", sim::percentile(errors, 0.5)}, {"p99", sim::percentile(errors, 0.99)}};
  j["vision"] = v;
  fmt::print("{}\n", j.dump(2));
}

const CommandRegistration kSimulateVision{[](CLI::App& root) {
  auto o = std::make_shared<SimulateVisionOptions>();
  auto* cmd = root.add_subcommand("simulate-vision",
                                  "Simulate the pick line with the vision pipeline as the camera (rendered frames, "
                                  "detection, tracking): vision's misses are 'not detected' (JSON)");
  add_sim_flags(cmd, o->sim);
  cmd->add_option("--pixel-format", o->format, "mono (the paper's acA1300-30gm) or color")
      ->check(CLI::IsMember({"mono", "color"}));
  add_text_option(cmd, "--exposure-ms", o->exposure_text,
                  "exposure [ms], 0.01 to 33 (motion blur = belt speed x exposure; default 5)");
  add_text_option(cmd, "--noise", o->noise_text, "sensor noise sigma [DN], 0 to 50 (default 2)");
  cmd->callback([o] { run_simulate_vision(*o); });
}};

}  // namespace
}  // namespace pickline::cli
