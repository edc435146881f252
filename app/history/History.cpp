// History in SQLite (docs/history.md): schema and its migrations, the writer thread, the queries
// and the shift report. Every statement is prepared with bound values (no text pasted into SQL).
#include "History.h"

#include <QDateTime>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSqlDatabase>
#include <QSqlError>
#include <QSqlQuery>
#include <QSqlRecord>
#include <QTimeZone>
#include <QVariant>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>

namespace pickline::history {

namespace {

std::atomic<int> g_connection{0};

// Version 1: the first schema (picks without the detection position, no time index).
// Version 2: picks.detection_x / detection_y, index picks_by_time.
const char* const kSchemaV2[] = {
    "CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL)",
    "CREATE TABLE shifts(id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE, planned_start_utc REAL NOT NULL, "
    "planned_end_utc REAL NOT NULL)",
    "CREATE TABLE runs(id INTEGER PRIMARY KEY, uuid TEXT NOT NULL UNIQUE, source TEXT NOT NULL, cell TEXT NOT NULL "
    "DEFAULT '', started_utc REAL NOT NULL, ended_utc REAL, end_reason TEXT NOT NULL DEFAULT '', summary_json TEXT "
    "NOT NULL DEFAULT '', recording TEXT NOT NULL DEFAULT '')",
    "CREATE TABLE picks(id INTEGER PRIMARY KEY, run_id INTEGER NOT NULL REFERENCES runs(id), shift_id INTEGER NOT "
    "NULL REFERENCES shifts(id), epoch INTEGER NOT NULL, workpiece_id INTEGER NOT NULL, kind TEXT NOT NULL, "
    "detected INTEGER NOT NULL, detection_time REAL, detection_x REAL, detection_y REAL, arrival_time REAL, "
    "decision_time REAL, committed INTEGER NOT NULL, predicted_pick_time REAL, predicted_x REAL, predicted_y REAL, "
    "place_index INTEGER, measured INTEGER NOT NULL, executed_pick_time REAL, tool_x REAL, tool_y REAL, "
    "timing_error_ms REAL, position_error_mm REAL, outcome TEXT NOT NULL, cause TEXT NOT NULL, message TEXT NOT "
    "NULL, error_id INTEGER NOT NULL, decided_utc REAL NOT NULL, UNIQUE(run_id, epoch, workpiece_id))",
    "CREATE INDEX picks_by_shift ON picks(shift_id, outcome)",
    "CREATE INDEX picks_by_time ON picks(decided_utc)",
    "CREATE TABLE alarms(id INTEGER PRIMARY KEY, run_id INTEGER NOT NULL REFERENCES runs(id), shift_id INTEGER NOT "
    "NULL REFERENCES shifts(id), utc REAL NOT NULL, alarm_id INTEGER NOT NULL, text TEXT NOT NULL, "
    "acknowledged_utc REAL, cleared_utc REAL)",
    "CREATE TABLE link_events(id INTEGER PRIMARY KEY, run_id INTEGER NOT NULL REFERENCES runs(id), shift_id "
    "INTEGER NOT NULL REFERENCES shifts(id), utc REAL NOT NULL, link TEXT NOT NULL, event TEXT NOT NULL, detail "
    "TEXT NOT NULL)",
};

// Migration 1 -> 2.
const char* const kMigrate1To2[] = {
    "ALTER TABLE picks ADD COLUMN detection_x REAL",
    "ALTER TABLE picks ADD COLUMN detection_y REAL",
    "CREATE INDEX picks_by_time ON picks(decided_utc)",
};

QVariant opt(bool present, double v) { return present ? QVariant(v) : QVariant(QMetaType(QMetaType::Double)); }
QVariant opt(const std::optional<double>& v) { return v ? QVariant(*v) : QVariant(QMetaType(QMetaType::Double)); }
// Text columns are NOT NULL: a null QString binds as SQL NULL, so bind "" instead.
QString nn(const QString& s) { return s.isNull() ? QString(QLatin1String("")) : s; }
double num(const QVariant& v) { return v.isNull() ? 0.0 : v.toDouble(); }
std::optional<double> optNum(const QVariant& v) {
  if (v.isNull()) return std::nullopt;
  return v.toDouble();
}

QString shiftDay(double utc) {
  return QDateTime::fromSecsSinceEpoch(static_cast<qint64>(std::floor(utc)), QTimeZone::utc()).toString("yyyy-MM-dd");
}

double nearestRank(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  if (rank == 0) rank = 1;
  return v[rank - 1];
}

const char* kPickColumns =
    "run_id, shift_id, epoch, workpiece_id, kind, detected, detection_time, detection_x, detection_y, "
    "arrival_time, decision_time, committed, predicted_pick_time, predicted_x, predicted_y, place_index, measured, "
    "executed_pick_time, tool_x, tool_y, timing_error_ms, position_error_mm, outcome, cause, message, error_id, "
    "decided_utc";

}  // namespace

QString isoUtc(double utc) {
  return QDateTime::fromMSecsSinceEpoch(std::llround(utc * 1000.0), Qt::UTC).toString(Qt::ISODateWithMs);
}

// ---- shift pattern ----------------------------------------------------------------------------

std::optional<ShiftPattern> ShiftPattern::parse(const QString& text, QString* error) {
  ShiftPattern p;
  p.startMinutes.clear();
  for (const QString& part : text.split(',', Qt::SkipEmptyParts)) {
    const QStringList hm = part.trimmed().split(':');
    bool okH = false, okM = false;
    const int h = hm.size() == 2 ? hm[0].toInt(&okH) : -1;
    const int m = hm.size() == 2 ? hm[1].toInt(&okM) : -1;
    if (!okH || !okM || h < 0 || h > 23 || m < 0 || m > 59) {
      if (error) *error = QStringLiteral("shift start '%1': expected HH:MM with HH in [0, 23] and MM in [0, 59]").arg(part);
      return std::nullopt;
    }
    p.startMinutes.push_back(h * 60 + m);
  }
  if (p.startMinutes.isEmpty()) {
    if (error) *error = QStringLiteral("shift pattern: at least one start time HH:MM is needed, got '%1'").arg(text);
    return std::nullopt;
  }
  std::sort(p.startMinutes.begin(), p.startMinutes.end());
  if (std::adjacent_find(p.startMinutes.begin(), p.startMinutes.end()) != p.startMinutes.end()) {
    if (error) *error = QStringLiteral("shift pattern: a start time is given twice in '%1'").arg(text);
    return std::nullopt;
  }
  return p;
}

QString ShiftPattern::toString() const {
  QStringList parts;
  for (int m : startMinutes) parts << QStringLiteral("%1:%2").arg(m / 60, 2, 10, QChar('0')).arg(m % 60, 2, 10, QChar('0'));
  return parts.join(',');
}

ShiftRow ShiftPattern::shiftAt(double utc) const {
  const double day = std::floor(utc / 86400.0) * 86400.0;
  const double minute = (utc - day) / 60.0;
  const int n = static_cast<int>(startMinutes.size());
  int index = -1;
  for (int i = 0; i < n; ++i)
    if (startMinutes[i] <= minute) index = i;
  double dayStart = day;
  if (index < 0) {  // before the first start of the day: the last shift of the day before
    index = n - 1;
    dayStart -= 86400.0;
  }
  ShiftRow s;
  s.plannedStartUtc = dayStart + startMinutes[index] * 60.0;
  s.plannedEndUtc = index + 1 < n ? dayStart + startMinutes[index + 1] * 60.0 : dayStart + 86400.0 + startMinutes[0] * 60.0;
  s.name = QStringLiteral("%1.%2").arg(shiftDay(dayStart)).arg(index + 1);
  return s;
}

// ---- report JSON ------------------------------------------------------------------------------

QString ShiftReport::toJson() const {
  QJsonObject j;
  j["shift"] = shift.name;
  j["planned_start_utc"] = isoUtc(shift.plannedStartUtc);
  j["planned_end_utc"] = isoUtc(shift.plannedEndUtc);
  j["planned_s"] = plannedS;
  j["running_s"] = runningS;
  j["availability"] = availability;
  j["runs"] = runs;
  j["workpieces"] = workpieces;
  j["picked"] = picked;
  j["missed"] = missed;
  j["unfinished"] = unfinished;
  QJsonObject causes;
  for (auto it = missesByCause.begin(); it != missesByCause.end(); ++it) causes[it.key()] = it.value();
  j["misses_by_cause"] = causes;
  QJsonObject kinds;
  for (auto it = byKind.begin(); it != byKind.end(); ++it) kinds[it.key()] = it.value();
  j["picked_by_kind"] = kinds;
  j["picks_per_min_running"] = picksPerMinRunning;
  j["picks_per_min_planned"] = picksPerMinPlanned;
  j["timing_error_ms"] = QJsonObject{{"mean", timingErrorMeanMs}, {"p95", timingErrorP95Ms}};
  j["position_error_mm"] = QJsonObject{{"mean", positionErrorMeanMm}, {"p95", positionErrorP95Mm}};
  QJsonArray a;
  for (const AlarmRow& r : alarms)
    a.append(QJsonObject{{"utc", isoUtc(r.utc)},
                         {"id", r.alarmId},
                         {"text", r.text}});
  j["alarms"] = a;
  j["link_losses"] = linkLosses;
  return QString::fromUtf8(QJsonDocument(j).toJson(QJsonDocument::Indented));
}

// ---- database ---------------------------------------------------------------------------------

struct HistoryDatabase::Impl {
  QString name;
  QSqlDatabase db;
  ShiftPattern pattern;
  QHash<QString, qint64> shiftIds;
  QString lastError;

