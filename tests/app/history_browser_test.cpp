// The history browser (app/gui/HistoryBrowser, docs/history.md "GUI") on real SQLite files written
// through pickline_history's HistoryWriter:
//  - seeded random filters (shift or time range, kinds, outcomes, causes) chosen in the window's
//    lists return exactly the rows of an SQL query written here and run with the sqlite3 C library;
//    sorting by a column orders those rows; the table model reads only the pages it shows;
//  - the CSV export equals the stdout of the real `pickline-cli history --csv` for the same filter;
//  - the shift report of a small hand-made history shows hand-computed figures, equals
//    `pickline-cli history --report`, and is written as PDF (starts with %PDF, the expected page
//    count) and PNG (decodes, expected size, not blank);
//  - File > Shift history... of the main window opens the browser.
#include <sqlite3.h>

#include <QAction>
#include <QJsonDocument>
#include <QJsonObject>
#include <QListWidget>
#include <QMenuBar>
#include <QProcess>
#include <QRegularExpression>
#include <QStandardPaths>
#include <QTableView>
#include <QTemporaryDir>
#include <QTimeZone>
#include <QtTest>

#include <cmath>
#include <random>

#include "HistoryBrowser.h"
#include "HistoryPickModel.h"
#include "MainWindow.h"
#include "ShiftReportPainter.h"
#include "property_env.hpp"

using namespace pickline::history;
using pickline::gui::HistoryBrowser;
using pickline::gui::HistoryPickModel;
using Filter = pickline::gui::HistoryBrowser::Filter;

namespace {

double utcOf(const char* iso) { return static_cast<double>(QDateTime::fromString(iso, Qt::ISODate).toMSecsSinceEpoch()) * 1e-3; }

// Rows "run/epoch/id" of an SQL query, run with the sqlite3 C library (not through Qt SQL).
QStringList sqliteKeys(const QString& path, const QString& sql) {
  QStringList out;
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.toUtf8().constData(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) return {"<open failed>"};
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(db, sql.toUtf8().constData(), -1, &st, nullptr) != SQLITE_OK) {
    out << QStringLiteral("<sql error: %1>").arg(sqlite3_errmsg(db));
  } else {
    while (sqlite3_step(st) == SQLITE_ROW)
      out << QStringLiteral("%1/%2/%3").arg(sqlite3_column_int64(st, 0)).arg(sqlite3_column_int64(st, 1)).arg(sqlite3_column_int64(st, 2));
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  return out;
}

QStringList modelKeys(const HistoryPickModel& m) {
  QStringList out;
  for (int r = 0; r < m.rowCount(); ++r) {
    const PickRow p = m.pickAt(r);
    out << QStringLiteral("%1/%2/%3").arg(p.runId).arg(p.epoch).arg(p.workpieceId);
  }
  return out;
}

QString quoted(const QStringList& tokens) {
  QStringList q;
  for (const QString& t : tokens) q << "'" + t + "'";
  return q.join(',');
}

QByteArray runCli(const QStringList& args, int* exitCode = nullptr) {
  QProcess p;
  p.start(QStringLiteral(PICKLINE_CLI), args);
  if (!p.waitForFinished(60000)) return "<timeout>";
  if (exitCode) *exitCode = p.exitCode();
  return p.readAllStandardOutput();
}

QByteArray readAll(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray("<missing>");
}

PickRow makePick(quint64 id, const QString& kind, const QString& outcome, const QString& cause, double utc) {
  PickRow p;
  p.workpieceId = id;
  p.kind = kind;
  p.detected = !kind.isEmpty();
  p.detectionTime = static_cast<double>(id) * 0.5;
  p.detectionX = 100.0;
  p.detectionY = static_cast<double>(id % 17) - 8.0;
  p.outcome = outcome;
  p.cause = cause;
  p.decidedUtc = utc;
  if (outcome == "picked") {
    p.committed = true;
    p.predictedPickTime = p.detectionTime + 1.5;
    p.predictedX = 400.0;
    p.predictedY = p.detectionY;
    p.measured = true;
    p.executedPickTime = p.predictedPickTime;
  }
  return p;
}

}  // namespace

class HistoryBrowserTest : public QObject {
  Q_OBJECT
 private:
  QTemporaryDir m_dir;
  QString m_random;  // a seeded random history over two shifts
  QString m_small;   // the hand-made history of the report test

