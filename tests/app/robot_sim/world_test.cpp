// pickline-robot-sim: the workpiece stream (the line simulation's), the detection lines (parsed
// with the core codec, checked against the camera geometry by hand and against the simulator's
// log), and the pick judge (held, placed, missed with the distance).
#include <gtest/gtest.h>

#include <map>

#include "pickline/cell/cell.hpp"
#include "pickline/link/detections.hpp"
#include "pickline/sim/workpiece_stream.hpp"
#include "robot_sim_harness.h"

using namespace pickline;
using namespace pickline::testing;

namespace {

//! Collects detection lines with the core decoder.
struct DetectionReader {
  explicit DetectionReader(int port) : client(port) {}
  void readFor(double seconds) {
    const auto t0 = Clock::now();
    while (secondsSince(t0) < seconds) pump(10);
  }
  bool readUntil(std::size_t count, double timeoutS) {
    const auto t0 = Clock::now();
    while (detections.size() < count && secondsSince(t0) < timeoutS) pump(10);
    return detections.size() >= count;
  }
  void pump(int ms) {
    const std::string bytes = client.receive(ms);
    raw += bytes;
    if (!bytes.empty()) decoder.feed(bytes, detections, faults);
  }
  TcpClient client;
  link::DetectionStreamDecoder decoder;
  std::vector<link::Detection> detections;
  std::vector<link::DetectionFault> faults;
  std::string raw;
};

// Table 3 circumradii by hand: round 70 / 20 mm, cable 100 x 12, square 20, triangle 35 (R = s / sqrt 3).
double circumradius(const std::string& kind) {
  if (kind == "white_round") return 35.0;
  if (kind == "green_round") return 10.0;
  if (kind == "pcb_cable") return std::hypot(50.0, 6.0);
  if (kind == "red_square") return 10.0 * std::sqrt(2.0);
  if (kind == "blue_triangle") return 35.0 / std::sqrt(3.0);
  return -1.0;
}

// Waits until the simulated time reaches t (polling SimTime() on a dashboard connection).
double waitSimTime(TcpClient& dash, double t) {
  while (true) {
    const auto r = dash.request("SimTime()");
    const double now = std::stod(r.values);
    if (now >= t) return now;
    if (t - now > 0.05) std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>((t - now - 0.03) * 1000.0)));
  }
}

}  // namespace

TEST(Detections, LinesFollowTheCameraAndMatchTheLogAndTheSharedStream) {
  SimSession s({"--time-scale", "20", "--count", "12", "--rate", "60", "--seed", "7", "--stream-start", "enable"});
  DetectionReader det(s.sim.port("detections_port"));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // connected before the stream starts
  ASSERT_EQ(s.dash("EnableRobot()").error_id, 0);
  // 12 pieces a second apart, detected ~3 s after entering: about 15 simulated seconds (0.75 s wall).
  ASSERT_TRUE(det.readUntil(12, 5.0)) << det.detections.size();
  det.readFor(0.1);
  EXPECT_TRUE(det.faults.empty());
  ASSERT_EQ(det.detections.size(), 12u);
  s.sim.stop();
  // The log: one workpiece line per arrival, one detection line per line sent.
  std::map<std::uint64_t, json> pieces, logged;
  double streamStart = -1.0;
  for (const auto& j : s.sim.log()) {
    if (j.at("event") == "workpiece") pieces[j.at("id").get<std::uint64_t>()] = j;
    if (j.at("event") == "detection") logged[j.at("id").get<std::uint64_t>()] = j;
    if (j.at("event") == "stream_start") streamStart = j.at("t").get<double>();
  }
  ASSERT_GE(streamStart, 0.0);
  ASSERT_EQ(logged.size(), 12u);
  // The same workpieces as the line simulation for this seed (core/sim's generator).
  sim::StreamConfig stream;
  stream.rate = 60.0;
  const auto expected = sim::generate_workpieces(cell::default_cell(), stream, 12, 7);
  ASSERT_TRUE(expected.ok());
  for (const auto& d : det.detections) {
    ASSERT_TRUE(pieces.count(d.id) && logged.count(d.id)) << d.id;
    const json& w = pieces[d.id];
    const json& l = logged[d.id];
    const auto& e = expected.workpieces.at(d.id);
    EXPECT_EQ(d.kind, std::string(sim::shape_of(e.kind).name));
    EXPECT_NEAR(w.at("arrival_t").get<double>(), streamStart + e.arrival_time, 1e-9);
    EXPECT_NEAR(w.at("y").get<double>(), e.y, 1e-12);
    // The line as logged.
    EXPECT_EQ(link::format_detection_line(d), l.at("line").get<std::string>() + "\n");
    // Camera geometry by hand: belt frame origin at the entry (-1200, 400), field of view at belt
    // x in [300, 500]; reported at the first frame (30/s from the stream start) with the piece wholly inside.
    const double exposure = l.at("exposure_t").get<double>();
    const double arrival = w.at("arrival_t").get<double>();
    const double R = circumradius(d.kind);
    ASSERT_GT(R, 0.0) << d.kind;
    EXPECT_NEAR(d.x, 100.0 * (exposure - arrival), 1e-6);
    EXPECT_GE(d.x - R, 300.0 - 1e-6);
    EXPECT_LT(d.x - R, 300.0 + 100.0 / 30.0 + 1e-6) << "the first frame after it is wholly in view";
    EXPECT_LE(d.x + R, 500.0 + 1e-6);
    const double frames = (exposure - streamStart) * 30.0;
    EXPECT_NEAR(frames, std::round(frames), 1e-6) << "exposure on a frame";
    EXPECT_NEAR(l.at("t").get<double>(), exposure + 0.05, 1e-9) << "sent after the detection latency";
    EXPECT_NEAR(d.y, w.at("y").get<double>() - 400.0, 1e-6);
    EXPECT_NEAR(d.angle, w.at("orientation").get<double>(), 1e-6);
    EXPECT_EQ(d.encoder_count, std::llround(100.0 * 100.0 * exposure)) << "latched at exposure";
  }
}