  bool exec(const QString& sql, QString* error) {
    QSqlQuery q(db);
    if (q.exec(sql)) {
      q.finish();
      return true;
    }
    if (error) *error = QStringLiteral("%1: %2").arg(sql.left(60), q.lastError().text());
    return false;
  }
  QVariant scalar(const QString& sql) const {
    QSqlQuery q(db);
    if (q.exec(sql) && q.next()) return q.value(0);
    return {};
  }
};

HistoryDatabase::HistoryDatabase() : d(std::make_unique<Impl>()) {
  d->name = QStringLiteral("pickline_history_%1").arg(++g_connection);
}

HistoryDatabase::~HistoryDatabase() { close(); }

void HistoryDatabase::close() {
  if (!d->db.isValid()) return;
  d->db.close();
  d->db = QSqlDatabase();
  QSqlDatabase::removeDatabase(d->name);
}

bool HistoryDatabase::isOpen() const { return d->db.isValid() && d->db.isOpen(); }

bool HistoryDatabase::open(const QString& path, QString* error) {
  close();
  d->db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), d->name);
  d->db.setDatabaseName(path);
  d->db.setConnectOptions(QStringLiteral("QSQLITE_BUSY_TIMEOUT=5000"));
  if (!d->db.open()) {
    if (error) *error = QStringLiteral("history '%1': %2").arg(path, d->db.lastError().text());
    close();
    return false;
  }
  // The file must be SQLite: reading the schema fails on anything else.
  {
    QSqlQuery probe(d->db);
    if (!probe.exec(QStringLiteral("SELECT count(*) FROM sqlite_master"))) {
      if (error) *error = QStringLiteral("history '%1' is not an SQLite database: %2").arg(path, probe.lastError().text());
      probe = QSqlQuery();
      close();
      return false;
    }
    probe.finish();  // no open statement: journal_mode cannot change inside a read transaction
  }
  QString why;
  if (!d->exec(QStringLiteral("PRAGMA journal_mode=WAL"), &why) || !d->exec(QStringLiteral("PRAGMA synchronous=NORMAL"), &why) ||
      !d->exec(QStringLiteral("PRAGMA foreign_keys=ON"), &why) || !migrate(&why)) {
    if (error) *error = QStringLiteral("history '%1': %2").arg(path, why);
    close();
    return false;
  }
  d->pattern = shiftPattern();
  return true;
}

