// `run --history FILE --record FILE`: builds the recorder and the history writer (docs/history.md,
// docs/recording.md).
#include "run_record_options.hpp"

#include <fmt/format.h>

#include <QDateTime>
#include <QUuid>

#include "LinkTypes.h"
#include "command_registry.hpp"
#include "run_history.hpp"
#include "run_journal.hpp"

namespace pickline::cli {

void addRecordOptions(CLI::App* cmd, RecordOptions& o) {
  cmd->add_option("--history", o.history, "write runs, picks, alarms and link events to this SQLite file (docs/history.md)");
  cmd->add_option("--record", o.record, "record every link's traffic to FILE for `replay` (docs/recording.md)");
  cmd->add_option("--shift-pattern", o.shiftPattern,
                  "UTC shift start times stored in the --history file, e.g. 06:00,14:00,22:00 (the default)");
}

std::shared_ptr<RunHooks> makeRunHooks(const RecordOptions& o, const RunConfig& config, const std::string& cellName) {
  if (o.history.empty() && o.record.empty()) {
    if (!o.shiftPattern.empty()) throw UsageError{"--shift-pattern: needs --history"};
    return nullptr;
  }
  std::optional<history::ShiftPattern> pattern;
  if (!o.shiftPattern.empty()) {
    QString why;
    pattern = history::ShiftPattern::parse(QString::fromStdString(o.shiftPattern), &why);
    if (!pattern) throw UsageError{"--shift-pattern: " + why.toStdString()};
  }
  RunAnchor anchor;
  anchor.utc = static_cast<double>(QDateTime::currentMSecsSinceEpoch()) * 1e-3;
  anchor.wall = static_cast<double>(comms::rawMonotonicNs()) * 1e-9;
  auto list = std::make_shared<RunHookList>();
  if (!o.record.empty()) {
    auto rec = std::make_shared<RunRecorder>(o.record, config, anchor);
    std::string why;
    if (!rec->open(&why)) throw UsageError{why};
    list->add(rec);
  }
  if (!o.history.empty()) {
    history::RunRow run;
    run.uuid = QUuid::createUuid().toString(QUuid::WithoutBraces);
    run.source = QStringLiteral("live");
    run.cell = QString::fromStdString(cellName);
    run.startedUtc = anchor.utc;
    run.recording = QString::fromStdString(o.record);
    auto h = std::make_shared<HistoryHooks>(QString::fromStdString(o.history), run, anchor, true);
    std::string why;
    if (!h->start(pattern, &why)) throw UsageError{why};
    list->add(h);
  }
  return list;
}

}  // namespace pickline::cli