TEST(Detections, ANegativeXBeltTurnsTheBeltFrame) {
  // Mirrored conveyor: entry at +1200, moving -x, camera at [700, 900].
  const std::string cell = writeCell([](json& c) {
    c["conveyor"]["direction"] = "-x";
    c["conveyor"]["entry_x"] = 1200.0;
    c["camera"]["fov_x_min"] = 700.0;
    c["camera"]["fov_x_max"] = 900.0;
  });
  SimSession s({"--time-scale", "20", "--count", "3", "--rate", "60", "--cell", cell, "--stream-start", "enable"});
  DetectionReader det(s.sim.port("detections_port"));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_EQ(s.dash("EnableRobot()").error_id, 0);
  ASSERT_TRUE(det.readUntil(3, 5.0));
  std::map<std::uint64_t, json> pieces;
  for (const auto& j : s.sim.events("workpiece")) pieces[j.at("id").get<std::uint64_t>()] = j;
  for (const auto& d : det.detections) {
    const json& w = pieces.at(d.id);
    EXPECT_GE(d.x - circumradius(d.kind), 300.0 - 1e-6) << "belt x runs downstream (towards -x)";
    EXPECT_NEAR(d.y, 400.0 - w.at("y").get<double>(), 1e-6) << "belt y = -(cell y - centre)";
    double expectedAngle = w.at("orientation").get<double>() - kPi;
    expectedAngle = std::remainder(expectedAngle, 2.0 * kPi);
    EXPECT_NEAR(std::remainder(d.angle - expectedAngle, 2.0 * kPi), 0.0, 1e-6);
  }
}