int HistoryDatabase::schemaVersion() const { return d->scalar(QStringLiteral("PRAGMA user_version")).toInt(); }

QString HistoryDatabase::journalMode() const { return d->scalar(QStringLiteral("PRAGMA journal_mode")).toString(); }

bool HistoryDatabase::migrate(QString* error) {
  const int version = schemaVersion();
  if (version > kSchemaVersion) {
    if (error)
      *error = QStringLiteral("schema version %1 is newer than this Pickline's %2: not opened (upgrade Pickline)")
                   .arg(version)
                   .arg(kSchemaVersion);
    return false;
  }
  if (version == kSchemaVersion) return true;
  const int tables = d->scalar(QStringLiteral("SELECT count(*) FROM sqlite_master WHERE type='table'")).toInt();
  if (version == 0 && tables > 0) {
    if (error) *error = QStringLiteral("the file holds tables but no Pickline schema version (PRAGMA user_version = 0)");
    return false;
  }
  if (!d->db.transaction()) {
    if (error) *error = d->db.lastError().text();
    return false;
  }
  bool ok = true;
  if (version == 0) {
    for (const char* s : kSchemaV2) ok = ok && d->exec(QString::fromLatin1(s), error);
    ok = ok && d->exec(QStringLiteral("INSERT INTO meta(key, value) VALUES('shift_pattern', '%1')").arg(ShiftPattern{}.toString()), error);
  } else {
    if (version <= 1)
      for (const char* s : kMigrate1To2) ok = ok && d->exec(QString::fromLatin1(s), error);
  }
  ok = ok && d->exec(QStringLiteral("PRAGMA user_version = %1").arg(kSchemaVersion), error);
  if (!ok) {
    d->db.rollback();
    return false;
  }
  return d->db.commit();
}

ShiftPattern HistoryDatabase::shiftPattern() const {
  const QVariant v = d->scalar(QStringLiteral("SELECT value FROM meta WHERE key='shift_pattern'"));
  if (auto p = ShiftPattern::parse(v.toString(), nullptr)) return *p;
  return ShiftPattern{};
}

bool HistoryDatabase::setShiftPattern(const ShiftPattern& pattern, QString* error) {
  QSqlQuery q(d->db);
  q.prepare(QStringLiteral("INSERT INTO meta(key, value) VALUES('shift_pattern', ?) ON CONFLICT(key) DO UPDATE SET value=excluded.value"));
  q.addBindValue(pattern.toString());
  if (!q.exec()) {
    if (error) *error = q.lastError().text();
    return false;
  }
  d->pattern = pattern;
  return true;
}

qint64 HistoryDatabase::shiftIdAt(double utc) {
  const ShiftRow s = d->pattern.shiftAt(utc);
  if (auto it = d->shiftIds.find(s.name); it != d->shiftIds.end()) return it.value();
  QSqlQuery q(d->db);
  q.prepare(QStringLiteral("INSERT OR IGNORE INTO shifts(name, planned_start_utc, planned_end_utc) VALUES(?, ?, ?)"));
  q.addBindValue(nn(s.name));
  q.addBindValue(s.plannedStartUtc);
  q.addBindValue(s.plannedEndUtc);
  q.exec();
  q.prepare(QStringLiteral("SELECT id FROM shifts WHERE name = ?"));
  q.addBindValue(nn(s.name));
  qint64 id = 0;
  if (q.exec() && q.next()) id = q.value(0).toLongLong();
  d->shiftIds.insert(s.name, id);
  return id;
}

QVector<ShiftRow> HistoryDatabase::shifts() const {
  QVector<ShiftRow> out;
  QSqlQuery q(d->db);
  q.exec(QStringLiteral("SELECT id, name, planned_start_utc, planned_end_utc FROM shifts ORDER BY planned_start_utc"));
  while (q.next()) out.push_back({q.value(0).toLongLong(), q.value(1).toString(), q.value(2).toDouble(), q.value(3).toDouble()});
  return out;
}

std::optional<ShiftRow> HistoryDatabase::shift(const QString& name) const {
  QSqlQuery q(d->db);
  q.prepare(QStringLiteral("SELECT id, name, planned_start_utc, planned_end_utc FROM shifts WHERE name = ?"));
  q.addBindValue(name);
  if (!q.exec() || !q.next()) return std::nullopt;
  return ShiftRow{q.value(0).toLongLong(), q.value(1).toString(), q.value(2).toDouble(), q.value(3).toDouble()};
}

bool HistoryDatabase::begin() { return d->db.transaction(); }

bool HistoryDatabase::commit(QString* error) {
  if (d->db.commit()) return true;
  if (error) *error = d->db.lastError().text();
  return false;
}

void HistoryDatabase::rollback() { d->db.rollback(); }