  void writeRandomHistory() {
    m_random = m_dir.filePath("random.sqlite");
    HistoryWriter w(m_random, {});
    QString why;
    QVERIFY2(w.start(&why), qPrintable(why));
    std::mt19937_64 rng(pickline::testing::property_seed());
    const QStringList kinds{"white_round", "black_square", "red_disc", ""};
    const QStringList causes{"left_while_busy", "grip_missed", "unreachable", "not_detected", "refused"};
    std::uniform_real_distribution<double> u(0.0, 1.0);
    // Two runs, 05:00 - 07:00 UTC: shifts 2026-12-14.3 (22:00-06:00) and 2026-12-15.1 (06:00-14:00).
    const double start = utcOf("2026-12-15T05:00:00Z");
    for (int run = 0; run < 2; ++run) {
      RunRow r;
      r.uuid = QStringLiteral("run-%1").arg(run);
      r.source = "live";
      r.startedUtc = start + run * 3600.0;
      w.beginRun(r);
      for (int i = 0; i < 400; ++i) {
        const double kr = u(rng);  // 4 % id gaps
        const QString kind = kr < 0.04 ? QString() : kinds[static_cast<int>((kr - 0.04) / 0.96 * 2.999)];
        const double o = u(rng);
        const QString outcome = kind.isEmpty() ? "missed" : o < 0.8 ? "picked" : o < 0.95 ? "missed" : "unfinished";
        const QString cause = outcome == "picked" ? "" : kind.isEmpty() ? "not_detected" : outcome == "unfinished" ? "unfinished"
                                                                                          : causes[static_cast<int>(u(rng) * 4.999)];
        PickRow p = makePick(static_cast<quint64>(i), kind, outcome, cause, r.startedUtc + i * 9.0 + u(rng) * 4.0);
        p.epoch = i < 200 ? 0 : 1;
        if (p.measured) {
          p.timingErrorMs = (u(rng) - 0.5) * 8.0;
          p.positionErrorMm = u(rng) * 2.0;
        }
        w.addPick(r.uuid, p);
      }
    }
    w.stop();
    QVERIFY2(w.error().isEmpty(), qPrintable(w.error()));
  }

