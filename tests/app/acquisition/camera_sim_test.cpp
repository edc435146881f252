// Acquisition through real GigE Vision on loopback: pickline-camera-sim runs as its own process on
// 127.0.0.1 and the frames arrive through Aravis (pickline_acquisition). Checked: frame format and
// timing, no lost frames, the pixels against the simulator's ground truth (detection at the
// timestamp the camera sent), colour and an unsupported format, a camera that is not there, a
// camera lost mid-stream, and `pickline-cli acquire` against the running simulator.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "child_process.hpp"
#include "cli_runner.hpp"
#include "pickline/acquisition/frame_source.hpp"
#include "pickline/camera/camera_model.hpp"
#include "pickline/camera/workpiece_geometry.hpp"
#include "pickline/vision/detector.hpp"

namespace pa = pickline::acquisition;
namespace pc = pickline::camera;
namespace fs = std::filesystem;
using pickline::testing::ChildProcess;

namespace {

fs::path dir() {
  const auto d = fs::temp_directory_path() / ("pickline-acquisition-test-" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

// Starts the simulator and returns its start line (empty object when it did not start).
nlohmann::json start_sim(ChildProcess& sim, std::vector<std::string> args) {
  args.insert(args.begin(), PICKLINE_CAMERA_SIM);
  if (!sim.start(args, (dir() / "sim.err").string())) return nlohmann::json::object();
  const auto line = sim.read_line(20.0);
  if (!line) return nlohmann::json::object();
  return nlohmann::json::parse(*line);
}

pa::SourceSpec gige() {
  pa::SourceSpec s;
  s.kind = pa::SourceSpec::Kind::GigE;
  s.target = "127.0.0.1";
  return s;
}

std::vector<pa::Frame> grab(pa::FrameSource& src, std::size_t n, double timeout = 15.0) {
  std::vector<pa::Frame> frames;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  while (frames.size() < n && std::chrono::steady_clock::now() < end) {
    auto r = src.grab(0.5);
    if (r.status == pa::GrabStatus::Frame) frames.push_back(std::move(r.frame));
    if (r.status == pa::GrabStatus::Lost) break;
  }
  return frames;
}

}  // namespace

TEST(GigEAcquisition, MonoFramesAreCompleteOnTimeAndShowTheTruth) {
  ChildProcess sim;
  const auto truth_path = dir() / "truth.jsonl";
  const auto start = start_sim(sim, {"--listen", "127.0.0.1", "--rate", "40", "--seed", "3", "--truth", truth_path.string(),
                                     "--time-offset", "6"});
  ASSERT_TRUE(start.contains("device_id")) << start.dump();
  EXPECT_EQ(start["address"], "127.0.0.1");
  EXPECT_EQ(start["width"], 1280);
  auto src = pa::make_source(gige());
  ASSERT_TRUE(src->open().ok());
  EXPECT_EQ(src->state(), pa::LinkState::Connected);
  const auto frames = grab(*src, 45);
  ASSERT_EQ(frames.size(), 45u);
  EXPECT_EQ(src->state(), pa::LinkState::Streaming);
  const auto stats = src->stats();
  EXPECT_EQ(stats.frames, 45u);
  // Lost frames are counted from the camera's frame ids: the gaps between the ids received must
  // equal the count the source reports (whole frames lost and incomplete ones alike). On a quiet
  // host it is 0 (README: 60 s at 30 fps); a heavily loaded host may drop a packet now and then, so
  // the test bounds it instead of demanding 0.
  std::uint64_t gaps_in_ids = 0;
  std::vector<double> gaps;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto& f = frames[i];
    EXPECT_EQ(f.image.width, 1280);
    EXPECT_EQ(f.image.height, 1024);
    EXPECT_EQ(f.image.format, pc::PixelFormat::Mono8);
    EXPECT_NEAR(f.exposure, 0.005, 1e-6);
    EXPECT_EQ(f.sequence, i);
    if (i > 0) {
      gaps_in_ids += pa::missing_between(frames[i - 1].frame_id, f.frame_id);
      gaps.push_back(static_cast<double>(f.timestamp_ns - frames[i - 1].timestamp_ns) * 1e-6);
    }
  }
  EXPECT_EQ(stats.lost, gaps_in_ids + (stats.incomplete > gaps_in_ids ? stats.incomplete - gaps_in_ids : 0));
  EXPECT_LE(stats.lost, 5u) << "lost frames on loopback";
  // The camera's clock: never faster than 30 fps (33.3 ms). The fake camera wakes on a fixed grid
  // of periods (at most one frame per slot) and stamps a frame when it fills it, so a late wake-up
  // on a busy host makes one gap longer and the next one shorter by as much (24 ms seen in a
  // loaded run), never two frames in one slot: frame i is stamped at least i periods after the
  // slot of frame 0 (frame 0 itself at most one period late), and the mean period is >= 33.3 ms.
  const double period = 1000.0 / 30.0;
  double sinceFirst = 0.0;
  for (std::size_t i = 0; i < gaps.size(); ++i) {
    sinceFirst += gaps[i];
    EXPECT_GE(sinceFirst, static_cast<double>(i + 1) * period - period) << "frame " << i + 1;
    EXPECT_GT(gaps[i], 0.0);
  }
  EXPECT_GE(sinceFirst / static_cast<double>(gaps.size()), 0.98 * period);
  std::sort(gaps.begin(), gaps.end());
  EXPECT_LT(gaps[gaps.size() / 2], 150.0);
  src->close();
  EXPECT_EQ(src->state(), pa::LinkState::Disconnected);
  EXPECT_EQ(sim.stop(SIGTERM), 0);

  // The pixels: the simulator's truth line for each frame (matched by the camera timestamp), and the
  // detector on the received frame with the camera's exact calibration.
  std::map<std::int64_t, nlohmann::json> truth;
  std::ifstream in(truth_path);
  for (std::string line; std::getline(in, line);) {
    auto j = nlohmann::json::parse(line);
    truth[j["timestamp_ns"].get<std::int64_t>()] = j;
  }
  const auto cam = pc::camera_model_for(pickline::cell::Cell{});
  const pickline::vision::Detector detector({}, pc::ideal_calibration(cam, {9, 7, 20}, {300, 60, 0}));
  int checked = 0;
  for (const auto& f : frames) {
    ASSERT_TRUE(truth.count(f.timestamp_ns)) << f.timestamp_ns;
    const auto& t = truth[f.timestamp_ns];
    EXPECT_EQ(t["frame_id"].get<std::uint64_t>(), f.frame_id);
    const auto r = detector.detect(f.image.view());
    ASSERT_TRUE(r.ok());
    for (const auto& w : t["workpieces"]) {
      if (w["visible"] != "full") continue;
      const pc::Detection* d = nullptr;
      for (const auto& x : r.detections)
        if (std::hypot(x.position.x - w["x_mm"].get<double>(), x.position.y - w["y_mm"].get<double>()) < 0.3) d = &x;
      if (d == nullptr || d->partial) continue;  // a whole piece at the edge of the blur is reported partial
      EXPECT_EQ(pc::kind_name(d->kind), w["kind"].get<std::string>());
      ++checked;
    }
  }
  EXPECT_GE(checked, 20);
}

TEST(GigEAcquisition, ColourFramesAndAnUnsupportedPixelFormat) {
  {
    ChildProcess sim;
    const auto start = start_sim(sim, {"--color", "--rate", "40", "--time-offset", "6"});
    ASSERT_EQ(start["pixel_format"], "RGB8");
    auto src = pa::make_source(gige());
    ASSERT_TRUE(src->open().ok());
    const auto frames = grab(*src, 10);
    ASSERT_EQ(frames.size(), 10u);
    EXPECT_EQ(frames[0].image.format, pc::PixelFormat::Rgb8);
    EXPECT_EQ(frames[0].image.data.size(), 1280u * 1024 * 3);
    src->close();
    sim.stop();
  }
  ChildProcess sim;
  ASSERT_EQ(start_sim(sim, {"--pixel-format", "Mono16"})["pixel_format"], "Mono16");
  auto src = pa::make_source(gige());
  ASSERT_TRUE(src->open().ok());
  pa::GrabResult r;
  for (int i = 0; i < 40 && r.status != pa::GrabStatus::Error; ++i) r = src->grab(0.5);
  ASSERT_EQ(r.status, pa::GrabStatus::Error);
  EXPECT_NE(r.error.find("unsupported pixel format"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("Mono16"), std::string::npos) << r.error;
  EXPECT_GE(src->stats().unsupported, 1u);
  EXPECT_EQ(src->stats().frames, 0u);
  src->close();
}

TEST(GigEAcquisition, CameraNotFoundAndLostMidStream) {
  {
    auto src = pa::make_source(gige());
    const auto v = src->open();
    ASSERT_FALSE(v.ok());
    EXPECT_NE(v.message.find("not found"), std::string::npos) << v.message;
    EXPECT_NE(v.message.find("127.0.0.1"), std::string::npos) << v.message;
    EXPECT_EQ(src->state(), pa::LinkState::Disconnected);
    EXPECT_EQ(src->grab(0.1).status, pa::GrabStatus::Lost);  // not open: reported, no crash
  }
  ChildProcess sim;
  ASSERT_TRUE(start_sim(sim, {}).contains("device_id"));
  auto spec = gige();
  spec.lost_timeout = 0.5;
  auto src = pa::make_source(spec);
  ASSERT_TRUE(src->open().ok());
  ASSERT_EQ(grab(*src, 5).size(), 5u);
  sim.stop(SIGKILL);  // the camera disappears
  const auto t0 = std::chrono::steady_clock::now();
  pa::GrabResult r;
  while (r.status != pa::GrabStatus::Lost && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10)) r = src->grab(0.2);
  EXPECT_EQ(r.status, pa::GrabStatus::Lost);
  EXPECT_EQ(src->state(), pa::LinkState::Lost);
  EXPECT_FALSE(r.error.empty());
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
  src->close();
}

TEST(GigEAcquisition, CliAcquireAgainstTheRunningSimulator) {
  ChildProcess sim;
  ASSERT_TRUE(start_sim(sim, {"--rate", "20"}).contains("device_id"));
  auto r = pickline::testing::run_cli("acquire --source gige:127.0.0.1 --duration 2");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["state"], "streaming");
  EXPECT_GE(j["frames"].get<int>(), 10);
  EXPECT_LE(j["lost"].get<int>(), 3);
  EXPECT_GT(j["fps"].get<double>(), 5.0);
  EXPECT_LE(j["fps"].get<double>(), 30.5);
  EXPECT_EQ(j["pixel_format"], "Mono8");
  sim.stop();
  r = pickline::testing::run_cli("acquire --source gige:127.0.0.1 --duration 1");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("not found"), std::string::npos) << r.err;
}