qint64 HistoryDatabase::insertRun(const RunRow& r, QString* error) {
  QSqlQuery q(d->db);
  q.prepare(QStringLiteral("INSERT INTO runs(uuid, source, cell, started_utc, ended_utc, end_reason, summary_json, recording) "
                           "VALUES(?, ?, ?, ?, ?, ?, ?, ?)"));
  q.addBindValue(nn(r.uuid));
  q.addBindValue(nn(r.source));
  q.addBindValue(nn(r.cell));
  q.addBindValue(r.startedUtc);
  q.addBindValue(opt(r.endedUtc));
  q.addBindValue(nn(r.endReason));
  q.addBindValue(nn(r.summaryJson));
  q.addBindValue(nn(r.recording));
  if (!q.exec()) {
    if (error) *error = q.lastError().text();
    return 0;
  }
  return q.lastInsertId().toLongLong();
}

bool HistoryDatabase::finishRun(qint64 runId, double endedUtc, const QString& endReason, const QString& summaryJson,
                                QString* error) {
  QSqlQuery q(d->db);
  q.prepare(QStringLiteral("UPDATE runs SET ended_utc = ?, end_reason = ?, summary_json = ? WHERE id = ?"));
  q.addBindValue(endedUtc);
  q.addBindValue(nn(endReason));
  q.addBindValue(nn(summaryJson));
  q.addBindValue(runId);
  if (q.exec()) return true;
  if (error) *error = q.lastError().text();
  return false;
}

bool HistoryDatabase::upsertPick(const PickRow& p, QString* error) {
  QSqlQuery q(d->db);
  QString sql = QStringLiteral("INSERT INTO picks(%1) VALUES(?").arg(QLatin1String(kPickColumns));
  for (int i = 1; i < 27; ++i) sql += QStringLiteral(", ?");
  sql += QStringLiteral(") ON CONFLICT(run_id, epoch, workpiece_id) DO UPDATE SET ");
  QStringList sets;
  for (const QString& c : QString::fromLatin1(kPickColumns).split(QStringLiteral(", ")))
    if (c != "run_id" && c != "epoch" && c != "workpiece_id") sets << QStringLiteral("%1=excluded.%1").arg(c);
  sql += sets.join(", ");
  q.prepare(sql);
  q.addBindValue(p.runId);
  q.addBindValue(p.shiftId);
  q.addBindValue(p.epoch);
  q.addBindValue(static_cast<qint64>(p.workpieceId));
  q.addBindValue(nn(p.kind));
  q.addBindValue(p.detected ? 1 : 0);
  q.addBindValue(opt(p.detected, p.detectionTime));
  q.addBindValue(opt(p.detected, p.detectionX));
  q.addBindValue(opt(p.detected, p.detectionY));
  q.addBindValue(opt(p.detected, p.arrivalTime));
  q.addBindValue(opt(p.detected, p.decisionTime));
  q.addBindValue(p.committed ? 1 : 0);
  q.addBindValue(opt(p.committed, p.predictedPickTime));
  q.addBindValue(opt(p.committed, p.predictedX));
  q.addBindValue(opt(p.committed, p.predictedY));
  q.addBindValue(p.committed ? QVariant(p.placeIndex) : QVariant(QMetaType(QMetaType::Int)));
  q.addBindValue(p.measured ? 1 : 0);
  q.addBindValue(opt(p.measured, p.executedPickTime));
  q.addBindValue(opt(p.measured, p.toolX));
  q.addBindValue(opt(p.measured, p.toolY));
  q.addBindValue(opt(p.measured, p.timingErrorMs));
  q.addBindValue(opt(p.measured, p.positionErrorMm));
  q.addBindValue(nn(p.outcome));
  q.addBindValue(nn(p.cause));
  q.addBindValue(nn(p.message));
  q.addBindValue(p.errorId);
  q.addBindValue(p.decidedUtc);
  if (q.exec()) return true;
  if (error) *error = q.lastError().text();
  return false;
}

bool HistoryDatabase::insertAlarm(const AlarmRow& a, QString* error) {
  QSqlQuery q(d->db);
  q.prepare(QStringLiteral("INSERT INTO alarms(run_id, shift_id, utc, alarm_id, text, acknowledged_utc, cleared_utc) VALUES(?, ?, ?, ?, ?, ?, ?)"));
  q.addBindValue(a.runId);
  q.addBindValue(a.shiftId);
  q.addBindValue(a.utc);
  q.addBindValue(a.alarmId);
  q.addBindValue(nn(a.text));
  q.addBindValue(opt(a.acknowledgedUtc));
  q.addBindValue(opt(a.clearedUtc));
  if (q.exec()) return true;
  if (error) *error = q.lastError().text();
  return false;
}

bool HistoryDatabase::insertLinkEvent(const LinkEventRow& e, QString* error) {
  QSqlQuery q(d->db);
  q.prepare(QStringLiteral("INSERT INTO link_events(run_id, shift_id, utc, link, event, detail) VALUES(?, ?, ?, ?, ?, ?)"));
  q.addBindValue(e.runId);
  q.addBindValue(e.shiftId);
  q.addBindValue(e.utc);
  q.addBindValue(nn(e.link));
  q.addBindValue(nn(e.event));
  q.addBindValue(nn(e.detail));
  if (q.exec()) return true;
  if (error) *error = q.lastError().text();
  return false;
}

QVector<RunRow> HistoryDatabase::runs() const {
  QVector<RunRow> out;
  QSqlQuery q(d->db);
  q.setForwardOnly(true);
  q.exec(QStringLiteral("SELECT id, uuid, source, cell, started_utc, ended_utc, end_reason, summary_json, recording FROM runs ORDER BY id"));
  while (q.next()) {
    RunRow r;
    r.id = q.value(0).toLongLong();
    r.uuid = q.value(1).toString();
    r.source = q.value(2).toString();
    r.cell = q.value(3).toString();
    r.startedUtc = q.value(4).toDouble();
    r.endedUtc = optNum(q.value(5));
    r.endReason = q.value(6).toString();
    r.summaryJson = q.value(7).toString();
    r.recording = q.value(8).toString();
    out.push_back(r);
  }
  return out;
}