  void writeSmallHistory() {
    // Shift 2026-12-15.1 (06:00-14:00 UTC, planned 8 h): running 06:30-08:30 (lost), 09:00-12:00
    // (stopped): 5 h. 90 picked (60 white_round, 30 black_square), 6 missed (4 left_while_busy,
    // 2 unreachable), 1 unfinished; 3 alarms; one link loss. Shift 2026-12-15.2 holds 65 alarms.
    m_small = m_dir.filePath("small.sqlite");
    HistoryWriter w(m_small, {});
    QString why;
    QVERIFY2(w.start(&why), qPrintable(why));
    RunRow r;
    r.uuid = "s";
    r.source = "live";
    r.startedUtc = utcOf("2026-12-15T06:30:00Z");
    w.beginRun(r);
    auto line = [&](const char* at, const char* ev) {
      LinkEventRow e;
      e.utc = utcOf(at);
      e.link = "line";
      e.event = ev;
      w.addLinkEvent("s", e);
    };
    line("2026-12-15T06:30:00Z", "running");
    line("2026-12-15T08:30:00Z", "lost");
    line("2026-12-15T09:00:00Z", "running");
    line("2026-12-15T12:00:00Z", "stopped");
    const double t0 = utcOf("2026-12-15T06:31:00Z");
    for (int i = 1; i <= 90; ++i) {
      PickRow p = makePick(static_cast<quint64>(i), i <= 60 ? "white_round" : "black_square", "picked", "", t0 + i * 60.0);
      p.timingErrorMs = (i % 2 == 0 ? 0.1 : -0.1) * i;  // |e| = 0.1 i
      p.positionErrorMm = 0.02 * i;
      w.addPick("s", p);
    }
    for (int i = 91; i <= 96; ++i)
      w.addPick("s", makePick(static_cast<quint64>(i), "white_round", "missed", i <= 94 ? "left_while_busy" : "unreachable", t0 + i * 60.0));
    w.addPick("s", makePick(97, "black_square", "unfinished", "unfinished", t0 + 97 * 60.0));
    const int ids[] = {22, 23, 22};
    for (int k = 0; k < 3; ++k) {
      AlarmRow a;
      a.utc = utcOf("2026-12-15T08:29:00Z") + k * 10.0;
      a.alarmId = ids[k];
      a.text = ids[k] == 22 ? "servo overcurrent" : "encoder count lost";
      w.addAlarm("s", a);
    }
    for (int k = 0; k < 65; ++k) {
      AlarmRow a;
      a.utc = utcOf("2026-12-15T15:00:00Z") + k * 60.0;
      a.alarmId = 100 + k;
      a.text = QStringLiteral("alarm number %1").arg(k);
      w.addAlarm("s", a);
    }
    w.endRun("s", utcOf("2026-12-15T16:10:00Z"), "completed", "{}");
    w.stop();
    QVERIFY2(w.error().isEmpty(), qPrintable(w.error()));
  }

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QVERIFY(m_dir.isValid());
    writeRandomHistory();
    writeSmallHistory();
  }

  void filtersReturnTheRowsOfAnIndependentQuery() {
    HistoryBrowser b({}, false);
    QString why;
    QVERIFY2(b.openHistory(m_random, &why), qPrintable(why));
    QCOMPARE(b.shiftNames(), (QStringList{"2026-12-14.3", "2026-12-15.1"}));
    std::mt19937_64 rng(pickline::testing::property_seed() + 1);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const QStringList kinds{"", "black_square", "red_disc", "white_round"};
    const QStringList outcomes{"picked", "missed", "unfinished"};
    const QStringList causes{"", "grip_missed", "left_while_busy", "not_detected", "refused", "unfinished", "unreachable"};
    QCOMPARE(qsizetype(b.filterList(Filter::Kind)->count()), kinds.size());
    QCOMPARE(qsizetype(b.filterList(Filter::Cause)->count()), causes.size());
    const auto subset = [&](const QStringList& all) {
      QStringList s;
      for (const QString& t : all)
        if (u(rng) < 0.6) s << t;
      return s;
    };
    const std::size_t cases = pickline::testing::property_cases(40);
    int nonEmpty = 0;
    for (std::size_t c = 0; c < cases; ++c) {
      QStringList where;
      if (u(rng) < 0.5) {
        const QString shift = u(rng) < 0.5 ? "2026-12-14.3" : "2026-12-15.1";
        QVERIFY(b.selectShift(shift));
        where << QStringLiteral("shift_id = (SELECT id FROM shifts WHERE name = '%1')").arg(shift);
      } else {
        // Whole seconds: the range editors show seconds.
        const double from = utcOf("2026-12-15T05:00:00Z") + std::floor(u(rng) * 7200.0);
        const double to = from + std::floor(u(rng) * 3600.0);
        b.selectTimeRange(from, to);
        where << QStringLiteral("decided_utc >= %1 AND decided_utc < %2").arg(from, 0, 'f', 0).arg(to, 0, 'f', 0);
      }
      const QStringList k = subset(kinds), o = subset(outcomes), ca = subset(causes);
      b.setChecked(Filter::Kind, k);
      b.setChecked(Filter::Outcome, o);
      b.setChecked(Filter::Cause, ca);
      where << QStringLiteral("kind IN (%1)").arg(quoted(k)) << QStringLiteral("outcome IN (%1)").arg(quoted(o))
            << QStringLiteral("cause IN (%1)").arg(quoted(ca));
      const QStringList expected =
          (k.isEmpty() || o.isEmpty() || ca.isEmpty())
              ? QStringList{}
              : sqliteKeys(m_random, "SELECT run_id, epoch, workpiece_id FROM picks WHERE " + where.join(" AND ") +
                                         " ORDER BY decided_utc, run_id, epoch, workpiece_id");
      QCOMPARE(modelKeys(*b.pickModel()), expected);
      QVERIFY(b.statusText().startsWith(QString::number(expected.size()) + " picks"));
      if (!expected.isEmpty()) ++nonEmpty;
    }
    QVERIFY(nonEmpty >= static_cast<int>(cases) / 4);  // the filters were not all empty

    // Sorting by timing error, descending: the same rows, ordered by the column, unmeasured (NULL) last.
    QVERIFY(b.selectShift("2026-12-15.1"));
    for (Filter f : {Filter::Kind, Filter::Outcome, Filter::Cause}) {
      QStringList all;
      for (int i = 0; i < b.filterList(f)->count(); ++i) all << b.filterList(f)->item(i)->data(Qt::UserRole).toString();
      b.setChecked(f, all);
    }
    const QStringList timeOrder = modelKeys(*b.pickModel());
    QCOMPARE(timeOrder, sqliteKeys(m_random, "SELECT run_id, epoch, workpiece_id FROM picks WHERE decided_utc >= " +
                                                 QString::number(utcOf("2026-12-15T06:00:00Z"), 'f', 0) +
                                                 " AND decided_utc < " + QString::number(utcOf("2026-12-15T14:00:00Z"), 'f', 0) +
                                                 " ORDER BY decided_utc, run_id, epoch, workpiece_id"));
    const int col = static_cast<int>(PickColumn::TimingErrorMs);
    b.pickTable()->sortByColumn(col, Qt::DescendingOrder);
    const HistoryPickModel& m = *b.pickModel();
    QStringList sorted = modelKeys(m), a = timeOrder;
    std::sort(sorted.begin(), sorted.end());
    std::sort(a.begin(), a.end());
    QCOMPARE(sorted, a);
    bool nullSeen = false;
    for (int r = 1; r < m.rowCount(); ++r) {
      const QVariant prev = m.data(m.index(r - 1, col), HistoryPickModel::RawRole);
      const QVariant cur = m.data(m.index(r, col), HistoryPickModel::RawRole);
      if (!cur.isValid()) nullSeen = true;
      if (!prev.isValid()) QVERIFY2(!cur.isValid(), "a measured pick after an unmeasured one");
      else if (cur.isValid()) QVERIFY(prev.toDouble() >= cur.toDouble());
    }
    QVERIFY(nullSeen);
  }

  void theTableReadsOnlyThePagesItShows() {
    HistoryBrowser b({}, false);
    QVERIFY(b.openHistory(m_random));
    QVERIFY(b.selectShift("2026-12-15.1"));
    b.show();
    QVERIFY(QTest::qWaitForWindowExposed(&b));
    QTest::qWait(50);
    const HistoryPickModel& m = *b.pickModel();
    QVERIFY(m.rowCount() > 2 * HistoryPickModel::kPageRows);  // more rows than the pages read below
    QVERIFY2(m.rowsRead() <= HistoryPickModel::kPageRows, qPrintable(QString::number(m.rowsRead())));
    b.pickTable()->scrollToBottom();
    QTest::qWait(50);
    QVERIFY(m.cachedPages() <= 3);
    QVERIFY(m.rowsRead() < m.rowCount());
  }

  void csvExportEqualsTheCli() {
    HistoryBrowser b({}, false);
    QVERIFY(b.openHistory(m_random));
    struct Case {
      QString shift;
      const char* from;
      const char* to;
      QStringList kinds, outcomes, causes;
    };
    const QList<Case> cases{
        {"2026-12-15.1", nullptr, nullptr, {"white_round"}, {"picked", "missed"}, {}},
        {"2026-12-14.3", nullptr, nullptr, {}, {"missed"}, {"grip_missed", "not_detected"}},
        {{}, "2026-12-15T05:30:00Z", "2026-12-15T06:10:00Z", {"black_square", "red_disc"}, {}, {}},
        {"2026-12-15.1", nullptr, nullptr, {}, {}, {}},
    };
    for (const Case& c : cases) {
      QStringList args{"history", m_random, "--csv"};
      if (!c.shift.isEmpty()) {
        QVERIFY(b.selectShift(c.shift));
        args << "--shift" << c.shift;
      } else {
        b.selectTimeRange(utcOf(c.from), utcOf(c.to));
        args << "--from" << c.from << "--to" << c.to;
      }
      const auto choose = [&](Filter f, const QStringList& tokens, const char* flag) {
        QStringList all;
        for (int i = 0; i < b.filterList(f)->count(); ++i) all << b.filterList(f)->item(i)->data(Qt::UserRole).toString();
        b.setChecked(f, tokens.isEmpty() ? all : tokens);
        for (const QString& t : tokens) args << flag << t;
      };
      choose(Filter::Kind, c.kinds, "--kind");
      choose(Filter::Outcome, c.outcomes, "--outcome");
      choose(Filter::Cause, c.causes, "--cause");
      const QString file = m_dir.filePath("export.csv");
      QString why;
      QVERIFY2(b.exportCsv(file, &why), qPrintable(why));
      int code = -1;
      const QByteArray cli = runCli(args, &code);
      QCOMPARE(code, 0);
      const QByteArray gui = readAll(file);
      QVERIFY(gui.count('\n') > 1);  // a header and rows
      QCOMPARE(gui, cli);
      QCOMPARE(gui.count('\n') - 1, qsizetype(b.pickModel()->rowCount()));
    }
    // A file that cannot be written: an error naming it, no crash.
    QString why;
    QVERIFY(!b.exportCsv(m_dir.filePath("no/such/dir/x.csv"), &why));
    QVERIFY(why.contains("no/such/dir"));
  }

  void shiftReportShowsHandComputedFigures() {
    HistoryBrowser b({}, false);
    QVERIFY(b.openHistory(m_small));
    QVERIFY(b.selectShift("2026-12-15.1"));
    const auto r = b.currentReport();
    QVERIFY(r);
    // Hand-computed (see writeSmallHistory): running 5 h of 8 h; 90/300 and 90/480 picks/min;
    // |timing error| 0.1 i for i = 1..90: mean 4.55, nearest-rank p95 = the 86th = 8.6; position
    // 0.02 i: mean 0.91, p95 1.72.
    QCOMPARE(r->plannedS, 28800.0);
    QCOMPARE(r->runningS, 18000.0);
    QCOMPARE(r->availability, 0.625);
    QCOMPARE(r->workpieces, qint64(97));
    QCOMPARE(r->picked, qint64(90));
    QCOMPARE(r->missed, qint64(6));
    QCOMPARE(r->unfinished, qint64(1));
    QCOMPARE(r->missesByCause.value("left_while_busy"), qint64(4));
    QCOMPARE(r->missesByCause.value("unreachable"), qint64(2));
    QCOMPARE(r->missesByCause.value("unfinished"), qint64(1));
    QCOMPARE(r->byKind.value("white_round"), qint64(60));
    QCOMPARE(r->byKind.value("black_square"), qint64(30));
    QVERIFY(std::abs(r->picksPerMinRunning - 0.3) < 1e-12);
    QVERIFY(std::abs(r->picksPerMinPlanned - 0.1875) < 1e-12);
    QVERIFY(std::abs(r->timingErrorMeanMs - 4.55) < 1e-9);
    QVERIFY(std::abs(r->timingErrorP95Ms - 8.6) < 1e-9);
    QVERIFY(std::abs(r->positionErrorMeanMm - 0.91) < 1e-9);
    QVERIFY(std::abs(r->positionErrorP95Mm - 1.72) < 1e-9);
    QCOMPARE(r->alarms.size(), qsizetype(3));
    QCOMPARE(r->linkLosses, qint64(1));
    QCOMPARE(r->runs, qint64(1));

    // The printed figures.
    QMap<QString, QString> shown;
    for (const auto& f : pickline::gui::shiftReportFigures(*r)) shown.insert(f.label, f.value);
    QCOMPARE(shown.value("Planned time (shift window)"), QString("8:00:00"));
    QCOMPARE(shown.value("Running time"), QString("5:00:00"));
    QCOMPARE(shown.value("Availability (running / planned)"), QString("62.5 %"));
    QCOMPARE(shown.value("Workpieces"), QString("97"));
    QCOMPARE(shown.value("Picked"), QString("90"));
    QCOMPARE(shown.value("Missed"), QString("6"));
    QCOMPARE(shown.value("Unfinished"), QString("1"));
    QCOMPARE(shown.value("Picks/min (running time)"), QString("0.30"));
    QCOMPARE(shown.value("Picks/min (planned time)"), QString("0.19"));
    QCOMPARE(shown.value("Timing error |mean| / p95"), QString("4.55 / 8.60 ms"));
    QCOMPARE(shown.value("Position error mean / p95"), QString("0.91 / 1.72 mm"));
    QCOMPARE(shown.value("Alarms"), QString("3"));
    QCOMPARE(shown.value("Link losses"), QString("1"));

    // The same figures as `pickline-cli history --report`.
    int code = -1;
    const QJsonObject cli = QJsonDocument::fromJson(runCli({"history", m_small, "--shift", "2026-12-15.1", "--report"}, &code)).object();
    QCOMPARE(code, 0);
    QCOMPARE(cli.value("availability").toDouble(), r->availability);
    QCOMPARE(cli.value("running_s").toDouble(), r->runningS);
    QCOMPARE(cli.value("picked").toInteger(), r->picked);
    QCOMPARE(cli.value("picks_per_min_running").toDouble(), r->picksPerMinRunning);
    QCOMPARE(cli.value("misses_by_cause").toObject().value("left_while_busy").toInteger(), qint64(4));
    QCOMPARE(cli.value("alarms").toArray().size(), r->alarms.size());

    // In time-range mode there is no shift report.
    b.selectTimeRange(utcOf("2026-12-15T06:00:00Z"), utcOf("2026-12-15T07:00:00Z"));
    QVERIFY(!b.currentReport());
    QString why;
    QVERIFY(!b.exportReport(m_dir.filePath("none.pdf"), &why));
    QVERIFY(why.contains("shift"));
  }

  void reportIsWrittenAsPdfAndPng() {
    HistoryBrowser b({}, false);
    QVERIFY(b.openHistory(m_small));
    // 3 alarms: one page. 65 alarms: 18 on page 1, 44 on page 2, 3 on page 3.
    const QList<QPair<QString, int>> shifts{{"2026-12-15.1", 1}, {"2026-12-15.2", 3}};
    for (const auto& [shift, pages] : shifts) {
      QVERIFY(b.selectShift(shift));
      const QString pdf = m_dir.filePath(shift + ".pdf");
      QString why;
      QVERIFY2(b.exportReport(pdf, &why), qPrintable(why));
      const QByteArray bytes = readAll(pdf);
      QVERIFY(bytes.startsWith("%PDF-"));
      QVERIFY(bytes.trimmed().endsWith("%%EOF"));
      QCOMPARE(static_cast<int>(QString::fromLatin1(bytes).count(QRegularExpression("/Type\\s*/Page(?![a-zA-Z])"))), pages);
      const auto count = QRegularExpression("/Type\\s*/Pages\\b[^>]*?/Count\\s+(\\d+)").match(QString::fromLatin1(bytes));
      QVERIFY(count.hasMatch());
      QCOMPARE(count.captured(1).toInt(), pages);

      const QString png = m_dir.filePath(shift + ".png");
      QVERIFY2(b.exportReport(png, &why), qPrintable(why));
      QImage image;
      QVERIFY(image.load(png, "PNG"));
      // 2 device px per logical px; the pages 794 x 1123 one below the other with an 8 px gap.
      QCOMPARE(image.width(), 1588);
      QCOMPARE(image.height(), static_cast<int>(std::ceil((1123.0 * pages + 8.0 * (pages - 1)) * 2.0)));
      int dark = 0;
      for (int y = 0; y < 400; y += 2)
        for (int x = 0; x < image.width(); x += 2)
          if (qGray(image.pixel(x, y)) < 100) ++dark;
      QVERIFY2(dark > 500, qPrintable(QString::number(dark)));  // the title and the tiles are drawn
    }
  }

  // docs/screenshots: only with PICKLINE_SCREENSHOT_DIR set (run under Xvfb, QT_QPA_PLATFORM=xcb).
  void screenshots() {
    const QString dir = qEnvironmentVariable("PICKLINE_SCREENSHOT_DIR");
    if (dir.isEmpty()) QSKIP("PICKLINE_SCREENSHOT_DIR not set");
    HistoryBrowser b({}, false);
    QVERIFY(b.openHistory(m_random));
    QVERIFY(b.selectShift("2026-12-15.1"));
    b.resize(1500, 900);
    b.show();
    QVERIFY(QTest::qWaitForWindowExposed(&b));
    b.setChecked(Filter::Outcome, {"missed", "unfinished"});
    QTest::qWait(200);
    QVERIFY(b.grab().save(dir + "/history-browser.png"));
    b.setChecked(Filter::Outcome, {"picked", "missed", "unfinished"});
    QVERIFY(b.openHistory(m_small));
    QVERIFY(b.selectShift("2026-12-15.1"));
    b.showPage(1);
    QTest::qWait(200);
    QVERIFY(b.grab().save(dir + "/history-browser-report.png"));
    QString why;
    QVERIFY2(b.exportReport(dir + "/shift-report.png", &why), qPrintable(why));
  }

  void mainWindowFileMenuOpensTheBrowser() {
    pickline::gui::MainWindow::Options o;
    o.useSettings = false;
    pickline::gui::MainWindow w(o);
    QAction* open = nullptr;
    for (QAction* a : w.menuBar()->actions().first()->menu()->actions())
      if (a->text().startsWith("Shift &history")) open = a;
    QVERIFY(open);
    open->trigger();
    auto* browser = w.findChild<HistoryBrowser*>("historyBrowser");
    QVERIFY(browser);
    QVERIFY(browser->isVisible());
    QVERIFY(browser->statusText().startsWith("No history file open"));
    open->trigger();  // raised again, not a second window
    QCOMPARE(w.findChildren<HistoryBrowser*>().size(), qsizetype(1));
    browser->close();
  }
};

QTEST_MAIN(HistoryBrowserTest)
#include "history_browser_test.moc"
