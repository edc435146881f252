// The connection panel (issue 9, section 5) against the real pickline-robot-sim process on
// 127.0.0.1 (tests/app/robot_sim harness: ports from its start line, its log, a plain POSIX client
// for the test's own commands): state transitions, the round-trip latency shown, the live pose on
// the 2D view against the simulator's documented motion and its GetPose, the live TCP speed
// against the closed-form S-curve of the move, a killed simulator with reconnect and backoff, the
// heartbeat timeout of a stalled feedback, and the settings in QSettings.
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QRegularExpression>
#include <QSettings>
#include <QSpinBox>
#include <QStandardPaths>
#include <QtTest>

#include <cmath>
#include <memory>
#include <set>

#include "ConnectionPanel.h"
#include "LiveConnections.h"
#include "LiveOverlay.h"
#include "MainWindow.h"
#include "main_window_support.h"
#include "pickline/widgets/ProfilePlotWidget.h"
#include "pickline/widgets/WorkspaceView.h"
#include "live_settings_for_sim.h"
#include "robot_sim_harness.h"

using pickline::gui::ConnectionPanel;
using pickline::gui::LiveOverlay;
using pickline::gui::LiveSettings;
using pickline::gui::LiveSource;
using pickline::gui::MainWindow;
using pickline::testing::SimProcess;
using pickline::testing::TcpClient;
using pickline::testing::settingsFor;
using Q = pickline::widgets::ProfilePlotWidget::Quantity;

namespace {

std::unique_ptr<MainWindow> makeWindow() { return pickline::testing::makeMainWindow(QSize(1500, 950)); }

// "1.23 ms (p95 2.34 ms)" -> 1.23 (NaN when it is not a latency).
double shownLatency(const QString& text) {
  static const QRegularExpression re(QStringLiteral("^([0-9]+\\.[0-9]+) ms \\(p95 ([0-9]+\\.[0-9]+) ms\\)$"));
  const auto m = re.match(text);
  return m.hasMatch() ? m.captured(1).toDouble() : std::nan("");
}

}  // namespace