namespace {

// WHERE clause and bound values of a query over a table with shift_id, run_id and a time column.
struct Where {
  QString sql;
  QVariantList values;
};

Where whereOf(const PickQuery& query, const QString& timeColumn, bool pickFilters) {
  QStringList parts;
  Where w;
  if (query.shift) {
    parts << QStringLiteral("shift_id = (SELECT id FROM shifts WHERE name = ?)");
    w.values << *query.shift;
  }
  if (query.fromUtc) {
    parts << QStringLiteral("%1 >= ?").arg(timeColumn);
    w.values << *query.fromUtc;
  }
  if (query.toUtc) {
    parts << QStringLiteral("%1 < ?").arg(timeColumn);
    w.values << *query.toUtc;
  }
  if (query.runId) {
    parts << QStringLiteral("run_id = ?");
    w.values << *query.runId;
  }
  auto in = [&](const char* column, const QStringList& list) {
    if (list.isEmpty()) return;
    QStringList marks;
    for (const QString& v : list) {
      marks << QStringLiteral("?");
      w.values << v;
    }
    parts << QStringLiteral("%1 IN (%2)").arg(QLatin1String(column), marks.join(", "));
  };
  if (pickFilters) {
    in("kind", query.kinds);
    in("outcome", query.outcomes);
    in("cause", query.causes);
  }
  if (!parts.isEmpty()) w.sql = QStringLiteral(" WHERE ") + parts.join(QStringLiteral(" AND "));
  return w;
}

PickRow readPick(const QSqlQuery& q, int o) {
  PickRow p;
  p.runId = q.value(o + 0).toLongLong();
  p.shiftId = q.value(o + 1).toLongLong();
  p.epoch = q.value(o + 2).toInt();
  p.workpieceId = static_cast<quint64>(q.value(o + 3).toLongLong());
  p.kind = q.value(o + 4).toString();
  p.detected = q.value(o + 5).toInt() != 0;
  p.detectionTime = num(q.value(o + 6));
  p.detectionX = num(q.value(o + 7));
  p.detectionY = num(q.value(o + 8));
  p.arrivalTime = num(q.value(o + 9));
  p.decisionTime = num(q.value(o + 10));
  p.committed = q.value(o + 11).toInt() != 0;
  p.predictedPickTime = num(q.value(o + 12));
  p.predictedX = num(q.value(o + 13));
  p.predictedY = num(q.value(o + 14));
  p.placeIndex = q.value(o + 15).isNull() ? -1 : q.value(o + 15).toInt();
  p.measured = q.value(o + 16).toInt() != 0;
  p.executedPickTime = num(q.value(o + 17));
  p.toolX = num(q.value(o + 18));
  p.toolY = num(q.value(o + 19));
  p.timingErrorMs = num(q.value(o + 20));
  p.positionErrorMm = num(q.value(o + 21));
  p.outcome = q.value(o + 22).toString();
  p.cause = q.value(o + 23).toString();
  p.message = q.value(o + 24).toString();
  p.errorId = q.value(o + 25).toInt();
  p.decidedUtc = q.value(o + 26).toDouble();
  return p;
}

// The SQL of a primary sort column (shift: by its start, the shift names sort the same way).
QString orderSql(const PickOrder& order) {
  static const char* const kColumn[kPickColumnCount] = {
      "run_id", "shift_id", "epoch", "workpiece_id", "kind", "detected", "decided_utc", "detection_time",
      "detection_x", "detection_y", "predicted_pick_time", "predicted_x", "predicted_y", "executed_pick_time",
      "tool_x", "tool_y", "timing_error_ms", "position_error_mm", "outcome", "cause", "message"};
  const int c = std::clamp(static_cast<int>(order.column), 0, kPickColumnCount - 1);
  QString sql = QString::fromLatin1(kColumn[c]);
  if (order.column == PickColumn::Shift) sql = QStringLiteral("(SELECT planned_start_utc FROM shifts WHERE shifts.id = shift_id)");
  // NULLs (no detection, no prediction, not measured) sort as the smallest value in SQLite.
  return QStringLiteral(" ORDER BY %1 %2, decided_utc, run_id, epoch, workpiece_id")
      .arg(sql, order.descending ? QStringLiteral("DESC") : QStringLiteral("ASC"));
}

}  // namespace

QVector<PickRow> HistoryDatabase::picks(const PickQuery& query) const {
  QVector<PickRow> out;
  const Where w = whereOf(query, QStringLiteral("decided_utc"), true);
  QSqlQuery q(d->db);
  q.setForwardOnly(true);
  q.prepare(QStringLiteral("SELECT %1 FROM picks%2 ORDER BY decided_utc, run_id, epoch, workpiece_id")
                .arg(QLatin1String(kPickColumns), w.sql));
  for (const QVariant& v : w.values) q.addBindValue(v);
  if (!q.exec()) return out;
  while (q.next()) out.push_back(readPick(q, 0));
  return out;
}

