// ReplayLink and ReplayPlayer: a recording played through the real DetectionsSession built on a
// LinkManager whose link factory is the player's (the session cannot tell it from TCP). Pacing,
// speed changes, pause and seek are checked against a test clock (no timing of the machine).
#include <gtest/gtest.h>

#include "DetectionsSession.h"
#include "ReplayLink.h"
#include "pickline/link/detections.hpp"

namespace pickline::comms {
namespace {

using record::Record;
using record::RecordType;

constexpr qint64 kMs = 1'000'000;

// Detections 0..9, one every 10 ms from t = 10 ms, each line split over two chunks (the second
// half 1 ms later), after the link came up at t = 1 ms.
record::Recording detectionsRecording(const std::string& linkName) {
  record::Recording rec;
  Record n;
  n.type = RecordType::LinkName;
  n.data = linkName;
  rec.records.push_back(n);
  Record s;
  s.type = RecordType::State;
  s.time_ns = 1 * kMs;
  s.value = static_cast<std::uint8_t>(LinkState::Connected);
  rec.records.push_back(s);
  Record up;
  up.type = RecordType::Signal;
  up.time_ns = 1 * kMs;
  up.value = 1;
  rec.records.push_back(up);
  for (int i = 0; i < 10; ++i) {
    const link::Detection d{static_cast<std::uint64_t>(i), "white_round", 100.0 + i, 5.0, 0.0, 1000 + i};
    const std::string line = link::format_detection_line(d);
    Record a;
    a.type = RecordType::Received;
    a.time_ns = (10 + 10 * i) * kMs;
    a.data = line.substr(0, 5);
    rec.records.push_back(a);
    Record b = a;
    b.time_ns += kMs;
    b.data = line.substr(5);
    rec.records.push_back(b);
    Record c;  // clock reads and sent bytes are not traffic for the player
    c.type = RecordType::Clock;
    c.time_ns = b.time_ns;
    rec.records.push_back(c);
  }
  return rec;
}

struct Seen : QObject {
  std::vector<DetectionSample> detections;
};

TEST(ReplayPlayer, PlaysThroughTheSessionPacedBySpeedPausesAndSeeks) {
  ReplayPlayer player;
  qint64 wall = 5'000 * kMs;
  player.setWallClock([&] { return wall; });
  DetectionsSessionConfig config;
  player.setRecording(detectionsRecording(config.link.name.toStdString()));
  EXPECT_EQ(player.startNs(), 1 * kMs);
  EXPECT_EQ(player.endNs(), 101 * kMs);
  LinkManager manager;
  manager.setLinkFactory(player.linkFactory());
  DetectionsSession session(manager, config);
  ASSERT_NE(dynamic_cast<ReplayLink*>(session.link()), nullptr);
  Seen seen;
  QObject::connect(&session, &DetectionsSession::detectionReceived, &seen,
                   [&](const DetectionSample& d) { seen.detections.push_back(d); });
  session.connectSession();

  player.play();
  EXPECT_EQ(player.state(), ReplayState::Playing);
  wall += 34 * kMs;  // recorded 1 ms + 34 ms = 35 ms: detections 0, 1, 2 complete (11, 21, 31 ms)
  player.pump();
  ASSERT_EQ(seen.detections.size(), 3u);
  EXPECT_TRUE(session.link()->isConnected());
  EXPECT_EQ(seen.detections[2].detection.id, 2u);
  EXPECT_EQ(seen.detections[2].receivedNs, 31 * kMs);  // the recorded stamp, not the replay's clock
  EXPECT_EQ(player.positionNs(), 31 * kMs);

  // 10x from here: 1 ms of wall time is 10 ms of recording (no jump at the change).
  EXPECT_TRUE(player.setSpeed(10.0));
  wall += 1 * kMs;  // recorded 35 + 10 = 45 ms: detection 3 (41 ms)
  player.pump();
  EXPECT_EQ(seen.detections.size(), 4u);
  EXPECT_FALSE(player.setSpeed(0.05));
  EXPECT_FALSE(player.setSpeed(60.0));
  EXPECT_DOUBLE_EQ(player.speed(), 10.0);

  player.pause();
  wall += 10'000 * kMs;
  player.pump();
  EXPECT_EQ(seen.detections.size(), 4u);  // paused: nothing more

  // Back to the start: the session resyncs (a drop and a reconnect) and sees them all again.
  player.seek(0);
  EXPECT_TRUE(session.link()->isConnected() == false);  // at t = 0 the recorded link was not up yet
  player.play();
  wall += 10 * kMs;  // 100 ms of recording at 10x -> up to 100 ms: detections 0..8
  player.pump();
  EXPECT_EQ(seen.detections.size(), 4u + 9u);
  wall += 1 * kMs;
  player.pump();
  EXPECT_EQ(seen.detections.size(), 4u + 10u);
  EXPECT_EQ(player.state(), ReplayState::Finished);
  for (std::size_t i = 0; i < 10; ++i) EXPECT_EQ(seen.detections[4 + i].detection.id, i);
}

TEST(ReplayLink, WritesGoNowhereButAreKeptAndRecordedStampsAreDelivered) {
  ReplayLink link(QStringLiteral("x"));
  link.connectLink();
  std::vector<LinkChunk> chunks;
  QObject::connect(&link, &LinkInterface::bytesReceived, &link, [&](const LinkChunk& c) { chunks.push_back(c); });
  link.replayState(LinkState::Connected);
  link.writeBytes("MovJ(1,2,3,4)");
  link.replayChunk("0,{},MovJ(1,2,3,4);", 123, 100);
  ASSERT_EQ(link.written().size(), 1);
  EXPECT_EQ(link.written()[0], "MovJ(1,2,3,4)");
  ASSERT_EQ(chunks.size(), 1u);
  EXPECT_EQ(chunks[0].receivedNs, 123);
  EXPECT_EQ(chunks[0].requestNs, 100);
  EXPECT_EQ(chunks[0].sequence, 1u);
  link.replayState(LinkState::Disconnected);
  link.writeBytes("more");
  EXPECT_EQ(link.written().size(), 1);  // not connected: refused like a live link
  EXPECT_EQ(link.statistics().writesRejected, 1u);
}

}  // namespace
}  // namespace pickline::comms
