// The Dashboard records the runs it starts (issue 10, section 3), offers back the recordings a
// crash left without an end record, and compares every executed move with its plan (section 4).
// Everything against the real pickline-robot-sim on 127.0.0.1 (tests/app/robot_sim harness) and
// the real pickline-cli; expectations from outside the code under test: the recording replayed by
// another process (`pickline-cli replay` prints the summary and checks every command), the file
// states made by cutting the file at a record boundary computed here, the simulator's log of the
// Jumps it executed and the closed-form rest-to-rest durations of the harness (not core's).
#include <QCheckBox>
#include <QFrame>
#include <QLabel>
#include <QProcess>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QtTest>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "DashboardPage.h"
#include "LiveConnections.h"
#include "pickline/record/recording.hpp"
#include "pickline/widgets/TrendChart.h"
#include "robot_sim_harness.h"

using pickline::gui::DashboardPage;
using pickline::gui::LiveSettings;
using pickline::testing::SimProcess;
using json = nlohmann::json;
namespace fs = std::filesystem;
namespace record = pickline::record;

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

std::unique_ptr<DashboardPage> makePage(const LiveSettings& s = {}) {
  auto page = std::make_unique<DashboardPage>([] { return pickline::cell::Cell{}; }, [s] { return s; });
  page->resize(1500, 900);
  page->show();
  return page;
}

QString newFolder(const char* stem) {
  const QString dir = QString::fromStdString(pickline::testing::uniquePath(stem));
  QDir().mkpath(dir);
  return dir;
}

// Byte offset of the end of record `count` (0 = just the magic), from the frames' own sizes.
std::uint64_t offsetAfter(const record::Recording& rec, std::size_t count) {
  std::uint64_t off = 8;  // "PLREC001"
  for (std::size_t i = 0; i < count; ++i) off += record::encode_record(rec.records[i]).size();
  return off;
}

void copyPrefix(const QString& from, const QString& to, std::uint64_t bytes) {
  std::ifstream in(from.toStdString(), std::ios::binary);
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  QVERIFY(bytes <= data.size());
  std::ofstream(to.toStdString(), std::ios::binary).write(data.data(), static_cast<std::streamsize>(bytes));
}

void makeOld(const QString& path) {
  fs::last_write_time(path.toStdString(), fs::file_time_type::clock::now() - std::chrono::minutes(2));
}

// As a run that still writes it leaves it: modified just now.
void touch(const QString& path) { fs::last_write_time(path.toStdString(), fs::file_time_type::clock::now()); }

}  // namespace