QVector<AlarmRow> HistoryDatabase::alarms(const PickQuery& query) const {
  QVector<AlarmRow> out;
  const Where w = whereOf(query, QStringLiteral("utc"), false);
  QSqlQuery q(d->db);
  q.setForwardOnly(true);
  q.prepare(QStringLiteral("SELECT run_id, shift_id, utc, alarm_id, text, acknowledged_utc, cleared_utc FROM alarms%1 ORDER BY utc, id").arg(w.sql));
  for (const QVariant& v : w.values) q.addBindValue(v);
  if (!q.exec()) return out;
  while (q.next())
    out.push_back({q.value(0).toLongLong(), q.value(1).toLongLong(), q.value(2).toDouble(), q.value(3).toInt(),
                   q.value(4).toString(), optNum(q.value(5)), optNum(q.value(6))});
  return out;
}

QVector<LinkEventRow> HistoryDatabase::linkEvents(const PickQuery& query) const {
  QVector<LinkEventRow> out;
  const Where w = whereOf(query, QStringLiteral("utc"), false);
  QSqlQuery q(d->db);
  q.setForwardOnly(true);
  q.prepare(QStringLiteral("SELECT run_id, shift_id, utc, link, event, detail FROM link_events%1 ORDER BY utc, id").arg(w.sql));
  for (const QVariant& v : w.values) q.addBindValue(v);
  if (!q.exec()) return out;
  while (q.next())
    out.push_back({q.value(0).toLongLong(), q.value(1).toLongLong(), q.value(2).toDouble(), q.value(3).toString(),
                   q.value(4).toString(), q.value(5).toString()});
  return out;
}

namespace {

QString csvField(const QString& s) {
  bool quote = false;
  for (const QChar c : s)
    if (c == ',' || c == '"' || c == '\n' || c == '\r') {
      quote = true;
      break;
    }
  if (!quote) return s;
  QString q = s;
  q.replace('"', QStringLiteral("\"\""));
  return '"' + q + '"';
}

QString g(double v) { return QString::number(v, 'g', 15); }

}  // namespace

QStringList pickCsvHeader() {
  return {"run_id", "shift", "epoch", "workpiece_id", "kind", "detected", "decided_utc", "detection_time_s",
          "detection_x_mm", "detection_y_mm", "predicted_pick_time_s", "predicted_x_mm", "predicted_y_mm",
          "executed_pick_time_s", "tool_x_mm", "tool_y_mm", "timing_error_ms", "position_error_mm", "outcome",
          "cause", "message"};
}

QStringList pickCsvFields(const PickRow& p, const QString& shiftName) {
  QStringList f;
  f << QString::number(p.runId) << shiftName << QString::number(p.epoch) << QString::number(p.workpieceId) << p.kind
    << (p.detected ? "1" : "0") << isoUtc(p.decidedUtc) << (p.detected ? g(p.detectionTime) : "")
    << (p.detected ? g(p.detectionX) : "") << (p.detected ? g(p.detectionY) : "")
    << (p.committed ? g(p.predictedPickTime) : "") << (p.committed ? g(p.predictedX) : "")
    << (p.committed ? g(p.predictedY) : "") << (p.measured ? g(p.executedPickTime) : "")
    << (p.measured ? g(p.toolX) : "") << (p.measured ? g(p.toolY) : "") << (p.measured ? g(p.timingErrorMs) : "")
    << (p.measured ? g(p.positionErrorMm) : "") << p.outcome << p.cause << p.message;
  return f;
}

QString HistoryDatabase::picksCsv(const PickQuery& query) const {
  QString out = pickCsvHeader().join(',') + '\n';
  QHash<qint64, QString> shiftNames;
  for (const ShiftRow& s : shifts()) shiftNames.insert(s.id, s.name);
  for (const PickRow& p : picks(query)) {
    QStringList f = pickCsvFields(p, shiftNames.value(p.shiftId));
    for (QString& x : f) x = csvField(x);
    out += f.join(',') + '\n';
  }
  return out;
}

QVector<qint64> HistoryDatabase::pickIds(const PickQuery& query, const PickOrder& order) const {
  QVector<qint64> out;
  const Where w = whereOf(query, QStringLiteral("decided_utc"), true);
  QSqlQuery q(d->db);
  q.setForwardOnly(true);
  q.prepare(QStringLiteral("SELECT id FROM picks%1%2").arg(w.sql, orderSql(order)));
  for (const QVariant& v : w.values) q.addBindValue(v);
  if (!q.exec()) return out;
  while (q.next()) out.push_back(q.value(0).toLongLong());
  return out;
}

QVector<PickRow> HistoryDatabase::picksByIds(const QVector<qint64>& ids) const {
  QVector<PickRow> out;
  out.reserve(ids.size());
  QHash<qint64, PickRow> byId;
  QSqlQuery q(d->db);
  q.setForwardOnly(true);
  constexpr qsizetype kChunk = 500;  // below SQLite's bound-parameter limit (999 before 3.32)
  for (qsizetype i = 0; i < ids.size(); i += kChunk) {
    const qsizetype n = std::min(kChunk, ids.size() - i);
    QStringList marks;
    for (qsizetype k = 0; k < n; ++k) marks << QStringLiteral("?");
    q.prepare(QStringLiteral("SELECT id, %1 FROM picks WHERE id IN (%2)").arg(QLatin1String(kPickColumns), marks.join(',')));
    for (qsizetype k = 0; k < n; ++k) q.addBindValue(ids[i + k]);
    if (!q.exec()) return out;
    while (q.next()) byId.insert(q.value(0).toLongLong(), readPick(q, 1));
  }
  for (qint64 id : ids)
    if (auto it = byId.find(id); it != byId.end()) out.push_back(it.value());
  return out;
}

qint64 HistoryDatabase::pickCount(const PickQuery& query) const {
  const Where w = whereOf(query, QStringLiteral("decided_utc"), true);
  QSqlQuery q(d->db);
  q.prepare(QStringLiteral("SELECT count(*) FROM picks%1").arg(w.sql));
  for (const QVariant& v : w.values) q.addBindValue(v);
  if (!q.exec() || !q.next()) return 0;
  return q.value(0).toLongLong();
}

