// `pickline-cli detect-bench`: the vision figures on simulated frames (one stream per kind,
// frames rendered like the camera simulator's): detection and classification rates, position
// error (median, p99), duplicate reports, and processing time per frame (one core: OpenCV runs
// single-threaded here). Prints one JSON object; exit 1 when a target is missed and --check is set.
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "command_registry.hpp"
#include "pickline/sim/line_simulation.hpp"
#include "pickline/vision/runtime.hpp"
#include "pickline/vision/stream_evaluation.hpp"

namespace pickline::cli {
namespace {

struct BenchOptions {
  std::size_t frames{2000};
  std::vector<std::string> kinds;
  std::uint64_t seed{1};
  std::string format{"mono"};
  double belt_speed{100.0};
  bool ideal{false};
  bool check{false};
  double exposure_ms{5.0};
  double noise{2.0};
  double texture{6.0};
  double belt_brightness{30.0};
  double vignetting{0.3};
};

double quantile(std::vector<double> v, double q) { return v.empty() ? 0.0 : sim::percentile(std::move(v), q); }

nlohmann::ordered_json summary(const vision::StreamEvaluation& e) {
  nlohmann::ordered_json j;
  j["frames"] = e.frames;
  j["instances"] = e.instances;
  j["detected"] = e.detected;
  j["detection_rate"] = e.instances ? static_cast<double>(e.detected) / static_cast<double>(e.instances) : 0.0;
  j["classified"] = e.classified;
  j["classification_rate"] = e.detected ? static_cast<double>(e.classified) / static_cast<double>(e.detected) : 0.0;
  j["false_positives"] = e.false_positives;
  j["position_error_mm"] = {{"median", quantile(e.position_errors, 0.5)},
                            {"p99", quantile(e.position_errors, 0.99)},
                            {"max", quantile(e.position_errors, 1.0)}};
  if (!e.angle_errors.empty()) {
    std::vector<double> deg;
    for (double a : e.angle_errors) deg.push_back(a * 180.0 / std::numbers::pi);
    j["angle_error_deg"] = {{"median", quantile(deg, 0.5)}, {"p99", quantile(deg, 0.99)}};
  }
  j["pieces"] = e.pieces;
  j["reported_pieces"] = e.reported_pieces;
  j["missed_pieces"] = e.missed_pieces;
  j["reports"] = e.reported;
  j["duplicate_reports"] = e.duplicates;
  j["unmatched_reports"] = e.unmatched_reports;
  j["wrong_kind_reports"] = e.wrong_kind_reports;
  j["report_error_mm"] = {{"median", quantile(e.report_errors, 0.5)}, {"p99", quantile(e.report_errors, 0.99)}};
  j["cpu_ms_per_frame"] = {{"median", quantile(e.cpu_ms, 0.5)}, {"p95", quantile(e.cpu_ms, 0.95)}, {"max", quantile(e.cpu_ms, 1.0)}};
  j["wall_ms_per_frame"] = {{"median", quantile(e.wall_ms, 0.5)}, {"p95", quantile(e.wall_ms, 0.95)}};
  j["calibration_rms_px"] = e.calibration.rms_px;
  return j;
}

void run_bench(const BenchOptions& o) {
  vision::set_thread_count(1);  // one core
  std::vector<sim::WorkpieceKind> kinds;
  if (o.kinds.empty())
    for (const auto& s : sim::workpiece_shapes()) kinds.push_back(s.kind);
  for (const auto& k : o.kinds) {
    const auto kind = sim::workpiece_kind_from_string(k);
    if (!kind) throw UsageError{fmt::format("--kind: unknown workpiece kind '{}'", k)};
    kinds.push_back(*kind);
  }
  std::vector<camera::PixelFormat> formats;
  if (o.format == "mono" || o.format == "both") formats.push_back(camera::PixelFormat::Mono8);
  if (o.format == "color" || o.format == "both") formats.push_back(camera::PixelFormat::Rgb8);

  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  vision::StreamEvaluation total;
  bool pass = true;
  for (const auto format : formats)
    for (const auto kind : kinds) {
      vision::StreamEvaluationConfig c;
      c.kind = kind;
      c.frames = o.frames;
      c.seed = o.seed;
      c.render.format = format;
      c.render.seed = o.seed;
      c.render.camera.exposure = o.exposure_ms * 1e-3;
      c.render.noise_sigma = o.noise;
      c.render.belt_texture = o.texture;
      c.render.belt_brightness = o.belt_brightness;
      c.render.vignetting = o.vignetting;
      c.belt_speed = o.belt_speed;
      c.calibrate = !o.ideal;
      const auto e = vision::evaluate_stream(c);
      if (!e.error.ok()) throw CommandFailure{fmt::format("{}: {}", sim::shape_of(kind).name, e.error.message)};
      nlohmann::ordered_json j;
      j["kind"] = std::string(sim::shape_of(kind).name);
      j["format"] = std::string(camera::to_string(format));
      const nlohmann::ordered_json figures = summary(e);
      for (auto it = figures.begin(); it != figures.end(); ++it) j[it.key()] = it.value();
      runs.push_back(j);
      total.frames += e.frames;
      total.instances += e.instances;
      total.detected += e.detected;
      total.classified += e.classified;
      total.false_positives += e.false_positives;
      total.position_errors.insert(total.position_errors.end(), e.position_errors.begin(), e.position_errors.end());
      total.angle_errors.insert(total.angle_errors.end(), e.angle_errors.begin(), e.angle_errors.end());
      total.cpu_ms.insert(total.cpu_ms.end(), e.cpu_ms.begin(), e.cpu_ms.end());
      total.wall_ms.insert(total.wall_ms.end(), e.wall_ms.begin(), e.wall_ms.end());
      total.pieces += e.pieces;
      total.missed_pieces += e.missed_pieces;
      total.reported += e.reported;
      total.reported_pieces += e.reported_pieces;
      total.duplicates += e.duplicates;
      total.unmatched_reports += e.unmatched_reports;
      total.wrong_kind_reports += e.wrong_kind_reports;
      total.report_errors.insert(total.report_errors.end(), e.report_errors.begin(), e.report_errors.end());
      total.calibration = e.calibration;
      const double det = e.instances ? static_cast<double>(e.detected) / static_cast<double>(e.instances) : 0.0;
      const double cls = e.detected ? static_cast<double>(e.classified) / static_cast<double>(e.detected) : 0.0;
      pass = pass && det >= 0.995 && cls >= 0.99 && quantile(e.position_errors, 0.5) <= 0.5 &&
             quantile(e.position_errors, 0.99) <= 2.0 && e.duplicates == 0;
    }
  const bool time_ok = quantile(total.cpu_ms, 0.5) <= 10.0;
  nlohmann::ordered_json j;
  j["targets"] = {{"detection_rate", ">= 0.995"}, {"classification_rate", ">= 0.99"}, {"position_error_median_mm", "<= 0.5"},
                  {"position_error_p99_mm", "<= 2"}, {"duplicate_reports", "0"}, {"cpu_ms_per_frame_median", "<= 10"}};
  j["pass"] = pass && time_ok;
  j["frames_per_kind"] = o.frames;
  j["seed"] = o.seed;
  j["belt_speed_mm_s"] = o.belt_speed;
  j["exposure_ms"] = o.exposure_ms;
  j["look"] = {{"noise_dn", o.noise}, {"belt_texture_dn", o.texture}, {"belt_brightness_dn", o.belt_brightness},
               {"vignetting", o.vignetting}};
  j["calibration"] = o.ideal ? "ideal" : "rendered checkerboard";
  j["overall"] = summary(total);
  j["runs"] = runs;
  fmt::print("{}\n", j.dump(2));
  if (o.check && !(pass && time_ok)) throw CommandFailure{"detect-bench: a target was missed (see \"pass\")"};
}

const CommandRegistration kDetectBench{[](CLI::App& root) {
  auto o = std::make_shared<BenchOptions>();
  auto* cmd = root.add_subcommand("detect-bench", "Vision figures on simulated frames: detection, classification, "
                                                  "position error, duplicates, time per frame (JSON)");
  cmd->add_option("--frames", o->frames, "frames per kind (and format)")->check(CLI::Range(std::size_t{1}, std::size_t{10'000'000}));
  cmd->add_option("--kind", o->kinds, "only these kinds (repeatable; default all five)");
  cmd->add_option("--seed", o->seed, "seed of streams, textures and noise");
  cmd->add_option("--format", o->format, "mono, color or both")->check(CLI::IsMember({"mono", "color", "both"}));
  cmd->add_option("--belt-speed", o->belt_speed, "belt speed [mm/s]")->check(CLI::Range(1.0, 2000.0));
  cmd->add_option("--exposure-ms", o->exposure_ms, "exposure [ms] (motion blur = speed x exposure)")->check(CLI::Range(0.01, 33.0));
  cmd->add_option("--noise", o->noise, "sensor noise sigma [DN]")->check(CLI::Range(0.0, 50.0));
  cmd->add_option("--texture", o->texture, "belt texture amplitude [DN]")->check(CLI::Range(0.0, 100.0));
  cmd->add_option("--belt-brightness", o->belt_brightness, "mean belt grey [DN]")->check(CLI::Range(0.0, 255.0));
  cmd->add_option("--vignetting", o->vignetting, "brightness lost at the corners [-]")->check(CLI::Range(0.0, 0.9));
  cmd->add_flag("--ideal-calibration", o->ideal, "use the camera model's exact calibration instead of a rendered checkerboard");
  cmd->add_flag("--check", o->check, "exit 1 when a target is missed");
  cmd->callback([o] { run_bench(*o); });
}};

}  // namespace
}  // namespace pickline::cli
