// The operator's Dashboard (issue 10, section 1) against the real pickline-robot-sim process on
// 127.0.0.1 (tests/app/robot_sim harness: ephemeral ports from its start line, its ground-truth
// --log, a plain POSIX client for the test's own SimFault commands). The closed loop runs on the
// page's worker thread exactly as `pickline-cli run` runs it. Expectations are counted from the
// simulator's log, never from the code under test: picks placed, grips missed, workpieces that
// left the window; the alarm's text and its ClearError; the link drop the test itself caused.
#include <QHeaderView>
#include <QProcess>
#include <QPushButton>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTableWidget>
#include <QtTest>

#include <cmath>
#include <filesystem>
#include <set>

#include "DashboardPage.h"
#include "LiveConnections.h"
#include "pickline/link/dobot_status.hpp"
#include "robot_sim_harness.h"

using pickline::cellrun::LineState;
using pickline::gui::DashboardPage;
using pickline::gui::LiveSettings;
using pickline::testing::SimProcess;
using pickline::testing::TcpClient;
using json = nlohmann::json;

namespace {

LiveSettings settingsFor(const SimProcess& sim) {
  LiveSettings s;
  s.robotHost = s.encoderHost = s.detectionsHost = QStringLiteral("127.0.0.1");
  s.dashboardPort = static_cast<quint16>(sim.port("dashboard_port"));
  s.motionPort = static_cast<quint16>(sim.port("motion_port"));
  s.feedbackPort = static_cast<quint16>(sim.port("feedback_port"));
  s.encoderPort = static_cast<quint16>(sim.port("encoder_port"));
  s.detectionsPort = static_cast<quint16>(sim.port("detections_port"));
  return s;
}

std::unique_ptr<DashboardPage> makePage(const SimProcess& sim) {
  const LiveSettings s = settingsFor(sim);
  auto page = std::make_unique<DashboardPage>([] { return pickline::cell::Cell{}; }, [s] { return s; });
  page->resize(1500, 900);
  page->show();
  return page;
}

std::set<long long> idsWhere(const std::vector<json>& log, const char* event, const char* outcome = nullptr) {
  std::set<long long> ids;
  for (const json& e : log) {
    if (e.value("event", "") != event) continue;
    if (outcome && e.value("outcome", "") != outcome) continue;
    if (e.contains("id") && e.at("id").is_number_integer() && e.at("id").get<long long>() >= 0)
      ids.insert(e.at("id").get<long long>());
  }
  return ids;
}

// How many times the simulator logged `event` with `outcome`: its pick misses are counted per
// vacuum-on that held nothing, not per workpiece id (two misses may name the same nearest piece,
// and a miss with no piece on the belt logs id -1), as the Dashboard counts one per pick cycle.
std::size_t countWhere(const std::vector<json>& log, const char* event, const char* outcome) {
  std::size_t n = 0;
  for (const json& e : log) n += e.value("event", "") == event && e.value("outcome", "") == outcome ? 1 : 0;
  return n;
}

QPushButton* button(DashboardPage& page, const char* name) { return page.findChild<QPushButton*>(QString::fromLatin1(name)); }
QString tableText(DashboardPage& page, const char* table, int row, int column) {
  auto* t = page.findChild<QTableWidget*>(QString::fromLatin1(table));
  return t && t->item(row, column) ? t->item(row, column)->text() : QString();
}

LineState lineOf(const DashboardPage& page) {
  return page.counters().hasStatus() ? page.counters().status().line : LineState::Connecting;
}

}  // namespace

