// The camera as the live cell's detections source, all real parts: pickline-camera-sim serves the
// belt over GigE Vision on 127.0.0.1, `pickline-cli track --serve` acquires (Aravis), detects,
// tracks and serves the detection lines on TCP like a smart camera, and the workbench's
// DetectionsSession (app/link) connects to it and decodes them. Checked against the simulator's
// ground truth: every detection is a real workpiece of the right kind at its exposure position,
// each workpiece is reported once, and every workpiece seen whole for long enough is reported.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <QCoreApplication>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "DetectionsSession.h"
#include "child_process.hpp"
#include "link_test_support.h"
#include "pickline/camera/calibration_json.hpp"
#include "pickline/camera/camera_model.hpp"

namespace pickline::comms {
namespace {

namespace fs = std::filesystem;
using pickline::testing::ChildProcess;
using pickline::testing::waitFor;

fs::path dir() {
  const auto d = fs::temp_directory_path() / ("pickline-live-vision-test-" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

// A port nobody listens on right now (bound and released; the race is harmless on loopback).
int free_port() {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  ::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(s);
  return ntohs(a.sin_port);
}

// j[key] as a number; a missing or non-number member fails the test with the object shown.
double num(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_number()) {
    ADD_FAILURE() << "member '" << key << "' is not a number in " << j.dump();
    return 0.0;
  }
  return j[key].get<double>();
}

TEST(LiveVisionSource, DetectionsSessionReceivesEachWorkpieceOnceFromTheCamera) {
  const auto truth_path = dir() / "truth.jsonl";
  ChildProcess sim;
  ASSERT_TRUE(sim.start({PICKLINE_CAMERA_SIM, "--listen", "127.0.0.1", "--rate", "60", "--seed", "11", "--truth",
                         truth_path.string(), "--time-offset", "6"},
                        (dir() / "sim.err").string()));
  const auto start_line = sim.read_line(20.0);
  ASSERT_TRUE(start_line.has_value());
  const auto start = nlohmann::json::parse(*start_line);
  ASSERT_TRUE(start.contains("t0_ns")) << start.dump();

  // The camera's calibration: its exact model (the calibration itself is tested elsewhere).
  const auto cam = camera::camera_model_for(cell::Cell{});
  const auto cal_path = dir() / "cal.json";
  ASSERT_TRUE(camera::save_calibration_file(camera::ideal_calibration(cam, {9, 7, 20}, {300, 60, 0}), cal_path).ok());

  const int port = free_port();
  LinkManager manager;
  DetectionsSessionConfig config;
  config.link.host = QStringLiteral("127.0.0.1");
  config.link.port = static_cast<quint16>(port);
  config.link.backoff.initial_delay = 0.05;
  config.link.backoff.max_delay = 0.2;
  DetectionsSession session(manager, config);
  std::vector<DetectionSample> received;
  std::vector<link::DetectionFault> faults;
  QObject::connect(&session, &DetectionsSession::detectionReceived, [&](const DetectionSample& s) { received.push_back(s); });
  QObject::connect(&session, &DetectionsSession::malformedLine, [&](const link::DetectionFault& f) { faults.push_back(f); });
  session.connectSession();

  ChildProcess track;
  ASSERT_TRUE(track.start({PICKLINE_CLI, "track", "--source", "gige:127.0.0.1", "--calib", cal_path.string(), "--duration",
                           "10", "--t0-ns", std::to_string(static_cast<long long>(num(start, "t0_ns"))), "--time-offset", "6",
                           "--counts-per-mm", std::to_string(num(start, "counts_per_mm")), "--belt-speed",
                           std::to_string(num(start, "belt_speed_mm_s")), "--serve",
                           "127.0.0.1:" + std::to_string(port), "--wait-client", "20"},
                          (dir() / "track.err").string()));
  // The session keeps reconnecting until the camera's port is up; the track command waits for it.
  std::optional<int> status;
  ASSERT_TRUE(waitFor([&] { return (status = track.wait(0.02)).has_value(); }, 60000)) << "track did not finish";
  EXPECT_EQ(*status, 0);
  // Lines in flight when the process ended.
  pickline::testing::pump(300);
  // What the track command printed on stdout is what the session received.
  std::vector<std::string> printed;
  while (auto line = track.read_line(0.5)) printed.push_back(*line);
  EXPECT_EQ(sim.stop(SIGTERM), 0);
  session.disconnectSession();

  std::ifstream err_in(dir() / "track.err");
  std::string err_line, last_err;
  while (std::getline(err_in, err_line)) last_err = err_line;
  const auto summary = nlohmann::json::parse(last_err);
  EXPECT_EQ(summary["connections"], 1) << last_err;
  EXPECT_EQ(summary["clients_dropped"], 0) << last_err;
  // 10 s at 30 fps; a loaded host renders fewer (the simulator renders each frame when it is sent),
  // which the tracker handles: the belt model gives every frame its encoder count.
  EXPECT_GE(num(summary, "frames"), 15) << last_err;

  EXPECT_TRUE(faults.empty());
  ASSERT_EQ(received.size(), printed.size());
  ASSERT_GE(received.size(), 3u) << "rate 60/min over 10 s";

  // Truth per latched encoder count (one line per frame the simulator sent).
  std::map<long long, nlohmann::json> truth_by_count;
  std::map<long long, int> whole_frames;  // truth id -> frames in which it was wholly visible
  std::ifstream in(truth_path);
  // Only the frames the track command processed (the simulator goes on until it is stopped).
  const auto first = static_cast<long long>(num(summary, "first_encoder_count"));
  const auto last = static_cast<long long>(num(summary, "last_encoder_count"));
  for (std::string line; std::getline(in, line);) {
    auto j = nlohmann::json::parse(line);
    const auto c = static_cast<long long>(num(j, "encoder_count"));
    if (c < first || c > last) continue;
    for (const auto& w : j["workpieces"])
      if (w["visible"] == "full") ++whole_frames[static_cast<long long>(num(w, "id"))];
    const auto count = static_cast<long long>(num(j, "encoder_count"));
    truth_by_count[count] = std::move(j);
  }
  std::set<long long> reported_truth, ids;
  for (const auto& s : received) {
    const auto& d = s.detection;
    EXPECT_TRUE(ids.insert(static_cast<long long>(d.id)).second) << "duplicate id " << d.id;
    ASSERT_TRUE(truth_by_count.count(d.encoder_count)) << "no frame latched count " << d.encoder_count;
    bool matched = false;
    for (const auto& w : truth_by_count[d.encoder_count]["workpieces"]) {
      if (std::hypot(num(w, "x_mm") - d.x, num(w, "y_mm") - d.y) > 0.5) continue;
      EXPECT_EQ(w["kind"].get<std::string>(), d.kind) << "detection " << d.id;
      EXPECT_TRUE(reported_truth.insert(static_cast<long long>(num(w, "id"))).second) << "workpiece " << w["id"] << " reported twice";
      matched = true;
    }
    EXPECT_TRUE(matched) << "detection " << d.id << " at " << d.x << ", " << d.y << " is no workpiece";
  }
  // A workpiece wholly in view for 10 of the frames the camera sent while the track command ran
  // must have been reported (tracks still open at the end are reported by Tracker::finish()).
  for (const auto& [id, n] : whole_frames) {
    if (n >= 10) EXPECT_TRUE(reported_truth.count(id)) << "workpiece " << id << " seen whole in " << n << " frames, never reported";
  }
}

}  // namespace
}  // namespace pickline::comms