QStringList HistoryDatabase::pickKinds() const {
  QStringList out;
  QSqlQuery q(d->db);
  q.exec(QStringLiteral("SELECT DISTINCT kind FROM picks ORDER BY kind"));
  while (q.next()) out << q.value(0).toString();
  return out;
}

QStringList HistoryDatabase::pickCauses() const {
  QStringList out;
  QSqlQuery q(d->db);
  q.exec(QStringLiteral("SELECT DISTINCT cause FROM picks ORDER BY cause"));
  while (q.next()) out << q.value(0).toString();
  return out;
}

std::optional<ShiftReport> HistoryDatabase::shiftReport(const QString& shiftName) const {
  const auto s = shift(shiftName);
  if (!s) return std::nullopt;
  ShiftReport r;
  r.shift = *s;
  r.plannedS = s->plannedEndUtc - s->plannedStartUtc;
  // Counts by outcome, cause and kind in SQL.
  QSqlQuery q(d->db);
  q.setForwardOnly(true);
  q.prepare(QStringLiteral("SELECT outcome, cause, kind, count(*) FROM picks WHERE shift_id = ? GROUP BY outcome, cause, kind"));
  q.addBindValue(s->id);
  q.exec();
  while (q.next()) {
    const QString outcome = q.value(0).toString();
    const qint64 n = q.value(3).toLongLong();
    r.workpieces += n;
    if (outcome == "picked") {
      r.picked += n;
      r.byKind[q.value(2).toString()] += n;
    } else {
      (outcome == "missed" ? r.missed : r.unfinished) += n;
      r.missesByCause[q.value(1).toString()] += n;
    }
  }
  // Error statistics of the measured picks.
  std::vector<double> timing, position;
  q.prepare(QStringLiteral("SELECT abs(timing_error_ms), position_error_mm FROM picks WHERE shift_id = ? AND outcome = 'picked' AND measured = 1"));
  q.addBindValue(s->id);
  q.exec();
  while (q.next()) {
    timing.push_back(q.value(0).toDouble());
    position.push_back(q.value(1).toDouble());
  }
  auto mean = [](const std::vector<double>& v) {
    double sum = 0.0;
    for (double x : v) sum += x;
    return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
  };
  r.timingErrorMeanMs = mean(timing);
  r.timingErrorP95Ms = nearestRank(timing, 0.95);
  r.positionErrorMeanMm = mean(position);
  r.positionErrorP95Mm = nearestRank(position, 0.95);
  PickQuery inShift;
  inShift.shift = shiftName;
  r.alarms = alarms(inShift);
  // Running time: per run, from each "running" line event to the next stop ("stopped", "lost")
  // or the run's end (a run without an end, e.g. killed: its last row), clipped to the window.
  const double w0 = s->plannedStartUtc;
  const double w1 = s->plannedEndUtc;
  q.prepare(QStringLiteral(
      "SELECT r.id, r.ended_utc, (SELECT max(decided_utc) FROM picks WHERE run_id = r.id), "
      "(SELECT max(utc) FROM link_events WHERE run_id = r.id) FROM runs r "
      "WHERE r.started_utc < ? AND (r.ended_utc IS NULL OR r.ended_utc > ?)"));
  q.addBindValue(w1);
  q.addBindValue(w0);
  q.exec();
  struct RunSpan {
    qint64 id;
    double end;
  };
  std::vector<RunSpan> spans;
  while (q.next()) {
    double end = q.value(1).isNull() ? std::max(num(q.value(2)), num(q.value(3))) : q.value(1).toDouble();
    spans.push_back({q.value(0).toLongLong(), end});
  }
  QSqlQuery e(d->db);
  e.setForwardOnly(true);
  for (const RunSpan& sp : spans) {
    bool any = false;
    e.prepare(QStringLiteral("SELECT utc, event FROM link_events WHERE run_id = ? AND link = 'line' ORDER BY utc, id"));
    e.addBindValue(sp.id);
    e.exec();
    bool running = false;
    double since = 0.0;
    auto add = [&](double a, double b) {
      const double lo = std::max(a, w0);
      const double hi = std::min(b, w1);
      if (hi > lo) r.runningS += hi - lo;
    };
    while (e.next()) {
      const double t = e.value(0).toDouble();
      const QString ev = e.value(1).toString();
      if (ev == "lost") {
        if (t >= w0 && t < w1) ++r.linkLosses;
      }
      if (ev == "running") {
        if (!running) since = t;
        running = true;
      } else if (ev == "stopped" || ev == "lost") {
        if (running) add(since, t);
        running = false;
      }
      any = true;
    }
    if (running) add(since, sp.end);
    QSqlQuery c(d->db);
    c.prepare(QStringLiteral("SELECT count(*) FROM picks WHERE run_id = ? AND shift_id = ?"));
    c.addBindValue(sp.id);
    c.addBindValue(s->id);
    if ((c.exec() && c.next() && c.value(0).toLongLong() > 0) || any) ++r.runs;
  }
  r.availability = r.plannedS > 0.0 ? std::clamp(r.runningS / r.plannedS, 0.0, 1.0) : 0.0;
  r.picksPerMinRunning = r.runningS > 0.0 ? static_cast<double>(r.picked) * 60.0 / r.runningS : 0.0;
  r.picksPerMinPlanned = r.plannedS > 0.0 ? static_cast<double>(r.picked) * 60.0 / r.plannedS : 0.0;
  return r;
}

// ---- writer -----------------------------------------------------------------------------------

