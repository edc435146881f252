// `pickline-cli replay FILE`: plays a `run --record` recording through the same sessions and the
// same closed loop as `run` (docs/recording.md) and prints the summary JSON the run printed.
// Exit 0 when the replay reproduced the run (same commands, same summary), 1 when it did not or
// the recording is orphaned (the summary of what it holds is printed all the same), 2 for usage.
#include <fmt/format.h>

#include <QCoreApplication>
#include <QUuid>
#include <cstdio>
#include <memory>
#include <string>

#include "closed_loop_run.hpp"
#include "command_registry.hpp"
#include "pickline/record/recording.hpp"
#include "pickline/sim/closed_loop.hpp"
#include "run_history.hpp"
#include "run_journal.hpp"

namespace pickline::cli {
namespace {

struct ReplayOptions {
  std::string file;
  double speed{1.0};
  std::string history;
  std::string events;
};

const CommandRegistration kReplay{[](CLI::App& root) {
  auto o = std::make_shared<ReplayOptions>();
  auto* cmd = root.add_subcommand("replay", "Replay a `run --record` recording through the closed loop (JSON summary)");
  cmd->add_option("file", o->file, "the recording")->required();
  cmd->add_option("--speed", o->speed, "replay speed factor in [0.1, 50] (1 = as recorded)");
  cmd->add_option("--history", o->history, "write the replayed run's rows to this SQLite file");
  cmd->add_option("--events", o->events, "write one JSON line per event to FILE (as `run --events`)");
  cmd->callback([o] {
    if (!(o->speed >= 0.1 && o->speed <= 50.0))
      throw UsageError{fmt::format("--speed: must be in [0.1, 50], got {}", o->speed)};
    record::Recording rec;
    std::string why;
    if (record::read_recording(o->file, rec, &why) != record::ReadStatus::Ok) throw UsageError{"replay: " + why};
    const auto header = nlohmann::json::parse(rec.header_json(), nullptr, false);
    if (header.is_discarded() || !header.is_object() || !header.contains("run"))
      throw UsageError{fmt::format("replay: '{}' has no readable header record", o->file)};
    RunConfig config;
    if (!runConfigFromJson(header.at("run"), config, &why)) throw UsageError{"replay: " + why};
    config.eventsPath = o->events;
    if (!config.eventsPath.empty()) {
      std::FILE* f = std::fopen(config.eventsPath.c_str(), "w");
      if (!f) throw UsageError{fmt::format("--events: cannot write '{}'", config.eventsPath)};
      std::fclose(f);
    }
    const bool orphaned = rec.end_record() == nullptr;
    if (orphaned)
      std::fprintf(stderr, "warning: replay: '%s' has no end record (orphaned by a crash; %s tail): replaying what it holds\n",
                   o->file.c_str(), std::string(record::to_string(rec.end)).c_str());
    const std::string recordedSummary = orphaned ? std::string() : rec.end_record()->data;
    RunAnchor anchor;
    anchor.utc = header.value("utc0", 0.0);
    anchor.wall = header.value("wall0", 0.0);

    int argc = 1;
    char name[] = "pickline-cli";
    char* argv[] = {name, nullptr};
    QCoreApplication app(argc, argv);
    auto replayer = std::make_shared<RunReplayer>(std::move(rec), o->speed);
    auto list = std::make_shared<RunHookList>();
    list->add(replayer);
    if (!o->history.empty()) {
      history::RunRow run;
      run.uuid = QUuid::createUuid().toString(QUuid::WithoutBraces);
      run.source = QStringLiteral("replay");
      run.cell = QString::fromStdString(config.cell.name);
      run.startedUtc = anchor.utc;
      run.recording = QString::fromStdString(o->file);
      auto h = std::make_shared<HistoryHooks>(QString::fromStdString(o->history), run, anchor, false);
      if (!h->start(std::nullopt, &why)) throw UsageError{why};
      list->add(h);
    }
    config.hooks = list;
    const RunOutcome out = runClosedLoop(config);
    const std::string summary = sim::run_summary_json(out.summary);
    fmt::print("{}", summary);
    std::fflush(stdout);
    const ReplayCheck& c = replayer->check();
    std::fprintf(stderr,
                 "replay: %llu records, %llu clock reads (%llu missing, %llu unread), %llu commands compared, %llu "
                 "differ; summary %s\n",
                 static_cast<unsigned long long>(c.records), static_cast<unsigned long long>(c.clockReads),
                 static_cast<unsigned long long>(c.clockMissing), static_cast<unsigned long long>(c.clockUnread),
                 static_cast<unsigned long long>(c.writesCompared), static_cast<unsigned long long>(c.writesDiffer),
                 orphaned ? "not recorded (orphaned)" : (summary == recordedSummary ? "identical to the recorded one" : "DIFFERS from the recorded one"));
    if (!c.firstMissing.empty()) std::fprintf(stderr, "replay: first missing clock read at %s\n", c.firstMissing.c_str());
    std::fflush(stderr);
    if (orphaned) throw CommandFailure{"the recording is orphaned: the summary covers what it holds"};
    if (summary != recordedSummary || c.writesDiffer != 0)
      throw CommandFailure{"the replay did not reproduce the recorded run"};
  });
}};

}  // namespace
}  // namespace pickline::cli
