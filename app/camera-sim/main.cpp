// pickline-camera-sim: serves rendered frames of the belt over GigE Vision (an Aravis fake GigE
// Vision camera on a local address, e.g. 127.0.0.1), or renders one frame to a file (--snapshot).
// The scene comes from the line simulation's workpiece stream (one seed, one stream); the camera
// looks at the cell's camera field of view. Every served frame's ground truth goes to --truth as
// one JSON line. At start one JSON line on stdout says what is served.
//
// Scene time of a frame = (camera timestamp - t0) + exposure / 2 + --time-offset, so the belt moves
// in real time and positions in the truth are those at the middle of the exposure.
#include <arv.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <regex>
#include <thread>
#include <unistd.h>

#include "pickline/camera/camera_model.hpp"
#include "pickline/camera/scene.hpp"
#include "pickline/camera/workpiece_geometry.hpp"
#include "pickline/cell/cell_json.hpp"
#include "pickline/vision/image_io.hpp"
#include "pickline/vision/renderer.hpp"

namespace {

using namespace pickline;

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

struct Options {
  std::string listen{"127.0.0.1"};
  std::string serial{"PICKLINE-SIM"};
  std::string cell_path;
  std::uint64_t seed{1};
  double rate{10.0};
  std::string stream{"regular"};
  std::string kind;
  double belt_speed{0.0};
  bool mono{false}, color{false};
  std::string pixel_format;
  bool checkerboard{false};
  std::string pattern{"9x7"};
  double square{20.0};
  std::string board_pose;
  std::string truth;
  double fps{0.0};
  double exposure_us{5000.0};
  double duration{0.0};
  double counts_per_mm{10.0};
  double time_offset{0.0};
  double mm_per_px{0.2};
  int width{1280}, height{1024};
  double noise{2.0};
  std::string snapshot;
  double time{0.0};
};

std::int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

[[noreturn]] void usage_error(const std::string& m) {
  fmt::print(stderr, "error: {}\n", m);
  std::exit(2);
}

// Everything the fill callback needs; the callback runs on the fake camera's thread.
struct Server {
  Options o;
  cell::Cell cell;
  camera::CameraModel camera;
  std::unique_ptr<camera::StreamScene> scene;
  vision::CheckerboardScene board;
  vision::RenderConfig base;
  std::map<std::tuple<int, int, int>, std::unique_ptr<vision::BeltRenderer>> renderers;
  std::int64_t t0_ns{0};
  std::FILE* truth{nullptr};
  std::atomic<std::uint64_t> frames{0};
  std::mutex mutex;

  vision::BeltRenderer& renderer(int w, int h, camera::PixelFormat f) {
    const auto key = std::make_tuple(w, h, static_cast<int>(f));
    auto& r = renderers[key];
    if (!r) {
      vision::RenderConfig c = base;
      c.camera.width = w;
      c.camera.height = h;
      c.format = f;
      r = std::make_unique<vision::BeltRenderer>(c);
    }
    return *r;
  }

