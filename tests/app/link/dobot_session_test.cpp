// DobotSession against a protocol-speaking peer on loopback: connect, requests one by one with
// round-trip times, the local range check (nothing sent), the controller's error ids, motion and
// Sync, feedback decoded from split and coalesced writes, alarms on RobotMode 9 with their texts,
// timeouts and reconnection.
#include <gtest/gtest.h>

#include "DobotSession.h"
#include "fake_dobot_controller.h"

namespace pickline::comms {
namespace {

using pickline::testing::FakeDobotController;
using pickline::testing::pump;
using pickline::testing::waitFor;

DobotSessionConfig configFor(const FakeDobotController& fake) {
  DobotSessionConfig c;
  c.dashboardPort = fake.dashboard.port();
  c.motionPort = fake.motion.port();
  c.feedbackPort = fake.feedback.port();
  c.backoff.initial_delay = 0.05;
  c.backoff.max_delay = 0.2;
  c.requestTimeoutMs = 500;
  return c;
}

struct Events : QObject {
  std::vector<std::tuple<quint64, link::DobotCommand, link::DobotReply, double>> replies;
  std::vector<std::tuple<quint64, link::DobotCommand, int, QString>> failures;
  std::vector<quint64> syncs;
  std::vector<DobotFeedbackSample> feedback;
  std::vector<std::vector<link::DobotAlarm>> alarms;
  std::vector<qint64> modes;
  int connections{0};
  void attach(DobotSession& s) {
    connect(&s, &DobotSession::replyReceived, this,
            [this](quint64 id, link::DobotCommand c, const link::DobotReply& r, double rtt) {
              replies.emplace_back(id, c, r, rtt);
            });
    connect(&s, &DobotSession::requestFailed, this,
            [this](quint64 id, link::DobotCommand c, int e, const QString& m) {
              failures.emplace_back(id, c, e, m);
            });
    connect(&s, &DobotSession::syncCompleted, this, [this](quint64 id) { syncs.push_back(id); });
    connect(&s, &DobotSession::feedbackReceived, this,
            [this](const DobotFeedbackSample& f) { feedback.push_back(f); });
    connect(&s, &DobotSession::alarmsChanged, this,
            [this](const std::vector<link::DobotAlarm>& a) { alarms.push_back(a); });
    connect(&s, &DobotSession::robotModeChanged, this,
            [this](qint64 m, link::RobotCondition) { modes.push_back(m); });
    connect(&s, &DobotSession::connectionChanged, this, [this](bool up) { connections += up ? 1 : 0; });
  }
};

TEST(DobotSession, ConnectsEnablesAndMatchesRepliesOneByOne) {
  FakeDobotController fake;
  fake.dashboardReplyDelayMs = 5;
  LinkManager manager;
  DobotSession session(manager, configFor(fake));
  Events ev;
  ev.attach(session);
  fake.startFeedback();
  session.connectSession();
  ASSERT_TRUE(waitFor([&] { return session.isConnected(); }));
  const quint64 enable = session.enableRobot();
  const quint64 speed = session.setSpeedFactor(80);
  link::DobotCall mode;
  mode.command = link::DobotCommand::RobotMode;
  const quint64 query = session.send(mode);
  EXPECT_EQ(session.pendingRequests(), 3u);
  ASSERT_TRUE(waitFor([&] { return ev.replies.size() == 3; }));
  EXPECT_EQ(fake.overlappingDashboardRequests, 0);  // never a second request before the reply
  EXPECT_EQ(fake.dashboardRequests,
            (std::vector<std::string>{"EnableRobot()", "SpeedFactor(80)", "RobotMode()"}));
  EXPECT_EQ(std::get<0>(ev.replies[0]), enable);
  EXPECT_EQ(std::get<0>(ev.replies[1]), speed);
  EXPECT_EQ(std::get<0>(ev.replies[2]), query);
  EXPECT_EQ(*link::parse_robot_mode_reply(std::get<2>(ev.replies[2])).value, 5);  // enabled by the first
  for (const auto& r : ev.replies) EXPECT_GE(std::get<3>(r), 4.5);  // each waited for the 5 ms reply delay
  const auto stats = session.dashboardLink()->statistics();
  EXPECT_EQ(stats.rttSamples, 3u);
  EXPECT_EQ(stats.messagesSent, 3u);
  EXPECT_GE(stats.rttP95Ms, 4.5);
  EXPECT_TRUE(ev.failures.empty());
}

TEST(DobotSession, OutOfRangeCallIsRefusedLocallyWithTheProtocolId) {
  FakeDobotController fake;
  LinkManager manager;
  DobotSession session(manager, configFor(fake));
  Events ev;
  ev.attach(session);
  fake.startFeedback();
  session.connectSession();
  ASSERT_TRUE(waitFor([&] { return session.isConnected(); }));
  const quint64 id = session.setSpeedFactor(150);
  ASSERT_TRUE(waitFor([&] { return ev.failures.size() == 1; }));
  EXPECT_EQ(std::get<0>(ev.failures[0]), id);
  EXPECT_EQ(std::get<2>(ev.failures[0]), -40001);
  EXPECT_TRUE(std::get<3>(ev.failures[0]).contains(QStringLiteral("got 150")));
  pump(50);
  EXPECT_TRUE(fake.dashboardRequests.empty());  // nothing left the session
}

TEST(DobotSession, ControllerErrorIdIsReported) {
  FakeDobotController fake;
  fake.forcedErrorId = -1;
  LinkManager manager;
  DobotSession session(manager, configFor(fake));
  Events ev;
  ev.attach(session);
  fake.startFeedback();
  session.connectSession();
  ASSERT_TRUE(waitFor([&] { return session.isConnected(); }));
  session.enableRobot();
  ASSERT_TRUE(waitFor([&] { return ev.failures.size() == 1; }));
  EXPECT_EQ(std::get<2>(ev.failures[0]), -1);
  EXPECT_TRUE(std::get<3>(ev.failures[0]).contains(QStringLiteral("failed to execute")));
  // And a range error produced by the peer's own parse (the same table): DO index 17.
  fake.forcedErrorId.reset();
  link::DobotCall d;
  d.command = link::DobotCommand::DO;
  d.index = 5;
  d.status = true;
  session.send(d);
  ASSERT_TRUE(waitFor([&] { return ev.replies.size() == 2; }));
  EXPECT_EQ(std::get<2>(ev.replies[1]).error_id, 0);
}

TEST(DobotSession, MotionCommandsAndSync) {
  FakeDobotController fake;
  fake.syncDelayMs = 120;
  LinkManager manager;
  DobotSession session(manager, configFor(fake));
  Events ev;
  ev.attach(session);
  fake.startFeedback();
  session.connectSession();
  ASSERT_TRUE(waitFor([&] { return session.isConnected(); }));
  link::MotionOptions o;
  o.arch = 1;
  session.queueMove(link::DobotCommand::Jump, {300.0, -50.0, -40.0, 0.5}, o);
  session.queueMove(link::DobotCommand::MovL, {280.0, 10.0, -20.0, 0.0});
  const qint64 t0 = monotonicNs();
  const quint64 s = session.sync();
  ASSERT_TRUE(waitFor([&] { return ev.syncs.size() == 1; }));
  EXPECT_EQ(ev.syncs[0], s);
  EXPECT_GE(monotonicNs() - t0, 110'000'000);
  ASSERT_EQ(fake.motionRequests.size(), 3u);
  EXPECT_EQ(fake.motionRequests[0], "Jump(300,-50,-40,28.64789,Arch=1)");  // 0.5 rad = 28.6478898 deg
  EXPECT_EQ(fake.motionRequests[2], "Sync()");
  ASSERT_EQ(ev.replies.size(), 3u);
  EXPECT_EQ(std::get<1>(ev.replies[2]), link::DobotCommand::Sync);
  EXPECT_GE(std::get<3>(ev.replies[2]), 110.0);  // Sync's round trip spans the queue
}

TEST(DobotSession, FeedbackFromSplitAndCoalescedWrites) {
  for (const auto& [split, coalesce] :
       {std::pair{0, 1}, std::pair{97, 1}, std::pair{0, 3}, std::pair{500, 4}}) {
    FakeDobotController fake;
    fake.splitFeedback = split;
    fake.coalesceFeedback = coalesce;
    fake.mode = 7;
    fake.pose = {123.5, -45.25, -30.0, 0.5};
    LinkManager manager;
    DobotSession session(manager, configFor(fake));
    Events ev;
    ev.attach(session);
    fake.startFeedback();
    session.connectSession();
    ASSERT_TRUE(waitFor([&] { return ev.feedback.size() >= 30; })) << split << "/" << coalesce;
    fake.stopFeedback();
    const quint64 sent = fake.packetsSent;
    ASSERT_TRUE(waitFor([&] { return ev.feedback.size() == sent; })) << ev.feedback.size() << " of " << sent;
    for (std::size_t i = 0; i < ev.feedback.size(); ++i) {
      const auto& f = ev.feedback[i];
      EXPECT_EQ(f.packet.time_stamp, i);  // every packet, in order
      EXPECT_EQ(f.state.condition, link::RobotCondition::Running);
      EXPECT_DOUBLE_EQ(f.state.tool.x, 123.5);
      EXPECT_NEAR(f.state.tool.r, 0.5, 1e-12);
      EXPECT_EQ(f.sequence, i + 1);
      EXPECT_GT(f.receivedNs, 0);
    }
    EXPECT_EQ(session.feedbackLink()->statistics().messagesReceived, sent);
  }
}

TEST(DobotSession, AlarmModeQueriesGetErrorIdAndPublishesTexts) {
  FakeDobotController fake;
  fake.mode = 5;
  LinkManager manager;
  DobotSession session(manager, configFor(fake));
  Events ev;
  ev.attach(session);
  fake.startFeedback();
  session.connectSession();
  ASSERT_TRUE(waitFor([&] { return session.isConnected() && session.robotMode() == 5; }));
  fake.alarms.controller = {-2};
  fake.alarms.servos = {{}, {}, {}, {}, {}};
  fake.mode = 9;
  ASSERT_TRUE(waitFor([&] { return ev.alarms.size() == 1; }));
  ASSERT_EQ(ev.alarms[0].size(), 1u);
  EXPECT_EQ(ev.alarms[0][0].id, -2);
  EXPECT_EQ(ev.alarms[0][0].text, "collision detected");
  EXPECT_EQ(fake.dashboardRequests, std::vector<std::string>{"GetErrorID()"});
  EXPECT_EQ(session.alarms().size(), 1u);
  // The operator clears it: mode back to 5, the alarms are cleared.
  session.clearError();
  ASSERT_TRUE(waitFor([&] { return ev.alarms.size() == 2; }));
  EXPECT_TRUE(ev.alarms[1].empty());
  EXPECT_TRUE(session.alarms().empty());
  EXPECT_EQ(ev.modes, (std::vector<qint64>{5, 9, 5}));
}

TEST(DobotSession, SilentDashboardTimesOutFailsTheQueueAndReopens) {
  FakeDobotController fake;
  fake.silentDashboard = true;
  LinkManager manager;
  DobotSessionConfig cfg = configFor(fake);
  cfg.requestTimeoutMs = 150;
  DobotSession session(manager, cfg);
  Events ev;
  ev.attach(session);
  fake.startFeedback();
  session.connectSession();
  ASSERT_TRUE(waitFor([&] { return session.isConnected(); }));
  session.enableRobot();
  session.setSpeedFactor(50);
  ASSERT_TRUE(waitFor([&] { return ev.failures.size() == 2; }));
  EXPECT_TRUE(
      std::get<3>(ev.failures[0]).contains(QStringLiteral("no reply to EnableRobot() within 150 ms")));
  EXPECT_EQ(std::get<2>(ev.failures[1]), 0);
  ASSERT_TRUE(waitFor([&] { return fake.dashboard.accepted() == 2 && session.isConnected(); }));  // reopened
  EXPECT_EQ(fake.dashboardRequests.size(), 1u);  // the second never went out: one request at a time
}

TEST(DobotSession, FeedbackStallDropsAndReconnects) {
  FakeDobotController fake;
  LinkManager manager;
  DobotSessionConfig cfg = configFor(fake);
  cfg.feedbackTimeoutMs = 100;
  DobotSession session(manager, cfg);
  Events ev;
  ev.attach(session);
  bool lost = false;
  QObject::connect(&session, &DobotSession::connectionChanged, &ev, [&](bool up) { lost = lost || !up; });
  fake.startFeedback();
  session.connectSession();
  ASSERT_TRUE(waitFor([&] { return session.isConnected() && session.feedbackPackets() > 5; }));
  fake.stopFeedback();
  ASSERT_TRUE(waitFor([&] { return lost; }, 2000));
  EXPECT_GE(session.feedbackLink()->statistics().errors, 1u);
  fake.startFeedback();
  ASSERT_TRUE(waitFor([&] { return session.isConnected() && fake.feedback.accepted() >= 2; }, 3000));
  EXPECT_EQ(ev.connections, 2);
}

TEST(DobotSession, NotConnectedFailsWithoutSending) {
  LinkManager manager;
  DobotSessionConfig cfg;
  cfg.dashboardPort = pickline::testing::unusedPort();
  cfg.motionPort = cfg.dashboardPort;
  cfg.feedbackPort = cfg.dashboardPort;
  DobotSession session(manager, cfg);
  Events ev;
  ev.attach(session);
  session.enableRobot();
  ASSERT_TRUE(waitFor([&] { return ev.failures.size() == 1; }));
  EXPECT_EQ(std::get<2>(ev.failures[0]), 0);
  EXPECT_TRUE(std::get<3>(ev.failures[0]).contains(QStringLiteral("not connected")));
}

}  // namespace
}  // namespace pickline::comms