struct HistoryWriter::Op {
  enum class Kind { Run, Pick, Alarm, Link, End } kind{Kind::Pick};
  QString uuid;
  RunRow run;
  PickRow pick;
  AlarmRow alarm;
  LinkEventRow link;
  double endedUtc{0.0};
  QString endReason;
  QString summary;
};

HistoryWriter::HistoryWriter(QString path, Options options) : m_path(std::move(path)), m_options(std::move(options)) {
  m_options.flushMs = std::clamp(m_options.flushMs, 1, 1000);
}

HistoryWriter::~HistoryWriter() { stop(); }

bool HistoryWriter::start(QString* error) {
  m_thread = std::thread([this] { loop(); });
  std::unique_lock lock(m_mutex);
  m_cv.wait(lock, [this] { return m_openDone; });
  m_started = true;
  if (!m_openOk) {
    if (error) *error = m_error;
    lock.unlock();
    stop();
    return false;
  }
  return true;
}

void HistoryWriter::push(Op op) {
  {
    std::lock_guard lock(m_mutex);
    m_queue.push_back(std::move(op));
  }
  m_cv.notify_all();
}

void HistoryWriter::beginRun(const RunRow& run) {
  Op op;
  op.kind = Op::Kind::Run;
  op.uuid = run.uuid;
  op.run = run;
  push(std::move(op));
}

void HistoryWriter::addPick(const QString& uuid, PickRow pick) {
  Op op;
  op.kind = Op::Kind::Pick;
  op.uuid = uuid;
  op.pick = std::move(pick);
  push(std::move(op));
}

void HistoryWriter::addAlarm(const QString& uuid, AlarmRow alarm) {
  Op op;
  op.kind = Op::Kind::Alarm;
  op.uuid = uuid;
  op.alarm = std::move(alarm);
  push(std::move(op));
}

void HistoryWriter::addLinkEvent(const QString& uuid, LinkEventRow event) {
  Op op;
  op.kind = Op::Kind::Link;
  op.uuid = uuid;
  op.link = std::move(event);
  push(std::move(op));
}

void HistoryWriter::endRun(const QString& uuid, double endedUtc, const QString& endReason, const QString& summaryJson) {
  Op op;
  op.kind = Op::Kind::End;
  op.uuid = uuid;
  op.endedUtc = endedUtc;
  op.endReason = endReason;
  op.summary = summaryJson;
  push(std::move(op));
}

void HistoryWriter::stop() {
  {
    std::lock_guard lock(m_mutex);
    m_stop = true;
  }
  m_cv.notify_all();
  if (m_thread.joinable()) m_thread.join();
}

QString HistoryWriter::error() const {
  std::lock_guard lock(m_mutex);
  return m_error;
}

void HistoryWriter::loop() {
  HistoryDatabase db;
  QString why;
  const bool ok = db.open(m_path, &why);
  {
    std::lock_guard lock(m_mutex);
    m_openDone = true;
    m_openOk = ok;
    if (!ok) m_error = why;
  }
  m_cv.notify_all();
  if (!ok) return;
  QHash<QString, qint64> runIds;
  quint64 batchNo = 0;
  quint64 totalPicks = 0;
  QSet<QString> seenPicks;
  while (true) {
    std::vector<Op> ops;
    {
      std::unique_lock lock(m_mutex);
      m_cv.wait(lock, [this] { return m_stop || !m_queue.empty(); });
      if (!m_queue.empty() && !m_stop) {
        // A batch: what arrives within flushMs of its first row.
        m_cv.wait_for(lock, std::chrono::milliseconds(m_options.flushMs), [this] { return m_stop; });
      }
      ops.swap(m_queue);
      if (ops.empty() && m_stop) break;
    }
    BatchReport rep;
    rep.batch = ++batchNo;
    QString err;
    bool good = db.begin();
    for (const Op& op : ops) {
      if (!good) break;
      const qint64 runId = runIds.value(op.uuid, 0);
      switch (op.kind) {
        case Op::Kind::Run: {
          const qint64 id = db.insertRun(op.run, &err);
          good = id > 0;
          runIds.insert(op.uuid, id);
          break;
        }
        case Op::Kind::Pick: {
          PickRow p = op.pick;
          p.runId = runId;
          p.shiftId = db.shiftIdAt(p.decidedUtc);
          good = db.upsertPick(p, &err);
          const QString key = QStringLiteral("%1/%2").arg(p.epoch).arg(p.workpieceId);
          rep.pickKeys << key;
          ++rep.picks;
          if (!seenPicks.contains(op.uuid + key)) {
            seenPicks.insert(op.uuid + key);
            ++totalPicks;
          }
          break;
        }
        case Op::Kind::Alarm: {
          AlarmRow a = op.alarm;
          a.runId = runId;
          a.shiftId = db.shiftIdAt(a.utc);
          good = db.insertAlarm(a, &err);
          ++rep.alarms;
          break;
        }
        case Op::Kind::Link: {
          LinkEventRow e = op.link;
          e.runId = runId;
          e.shiftId = db.shiftIdAt(e.utc);
          good = db.insertLinkEvent(e, &err);
          ++rep.linkEvents;
          break;
        }
        case Op::Kind::End:
          good = db.finishRun(runId, op.endedUtc, op.endReason, op.summary, &err);
          break;
      }
    }
    if (good) good = db.commit(&err);
    if (!good) {
      db.rollback();
      std::lock_guard lock(m_mutex);
      if (m_error.isEmpty()) m_error = err.isEmpty() ? QStringLiteral("history: a batch could not be written") : err;
      continue;
    }
    rep.totalPicks = totalPicks;
    if (m_options.onBatch) m_options.onBatch(rep);
  }
}

}  // namespace pickline::history