  // Renders the frame for exposure instant t into `out` and returns its truth line.
  nlohmann::ordered_json render(double t, double exposure, std::uint64_t seq, camera::MutableImageView out) {
    vision::BeltRenderer& r = renderer(out.width, out.height, out.format);
    camera::CameraModel cam = r.config().camera;
    cam.exposure = exposure;
    nlohmann::ordered_json j;
    const double travel = scene->belt_travel(t);
    const camera::BeltEncoderModel enc{o.counts_per_mm, scene->belt_speed(t), 0.0, 0};
    j["t"] = t;
    j["exposure_us"] = exposure * 1e6;
    j["encoder_count"] = enc.count_at(t);
    j["belt_travel_mm"] = travel;
    j["pixel_format"] = std::string(camera::to_string(out.format));
    if (o.checkerboard) {
      (void)r.render_checkerboard(board, seq, out);
      j["checkerboard"] = {{"cols", board.pattern.cols},
                           {"rows", board.pattern.rows},
                           {"square_mm", board.pattern.square},
                           {"x_mm", board.pose.x},
                           {"y_mm", board.pose.y},
                           {"angle_deg", board.pose.angle * 180.0 / std::numbers::pi}};
      j["workpieces"] = nlohmann::ordered_json::array();
      return j;
    }
    // Belt x range seen by the image (the corners of the image, any yaw).
    double x_lo = 1e300, x_hi = -1e300;
    for (auto p : {camera::PixelPoint{0, 0}, {cam.width - 1.0, 0}, {0, cam.height - 1.0}, {cam.width - 1.0, cam.height - 1.0}}) {
      const auto b = cam.to_belt(p);
      x_lo = std::min(x_lo, b.x), x_hi = std::max(x_hi, b.x);
    }
    auto pieces = scene->pieces_at(t, x_lo, x_hi);
    (void)r.render(pieces, travel, scene->belt_speed(t), exposure, seq, out);
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const auto& p : pieces) {
      const auto outline = camera::workpiece_outline(p.kind, p.position, p.angle);
      if (!cam.touches(outline)) continue;
      const double sym = sim::shape_of(p.kind).symmetry;
      list.push_back({{"id", p.id},
                      {"kind", std::string(camera::kind_name(p.kind))},
                      {"x_mm", p.position.x},
                      {"y_mm", p.position.y},
                      {"angle_deg", camera::reduce_angle(p.angle, sym) * 180.0 / std::numbers::pi},
                      {"visible", cam.contains(outline, 0.5) ? "full" : "partial"}});
    }
    j["workpieces"] = list;
    return j;
  }
};

Server* g_server = nullptr;

extern "C" void fill_pattern(ArvBuffer* buffer, void* data, guint32 exposure_time_us, guint32 gain, ArvPixelFormat pf) {
  (void)gain;
  auto* s = static_cast<Server*>(data);
  if (buffer == nullptr) return;
  const int w = arv_buffer_get_image_width(buffer), h = arv_buffer_get_image_height(buffer);
  size_t size = 0;
  auto* pixels = static_cast<std::uint8_t*>(const_cast<void*>(arv_buffer_get_data(buffer, &size)));
  camera::PixelFormat format;
  if (pf == ARV_PIXEL_FORMAT_MONO_8) format = camera::PixelFormat::Mono8;
  else if (pf == ARV_PIXEL_FORMAT_RGB_8_PACKED) format = camera::PixelFormat::Rgb8;
  else if (pf == ARV_PIXEL_FORMAT_MONO_16) format = camera::PixelFormat::Mono16;
  else return;  // Bayer: not rendered (the buffer keeps its previous content)
  const std::int64_t ts = static_cast<std::int64_t>(arv_buffer_get_timestamp(buffer));
  const double exposure = std::max(1.0, static_cast<double>(exposure_time_us)) * 1e-6;
  const double t = static_cast<double>(ts - s->t0_ns) * 1e-9 + 0.5 * exposure + s->o.time_offset;
  const std::uint64_t seq = s->frames++;
  const camera::MutableImageView out{pixels, w, h, static_cast<std::size_t>(w) * camera::bytes_per_pixel(format), format};
  std::lock_guard<std::mutex> lock(s->mutex);
  auto j = s->render(t, exposure, seq, out);
  if (s->truth != nullptr) {
    nlohmann::ordered_json line;
    line["frame_id"] = arv_buffer_get_frame_id(buffer);
    line["seq"] = seq;
    line["timestamp_ns"] = ts;
    for (auto it = j.begin(); it != j.end(); ++it) line[it.key()] = it.value();
    std::fputs((line.dump() + "\n").c_str(), s->truth);
    std::fflush(s->truth);
  }
}