class ConnectionPanelTest : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName(QStringLiteral("PicklineTest"));
    QCoreApplication::setApplicationName(QStringLiteral("connection_panel_test"));
  }

  // Disconnected -> connecting/connected for each source; the latency shown is a real round trip
  // (the probes are in the simulator's log); Disconnect goes back to "disconnected".
  void statesAndLatency() {
    SimProcess sim;
    sim.start({});
    auto w = makeWindow();
    auto* panel = w->findChild<ConnectionPanel*>();
    QVERIFY(panel);
    panel->setSettings(settingsFor(sim));
    for (auto s : {LiveSource::Robot, LiveSource::Encoder, LiveSource::Detections})
      QCOMPARE(panel->stateText(s), QStringLiteral("disconnected"));
    QCOMPARE(panel->latencyText(LiveSource::Robot), QStringLiteral("—"));

    QTest::mouseClick(panel->connectButton(LiveSource::Robot), Qt::LeftButton);
    QCOMPARE(panel->connectButton(LiveSource::Robot)->text(), QStringLiteral("Disconnect"));
    QTRY_COMPARE_WITH_TIMEOUT(panel->stateText(LiveSource::Robot), QStringLiteral("connected"), 5000);
    panel->toggle(LiveSource::Encoder);
    panel->toggle(LiveSource::Detections);
    QTRY_COMPARE_WITH_TIMEOUT(panel->stateText(LiveSource::Encoder), QStringLiteral("connected"), 5000);
    QTRY_COMPARE_WITH_TIMEOUT(panel->stateText(LiveSource::Detections), QStringLiteral("connected"), 5000);

    // Round trips: the robot's RobotMode() probes and the encoder's Modbus polls.
    QTRY_VERIFY_WITH_TIMEOUT(!std::isnan(shownLatency(panel->latencyText(LiveSource::Robot))), 5000);
    QTRY_VERIFY_WITH_TIMEOUT(!std::isnan(shownLatency(panel->latencyText(LiveSource::Encoder))), 5000);
    const double robotMs = shownLatency(panel->latencyText(LiveSource::Robot));
    QVERIFY2(robotMs > 0.0 && robotMs < 200.0, qPrintable(panel->latencyText(LiveSource::Robot)));
    QVERIFY(panel->latencyText(LiveSource::Detections).startsWith(QStringLiteral("one-way stream")));
    // The probes reached the controller: RobotMode() requests answered on the dashboard.
    QTRY_VERIFY_WITH_TIMEOUT(
        [&] {
          int n = 0;
          for (const auto& e : sim.events("command"))
            if (e.value("text", "") == "RobotMode()" && e.value("port", "") == "dashboard") ++n;
          return n >= 3;
        }(),
        5000);
    // The feedback flows at 8 ms: the detail line counts packets, the mode is the simulator's (4 disabled).
    QTRY_VERIFY_WITH_TIMEOUT(panel->detailText(LiveSource::Robot).contains(QStringLiteral("mode 4 (disabled)")), 3000);
    const quint64 before = panel->connections()->status(LiveSource::Robot).messages;
    QTest::qWait(500);
    const quint64 after = panel->connections()->status(LiveSource::Robot).messages;
    QVERIFY2(after - before >= 40 && after - before <= 80, qPrintable(QString::number(after - before)));

    QTest::mouseClick(panel->connectButton(LiveSource::Robot), Qt::LeftButton);
    QCOMPARE(panel->stateText(LiveSource::Robot), QStringLiteral("disconnected"));
    QCOMPARE(panel->connectButton(LiveSource::Robot)->text(), QStringLiteral("Connect"));
    QTRY_VERIFY_WITH_TIMEOUT(
        [&] {
          for (const auto& e : sim.events("connection"))
            if (e.value("port", "") == "feedback" && e.value("state", "") == "closed") return true;
          return false;
        }(),
        3000);
  }

  // The pose on the workspace view is the simulator's: after MovL to a cell point (user frame 1)
  // it is that point (the simulator's MovL ends exactly on its target, docs/robot-sim.md 5) and the
  // simulator's own GetPose(1,0); the elbow is on link 1 (325 mm) and link 2 (275 mm). The live
  // speed of the next move (304.1 mm, straight) is the closed-form rest-to-rest S-curve of the
  // cell's limits: its peak is the cruise speed 450 mm/s and it lasts restToRestTime().
  void poseAndSpeedEqualTheSimulator() {
    SimProcess sim;
    sim.start({});
    auto w = makeWindow();
    w->show();
    auto* panel = w->findChild<ConnectionPanel*>();
    auto* overlay = w->findChild<LiveOverlay*>();
    QVERIFY(panel && overlay);
    panel->setSettings(settingsFor(sim));
    panel->toggle(LiveSource::Robot);
    QTRY_COMPARE_WITH_TIMEOUT(panel->stateText(LiveSource::Robot), QStringLiteral("connected"), 5000);
    QTRY_VERIFY_WITH_TIMEOUT(w->workspaceView()->livePose().valid, 3000);

    TcpClient dash(sim.port("dashboard_port")), motion(sim.port("motion_port"));
    QCOMPARE(dash.request("EnableRobot()").error_id, 0);
    QCOMPARE(motion.request("MovL(150,200,0,0,User=1)").error_id, 0);
    QCOMPARE(motion.request("Sync()", 20000).error_id, 0);
    const auto reply = dash.request("GetPose(1,0)");
    QCOMPARE(reply.error_id, 0);
    const auto simPose = pickline::testing::replyNumbers(reply);
    QCOMPARE(simPose.size(), std::size_t{4});
    QTRY_VERIFY_WITH_TIMEOUT(std::abs(w->workspaceView()->livePose().tool.x - 150.0) < 1e-6 &&
                                 std::abs(w->workspaceView()->livePose().tool.y - 200.0) < 1e-6 &&
                                 w->workspaceView()->livePose().condition == "idle",  // the packet after the last step
                             2000);
    const auto pose = w->workspaceView()->livePose();
    QVERIFY(std::abs(pose.tool.x - simPose[0]) < 1e-3);
    QVERIFY(std::abs(pose.tool.y - simPose[1]) < 1e-3);
    QVERIFY(std::abs(pose.z - simPose[2]) < 1e-3);
    QVERIFY(std::abs(pose.z - 0.0) < 1e-6);
    QVERIFY(!pose.stale);
    QCOMPARE(QString::fromStdString(pose.condition), QStringLiteral("idle"));
    QVERIFY(std::abs(std::hypot(pose.elbow.x, pose.elbow.y) - 325.0) < 1e-6);  // base at the cell origin
    QVERIFY(std::abs(std::hypot(pose.tool.x - pose.elbow.x, pose.tool.y - pose.elbow.y) - 275.0) < 1e-6);

    // The next move's live speed over the profile plot.
    const quint64 moves0 = overlay->movesSeen();
    QCOMPARE(motion.request("MovL(-150,250,0,0,User=1)").error_id, 0);
    QCOMPARE(motion.request("Sync()", 20000).error_id, 0);
    QTRY_VERIFY_WITH_TIMEOUT(std::abs(w->workspaceView()->livePose().tool.x + 150.0) < 1e-6, 2000);
    QTest::qWait(100);
    QCOMPARE(overlay->movesSeen(), moves0 + 1);
    const auto& series = w->profilePlot()->liveSeries(Q::Velocity);
    QVERIFY(series.size() > 50);
    double peak = 0.0, last = 0.0;
    for (std::size_t i = 0; i < series.size(); ++i) {
      peak = std::max(peak, series.samples()[i].y());
      last = series.samples()[i].x();
    }
    const double L = std::hypot(300.0, 50.0);
    const double T = pickline::testing::restToRestTime(L, 450.0, 1000.0, 15000.0);
    QVERIFY2(std::abs(peak - 450.0) < 1e-6, qPrintable(QString::number(peak)));
    // The series' t = 0 is the last packet at rest, so the move starts s0 after it, 0 <= s0 and
    // s0 <= x1 - 1.15 ms (x1: the first moving packet; v reaches the 0.01 mm/s threshold 1.15 ms
    // after the start at 15000 mm/s^3). The command arrives at any phase of the 8 ms feedback, so
    // s0 is anywhere in that range. Fit the offset on a 0.1 ms grid: every live sample at series
    // time x is the closed form at x - s0 within 1.05 mm/s, and the series ends with the first
    // packet at rest after the end (at most one packet gap after T).
    const auto& xs = series.samples();
    const double x1 = xs[1].x();                                        // first moving packet
    const double lastGap = xs[xs.size() - 1].x() - xs[xs.size() - 2].x();  // last moving -> first at rest
    double bestStart = 0.0, bestErr = 1e300;
    for (int k = -12; k <= static_cast<int>(std::ceil(x1 / 1e-4)); ++k) {
      const double s0 = k * 1e-4;
      double err = 0.0;
      for (const QPointF& p : xs) {
        const double t = p.x() - s0;
        const double v = t <= 0.0 || t >= T ? 0.0 : pickline::testing::restToRestState(t, L, 450.0, 1000.0, 15000.0)[1];
        err = std::max(err, std::abs(p.y() - v));
      }
      if (err < bestErr) {
        bestErr = err;
        bestStart = s0;
      }
    }
    // Tolerance: one 1 ms interpolator step of a_max (the simulator's speed may be its 1 ms
    // difference, up to 1 ms behind: 1000 mm/s^2 x 1 ms = 1 mm/s), plus rounding.
    QVERIFY2(bestErr < 1.05, qPrintable(QStringLiteral("max error %1 mm/s at start %2 s").arg(bestErr).arg(bestStart)));
    QVERIFY2(bestStart >= -0.0012 && bestStart <= x1 - 0.00115 + 0.0001,
             qPrintable(QStringLiteral("start %1 s after the rest packet, first moving packet at %2 s").arg(bestStart).arg(x1)));
    QVERIFY2(last - bestStart >= T - 0.0012 && last - bestStart <= T + lastGap + 0.0001,
             qPrintable(QStringLiteral("%1 - %2 vs %3 (last gap %4)").arg(last).arg(bestStart).arg(T).arg(lastGap)));
  }

  // Planned versus executed in the profile plots: a controller with F = 0.9 x the cell's
  // (--speed-scale 0.9) runs a 304.1 mm straight move; the readout shows its duration and peak
  // speed against the cell's plan for that distance: executed - planned = T(L, 405) - T(L, 450)
  // (the harness's closed form) and 405 - 450 mm/s.
  void executedMoveReadoutShowsTheSlowerController() {
    SimProcess sim;
    sim.start({"--speed-scale", "0.9", "--time-scale", "5"});
    auto w = makeWindow();
    w->show();
    auto* panel = w->findChild<ConnectionPanel*>();
    auto* overlay = w->findChild<LiveOverlay*>();
    QVERIFY(panel && overlay);
    panel->setSettings(settingsFor(sim));
    panel->toggle(LiveSource::Robot);
    QTRY_COMPARE_WITH_TIMEOUT(panel->stateText(LiveSource::Robot), QStringLiteral("connected"), 5000);
    TcpClient dash(sim.port("dashboard_port")), motion(sim.port("motion_port"));
    QCOMPARE(dash.request("EnableRobot()").error_id, 0);
    QCOMPARE(motion.request("MovL(150,200,0,0,User=1)").error_id, 0);
    QCOMPARE(motion.request("Sync()", 20000).error_id, 0);
    QTRY_VERIFY_WITH_TIMEOUT(std::abs(w->workspaceView()->livePose().tool.x - 150.0) < 1e-6, 3000);
    QTest::qWait(300);
    QCOMPARE(motion.request("MovL(-150,250,0,0,User=1)").error_id, 0);
    QCOMPARE(motion.request("Sync()", 20000).error_id, 0);
    const double L = std::hypot(300.0, 50.0);
    QTRY_VERIFY_WITH_TIMEOUT(!overlay->liveMoveParts().empty() &&
                                 std::abs(overlay->liveMoveParts().back().distance - L) < 0.05,
                             3000);
    const auto& m = overlay->liveMoveParts().back();
    QCOMPARE(m.axis, pickline::motion::MoveAxis::Level);
    const double expected = pickline::testing::restToRestTime(L, 405.0, 1000.0, 15000.0) -
                            pickline::testing::restToRestTime(L, 450.0, 1000.0, 15000.0);
    QVERIFY2(std::abs(m.durationDifference - expected) < 0.002,
             qPrintable(QStringLiteral("%1 vs %2").arg(m.durationDifference).arg(expected)));
    QVERIFY(std::abs(m.measuredPeakSpeed - 405.0) < 0.5);
    QVERIFY(w->profilePlot()->hasExecutedMove());
    const QString text = w->profilePlot()->executedReadout();
    QVERIFY2(text.contains(QStringLiteral("ΔT = +%1 ms").arg(1e3 * m.durationDifference, 0, 'f', 1)) &&
                 text.contains(QStringLiteral("Δv = -45.0 mm/s")) && text.contains(QStringLiteral("L = 304.1 mm")),
             qPrintable(text));
    QVERIFY(w->findChild<QLabel*>(QStringLiteral("plotReadout"))->text().contains(QStringLiteral("Executed level move")));
  }

  // SIGKILL the simulator: the robot goes to "waiting" with growing backoff delays (0.1, 0.2,
  // 0.4, 0.4 s with a 0.4 s cap), and when a simulator listens on the same ports again it is
  // "connected" again.
  void killedSimulatorReconnectsWithBackoff() {
    SimProcess sim;
    sim.start({});
    auto w = makeWindow();
    auto* panel = w->findChild<ConnectionPanel*>();
    LiveSettings s = settingsFor(sim);
    s.backoffInitialMs = 100;
    s.backoffMaxMs = 400;
    panel->setSettings(s);
    panel->toggle(LiveSource::Robot);
    QTRY_COMPARE_WITH_TIMEOUT(panel->stateText(LiveSource::Robot), QStringLiteral("connected"), 5000);
    const std::vector<std::string> ports = {"--dashboard-port", std::to_string(s.dashboardPort),
                                            "--motion-port",    std::to_string(s.motionPort),
                                            "--feedback-port",  std::to_string(s.feedbackPort),
                                            "--epson-port",     "0",
                                            "--encoder-port",   "0",
                                            "--detections-port", "0"};
    sim.kill();
    std::set<QString> delays;
    QElapsedTimer t;
    t.start();
    static const QRegularExpression re(QStringLiteral("^waiting \\(attempt ([0-9]+), next in ([0-9.]+) s\\)$"));
    int maxAttempt = 0;
    while (t.elapsed() < 2500) {
      panel->refresh();
      const auto m = re.match(panel->stateText(LiveSource::Robot));
      if (m.hasMatch()) {
        delays.insert(m.captured(2));
        maxAttempt = std::max(maxAttempt, m.captured(1).toInt());
      }
      QTest::qWait(10);
    }
    QVERIFY2(maxAttempt >= 3, qPrintable(QString::number(maxAttempt)));
    // 0.1 * 2^n capped at 0.4 (LiveSettings::backoff(): factor 2).
    QVERIFY2(delays.count(QStringLiteral("0.10")) && delays.count(QStringLiteral("0.20")) &&
                 delays.count(QStringLiteral("0.40")),
             qPrintable(QStringList(QList<QString>(delays.begin(), delays.end())).join(QLatin1Char(' '))));
    for (const auto& d : delays) QVERIFY2(d.toDouble() <= 0.4 + 1e-9, qPrintable(d));
    QVERIFY(panel->detailText(LiveSource::Robot).contains(QStringLiteral("last error")));

    SimProcess again;
    again.start(ports, false);
    QTRY_COMPARE_WITH_TIMEOUT(panel->stateText(LiveSource::Robot), QStringLiteral("connected"), 5000);
    QVERIFY(panel->connections()->status(LiveSource::Robot).connects >= 6);  // 3 links, twice
    QTRY_VERIFY_WITH_TIMEOUT(!w->workspaceView()->livePose().stale && w->workspaceView()->livePose().valid, 2000);
  }

  // A stalled feedback (connections open, no packets) is a lost link after the heartbeat timeout.
  void heartbeatTimeout() {
    SimProcess sim;
    sim.start({});
    auto w = makeWindow();
    auto* panel = w->findChild<ConnectionPanel*>();
    LiveSettings s = settingsFor(sim);
    s.heartbeatMs = 300;
    s.backoffInitialMs = 50;
    panel->setSettings(s);
    panel->toggle(LiveSource::Robot);
    QTRY_COMPARE_WITH_TIMEOUT(panel->stateText(LiveSource::Robot), QStringLiteral("connected"), 5000);
    TcpClient dash(sim.port("dashboard_port"));
    QElapsedTimer t;
    QCOMPARE(dash.request("SimFault(stall,0)").error_id, 0);
    t.start();
    QTRY_VERIFY_WITH_TIMEOUT(panel->detailText(LiveSource::Robot).contains(QStringLiteral("heartbeat timeout")), 3000);
    const qint64 detected = t.elapsed();
    QVERIFY2(detected >= 250, qPrintable(QString::number(detected)));  // not before the 300 ms (8 ms packet slack)
    QTRY_VERIFY_WITH_TIMEOUT(w->workspaceView()->livePose().stale, 1000);
    QCOMPARE(dash.request("SimFault(clear)").error_id, 0);
    QTRY_COMPARE_WITH_TIMEOUT(panel->stateText(LiveSource::Robot), QStringLiteral("connected"), 5000);
    QTRY_VERIFY_WITH_TIMEOUT(!w->workspaceView()->livePose().stale, 2000);
  }

  // The panel's settings survive the window (QSettings, test mode paths).
  void settingsPersist() {
    QSettings().clear();
    {
      LiveConnectionsHolder h;
      auto* panel = new ConnectionPanel(h.live, true);
      auto* host = panel->findChild<QLineEdit*>(QStringLiteral("robotHost"));
      auto* port = panel->findChild<QSpinBox*>(QStringLiteral("robotPort0"));
      auto* hb = panel->findChild<QSpinBox*>(QStringLiteral("heartbeat"));
      QVERIFY(host && port && hb);
      QCOMPARE(port->value(), 29999);
      host->setText(QStringLiteral("10.1.2.3"));
      port->setValue(12345);
      hb->setValue(777);
      delete panel;
    }
    LiveConnectionsHolder h;
    ConnectionPanel panel(h.live, true);
    QCOMPARE(panel.editedSettings().robotHost, QStringLiteral("10.1.2.3"));
    QCOMPARE(panel.editedSettings().dashboardPort, quint16{12345});
    QCOMPARE(panel.editedSettings().heartbeatMs, 777);
    QCOMPARE(h.live->settings().dashboardPort, quint16{12345});
  }

  // --connect SPEC parsing: every key, and errors naming the key.
  void connectSpec() {
    LiveSettings s;
    QCOMPARE(s.applySpec(QStringLiteral("host=10.0.0.2,dashboard=1,motion=2,feedback=3,encoder=4,detections=5,"
                                        "heartbeat_ms=50,backoff_ms=20,backoff_max_ms=10,reconnect=0")),
             QString());
    QCOMPARE(s.robotHost, QStringLiteral("10.0.0.2"));
    QCOMPARE(s.detectionsHost, QStringLiteral("10.0.0.2"));
    QCOMPARE(s.feedbackPort, quint16{3});
    QCOMPARE(s.backoffMaxMs, 20);  // raised to the initial delay
    QVERIFY(!s.backoff().enabled);
    QVERIFY(s.applySpec(QStringLiteral("feedback=70000")).contains(QStringLiteral("feedback")));
    QVERIFY(s.applySpec(QStringLiteral("bogus=1")).contains(QStringLiteral("bogus")));
    QVERIFY(s.applySpec(QStringLiteral("heartbeat_ms")).contains(QStringLiteral("key=value")));
  }

 private:
  struct LiveConnectionsHolder {
    pickline::gui::LiveConnections* live = new pickline::gui::LiveConnections;
    ~LiveConnectionsHolder() { delete live; }
  };
};

QTEST_MAIN(ConnectionPanelTest)
#include "connection_panel_test.moc"
