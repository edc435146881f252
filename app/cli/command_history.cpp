// `pickline-cli history FILE`: queries of a history file (docs/history.md): picks of a shift or a
// time range filtered by kind / outcome / cause as JSON lines or CSV, the shift report as JSON,
// the list of shifts and runs, the recording check.
#include <fmt/format.h>

#include <QCoreApplication>
#include <QDateTime>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTimeZone>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "History.h"
#include "command_registry.hpp"

namespace pickline::cli {
namespace {

struct HistoryOptions {
  std::string file;
  std::string shift;
  std::string from;
  std::string to;
  std::vector<std::string> kinds;
  std::vector<std::string> outcomes;
  std::vector<std::string> causes;
  bool csv{false};
  bool report{false};
  bool shifts{false};
  bool runs{false};
};

double parseUtc(const char* option, const std::string& text) {
  QDateTime t = QDateTime::fromString(QString::fromStdString(text), Qt::ISODateWithMs);
  if (!t.isValid()) t = QDateTime::fromString(QString::fromStdString(text), Qt::ISODate);
  if (!t.isValid())
    throw UsageError{fmt::format("{}: expected an ISO 8601 time such as 2026-12-15T06:00:00Z, got '{}'", option, text)};
  if (t.timeSpec() == Qt::LocalTime) t.setTimeZone(QTimeZone::utc());  // no zone given: UTC
  return static_cast<double>(t.toMSecsSinceEpoch()) * 1e-3;
}

QString iso(double utc) { return history::isoUtc(utc); }

const CommandRegistration kHistory{[](CLI::App& root) {
  auto o = std::make_shared<HistoryOptions>();
  auto* cmd = root.add_subcommand("history", "Query a history file: picks (JSON lines or --csv), --report, --shifts, --runs");
  cmd->add_option("file", o->file, "the SQLite history file (written by run --history)")->required();
  cmd->add_option("--shift", o->shift, "shift name, e.g. 2026-12-15.1 (see --shifts)");
  cmd->add_option("--from", o->from, "from this UTC time (ISO 8601), inclusive");
  cmd->add_option("--to", o->to, "to this UTC time (ISO 8601), exclusive");
  cmd->add_option("--kind", o->kinds, "only these workpiece kinds (repeatable)");
  cmd->add_option("--outcome", o->outcomes, "only these outcomes: picked, missed, unfinished (repeatable)");
  cmd->add_option("--cause", o->causes, "only these miss causes (repeatable)");
  cmd->add_flag("--csv", o->csv, "print the picks as CSV");
  cmd->add_flag("--report", o->report, "print the shift report of --shift as JSON");
  cmd->add_flag("--shifts", o->shifts, "list the shifts as JSON");
  cmd->add_flag("--runs", o->runs, "list the runs as JSON");
  cmd->callback([o] {
    for (const std::string& v : o->outcomes)
      if (v != "picked" && v != "missed" && v != "unfinished")
        throw UsageError{fmt::format("--outcome: must be picked, missed or unfinished, got '{}'", v)};
    if (o->report && o->shift.empty()) throw UsageError{"--report: needs --shift NAME"};
    if (!QFileInfo::exists(QString::fromStdString(o->file)))
      throw UsageError{fmt::format("history: no such file '{}'", o->file)};
    int argc = 1;
    char name[] = "pickline-cli";
    char* argv[] = {name, nullptr};
    QCoreApplication app(argc, argv);
    history::HistoryDatabase db;
    QString why;
    if (!db.open(QString::fromStdString(o->file), &why)) throw UsageError{why.toStdString()};
    history::PickQuery q;
    if (!o->shift.empty()) {
      if (!db.shift(QString::fromStdString(o->shift)))
        throw UsageError{fmt::format("--shift: no shift '{}' in the file (see --shifts)", o->shift)};
      q.shift = QString::fromStdString(o->shift);
    }
    if (!o->from.empty()) q.fromUtc = parseUtc("--from", o->from);
    if (!o->to.empty()) q.toUtc = parseUtc("--to", o->to);
    for (const auto& k : o->kinds) q.kinds << QString::fromStdString(k);
    for (const auto& k : o->outcomes) q.outcomes << QString::fromStdString(k);
    for (const auto& k : o->causes) q.causes << QString::fromStdString(k);
    if (o->report) {
      const auto r = db.shiftReport(*q.shift);
      fmt::print("{}", r->toJson().toStdString());
    } else if (o->shifts) {
      QJsonArray a;
      for (const auto& s : db.shifts())
        a.append(QJsonObject{{"name", s.name}, {"planned_start_utc", iso(s.plannedStartUtc)}, {"planned_end_utc", iso(s.plannedEndUtc)}});
      fmt::print("{}", QJsonDocument(a).toJson(QJsonDocument::Indented).toStdString());
    } else if (o->runs) {
      QJsonArray a;
      for (const auto& r : db.runs())
        a.append(QJsonObject{{"id", r.id},
                             {"uuid", r.uuid},
                             {"source", r.source},
                             {"cell", r.cell},
                             {"started_utc", iso(r.startedUtc)},
                             {"ended_utc", r.endedUtc ? QJsonValue(iso(*r.endedUtc)) : QJsonValue()},
                             {"end", r.endReason},
                             {"recording", r.recording}});
      fmt::print("{}", QJsonDocument(a).toJson(QJsonDocument::Indented).toStdString());
    } else if (o->csv) {
      fmt::print("{}", db.picksCsv(q).toStdString());
    } else {
      for (const auto& p : db.picks(q)) {
        QJsonObject j{{"run_id", p.runId},       {"epoch", p.epoch},
                      {"id", static_cast<qint64>(p.workpieceId)}, {"kind", p.kind},
                      {"outcome", p.outcome},    {"cause", p.cause},
                      {"decided_utc", iso(p.decidedUtc)}};
        if (p.committed) {
          j["predicted_pick_time"] = p.predictedPickTime;
          j["predicted_x"] = p.predictedX;
          j["predicted_y"] = p.predictedY;
        }
        if (p.measured) {
          j["executed_pick_time"] = p.executedPickTime;
          j["timing_error_ms"] = p.timingErrorMs;
          j["position_error_mm"] = p.positionErrorMm;
        }
        fmt::print("{}\n", QJsonDocument(j).toJson(QJsonDocument::Compact).toStdString());
      }
    }
    std::fflush(stdout);
  });
}};

}  // namespace
}  // namespace pickline::cli