camera::CheckerboardPattern parse_pattern(const std::string& text, double square) {
  static const std::regex re(R"(^\s*(\d+)\s*[xX]\s*(\d+)\s*$)");
  std::smatch m;
  if (!std::regex_match(text, m, re)) usage_error(fmt::format("--pattern: expected COLSxROWS, got '{}'", text));
  camera::CheckerboardPattern p{std::stoi(m[1].str()), std::stoi(m[2].str()), square};
  if (auto v = p.validate(); !v.ok()) usage_error("--pattern: " + v.message);
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"pickline-camera-sim: the belt camera as a GigE Vision camera (Aravis fake camera)"};
  app.add_option("--listen", o.listen, "address to serve on (a local interface address or name)");
  app.add_option("--serial", o.serial, "serial number (device id Aravis-Fake-SERIAL), < 16 characters");
  app.add_option("--cell", o.cell_path, "cell file: belt, camera field of view, frame rate (default: built-in cell)");
  app.add_option("--seed", o.seed, "seed of the workpiece stream (the line simulation's)");
  app.add_option("--rate", o.rate, "arrival rate [workpieces/min]")->check(CLI::Range(1e-6, 60000.0));
  app.add_option("--stream", o.stream, "arrival process")->check(CLI::IsMember({"regular", "poisson", "burst"}));
  app.add_option("--kind", o.kind, "only this kind")
      ->check(CLI::IsMember({"white_round", "green_round", "pcb_cable", "red_square", "blue_triangle"}));
  app.add_option("--belt-speed", o.belt_speed, "belt speed [mm/s] (default: the cell's)")->check(CLI::Range(1e-3, 5000.0));
  auto* mono = app.add_flag("--mono", o.mono, "Mono8 frames (default)");
  auto* color = app.add_flag("--color", o.color, "RGB8 frames");
  mono->excludes(color);
  app.add_option("--pixel-format", o.pixel_format, "Mono8, RGB8 or Mono16 (overrides --mono/--color)")
      ->check(CLI::IsMember({"Mono8", "RGB8", "Mono16"}));
  app.add_flag("--checkerboard", o.checkerboard, "serve a checkerboard lying on the belt instead of workpieces");
  app.add_option("--pattern", o.pattern, "checkerboard inner corners COLSxROWS");
  app.add_option("--square", o.square, "checkerboard square [mm]")->check(CLI::Range(1.0, 200.0));
  app.add_option("--board-pose", o.board_pose, "checkerboard origin and x direction X,Y,ANGLE_DEG (belt frame)");
  app.add_option("--truth", o.truth, "write the ground truth of every frame here (JSON lines)");
  app.add_option("--fps", o.fps, "frames per second (default: the cell's camera rate)")->check(CLI::Range(0.1, 200.0));
  app.add_option("--exposure-us", o.exposure_us, "exposure time [us]")->check(CLI::Range(10.0, 1e6));
  app.add_option("--duration", o.duration, "stop after this many seconds (0 = until SIGINT/SIGTERM)")->check(CLI::Range(0.0, 1e7));
  app.add_option("--counts-per-mm", o.counts_per_mm, "encoder resolution of the simulated belt [counts/mm]")
      ->check(CLI::Range(1e-3, 1e6));
  app.add_option("--time-offset", o.time_offset, "scene time at the start [s] (line-simulation time)");
  app.add_option("--mm-per-px", o.mm_per_px, "pixel size on the belt [mm/px]")->check(CLI::Range(0.01, 10.0));
  app.add_option("--width", o.width, "image width [px]")->check(CLI::Range(16, 8192));
  app.add_option("--height", o.height, "image height [px]")->check(CLI::Range(16, 8192));
  app.add_option("--noise", o.noise, "sensor noise sigma [DN]")->check(CLI::Range(0.0, 50.0));
  app.add_option("--snapshot", o.snapshot, "render one frame (scene time --time) to this image file and exit");
  app.add_option("--time", o.time, "scene time of --snapshot [s]");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string what = e.what();
    for (char& c : what)
      if (c == '\n') c = ' ';
    fmt::print(stderr, "error: {}\n", what);
    return 2;
  }

  auto server = std::make_unique<Server>();
  server->o = o;
  if (!o.cell_path.empty()) {
    const auto loaded = cell::load_cell_file(o.cell_path);
    if (!loaded.ok()) usage_error("--cell: " + loaded.error.message);
    server->cell = loaded.cell;
  }
  cell::Cell& c = server->cell;
  if (o.belt_speed > 0) c.conveyor.speed = o.belt_speed;
  sim::SimulationConfig config;
  config.seed = o.seed;
  config.stream.kind = *sim::stream_kind_from_string(o.stream);
  config.stream.rate = o.rate;
  if (!o.kind.empty()) config.stream.kinds = {*sim::workpiece_kind_from_string(o.kind)};
  // Enough workpieces for the run: the whole duration (or a day when unbounded) plus the belt to the camera.
  const double horizon = (o.duration > 0 ? o.duration : 86400.0) + std::abs(o.time_offset) + o.time + 600.0;
  config.count = static_cast<std::size_t>(std::clamp(o.rate / 60.0 * horizon + 10.0, 1.0, 1e7));
  server->scene = std::make_unique<camera::StreamScene>(camera::line_stream(c, config), c.conveyor.speed);

  camera::CameraModel cam = camera::camera_model_for(c);
  cam.width = o.width;
  cam.height = o.height;
  cam.mm_per_px = o.mm_per_px;
  if (o.fps > 0) cam.frame_rate = o.fps;
  cam.exposure = std::min(o.exposure_us * 1e-6, 1.0 / cam.frame_rate);
  if (auto v = cam.validate(); !v.ok()) usage_error(v.message);
  server->camera = cam;
  camera::PixelFormat format = o.color ? camera::PixelFormat::Rgb8 : camera::PixelFormat::Mono8;
  if (!o.pixel_format.empty()) format = *camera::pixel_format_from_string(o.pixel_format);
  server->base.camera = cam;
  server->base.format = format;
  server->base.seed = o.seed;
  server->base.noise_sigma = o.noise;
  if (auto v = server->base.validate(); !v.ok()) usage_error(v.message);
  server->board.pattern = parse_pattern(o.pattern, o.square);
  if (!o.board_pose.empty()) {
    double x = 0, y = 0, a = 0;
    if (std::sscanf(o.board_pose.c_str(), "%lf,%lf,%lf", &x, &y, &a) != 3)
      usage_error(fmt::format("--board-pose: expected X,Y,ANGLE_DEG, got '{}'", o.board_pose));
    server->board.pose = {x, y, a * std::numbers::pi / 180.0};
  } else {
    // Centred in the view, x along the image's u axis.
    const auto& p = server->board.pattern;
    const camera::BeltPoint centre = cam.center;
    server->board.pose = {centre.x - 0.5 * (p.corners_x() - 1) * p.square, centre.y + 0.5 * (p.corners_y() - 1) * p.square, cam.yaw};
  }
  if (!o.truth.empty()) {
    server->truth = std::fopen(o.truth.c_str(), "w");
    if (server->truth == nullptr) usage_error(fmt::format("--truth: cannot write '{}'", o.truth));
  }

  nlohmann::ordered_json start;
  start["width"] = cam.width;
  start["height"] = cam.height;
  start["pixel_format"] = std::string(camera::to_string(format));
  start["fps"] = cam.frame_rate;
  start["exposure_us"] = cam.exposure * 1e6;
  start["mm_per_px"] = cam.mm_per_px;
  start["view_center_belt_mm"] = {cam.center.x, cam.center.y};
  start["belt_speed_mm_s"] = c.conveyor.speed;
  start["counts_per_mm"] = o.counts_per_mm;
  start["seed"] = o.seed;
  start["stream"] = o.stream;
  start["rate_per_min"] = o.rate;
  start["checkerboard"] = o.checkerboard;
  if (o.checkerboard)
    start["board_pose"] = {{"x_mm", server->board.pose.x}, {"y_mm", server->board.pose.y},
                           {"angle_deg", server->board.pose.angle * 180.0 / std::numbers::pi},
                           {"cols", server->board.pattern.cols}, {"rows", server->board.pattern.rows},
                           {"square_mm", server->board.pattern.square}};
  start["truth"] = o.truth.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(o.truth);

  if (!o.snapshot.empty()) {
    camera::Image img = camera::Image::zeros(cam.width, cam.height, format);
    auto j = server->render(o.time, cam.exposure, 0, img.mutable_view());
    if (auto v = vision::save_image(o.snapshot, img.view()); !v.ok()) usage_error("--snapshot: " + v.message);
    if (server->truth != nullptr) {
      nlohmann::ordered_json line;
      line["frame_id"] = 0;
      line["seq"] = 0;
      for (auto it = j.begin(); it != j.end(); ++it) line[it.key()] = it.value();
      std::fputs((line.dump() + "\n").c_str(), server->truth);
      std::fclose(server->truth);
    }
    start["snapshot"] = o.snapshot;
    start["time"] = o.time;
    fmt::print("{}\n", start.dump());
    return 0;
  }

  if (o.serial.empty() || o.serial.size() >= 16) usage_error("--serial: must have 1 to 15 characters");
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGPIPE, SIG_IGN);
  server->t0_ns = realtime_ns() - static_cast<std::int64_t>(0);
  ArvGvFakeCamera* gv = arv_gv_fake_camera_new(o.listen.c_str(), o.serial.c_str());
  if (gv == nullptr || !arv_gv_fake_camera_is_running(gv)) {
    fmt::print(stderr, "error: --listen: cannot serve a GigE Vision camera on '{}' (not a local interface, or "
                       "another camera already uses its port 3956)\n", o.listen);
    if (gv) g_object_unref(gv);
    return 1;
  }
  ArvFakeCamera* fake = arv_gv_fake_camera_get_fake_camera(gv);
  const int bpp = camera::bytes_per_pixel(format);
  (void)bpp;
  arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_SENSOR_WIDTH, static_cast<guint32>(std::max(cam.width, 2048)));
  arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_SENSOR_HEIGHT, static_cast<guint32>(std::max(cam.height, 2048)));
  arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_WIDTH, static_cast<guint32>(cam.width));
  arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_HEIGHT, static_cast<guint32>(cam.height));
  const ArvPixelFormat pf = format == camera::PixelFormat::Rgb8    ? ARV_PIXEL_FORMAT_RGB_8_PACKED
                            : format == camera::PixelFormat::Mono16 ? ARV_PIXEL_FORMAT_MONO_16
                                                                    : ARV_PIXEL_FORMAT_MONO_8;
  arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_PIXEL_FORMAT, pf);
  arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_ACQUISITION_FRAME_PERIOD_US,
                                 static_cast<guint32>(std::lround(1e6 / cam.frame_rate)));
  arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_EXPOSURE_TIME_US,
                                 static_cast<guint32>(std::lround(cam.exposure * 1e6)));
  // Build the renderer before the first frame (the belt texture takes a moment).
  (void)server->renderer(cam.width, cam.height, format);
  arv_fake_camera_set_fill_pattern(fake, fill_pattern, server.get());
  g_server = server.get();

  start["serial"] = o.serial;
  start["device_id"] = "Aravis-Fake-" + o.serial;
  start["address"] = o.listen;
  start["gvcp_port"] = 3956;
  start["t0_ns"] = server->t0_ns;
  start["time_offset_s"] = o.time_offset;
  start["pid"] = static_cast<long>(getpid());
  fmt::print("{}\n", start.dump());
  std::fflush(stdout);

  const auto begin = std::chrono::steady_clock::now();
  while (!g_stop) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (o.duration > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count() >= o.duration)
      break;
  }
  arv_fake_camera_set_fill_pattern(fake, nullptr, nullptr);
  g_object_unref(gv);
  if (server->truth != nullptr) std::fclose(server->truth);
  fmt::print(stderr, "{}\n", nlohmann::ordered_json{{"frames_served", server->frames.load()}}.dump());
  return 0;
}
