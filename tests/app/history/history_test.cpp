// History in SQLite (app/history, docs/history.md) on real files: schema version and WAL checked
// with the sqlite3 C library (not through the code under test), the migration of a version-1
// file written here from the documented DDL, shifts, the writer's batches, queries, CSV, and a
// shift report whose figures are worked out by hand.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <QCoreApplication>
#include <QDateTime>
#include <QTimeZone>
#include <cmath>
#include <filesystem>
#include <random>

#include "History.h"

namespace fs = std::filesystem;
using namespace pickline::history;

namespace {

QString tempDb(const std::string& stem) {
  static std::random_device rd;
  static const fs::path dir = fs::temp_directory_path() / ("pickline-history-test-" + std::to_string(rd()));
  fs::create_directories(dir);
  static int n = 0;
  return QString::fromStdString((dir / (stem + std::to_string(++n) + ".sqlite")).string());
}

double utcOf(const char* iso) { return static_cast<double>(QDateTime::fromString(iso, Qt::ISODate).toMSecsSinceEpoch()) * 1e-3; }

// A value read with the sqlite3 C library.
std::string sqliteScalar(const QString& path, const char* sql) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(path.toStdString().c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* st = nullptr;
  std::string out = "<error>";
  if (sqlite3_prepare_v2(db, sql, -1, &st, nullptr) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW) {
    const unsigned char* t = sqlite3_column_text(st, 0);
    out = t ? reinterpret_cast<const char*>(t) : "<null>";
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  return out;
}

void sqliteExec(const QString& path, const char* sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.toStdString().c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  ASSERT_EQ(sqlite3_exec(db, sql, nullptr, nullptr, &err), SQLITE_OK) << (err ? err : "");
  sqlite3_close(db);
}

PickRow pick(int id, const char* kind, const char* outcome, const char* cause, double utc) {
  PickRow p;
  p.workpieceId = static_cast<quint64>(id);
  p.kind = kind;
  p.detected = true;
  p.detectionTime = id;
  p.detectionX = 100.0 + id;
  p.detectionY = -5.0;
  p.outcome = outcome;
  p.cause = cause;
  p.decidedUtc = utc;
  if (QString(outcome) == "picked") {
    p.committed = true;
    p.predictedPickTime = id + 2.0;
    p.measured = true;
    p.executedPickTime = id + 2.0 + id * 1e-3;
    p.timingErrorMs = id;  // 1 .. n ms
    p.positionErrorMm = 0.1 * id;
  }
  return p;
}

}  // namespace

TEST(History, NewFileHasTheCurrentSchemaVersionAndIsInWalMode) {
  const QString path = tempDb("new");
  HistoryDatabase db;
  QString why;
  ASSERT_TRUE(db.open(path, &why)) << why.toStdString();
  EXPECT_EQ(db.schemaVersion(), kSchemaVersion);
  db.close();
  EXPECT_EQ(sqliteScalar(path, "PRAGMA user_version"), std::to_string(kSchemaVersion));
  EXPECT_EQ(sqliteScalar(path, "PRAGMA journal_mode"), "wal");
  EXPECT_EQ(sqliteScalar(path, "SELECT value FROM meta WHERE key='shift_pattern'"), "06:00,14:00,22:00");
}

TEST(History, VersionOneFileIsMigratedAndKeepsItsRows) {
  const QString path = tempDb("v1");
  // Version 1 as documented in docs/history.md (no detection position, no picks_by_time index).
  sqliteExec(path,
             "CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);"
             "CREATE TABLE shifts(id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE, planned_start_utc REAL NOT NULL, planned_end_utc REAL NOT NULL);"
             "CREATE TABLE runs(id INTEGER PRIMARY KEY, uuid TEXT NOT NULL UNIQUE, source TEXT NOT NULL, cell TEXT NOT NULL DEFAULT '', started_utc REAL NOT NULL, ended_utc REAL, end_reason TEXT NOT NULL DEFAULT '', summary_json TEXT NOT NULL DEFAULT '', recording TEXT NOT NULL DEFAULT '');"
             "CREATE TABLE picks(id INTEGER PRIMARY KEY, run_id INTEGER NOT NULL REFERENCES runs(id), shift_id INTEGER NOT NULL REFERENCES shifts(id), epoch INTEGER NOT NULL, workpiece_id INTEGER NOT NULL, kind TEXT NOT NULL, detected INTEGER NOT NULL, detection_time REAL, arrival_time REAL, decision_time REAL, committed INTEGER NOT NULL, predicted_pick_time REAL, predicted_x REAL, predicted_y REAL, place_index INTEGER, measured INTEGER NOT NULL, executed_pick_time REAL, tool_x REAL, tool_y REAL, timing_error_ms REAL, position_error_mm REAL, outcome TEXT NOT NULL, cause TEXT NOT NULL, message TEXT NOT NULL, error_id INTEGER NOT NULL, decided_utc REAL NOT NULL, UNIQUE(run_id, epoch, workpiece_id));"
             "CREATE INDEX picks_by_shift ON picks(shift_id, outcome);"
             "CREATE TABLE alarms(id INTEGER PRIMARY KEY, run_id INTEGER NOT NULL REFERENCES runs(id), shift_id INTEGER NOT NULL REFERENCES shifts(id), utc REAL NOT NULL, alarm_id INTEGER NOT NULL, text TEXT NOT NULL, acknowledged_utc REAL, cleared_utc REAL);"
             "CREATE TABLE link_events(id INTEGER PRIMARY KEY, run_id INTEGER NOT NULL REFERENCES runs(id), shift_id INTEGER NOT NULL REFERENCES shifts(id), utc REAL NOT NULL, link TEXT NOT NULL, event TEXT NOT NULL, detail TEXT NOT NULL);"
             "INSERT INTO meta VALUES('shift_pattern', '06:00,18:00');"
             "INSERT INTO shifts VALUES(1, '2026-12-15.1', 1797314400, 1797357600);"
             "INSERT INTO runs(id, uuid, source, started_utc) VALUES(1, 'old-run', 'live', 1797316000);"
             "INSERT INTO picks(run_id, shift_id, epoch, workpiece_id, kind, detected, detection_time, committed, measured, outcome, cause, message, error_id, decided_utc) "
             "VALUES(1, 1, 0, 42, 'white_round', 1, 12.5, 0, 0, 'missed', 'left_while_busy', '', 0, 1797316100);"
             "PRAGMA user_version = 1;");
  HistoryDatabase db;
  QString why;
  ASSERT_TRUE(db.open(path, &why)) << why.toStdString();
  EXPECT_EQ(db.schemaVersion(), 2);
  const auto rows = db.picks({});
  ASSERT_EQ(rows.size(), 1);
  EXPECT_EQ(rows[0].workpieceId, 42u);
  EXPECT_EQ(rows[0].cause, "left_while_busy");
  EXPECT_DOUBLE_EQ(rows[0].detectionTime, 12.5);
  EXPECT_DOUBLE_EQ(rows[0].detectionX, 0.0);  // new column, NULL in migrated rows
  EXPECT_EQ(db.shiftPattern().toString(), "06:00,18:00");  // the file's own settings are kept
  // New rows use the new columns.
  ASSERT_TRUE(db.begin());
  PickRow p = pick(43, "black_square", "picked", "", 1797316200);
  p.runId = 1;
  p.shiftId = db.shiftIdAt(p.decidedUtc);
  ASSERT_TRUE(db.upsertPick(p, &why)) << why.toStdString();
  ASSERT_TRUE(db.commit());
  db.close();
  EXPECT_EQ(sqliteScalar(path, "PRAGMA user_version"), "2");
  EXPECT_EQ(sqliteScalar(path, "SELECT count(*) FROM sqlite_master WHERE name='picks_by_time'"), "1");
  EXPECT_EQ(sqliteScalar(path, "SELECT detection_x FROM picks WHERE workpiece_id = 43"), "143.0");
  EXPECT_EQ(sqliteScalar(path, "PRAGMA integrity_check"), "ok");
}

TEST(History, NewerOrForeignFilesAreRefusedWithTheReason) {
  const QString newer = tempDb("newer");
  sqliteExec(newer, "CREATE TABLE x(a); PRAGMA user_version = 99;");
  HistoryDatabase db;
  QString why;
  EXPECT_FALSE(db.open(newer, &why));
  EXPECT_TRUE(why.contains("99")) << why.toStdString();
  const QString foreign = tempDb("foreign");
  sqliteExec(foreign, "CREATE TABLE x(a);");
  EXPECT_FALSE(db.open(foreign, &why));
  EXPECT_TRUE(why.contains("user_version")) << why.toStdString();
  const QString text = tempDb("text");
  { std::FILE* f = std::fopen(text.toStdString().c_str(), "w"); std::fputs("this is not a database, just some text that is long enough", f); std::fclose(f); }
  EXPECT_FALSE(db.open(text, &why));
  EXPECT_FALSE(why.isEmpty());
}

TEST(History, ShiftPatternNamesAndWindows) {
  const ShiftPattern p;  // 06:00, 14:00, 22:00
  ShiftRow s = p.shiftAt(utcOf("2026-12-15T05:59:59Z"));
  EXPECT_EQ(s.name, "2026-12-14.3");
  EXPECT_DOUBLE_EQ(s.plannedStartUtc, utcOf("2026-12-14T22:00:00Z"));
  EXPECT_DOUBLE_EQ(s.plannedEndUtc, utcOf("2026-12-15T06:00:00Z"));
  s = p.shiftAt(utcOf("2026-12-15T06:00:00Z"));
  EXPECT_EQ(s.name, "2026-12-15.1");
  EXPECT_DOUBLE_EQ(s.plannedEndUtc, utcOf("2026-12-15T14:00:00Z"));
  s = p.shiftAt(utcOf("2026-12-15T23:30:00Z"));
  EXPECT_EQ(s.name, "2026-12-15.3");
  EXPECT_DOUBLE_EQ(s.plannedEndUtc, utcOf("2026-12-16T06:00:00Z"));
  QString why;
  EXPECT_FALSE(ShiftPattern::parse("25:00", &why));
  EXPECT_TRUE(why.contains("25:00")) << why.toStdString();
  EXPECT_FALSE(ShiftPattern::parse("06:00,06:00", &why));
  ASSERT_TRUE(ShiftPattern::parse("18:00, 06:00", &why));
  EXPECT_EQ(ShiftPattern::parse("18:00, 06:00", &why)->toString(), "06:00,18:00");
}

// One shift 2026-12-15.1 (06:00-14:00 UTC, 8 h planned):
//   line running 07:00-08:00, lost at 08:00, running again 08:30-10:30 -> 3 h running,
//   availability 3/8 = 0.375.
//   60 picks (timing error i ms, position 0.1 i mm, i = 1..60; 40 white_round, 20 black_square),
//   5 missed left_while_busy, 3 missed grip_missed, 2 alarms; picks/min 60/180 running, 60/480 planned.
//   |timing| mean = 30.5 ms, nearest-rank p95 = value 57 (ceil(0.95 * 60)); position mean 3.05, p95 5.7 mm.
TEST(History, WriterBatchesQueriesCsvAndAHandComputedShiftReport) {
  const QString path = tempDb("report");
  std::vector<BatchReport> batches;
  std::mutex m;
  HistoryWriter::Options o;
  o.flushMs = 50;
  o.onBatch = [&](const BatchReport& b) {
    std::lock_guard lock(m);
    batches.push_back(b);
  };
  HistoryWriter w(path, o);
  QString why;
  ASSERT_TRUE(w.start(&why)) << why.toStdString();
  RunRow run;
  run.uuid = "run-1";
  run.source = "live";
  run.startedUtc = utcOf("2026-12-15T07:00:00Z");
  w.beginRun(run);
  auto line = [&](const char* at, const char* ev) {
    LinkEventRow e;
    e.utc = utcOf(at);
    e.link = "line";
    e.event = ev;
    w.addLinkEvent("run-1", e);
  };
  line("2026-12-15T07:00:00Z", "running");
  line("2026-12-15T08:00:00Z", "lost");
  line("2026-12-15T08:30:00Z", "running");
  const double t0 = utcOf("2026-12-15T07:01:00Z");
  for (int i = 1; i <= 60; ++i) w.addPick("run-1", pick(i, i <= 40 ? "white_round" : "black_square", "picked", "", t0 + i));
  for (int i = 61; i <= 65; ++i) w.addPick("run-1", pick(i, "white_round", "missed", "left_while_busy", t0 + i));
  for (int i = 66; i <= 68; ++i) w.addPick("run-1", pick(i, "black_square", "missed", "grip_missed", t0 + i));
  // A later decision of workpiece 68 replaces its row (no duplicate).
  PickRow again = pick(68, "black_square", "missed", "grip_missed", t0 + 68);
  again.message = "held input low, \"vacuum\" on";
  w.addPick("run-1", again);
  AlarmRow a;
  a.utc = utcOf("2026-12-15T08:00:00Z");
  a.alarmId = 22;
  a.text = "servo overcurrent";
  w.addAlarm("run-1", a);
  a.utc += 60;
  w.addAlarm("run-1", a);
  line("2026-12-15T10:30:00Z", "stopped");
  w.endRun("run-1", utcOf("2026-12-15T10:31:00Z"), "completed", "{}");
  // A pick of another shift (after 14:00): not in this shift's figures.
  w.addPick("run-1", pick(900, "white_round", "picked", "", utcOf("2026-12-15T14:00:01Z")));
  w.stop();
  EXPECT_TRUE(w.error().isEmpty()) << w.error().toStdString();
  ASSERT_FALSE(batches.empty());
  EXPECT_EQ(batches.back().totalPicks, 69u);  // 68 workpieces of the shift + 1 of the next

  EXPECT_EQ(sqliteScalar(path, "PRAGMA integrity_check"), "ok");
  EXPECT_EQ(sqliteScalar(path, "SELECT count(*) FROM picks"), "69");
  EXPECT_EQ(sqliteScalar(path, "SELECT message FROM picks WHERE workpiece_id = 68"), "held input low, \"vacuum\" on");

  HistoryDatabase db;
  ASSERT_TRUE(db.open(path, &why));
  PickQuery q;
  q.shift = "2026-12-15.1";
  EXPECT_EQ(db.picks(q).size(), 68);
  q.outcomes = {"missed"};
  EXPECT_EQ(db.picks(q).size(), 8);
  q.kinds = {"black_square"};
  EXPECT_EQ(db.picks(q).size(), 3);
  PickQuery range;
  range.fromUtc = t0 + 10;
  range.toUtc = t0 + 20;
  EXPECT_EQ(db.picks(range).size(), 10);  // ids 10..19

  const QString csv = db.picksCsv(q);
  const QStringList lines = csv.split('\n', Qt::SkipEmptyParts);
  ASSERT_EQ(lines.size(), 4);
  EXPECT_TRUE(lines[0].startsWith("run_id,shift,epoch,workpiece_id,kind"));
  EXPECT_TRUE(lines[3].contains("2026-12-15.1,0,68,black_square,1,2026-12-15T07:02:08.000Z")) << lines[3].toStdString();
  EXPECT_TRUE(lines[3].endsWith(",missed,grip_missed,\"held input low, \"\"vacuum\"\" on\"")) << lines[3].toStdString();

  const auto r = db.shiftReport("2026-12-15.1");
  ASSERT_TRUE(r);
  EXPECT_DOUBLE_EQ(r->plannedS, 8 * 3600.0);
  EXPECT_DOUBLE_EQ(r->runningS, 3 * 3600.0);
  EXPECT_DOUBLE_EQ(r->availability, 0.375);
  EXPECT_EQ(r->workpieces, 68);
  EXPECT_EQ(r->picked, 60);
  EXPECT_EQ(r->missed, 8);
  EXPECT_EQ(r->missesByCause.value("left_while_busy"), 5);
  EXPECT_EQ(r->missesByCause.value("grip_missed"), 3);
  EXPECT_EQ(r->byKind.value("white_round"), 40);
  EXPECT_EQ(r->byKind.value("black_square"), 20);
  EXPECT_NEAR(r->picksPerMinRunning, 60.0 / 180.0, 1e-12);
  EXPECT_NEAR(r->picksPerMinPlanned, 60.0 / 480.0, 1e-12);
  EXPECT_NEAR(r->timingErrorMeanMs, 30.5, 1e-9);
  EXPECT_NEAR(r->timingErrorP95Ms, 57.0, 1e-9);
  EXPECT_NEAR(r->positionErrorMeanMm, 3.05, 1e-9);
  EXPECT_NEAR(r->positionErrorP95Mm, 5.7, 1e-9);
  EXPECT_EQ(r->alarms.size(), 2);
  EXPECT_EQ(r->linkLosses, 1);
  EXPECT_EQ(r->runs, 1);
  EXPECT_TRUE(r->toJson().contains("\"availability\": 0.375")) << r->toJson().toStdString();
  EXPECT_FALSE(db.shiftReport("1999-01-01.1"));
  const auto runs = db.runs();
  ASSERT_EQ(runs.size(), 1);
  ASSERT_TRUE(runs[0].endedUtc);
  EXPECT_EQ(runs[0].endReason, "completed");
}

TEST(History, RunWithoutEndCountsRunningTimeUpToItsLastRow) {
  // A run killed while running: no "stopped" event and no end; running until its last row.
  const QString path = tempDb("killed");
  HistoryWriter w(path, {});
  QString why;
  ASSERT_TRUE(w.start(&why));
  RunRow run;
  run.uuid = "k";
  run.source = "live";
  run.startedUtc = utcOf("2026-12-15T09:00:00Z");
  w.beginRun(run);
  LinkEventRow e;
  e.utc = utcOf("2026-12-15T09:00:00Z");
  e.link = "line";
  e.event = "running";
  w.addLinkEvent("k", e);
  w.addPick("k", pick(1, "white_round", "picked", "", utcOf("2026-12-15T09:48:00Z")));
  w.stop();
  HistoryDatabase db;
  ASSERT_TRUE(db.open(path, &why));
  const auto r = db.shiftReport("2026-12-15.1");
  ASSERT_TRUE(r);
  EXPECT_DOUBLE_EQ(r->runningS, 48 * 60.0);
  EXPECT_DOUBLE_EQ(r->availability, 0.1);
}

int main(int argc, char** argv) {
  QCoreApplication app(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