class DashboardRecordTest : public QObject {
  Q_OBJECT
 private:
  QString m_recording;  // the page's recording of the first test, for the later ones
  QString m_summary;    // the summary that run printed

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName(QStringLiteral("pickline-test"));
    QCoreApplication::setApplicationName(QStringLiteral("dashboard-record-test"));
    QSettings().clear();
  }

  // The page records the run it starts (Record on, a timestamped file in the recordings folder),
  // and the file is a `run --record` recording: the real `pickline-cli replay` reproduces the run
  // from it (every command compared, the same summary), and so does the page's own replay.
  void aRecordedDashboardRunReplays() {
    SimProcess sim;
    sim.start({"--time-scale", "20", "--count", "12", "--seed", "2", "--stream-start", "enable"});
    const QString folder = newFolder("recordings");
    auto page = makePage(settingsFor(sim));
    page->setRecordingsFolder(folder);
    page->setRecordRuns(true);
    QVERIFY(page->findChild<QCheckBox*>(QStringLiteral("recordCheck"))->isChecked());
    page->setTimeScale(20.0);
    page->setCount(12);
    QSignalSpy finished(page.get(), &DashboardPage::runFinished);
    QVERIFY(page->startLive());
    const QString rec = page->lastRecording();
    QVERIFY(rec.startsWith(folder + QStringLiteral("/run-")) && rec.endsWith(QStringLiteral(".plrec")));
    QVERIFY(!page->findChild<QCheckBox*>(QStringLiteral("recordCheck"))->isEnabled());  // not during a run
    QVERIFY2(finished.wait(120000), "the run did not end within 120 s");
    QCOMPARE(page->lastExitCode(), 0);
    sim.stop();
    const json summary = json::parse(page->lastSummary().toStdString());
    QCOMPARE(summary.at("end").get<std::string>(), std::string("completed"));

    // The file: complete, its End record holds the summary the page showed.
    const record::RecordingCheck check = record::check_recording(rec.toStdString());
    QCOMPARE(check.state, record::RecordingState::Complete);
    record::Recording r;
    QCOMPARE(record::read_recording(rec.toStdString(), r), record::ReadStatus::Ok);
    QVERIFY(r.end_record() != nullptr);
    QCOMPARE(QString::fromStdString(r.end_record()->data), page->lastSummary());
    const json header = json::parse(r.header_json());
    QCOMPARE(header.at("run").at("hold_on_alarm").get<bool>(), true);  // the Dashboard holds the line on alarms
    QCOMPARE(header.at("run").at("count").get<int>(), 12);

    // Another process replays it: the same commands, the same summary.
    QProcess cli;
    cli.start(QStringLiteral(PICKLINE_CLI), {QStringLiteral("replay"), rec, QStringLiteral("--speed"), QStringLiteral("20")});
    QVERIFY(cli.waitForFinished(120000));
    const QString err = QString::fromUtf8(cli.readAllStandardError());
    QVERIFY2(cli.exitCode() == 0, qPrintable(err));
    QCOMPARE(QString::fromUtf8(cli.readAllStandardOutput()).trimmed(), page->lastSummary().trimmed());
    QVERIFY2(err.contains(QStringLiteral(" 0 differ; summary identical to the recorded one")), qPrintable(err));

    // The page's replay of its own recording.
    auto again = makePage();
    QSignalSpy replayed(again.get(), &DashboardPage::runFinished);
    QVERIFY(again->startReplay(rec, 10.0));
    QVERIFY(again->lastRecording().isEmpty());  // a replay is not recorded
    QVERIFY(replayed.wait(120000));
    QCOMPARE(again->lastSummary(), page->lastSummary());
    m_recording = rec;
    m_summary = page->lastSummary();
  }

  // A Pause and a Continue of the operator are in the recording: the replay takes them where the
  // run took them, and reproduces it (without them it would have committed picks the run did not).
  void operatorRequestsAreRecorded() {
    SimProcess sim;
    sim.start({"--time-scale", "20", "--count", "40", "--rate", "20", "--seed", "4", "--stream-start", "enable"});
    auto page = makePage(settingsFor(sim));
    page->setRecordingsFolder(newFolder("recordings-requests"));
    page->setRecordRuns(true);
    page->setTimeScale(20.0);
    page->setCount(40);  // 2 min of line time at 20 per minute: 6 s of wall time
    QSignalSpy finished(page.get(), &DashboardPage::runFinished);
    QVERIFY(page->startLive());
    QTRY_VERIFY_WITH_TIMEOUT(page->counters().hasStatus() && page->counters().shift().picked >= 2, 60000);
    page->pauseLine();
    QTRY_VERIFY_WITH_TIMEOUT(page->counters().status().line == pickline::cellrun::LineState::Paused, 5000);
    QTest::qWait(1000);  // 20 s of line time: workpieces are let go
    QVERIFY(finished.isEmpty());
    page->continueLine();
    QTRY_VERIFY_WITH_TIMEOUT(page->counters().status().line == pickline::cellrun::LineState::Running, 5000);
    const bool ended = !finished.isEmpty() || finished.wait(120000);
    QVERIFY2(ended, qPrintable(QStringLiteral("line %1, picked %2, missed %3, detected %4, status: %5")
                                   .arg(static_cast<int>(page->counters().status().line))
                                   .arg(page->counters().shift().picked)
                                   .arg(page->counters().shift().missed)
                                   .arg(page->counters().detected())
                                   .arg(page->findChild<QLabel*>(QStringLiteral("dashboardStatus"))->text())));
    QCOMPARE(page->lastExitCode(), 0);
    sim.stop();
    const json summary = json::parse(page->lastSummary().toStdString());
    QVERIFY2(summary.at("missed").get<int>() > 0, "the pause should have let workpieces go");
    record::Recording r;
    QCOMPARE(record::read_recording(page->lastRecording().toStdString(), r), record::ReadStatus::Ok);
    int requests = 0;
    for (const auto& x : r.records)
      if (x.type == record::RecordType::Stop && (x.value & 0x80) != 0) ++requests;
    QCOMPARE(requests, 2);
    QProcess cli;
    cli.start(QStringLiteral(PICKLINE_CLI),
              {QStringLiteral("replay"), page->lastRecording(), QStringLiteral("--speed"), QStringLiteral("20")});
    QVERIFY(cli.waitForFinished(120000));
    const QString err = QString::fromUtf8(cli.readAllStandardError());
    QVERIFY2(cli.exitCode() == 0, qPrintable(err));
    QCOMPARE(QString::fromUtf8(cli.readAllStandardOutput()).trimmed(), page->lastSummary().trimmed());
  }

  // At construction the page looks at its recordings folder: a copy cut after the record before
  // the End record (clean cut) and one cut inside a record (torn) are orphaned and offered; the
  // complete recording is not, nor an orphan modified just now (a run may still write it).
  void orphanedRecordingsAreOfferedAtStart() {
    QVERIFY(!m_recording.isEmpty());
    record::Recording r;
    QCOMPARE(record::read_recording(m_recording.toStdString(), r), record::ReadStatus::Ok);
    const std::size_t n = r.records.size();
    QCOMPARE(r.records.back().type, record::RecordType::End);
    const QString folder = newFolder("orphans");
    const QString complete = folder + QStringLiteral("/complete.plrec");
    const QString clean = folder + QStringLiteral("/a-cut-clean.plrec");
    const QString torn = folder + QStringLiteral("/b-cut-torn.plrec");
    const QString busy = folder + QStringLiteral("/c-busy.plrec");
    QVERIFY(QFile::copy(m_recording, complete));
    copyPrefix(m_recording, clean, offsetAfter(r, n - 1));
    copyPrefix(m_recording, torn, offsetAfter(r, n - 1) - 7);  // the last traffic record torn too
    copyPrefix(m_recording, busy, offsetAfter(r, n - 1));
    for (const QString& p : {complete, clean, torn}) makeOld(p);
    QCOMPARE(record::check_recording(clean.toStdString()).state, record::RecordingState::Orphaned);
    QCOMPARE(record::check_recording(torn.toStdString()).end, record::ReadEnd::Torn);

    QSettings().setValue(QStringLiteral("dashboard/recordingsFolder"), folder);
    touch(busy);
    auto page = makePage();
    QCOMPARE(page->recordingsFolder(), folder);
    QTRY_VERIFY_WITH_TIMEOUT(!page->isScanningRecordings(), 20000);
    QCOMPARE(page->offeredRecordings(), (QStringList{clean, torn}));
    auto* banner = page->findChild<QFrame*>(QStringLiteral("orphanBanner"));
    QVERIFY(banner && banner->isVisible());
    const QString text = page->findChild<QLabel*>(QStringLiteral("orphanText"))->text();
    QVERIFY2(text.contains(QStringLiteral("a-cut-clean.plrec")) && text.contains(QStringLiteral("1 of 2")), qPrintable(text));

    // Keep: not offered again, also not by the next page.
    page->keepOffered();
    QCOMPARE(page->offeredRecordings(), QStringList{torn});
    // Delete asks; "No" keeps the file.
    page->setConfirmHandler([](const QString&) { return false; });
    QVERIFY(!page->deleteOffered());
    QVERIFY(QFileInfo::exists(torn));
    page->setConfirmHandler([](const QString& q) { return q.contains(QStringLiteral("b-cut-torn.plrec")); });
    QVERIFY(page->deleteOffered());
    QVERIFY(!QFileInfo::exists(torn));
    QVERIFY(page->offeredRecordings().isEmpty());
    QVERIFY(!banner->isVisible());

    touch(busy);
    auto next = makePage();
    QTRY_VERIFY_WITH_TIMEOUT(!next->isScanningRecordings(), 20000);
    QVERIFY2(next->offeredRecordings().isEmpty(), qPrintable(next->offeredRecordings().join(QLatin1Char(','))));
    QVERIFY(!next->findChild<QFrame*>(QStringLiteral("orphanBanner"))->isVisible());

    // Replay of an offered orphan: what it holds, ending "recording_ended" (as `pickline-cli replay`)
    // when the file ends before the run did (cut at 60 % of its records: a crash mid-run; a file
    // cut just before its End record replays to the run's own end).
    const QString orphan = folder + QStringLiteral("/d-orphan.plrec");
    copyPrefix(m_recording, orphan, offsetAfter(r, n * 6 / 10));
    makeOld(orphan);
    touch(busy);
    next->scanRecordings();
    QTRY_VERIFY_WITH_TIMEOUT(!next->isScanningRecordings() && next->offeredRecordings() == QStringList{orphan}, 20000);
    QSignalSpy finished(next.get(), &DashboardPage::runFinished);
    QVERIFY(next->replayOffered());
    QVERIFY(finished.wait(120000));
    const json s = json::parse(next->lastSummary().toStdString());
    QCOMPARE(s.at("end").get<std::string>(), std::string("recording_ended"));
    const json recorded = json::parse(m_summary.toStdString());
    QVERIFY(s.at("picked").get<int>() < recorded.at("picked").get<int>());  // a part of the run
    QVERIFY(next->offeredRecordings().isEmpty());
  }

  // No folder, or an empty one: nothing is offered, the banner stays hidden, nothing blocks.
  void nothingIsOfferedWithoutOrphans() {
    QSettings().setValue(QStringLiteral("dashboard/recordingsFolder"), newFolder("empty"));
    auto page = makePage();
    QTRY_VERIFY_WITH_TIMEOUT(!page->isScanningRecordings(), 20000);
    QVERIFY(page->offeredRecordings().isEmpty());
    QVERIFY(!page->findChild<QFrame*>(QStringLiteral("orphanBanner"))->isVisible());
    QSettings().setValue(QStringLiteral("dashboard/recordingsFolder"), QStringLiteral("/nonexistent/pickline/recordings"));
    auto none = makePage();
    QTRY_VERIFY_WITH_TIMEOUT(!none->isScanningRecordings(), 20000);
    QVERIFY(none->offeredRecordings().isEmpty());
  }

  // Planned versus executed against a controller whose F is 0.9 of the cell's: every level move
  // (a Jump's transfer, longer than R3 = 198 mm: it cruises) lasts T(L, 0.9 F) - T(L, F) longer
  // than planned, from the harness's own closed form with L from the simulator's logged Jump
  // targets; vertical moves do not reach F and match the plan. The trend has one point per move.
  void executedMovesAreSlowerThanPlanned() {
    SimProcess sim;
    sim.start({"--time-scale", "20", "--speed-scale", "0.9", "--count", "10", "--seed", "3", "--stream-start", "enable"});
    auto page = makePage(settingsFor(sim));
    page->setRecordRuns(false);
    page->setTimeScale(20.0);
    page->setCount(10);
    QSignalSpy finished(page.get(), &DashboardPage::runFinished);
    QVERIFY(page->startLive());
    QVERIFY(page->lastRecording().isEmpty());
    QVERIFY2(finished.wait(120000), "the run did not end within 120 s");
    QCOMPARE(page->lastExitCode(), 0);
    sim.stop();
    const double F = 450.0, A = 1000.0, J = 15000.0;  // the built-in cell, Table 1 (a)

    struct Jump {
      double t, duration, L;
    };
    std::vector<Jump> jumps;
    for (const json& e : sim.events("move_start")) {
      if (e.value("command", "") != "Jump") continue;
      const json &a = e.at("start"), &b = e.at("target");
      const double L = std::hypot(b.at("x").get<double>() - a.at("x").get<double>(),
                                  b.at("y").get<double>() - a.at("y").get<double>());
      jumps.push_back({e.at("t").get<double>(), e.at("duration").get<double>(), L});
    }
    QVERIFY(jumps.size() >= 10);  // a pick and a place Jump per picked workpiece
    QVERIFY(std::count_if(jumps.begin(), jumps.end(), [](const Jump& j) { return j.L < 1.0; }) <= 1);

    const auto& moves = page->executedMoves();
    if (qEnvironmentVariableIsSet("PICKLINE_TEST_VERBOSE")) {
      for (const Jump& j : jumps) qInfo("jump t %.4f d %.4f L %.2f", j.t, j.duration, j.L);
      for (const auto& m : moves)
        qInfo("move %s t %.4f L %.2f planned %.4f measured %.4f diff %.4f peak %.2f", 
              m.axis == pickline::motion::MoveAxis::Level ? "level" : "vert", m.start, m.distance, m.plannedDuration,
              m.measuredDuration, m.durationDifference, m.measuredPeakSpeed);
    }
    QCOMPARE(moves.size(), page->executedMoveCount());  // the run is shorter than the 5 min window
    std::size_t level = 0;
    for (const Jump& j : jumps) {
      const pickline::gui::ExecutedMove* found = nullptr;
      int inside = 0;
      for (const auto& m : moves)
        if (m.axis == pickline::motion::MoveAxis::Level && m.start >= j.t - 0.002 && m.start < j.t + j.duration) {
          found = &m;
          ++inside;
        }
      if (j.L < 1.0) {  // a Jump straight up and down (the first, from home): no level move
        QCOMPARE(inside, 0);
        continue;
      }
      QCOMPARE(inside, 1);  // exactly one level move per Jump
      ++level;
      const double expected = pickline::testing::restToRestTime(j.L, 0.9 * F, A, J) -
                              pickline::testing::restToRestTime(j.L, F, A, J);
      QVERIFY2(j.L > 200.0 && expected > 0.01, qPrintable(QString::number(j.L)));  // all cruise (R3 = 191 mm at 405)
      QVERIFY2(std::abs(found->distance - j.L) < 0.05, qPrintable(QStringLiteral("%1 vs %2").arg(found->distance).arg(j.L)));
      QVERIFY2(std::abs(found->durationDifference - expected) < 0.002,
               qPrintable(QStringLiteral("Jump at %1: executed - planned %2 s, expected %3 s")
                              .arg(j.t)
                              .arg(found->durationDifference)
                              .arg(expected)));
      QVERIFY(found->durationDifference > 0.0);
      QVERIFY(std::abs(found->measuredPeakSpeed - 0.9 * F) < 0.5);
      QVERIFY(std::abs(found->plannedPeakSpeed - F) < 1e-6);
    }
    QCOMPARE(level, static_cast<std::size_t>(std::count_if(jumps.begin(), jumps.end(), [](const Jump& j) { return j.L >= 1.0; })));
    std::size_t vertical = 0;
    for (const auto& m : moves) {
      if (m.axis != pickline::motion::MoveAxis::Vertical) continue;
      ++vertical;
      const double expected = pickline::testing::restToRestTime(m.distance, 0.9 * F, A, J) -
                              pickline::testing::restToRestTime(m.distance, F, A, J);
      QVERIFY2(std::abs(m.durationDifference - expected) < 0.002,
               qPrintable(QStringLiteral("vertical %1 mm: %2 s, expected %3 s").arg(m.distance).arg(m.durationDifference).arg(expected)));
    }
    QVERIFY(vertical >= jumps.size());  // a rise and a descent per Jump (the last descent may end after the run)
    QCOMPARE(level + vertical, moves.size());

    // The trend: one point per move, at its start, executed - planned in ms.
    auto* chart = page->findChild<pickline::widgets::TrendChart*>(QStringLiteral("moveDurationChart"));
    QVERIFY(chart);
    QCOMPARE(chart->points().size(), moves.size());
    for (std::size_t i = 0; i < moves.size(); ++i) {
      QCOMPARE(chart->points()[i].t, moves[i].start);
      QCOMPARE(chart->points()[i].value, 1e3 * moves[i].durationDifference);
      if (moves[i].axis == pickline::motion::MoveAxis::Level) QVERIFY(chart->points()[i].value > 10.0);
    }
  }
};

QTEST_MAIN(DashboardRecordTest)
#include "dashboard_record_test.moc"
