// DetectionsSession over loopback TCP: lines split into random pieces and coalesced, malformed
// lines counted and reported with their reasons while the stream goes on, a half line dropped at
// a reconnect.
#include <gtest/gtest.h>

#include <random>

#include "DetectionsSession.h"
#include "link_test_support.h"

namespace pickline::comms {
namespace {

using pickline::testing::LoopbackPeer;
using pickline::testing::waitFor;

DetectionsSessionConfig configFor(quint16 port) {
  DetectionsSessionConfig c;
  c.link.port = port;
  c.link.backoff.initial_delay = 0.05;
  return c;
}

struct Events : QObject {
  std::vector<DetectionSample> detections;
  std::vector<link::DetectionFault> faults;
  void attach(DetectionsSession& s) {
    connect(&s, &DetectionsSession::detectionReceived, this,
            [this](const DetectionSample& d) { detections.push_back(d); });
    connect(&s, &DetectionsSession::malformedLine, this,
            [this](const link::DetectionFault& f) { faults.push_back(f); });
  }
};

TEST(DetectionsSession, SplitCoalescedAndMalformedLines) {
  LoopbackPeer camera;
  LinkManager manager;
  DetectionsSession session(manager, configFor(camera.port()));
  Events ev;
  ev.attach(session);
  session.connectSession();
  ASSERT_TRUE(waitFor([&] { return camera.clients() == 1; }));
  QByteArray stream = "id,kind,x_mm,y_mm,angle_deg,encoder_count\r\n";
  std::vector<link::Detection> sent;
  std::mt19937 rng(9);
  for (int i = 0; i < 200; ++i) {
    link::Detection d{static_cast<std::uint64_t>(i),
                      i % 2 ? "red_square" : "white_round",
                      -800.0 + i,
                      400.0 - 0.5 * i,
                      0.25,
                      4294960000LL + 100 * i};
    sent.push_back(d);
    stream += QByteArray::fromStdString(link::format_detection_line(d));
    if (i % 50 == 7) stream += "7,white_round,oops,400,0,12\n";  // x is not a number
    if (i % 50 == 20) stream += "this is not a detection\r\n";
  }
  camera.sendSplit(stream.left(stream.size() / 2), rng, 40);
  camera.send(stream.mid(stream.size() / 2));
  ASSERT_TRUE(waitFor([&] { return ev.detections.size() == sent.size(); }));
  for (std::size_t i = 0; i < sent.size(); ++i) {
    EXPECT_EQ(ev.detections[i].detection.id, sent[i].id);
    EXPECT_EQ(ev.detections[i].detection.kind, sent[i].kind);
    EXPECT_DOUBLE_EQ(ev.detections[i].detection.x, sent[i].x);
    EXPECT_EQ(ev.detections[i].detection.encoder_count, sent[i].encoder_count);
    EXPECT_GT(ev.detections[i].receivedNs, 0);
  }
  ASSERT_EQ(ev.faults.size(), 8u);
  EXPECT_EQ(ev.faults[0].error, link::DetectionError::BadNumber);
  EXPECT_EQ(ev.faults[0].field, "x_mm");
  EXPECT_EQ(ev.faults[1].error, link::DetectionError::FieldCount);
  const auto& st = session.stats();
  EXPECT_EQ(st.detections, 200u);
  EXPECT_EQ(st.malformed, 8u);
  EXPECT_EQ(st.headers, 1u);
  EXPECT_EQ(st.by_error[static_cast<std::size_t>(link::DetectionError::BadNumber)], 4u);
}

TEST(DetectionsSession, HalfLineIsDroppedAtReconnectAndCountersContinue) {
  LoopbackPeer camera;
  LinkManager manager;
  DetectionsSession session(manager, configFor(camera.port()));
  Events ev;
  ev.attach(session);
  session.connectSession();
  ASSERT_TRUE(waitFor([&] { return camera.clients() == 1; }));
  camera.send("1,a,1,2,3,4\n2,a,1,");  // the second line is cut by the disconnect
  ASSERT_TRUE(waitFor([&] { return ev.detections.size() == 1; }));
  camera.closeClients();
  ASSERT_TRUE(waitFor([&] { return camera.clients() == 1 && camera.accepted() == 2; }, 3000));
  camera.send("3,a,5,6,7,8\n");
  ASSERT_TRUE(waitFor([&] { return ev.detections.size() == 2; }));
  EXPECT_EQ(ev.detections[1].detection.id, 3u);  // "2,a,1,3,a,5,6,7,8" was not glued together
  EXPECT_TRUE(ev.faults.empty());
  EXPECT_EQ(session.stats().detections, 2u);
}

}  // namespace
}  // namespace pickline::comms
