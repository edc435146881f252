// The link library's sessions (app/link) against the real pickline-robot-sim process: the Epson
// adapter against the simulator's Remote Ethernet endpoint (error codes, silence, split lines,
// disconnect) and the Dobot session against its three ports (issue 9, section 6).
#include <gtest/gtest.h>

#include "DobotSession.h"
#include "EpsonSession.h"
#include "link_test_support.h"
#include "robot_sim_harness.h"

namespace pickline::comms {
namespace {

using pickline::testing::SimProcess;
using pickline::testing::TcpClient;
using pickline::testing::waitFor;

EpsonSessionConfig epsonConfig(const SimProcess& sim, const char* password = "pw") {
  EpsonSessionConfig c;
  c.port = static_cast<quint16>(sim.port("epson_port"));
  c.password = QString::fromUtf8(password);
  c.pollPeriodMs = 20;
  c.requestTimeoutMs = 500;
  c.backoff.initial_delay = 0.05;
  return c;
}

struct EpsonEvents : QObject {
  int logins{0};
  std::vector<std::pair<int, QString>> errors;
  std::vector<int> loginFailures;
  void attach(EpsonSession& s) {
    connect(&s, &EpsonSession::loggedIn, this, [this] { ++logins; });
    connect(&s, &EpsonSession::errorChanged, this, [this](int c, const QString& t) { errors.emplace_back(c, t); });
    connect(&s, &EpsonSession::loginFailed, this, [this](int c, const QString&) { loginFailures.push_back(c); });
  }
};

TEST(EpsonAdapterAgainstTheSimulator, StatusErrorCodesAndTheirTexts) {
  SimProcess sim;
  sim.start({"--time-scale", "10", "--epson-password", "pw", "--fault", "split,3"});  // every reply in 1..3-byte pieces
  TcpClient dash(sim.port("dashboard_port"));
  LinkManager manager;
  EpsonSession session(manager, epsonConfig(sim));
  EpsonEvents ev;
  ev.attach(session);
  session.connectSession();
  ASSERT_TRUE(waitFor([&] { return ev.logins == 1 && session.hasStatus(); }));
  EXPECT_FALSE(session.status().ready) << "the robot is disabled";
  ASSERT_EQ(dash.request("EnableRobot()").error_id, 0);
  ASSERT_TRUE(waitFor([&] { return session.status().ready; }));
  ASSERT_EQ(dash.request("SimFault(alarm,-2)").error_id, 0);
  ASSERT_TRUE(waitFor([&] { return !ev.errors.empty(); }));
  EXPECT_EQ(ev.errors.front(), std::make_pair(2, QStringLiteral("collision detected")));
  EXPECT_TRUE(session.status().error);
  ASSERT_EQ(dash.request("ClearError()").error_id, 0);
  ASSERT_TRUE(waitFor([&] { return ev.errors.size() == 2; }));
  EXPECT_EQ(ev.errors.back().first, 0);
  // The monitor sent nothing but Login and Get* (the simulator's log of every Epson request).
  for (const auto& e : sim.events("epson")) {
    const std::string text = e.at("text").get<std::string>();
    EXPECT_TRUE(text.rfind("$Login", 0) == 0 || text.rfind("$Get", 0) == 0) << text;
  }
}

TEST(EpsonAdapterAgainstTheSimulator, WrongPassword) {
  SimProcess sim;
  sim.start({"--time-scale", "10", "--epson-password", "right"});
  LinkManager manager;
  EpsonSession session(manager, epsonConfig(sim, "wrong"));
  EpsonEvents ev;
  ev.attach(session);
  session.connectSession();
  ASSERT_TRUE(waitFor([&] { return !ev.loginFailures.empty(); }));
  EXPECT_EQ(ev.loginFailures.front(), 13);
  EXPECT_FALSE(session.isLoggedIn());
}

TEST(EpsonAdapterAgainstTheSimulator, SilenceAndDisconnectReconnectAndLogInAgain) {
  SimProcess sim;
  // 1 simulated second of silence at K = 5 is 0.2 s: a 500 ms poll is too slow, the controller drops it.
  sim.start({"--time-scale", "5", "--epson-password", "pw", "--epson-timeout", "1"});
  LinkManager manager;
  EpsonSessionConfig slow = epsonConfig(sim);
  slow.pollPeriodMs = 500;
  EpsonSession session(manager, slow);
  EpsonEvents ev;
  ev.attach(session);
  session.connectSession();
  ASSERT_TRUE(waitFor([&] { return ev.logins >= 2; }, 8000)) << "dropped for silence, reconnected, logged in again";
  EXPECT_FALSE(sim.events("epson_timeout").empty());
  session.disconnectSession();
  pickline::testing::pump(100);
  // A fast poll keeps the connection; a dropped connection comes back.
  EpsonSession fast(manager, epsonConfig(sim));
  EpsonEvents ev2;
  ev2.attach(fast);
  fast.connectSession();
  ASSERT_TRUE(waitFor([&] { return ev2.logins == 1; }));
  const std::size_t timeouts = sim.events("epson_timeout").size();
  pickline::testing::pump(500);
  EXPECT_EQ(sim.events("epson_timeout").size(), timeouts) << "polling every 20 ms (0.1 simulated s) keeps it";
  TcpClient dash(sim.port("dashboard_port"));
  ASSERT_EQ(dash.request("SimFault(drop,epson,0)").error_id, 0);
  ASSERT_TRUE(waitFor([&] { return ev2.logins == 2; }, 5000));
  EXPECT_TRUE(fast.hasStatus());
}

TEST(DobotSessionAgainstTheSimulator, EnableMoveSyncFeedbackRefusalAndAlarm) {
  SimProcess sim;
  sim.start({"--time-scale", "5"});
  LinkManager manager;
  DobotSessionConfig c;
  c.dashboardPort = static_cast<quint16>(sim.port("dashboard_port"));
  c.motionPort = static_cast<quint16>(sim.port("motion_port"));
  c.feedbackPort = static_cast<quint16>(sim.port("feedback_port"));
  DobotSession session(manager, c);
  std::vector<DobotFeedbackSample> samples;
  std::vector<std::pair<quint64, int>> failures;
  std::vector<quint64> syncs;
  std::vector<link::DobotAlarm> alarms;
  QObject ctx;
  QObject::connect(&session, &DobotSession::feedbackReceived, &ctx, [&](const DobotFeedbackSample& s) { samples.push_back(s); });
  QObject::connect(&session, &DobotSession::requestFailed, &ctx,
                   [&](quint64 id, link::DobotCommand, int e, const QString&) { failures.emplace_back(id, e); });
  QObject::connect(&session, &DobotSession::syncCompleted, &ctx, [&](quint64 id) { syncs.push_back(id); });
  QObject::connect(&session, &DobotSession::alarmsChanged, &ctx, [&](const std::vector<link::DobotAlarm>& a) { alarms = a; });
  session.connectSession();
  ASSERT_TRUE(waitFor([&] { return session.isConnected() && !samples.empty(); }));
  session.enableRobot();
  // Cell (150, 200, 0) through user frame 1.
  link::MotionOptions cellFrame;
  cellFrame.user = 1;
  session.queueMove(link::DobotCommand::MovL, {150.0, 200.0, 0.0, 0.0}, cellFrame);
  const quint64 refused = session.queueMove(link::DobotCommand::MovL, {0.0, 100.0, 0.0, 0.0}, cellFrame);
  const quint64 sync = session.sync();
  ASSERT_TRUE(waitFor([&] { return !syncs.empty(); }, 10000));
  EXPECT_EQ(syncs.front(), sync);
  ASSERT_EQ(failures.size(), 1u);
  EXPECT_EQ(failures[0], std::make_pair(refused, -40001)) << "out of reach, the protocol's range error";
  // Base frame: cell (150, 200) is (200, -150) (the feedback may trail the Sync reply by a packet).
  ASSERT_TRUE(waitFor([&] { return std::abs(samples.back().state.tool.y + 150.0) < 1e-6; }));
  EXPECT_NEAR(samples.back().state.tool.x, 200.0, 1e-6);
  // An alarm: the session reads GetErrorID and the text.
  TcpClient dash(sim.port("dashboard_port"));
  ASSERT_EQ(dash.request("SimFault(alarm,-2)").error_id, 0);
  ASSERT_TRUE(waitFor([&] { return !alarms.empty(); }));
  EXPECT_EQ(alarms.front().id, -2);
  EXPECT_EQ(alarms.front().text, "collision detected");
  EXPECT_EQ(samples.back().state.condition, link::RobotCondition::Alarm);
}

}  // namespace
}  // namespace pickline::comms