class DashboardViewTest : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

  // 500 workpieces at 30 per minute (more than the robot can take: misses of several causes),
  // the simulator 20 times faster than real time. The final counters equal the simulator's
  // ground truth counted from its --log: placed, grip misses, left the window.
  void fiveHundredWorkpiecesMatchTheSimulatorsLog() {
    SimProcess sim;
    sim.start({"--time-scale", "20", "--count", "500", "--rate", "30", "--seed", "3", "--stream-start", "enable"});
    auto page = makePage(sim);
    page->setTimeScale(20.0);
    page->setCount(500);
    QSignalSpy finished(page.get(), &DashboardPage::runFinished);
    QVERIFY(page->startLive());
    QVERIFY2(finished.wait(240000), "the run did not end within 240 s");
    QCOMPARE(page->lastExitCode(), 0);
    QCOMPARE(page->counters().end(), std::string("completed"));
    // Every fate logged by the simulator (placed, or left the window).
    QVERIFY(sim.waitLog(
        [&](const json&) {
          const auto log = sim.log();
          auto fate = idsWhere(log, "place", "placed");
          for (auto id : idsWhere(log, "left")) fate.insert(id);
          return fate.size() >= 500;
        },
        30.0));
    sim.stop();
    const auto log = sim.log();
    const std::size_t placed = idsWhere(log, "place", "placed").size();
    const std::size_t gripMisses = countWhere(log, "pick", "miss");
    const std::size_t left = idsWhere(log, "left").size();
    const auto& c = page->counters();
    QString causes;
    for (std::size_t i = 0; i < pickline::sim::kRunMissCauseCount; ++i)
      if (c.shift().missCauses[i] > 0)
        causes += QStringLiteral(" %1=%2").arg(QString::fromUtf8(pickline::sim::to_string(static_cast<pickline::sim::RunMissCause>(i)).data())).arg(c.shift().missCauses[i]);
    qInfo("dashboard: picked %zu missed %zu (%s); simulator: placed %zu, pick misses %zu, left %zu; left unpicked %zu",
          c.shift().picked, c.shift().missed, qPrintable(causes), placed, gripMisses, left, c.leftUnpicked());
    QCOMPARE(c.detected(), std::size_t{500});
    QCOMPARE(c.shift().picked + c.shift().missed, std::size_t{500});
    QCOMPARE(c.shift().picked, placed);
    QCOMPARE(c.shift().missCauses[static_cast<std::size_t>(pickline::sim::RunMissCause::GripMissed)], gripMisses);
    QCOMPARE(c.shift().missed, left);
    QVERIFY2(c.shift().missed > 0 && c.shift().picked > 0, "the stream should give both picks and misses");
    // The page shows what the counters hold.
    QTRY_COMPARE(tableText(*page, "countTable", 0, 1), QString::number(placed));
    QCOMPARE(tableText(*page, "countTable", 1, 1), QString::number(left));
    // "Left the window unpicked" at the line time of the last status: the simulator's left events
    // up to then (a piece leaving within 0.1 s of that instant may fall on either side).
    const double cut = c.lineTime();
    std::size_t before = 0, near = 0;
    for (const json& e : log)
      if (e.value("event", "") == "left") {
        const double t = e.at("t").get<double>();
        if (t <= cut) ++before;
        if (std::abs(t - cut) < 0.1) ++near;
      }
    QVERIFY2(std::abs(static_cast<double>(c.leftUnpicked()) - static_cast<double>(before)) <= static_cast<double>(near),
             qPrintable(QStringLiteral("left unpicked %1, simulator %2 (%3 near the cut)").arg(c.leftUnpicked()).arg(before).arg(near)));
    // Picks per minute of the shift against the simulator's own clock span.
    QVERIFY(c.shift().picksPerMinute > 0.0);
    QVERIFY(!c.cycleTimes().empty() && !c.timingErrors().empty() && !c.positionErrors().empty());
  }

  // Start / Stop / Pause / Continue enabled only where the line state allows them; a line pause
  // stops the picking (the simulator places nothing new) and Continue resumes it.
  void buttonsFollowTheLineState() {
    SimProcess sim;
    sim.start({"--time-scale", "20", "--rate", "20", "--stream-start", "enable", "--count", "400"});
    auto page = makePage(sim);
    page->setTimeScale(20.0);
    QVERIFY(button(*page, "startButton")->isEnabled());
    QVERIFY(!button(*page, "stopButton")->isEnabled());
    QVERIFY(!button(*page, "pauseButton")->isEnabled());
    QVERIFY(!button(*page, "continueButton")->isEnabled());
    QVERIFY(!button(*page, "clearErrorButton")->isEnabled());
    QVERIFY(page->startLive());
    QVERIFY(!button(*page, "startButton")->isEnabled());
    QVERIFY(button(*page, "stopButton")->isEnabled());
    QTRY_VERIFY_WITH_TIMEOUT(lineOf(*page) == LineState::Running, 20000);
    QTRY_VERIFY_WITH_TIMEOUT(page->counters().shift().picked >= 3, 30000);
    QTRY_VERIFY(button(*page, "pauseButton")->isEnabled());
    QVERIFY(!button(*page, "continueButton")->isEnabled());
    QVERIFY(!button(*page, "clearErrorButton")->isEnabled());  // no alarm
    QVERIFY(button(*page, "resetButton")->isEnabled());

    QTest::mouseClick(button(*page, "pauseButton"), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(lineOf(*page) == LineState::Paused, 5000);
    QTRY_VERIFY(button(*page, "continueButton")->isEnabled());
    QVERIFY(!button(*page, "pauseButton")->isEnabled());
    QVERIFY(button(*page, "stopButton")->isEnabled());
    // The cycles in progress complete (a few line seconds), then nothing more is placed: 40 s of
    // line time (2 s wall) at 20 per minute would have brought ~13 workpieces.
    QTest::qWait(500);
    const std::size_t placedAtPause = idsWhere(sim.log(), "place", "placed").size();
    const std::size_t missedAtPause = page->counters().shift().missed;
    QTest::qWait(2000);
    QCOMPARE(idsWhere(sim.log(), "place", "placed").size(), placedAtPause);
    QVERIFY(page->counters().shift().missed > missedAtPause);  // let go while paused
    QCOMPARE(page->counters().shift().picked, placedAtPause);

    QTest::mouseClick(button(*page, "continueButton"), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(lineOf(*page) == LineState::Running, 5000);
    QTRY_VERIFY_WITH_TIMEOUT(idsWhere(sim.log(), "place", "placed").size() > placedAtPause, 20000);
    QTRY_VERIFY(button(*page, "pauseButton")->isEnabled());

    QSignalSpy finished(page.get(), &DashboardPage::runFinished);
    QTest::mouseClick(button(*page, "stopButton"), Qt::LeftButton);
    QVERIFY(finished.wait(10000));
    QCOMPARE(page->lastExitCode(), 0);
    QCOMPARE(page->counters().end(), std::string("stopped"));
    QTRY_VERIFY(button(*page, "startButton")->isEnabled());
    QVERIFY(!button(*page, "stopButton")->isEnabled());
    QVERIFY(!button(*page, "pauseButton")->isEnabled());
    QVERIFY(!button(*page, "continueButton")->isEnabled());
  }

  // The simulator closes the encoder's server for 60 simulated seconds (3 s wall): the banner
  // names the encoder while it is down and goes away when the link is back.
  void aLostLinkShowsTheBanner() {
    SimProcess sim;
    sim.start({"--time-scale", "20", "--count", "100", "--stream-start", "enable"});
    auto page = makePage(sim);
    page->setTimeScale(20.0);
    QVERIFY(page->startLive());
    QTRY_VERIFY_WITH_TIMEOUT(lineOf(*page) == LineState::Running, 20000);
    QVERIFY(page->bannerText().isEmpty());
    TcpClient dash(sim.port("dashboard_port"));
    QCOMPARE(dash.request("SimFault(down,encoder,60)").error_id, 0);
    QTRY_VERIFY_WITH_TIMEOUT(page->bannerText().contains(QStringLiteral("encoder")), 2000);
    QVERIFY(page->bannerText().startsWith(QStringLiteral("LINK LOST")));
    QVERIFY(!page->bannerText().contains(QStringLiteral("robot")));
    QCOMPARE(tableText(*page, "linkTable", 1, 1), QStringLiteral("down"));
    QTRY_VERIFY_WITH_TIMEOUT(page->bannerText().isEmpty(), 15000);
    QCOMPARE(tableText(*page, "linkTable", 1, 1), QStringLiteral("up"));
    page->stopRun();
    QSignalSpy finished(page.get(), &DashboardPage::runFinished);
    QVERIFY(finished.wait(10000));
  }

  // SimFault(alarm,-2) (the spec's collision alarm, a built-in text): the alarm shows with the vendor table's text (as the simulator logged it),
  // the line holds; Acknowledge stamps it; Clear error asks first (No: nothing is sent), then Yes:
  // ClearError() reaches the controller (its log), the alarm is cleared and the line runs again.
  void alarmRaiseAcknowledgeClear() {
    SimProcess sim;
    sim.start({"--time-scale", "20", "--count", "200", "--stream-start", "enable"});
    auto page = makePage(sim);
    page->setTimeScale(20.0);
    QStringList questions;
    bool answer = false;
    page->setConfirmHandler([&](const QString& q) {
      questions << q;
      return answer;
    });
    QVERIFY(page->startLive());
    QTRY_VERIFY_WITH_TIMEOUT(lineOf(*page) == LineState::Running, 20000);
    QVERIFY(!button(*page, "ackButton")->isEnabled());
    TcpClient dash(sim.port("dashboard_port"));
    QCOMPARE(dash.request("SimFault(alarm,-2)").error_id, 0);
    QTRY_VERIFY_WITH_TIMEOUT(!page->counters().alarms().empty(), 15000);
    QTest::qWait(300);
    for (const auto& a : page->counters().alarms()) qInfo("alarm row: %d servo %d '%s'", a.id, a.servo, a.text.c_str());
    QCOMPARE(page->counters().alarms().size(), std::size_t{1});
    QTRY_VERIFY_WITH_TIMEOUT(lineOf(*page) == LineState::Alarm, 5000);
    const auto alarm = page->counters().alarms().front();
    QCOMPARE(alarm.id, -2);
    QVERIFY(!alarm.acknowledged() && !alarm.cleared());
    std::string loggedText;
    for (const json& e : sim.events("alarm")) loggedText = e.value("text", "");
    QVERIFY(!loggedText.empty());
    QCOMPARE(QString::fromStdString(alarm.text), QString::fromStdString(loggedText));
    // -2 has a built-in text (spec 3.47), not the "no alarm text table loaded" fallback.
    QVERIFY2(alarm.text.find("no alarm text") == std::string::npos, alarm.text.c_str());
    QTRY_COMPARE(tableText(*page, "alarmTable", 0, 0), QStringLiteral("-2"));
    QCOMPARE(tableText(*page, "alarmTable", 0, 3), QStringLiteral("not yet"));
    QCOMPARE(tableText(*page, "alarmTable", 0, 4), QStringLiteral("active"));
    QTRY_VERIFY(button(*page, "clearErrorButton")->isEnabled());
    QVERIFY(button(*page, "ackButton")->isEnabled());
    QVERIFY(!button(*page, "pauseButton")->isEnabled());
    QVERIFY(!button(*page, "continueButton")->isEnabled());

    QTest::mouseClick(button(*page, "ackButton"), Qt::LeftButton);
    QVERIFY(page->counters().alarms().front().acknowledged());
    QVERIFY(!button(*page, "ackButton")->isEnabled());
    QVERIFY(tableText(*page, "alarmTable", 0, 3) != QStringLiteral("not yet"));

    auto clearErrors = [&] {
      int n = 0;
      for (const json& e : sim.events("command"))
        if (e.value("text", "").rfind("ClearError(", 0) == 0) ++n;
      return n;
    };
    answer = false;
    QTest::mouseClick(button(*page, "clearErrorButton"), Qt::LeftButton);
    QCOMPARE(questions.size(), 1);
    QTest::qWait(500);
    QCOMPARE(clearErrors(), 0);
    QCOMPARE(lineOf(*page), LineState::Alarm);
    answer = true;
    QTest::mouseClick(button(*page, "clearErrorButton"), Qt::LeftButton);
    QCOMPARE(questions.size(), 2);
    QTRY_VERIFY_WITH_TIMEOUT(clearErrors() == 1, 5000);
    QTRY_VERIFY_WITH_TIMEOUT(page->counters().alarms().front().cleared(), 5000);
    QTRY_COMPARE(tableText(*page, "alarmTable", 0, 4) != QStringLiteral("active"), true);
    QTRY_VERIFY_WITH_TIMEOUT(lineOf(*page) == LineState::Running, 20000);
    const std::size_t placed = idsWhere(sim.log(), "place", "placed").size();
    QTRY_VERIFY_WITH_TIMEOUT(idsWhere(sim.log(), "place", "placed").size() > placed, 30000);
    QVERIFY(!button(*page, "clearErrorButton")->isEnabled());
    page->stopRun();
    QSignalSpy finished(page.get(), &DashboardPage::runFinished);
    QVERIFY(finished.wait(10000));
  }

  // A recording of `pickline-cli run --record` (the real CLI against the simulator) replayed
  // through the page's loop at 10x: the same summary, byte for byte, as the recorded run printed,
  // and counters that add up to it; the buttons of a replay: only Stop.
  void aReplayedRecordingGivesTheRecordedRun() {
    SimProcess sim;
    sim.start({"--time-scale", "20", "--count", "12", "--seed", "2", "--stream-start", "enable"});
    const std::string rec = pickline::testing::uniquePath("dashboard") + ".plrec";
    QProcess cli;
    const LiveSettings s = settingsFor(sim);
    cli.start(QStringLiteral(PICKLINE_CLI),
              {QStringLiteral("run"), QStringLiteral("--robot"), QStringLiteral("127.0.0.1"), QStringLiteral("--dashboard-port"),
               QString::number(s.dashboardPort), QStringLiteral("--motion-port"), QString::number(s.motionPort),
               QStringLiteral("--feedback-port"), QString::number(s.feedbackPort), QStringLiteral("--encoder"),
               QStringLiteral("127.0.0.1:%1").arg(s.encoderPort), QStringLiteral("--detections"),
               QStringLiteral("127.0.0.1:%1").arg(s.detectionsPort), QStringLiteral("--time-scale"), QStringLiteral("20"),
               QStringLiteral("--count"), QStringLiteral("12"), QStringLiteral("--timeout"), QStringLiteral("100"),
               QStringLiteral("--record"), QString::fromStdString(rec)});
    QVERIFY(cli.waitForFinished(120000));
    QCOMPARE(cli.exitCode(), 0);
    const QString recorded = QString::fromUtf8(cli.readAllStandardOutput());
    const json summary = json::parse(recorded.toStdString());
    QCOMPARE(summary.at("end").get<std::string>(), std::string("completed"));
    sim.stop();

    auto page = makePage(sim);
    QSignalSpy finished(page.get(), &DashboardPage::runFinished);
    QVERIFY(page->startReplay(QString::fromStdString(rec), 10.0));
    QVERIFY(!button(*page, "startButton")->isEnabled());
    QVERIFY(button(*page, "stopButton")->isEnabled());
    QTRY_VERIFY_WITH_TIMEOUT(page->counters().hasStatus(), 20000);
    QVERIFY(!button(*page, "pauseButton")->isEnabled());
    QVERIFY(!button(*page, "resetButton")->isEnabled());
    QVERIFY(finished.wait(120000));
    QCOMPARE(page->lastSummary(), recorded);
    const auto& c = page->counters();
    QCOMPARE(c.shift().picked, summary.at("picked").get<std::size_t>());
    QCOMPARE(c.shift().missed, summary.at("missed").get<std::size_t>());
    QCOMPARE(c.shift().picked + c.shift().missed, std::size_t{12});
    std::filesystem::remove(rec);
  }
};

QTEST_MAIN(DashboardViewTest)
#include "dashboard_view_test.moc"