TEST(Picks, HeldPlacedAndMissedWithTheDistance) {
  // A camera close to the robot: entry -550, view [-500, -400]; green round sheets (R 10 mm).
  const std::string cell = writeCell([](json& c) {
    c["conveyor"]["entry_x"] = -550.0;
    c["camera"]["fov_x_min"] = -500.0;
    c["camera"]["fov_x_max"] = -400.0;
  });
  SimSession s({"--time-scale", "1", "--count", "2", "--rate", "20", "--kind", "green_round", "--cell", cell,
                "--stream-start", "enable"});
  DetectionReader det(s.sim.port("detections_port"));
  FeedbackReader fb(s.sim.port("feedback_port"));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_EQ(s.dash("EnableRobot()").error_id, 0);
  ASSERT_TRUE(det.readUntil(1, 5.0));
  const link::Detection d = det.detections[0];
  // Where and when the piece passes x = -300 (cell), from the line alone: exposure time from the
  // latched count (100 counts/mm at 100 mm/s), cell x at exposure = entry + belt x.
  const double tExposure = static_cast<double>(d.encoder_count) / 10000.0;
  const double yCell = 400.0 + d.y;
  const double xPick = -300.0;
  const double tPick = tExposure + (xPick - (-550.0 + d.x)) / 100.0;
  ASSERT_EQ(s.move("MovL(" + std::to_string(xPick) + "," + std::to_string(yCell) + ",0,0,User=1)").error_id, 0);
  ASSERT_EQ(s.sync().error_id, 0);
  const double sent = waitSimTime(s.dashboard, tPick);
  ASSERT_LT(sent - tPick, 0.01) << "late: the test could not keep up";
  ASSERT_EQ(s.dash("DO(1,1)").error_id, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(s.dash("DI(1)").values, "1") << "held: the vacuum sensor input";
  ASSERT_TRUE(fb.readUntil([](const link::FeedbackPacket& p) { return (p.digital_inputs & 1U) != 0; }, 2.0))
      << "DigitalInputs bit 0 in the feedback";
  EXPECT_TRUE(fb.packets.back().packet.digital_outputs & 1U);
  // Carry it to place point 0 and release (DO in queue order, after the move).
  ASSERT_EQ(s.move("Jump(-150,200,0,0,User=1)").error_id, 0);
  ASSERT_EQ(s.dash("DO(1,0)").error_id, 0);
  ASSERT_EQ(s.sync().error_id, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(s.dash("DI(1)").values, "0");
  const auto picks = s.sim.events("pick");
  ASSERT_EQ(picks.size(), 1u);
  EXPECT_EQ(picks[0].at("outcome"), "held");
  EXPECT_EQ(picks[0].at("id").get<std::uint64_t>(), d.id);
  EXPECT_LT(picks[0].at("distance").get<double>(), 1.0) << "timed within 10 ms";
  EXPECT_NEAR(picks[0].at("tool").at("x").get<double>(), xPick, 1e-6);
  const auto places = s.sim.events("place");
  ASSERT_EQ(places.size(), 1u);
  EXPECT_EQ(places[0].at("outcome"), "placed");
  EXPECT_EQ(places[0].at("place_index").get<int>(), 0);
  EXPECT_LT(places[0].at("distance").get<double>(), 1e-6);
  // The place move started after the DO on, and the DO off ran after the move ended (queue order).
  const auto dos = s.sim.events("do");
  ASSERT_EQ(dos.size(), 2u);
  const auto moves = s.sim.events("move_end");
  EXPECT_GE(dos[1].at("t").get<double>(), moves.back().at("t").get<double>());

  // The second piece: the tool waits 10 mm beside its path -> a miss with the distance.
  ASSERT_TRUE(det.readUntil(2, 8.0));
  const link::Detection d2 = det.detections[1];
  const double xPick2 = 100.0;  // further downstream: the robot was busy with the first piece
  const double t2 = static_cast<double>(d2.encoder_count) / 10000.0 + (xPick2 - (-550.0 + d2.x)) / 100.0;
  ASSERT_EQ(s.move("MovL(" + std::to_string(xPick2) + "," + std::to_string(400.0 + d2.y + 10.0) + ",0,0,User=1)").error_id, 0);
  ASSERT_EQ(s.sync().error_id, 0);
  const double sent2 = waitSimTime(s.dashboard, t2);
  ASSERT_LT(sent2 - t2, 0.01);
  ASSERT_EQ(s.dash("DO(1,1)").error_id, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(s.dash("DI(1)").values, "0");
  const auto picks2 = s.sim.events("pick");
  ASSERT_EQ(picks2.size(), 2u);
  EXPECT_EQ(picks2[1].at("outcome"), "miss");
  EXPECT_EQ(picks2[1].at("reason"), "too_far");
  EXPECT_EQ(picks2[1].at("id").get<std::uint64_t>(), d2.id);
  EXPECT_NEAR(picks2[1].at("distance").get<double>(), 10.0, 1.0);
  // Vacuum off and on again high above the belt: not at the surface.
  ASSERT_EQ(s.dash("DO(1,0)").error_id, 0);
  ASSERT_EQ(s.move("MovL(-300,300,50,0,User=1)").error_id, 0);
  ASSERT_EQ(s.dash("DO(1,1)").error_id, 0);
  ASSERT_EQ(s.sync().error_id, 0);
  ASSERT_TRUE(s.sim.waitLog([](const json& j) { return j.value("event", "") == "pick" && j.value("reason", "") == "not_at_surface"; }, 3.0));
  s.sim.stop();
  const auto summary = s.sim.events("summary");
  ASSERT_EQ(summary.size(), 1u);
  EXPECT_EQ(summary[0].at("generated").get<int>(), 2);
  EXPECT_EQ(summary[0].at("detected").get<int>(), 2);
  EXPECT_EQ(summary[0].at("picked").get<int>(), 1);
  EXPECT_EQ(summary[0].at("placed").get<int>(), 1);
  EXPECT_EQ(summary[0].at("missed_picks").get<int>(), 2);
}
