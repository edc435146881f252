// Issue 10, sections 2, 3 and 6 end to end: `pickline-cli run --history --record` against the real
// pickline-robot-sim (child processes on loopback), a kill -9 of the client mid-run, and
// `pickline-cli replay` of a recording. The history file is read with the sqlite3 C library,
// not with the code under test; the expectations are the client's own stdout/stderr/--events
// (what it reported before it died) and the summary the recorded run printed.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <fstream>
#include <regex>
#include <sstream>
#include <set>

#include "closed_loop_harness.hpp"

namespace pickline::testing {
namespace {

// The simulator 10x faster than real time: comfortable for the client on a loaded machine.
constexpr const char* kScaleText = "10";

struct Db {
  sqlite3* db{nullptr};
  explicit Db(const std::string& path) {
    // Read-write: the first opener after a kill recovers the WAL.
    if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) db = nullptr;
  }
  ~Db() { sqlite3_close(db); }
  std::vector<std::vector<std::string>> rows(const std::string& sql) const {
    std::vector<std::vector<std::string>> out;
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr) != SQLITE_OK) {
      out.push_back({std::string("<error: ") + sqlite3_errmsg(db) + ">"});
      return out;
    }
    while (sqlite3_step(st) == SQLITE_ROW) {
      std::vector<std::string> row;
      for (int i = 0; i < sqlite3_column_count(st); ++i) {
        const unsigned char* t = sqlite3_column_text(st, i);
        row.push_back(t ? reinterpret_cast<const char*>(t) : "NULL");
      }
      out.push_back(std::move(row));
    }
    sqlite3_finalize(st);
    return out;
  }
  std::string scalar(const std::string& sql) const {
    const auto r = rows(sql);
    return r.empty() || r[0].empty() ? "<none>" : r[0][0];
  }
};

// The complete "history: batch ..." lines of a stderr text: the keys "epoch/id" they list and the
// last total.
struct Reported {
  std::set<std::string> keys;
  std::size_t total{0};
  std::size_t batches{0};
};

Reported reported(const std::string& err) {
  Reported r;
  const std::regex line(R"(history: batch (\d+) committed: picks (\d+) \[([^\]]*)\] alarms \d+ link_events \d+; picks in total (\d+)\n)");
  for (auto it = std::sregex_iterator(err.begin(), err.end(), line); it != std::sregex_iterator(); ++it) {
    std::istringstream keys((*it)[3].str());
    std::string k;
    while (keys >> k) r.keys.insert(k);
    r.total = std::stoul((*it)[4].str());
    ++r.batches;
  }
  return r;
}

std::vector<std::string> runArgs(const Simulator& sim, std::vector<std::string> extra) {
  auto args = clientArgs(sim.ports);
  args.insert(args.end(), {"--time-scale", kScaleText, "--lead-ms", "25"});
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

}  // namespace

TEST(History, KillMinusNineMidRunLeavesAConsistentFileWithEveryReportedRowAndNoDuplicate) {
  Simulator sim;
  sim.run({"--time-scale", kScaleText, "--count", "1000", "--seed", "5", "--stream-start", "enable"});
  const std::string db = tempPath("history") + ".sqlite";
  const std::string events = tempPath("events") + ".jsonl";
  const std::string rec = tempPath("run") + ".plrec";
  Child client;
  client.start(PICKLINE_CLI,
               runArgs(sim, {"--count", "1000", "--timeout", "100", "--history", db, "--record", rec, "--events", events}),
               false);
  // Mid-run: after a few batches with picks in them.
  ASSERT_TRUE(waitUntil([&] { return reported(client.err()).total >= 25; }, 60.0)) << client.err();
  std::this_thread::sleep_for(std::chrono::milliseconds(120));  // inside a batch, not at its end
  client.kill(SIGKILL);
  const Reported rep = reported(client.err());
  ASSERT_GE(rep.batches, 2u);

  Db h(db);
  ASSERT_NE(h.db, nullptr);
  EXPECT_EQ(h.scalar("PRAGMA integrity_check"), "ok");
  EXPECT_EQ(h.scalar("PRAGMA user_version"), "2");
  EXPECT_EQ(h.scalar("PRAGMA journal_mode"), "wal");
  // No duplicate (run, epoch, workpiece), every key a batch line reported is there, and at least
  // as many rows as the last total (a batch may have committed after its line was printed? no:
  // the line follows the commit, so the file can only hold more).
  EXPECT_EQ(h.scalar("SELECT count(*) FROM (SELECT 1 FROM picks GROUP BY run_id, epoch, workpiece_id HAVING count(*) > 1)"), "0");
  std::set<std::string> inFile;
  for (const auto& row : h.rows("SELECT epoch || '/' || workpiece_id, outcome FROM picks")) inFile.insert(row[0]);
  for (const std::string& k : rep.keys) EXPECT_TRUE(inFile.count(k)) << "reported " << k << " missing";
  EXPECT_GE(inFile.size(), rep.total);
  // Every row matches what the run reported for that workpiece in its --events file.
  std::map<std::string, std::string> outcomes;
  for (const json& e : readJsonLines(events))
    if (e.contains("outcome")) outcomes[std::to_string(e.at("epoch").get<int>()) + "/" + std::to_string(e.at("id").get<std::uint64_t>())] = e.at("outcome");
  for (const auto& row : h.rows("SELECT epoch || '/' || workpiece_id, outcome FROM picks")) {
    ASSERT_TRUE(outcomes.count(row[0])) << row[0];
    EXPECT_EQ(outcomes[row[0]], row[1]) << row[0];
  }
  // The run is in the file and has no end (it was killed); its line went running.
  EXPECT_EQ(h.scalar("SELECT count(*) FROM runs WHERE ended_utc IS NULL"), "1");
  EXPECT_EQ(h.scalar("SELECT count(*) FROM link_events WHERE link = 'line' AND event = 'running'"), "1");

  // The recording the kill orphaned is recognised as such, and replays up to where it ends.
  Child replay;
  replay.start(PICKLINE_CLI, {"replay", rec, "--speed", "50"}, false);
  EXPECT_EQ(replay.wait(120.0), 1) << replay.err();
  EXPECT_NE(replay.err().find("orphaned"), std::string::npos) << replay.err();
  const json summary = json::parse(replay.out());
  EXPECT_EQ(summary.at("end"), "recording_ended");
  EXPECT_GE(summary.at("picked").get<std::size_t>(), 1u);
}

TEST(Replay, RecordedRunReplayedAtTenTimesGivesTheSameSummaryAndTheSameHistoryRows) {
  Simulator sim;
  sim.run({"--time-scale", kScaleText, "--count", "40", "--seed", "2", "--stream-start", "enable"});
  const std::string rec = tempPath("run") + ".plrec";
  const std::string live = tempPath("live") + ".sqlite";
  const std::string replayed = tempPath("replayed") + ".sqlite";
  Child client;
  const auto t0 = Clock::now();
  client.start(PICKLINE_CLI, runArgs(sim, {"--count", "40", "--timeout", "100", "--record", rec, "--history", live}), false);
  ASSERT_EQ(client.wait(110.0), 0) << client.err();
  const double liveS = since(t0);
  const std::string recorded = client.out();
  ASSERT_EQ(json::parse(recorded).at("end"), "completed");
  ASSERT_GE(json::parse(recorded).at("picked").get<int>(), 20);

  Child replay;
  const auto t1 = Clock::now();
  replay.start(PICKLINE_CLI, {"replay", rec, "--speed", "10", "--history", replayed}, false);
  ASSERT_EQ(replay.wait(120.0), 0) << replay.err();
  const double replayS = since(t1);
  std::printf("live run %.2f s, replay at 10x %.2f s\n", liveS, replayS);
  EXPECT_EQ(replay.out(), recorded);  // byte for byte
  EXPECT_NE(replay.err().find(" 0 differ; summary identical"), std::string::npos) << replay.err();
  EXPECT_NE(replay.err().find("(0 missing, 0 unread)"), std::string::npos) << replay.err();

  // The same rows (apart from the run's own id, uuid and source).
  Db a(live);
  Db b(replayed);
  const std::string picks =
      "SELECT s.name, p.epoch, p.workpiece_id, p.kind, p.detected, p.detection_time, p.detection_x, p.detection_y, "
      "p.arrival_time, p.decision_time, p.committed, p.predicted_pick_time, p.predicted_x, p.predicted_y, "
      "p.place_index, p.measured, p.executed_pick_time, p.tool_x, p.tool_y, p.timing_error_ms, p.position_error_mm, "
      "p.outcome, p.cause, p.message, p.error_id, p.decided_utc FROM picks p JOIN shifts s ON s.id = p.shift_id "
      "ORDER BY p.epoch, p.workpiece_id";
  const auto pa = a.rows(picks);
  ASSERT_EQ(pa.size(), 40u);
  EXPECT_EQ(pa, b.rows(picks));
  const std::string events = "SELECT utc, link, event, detail FROM link_events ORDER BY id";
  EXPECT_GE(a.rows(events).size(), 5u);  // robot/encoder/detections up, line running, line stopped
  EXPECT_EQ(a.rows(events), b.rows(events));
  const std::string alarms = "SELECT utc, alarm_id, text FROM alarms ORDER BY id";
  EXPECT_EQ(a.rows(alarms), b.rows(alarms));
  const std::string runs = "SELECT started_utc, ended_utc, end_reason, summary_json FROM runs";
  EXPECT_EQ(a.rows(runs), b.rows(runs));
  EXPECT_EQ(b.scalar("SELECT source FROM runs"), "replay");

  // The history command on the live file: shifts, CSV of the shift, the report.
  const json summary = json::parse(recorded);
  Child shifts;
  shifts.start(PICKLINE_CLI, {"history", live, "--shifts"}, false);
  ASSERT_EQ(shifts.wait(30.0), 0) << shifts.err();
  const json shiftList = json::parse(shifts.out());
  ASSERT_GE(shiftList.size(), 1u);
  const std::string shift = pa.front().front();  // the shift of the first pick (from SQLite)
  Child csv;
  csv.start(PICKLINE_CLI, {"history", live, "--shift", shift, "--csv"}, false);
  ASSERT_EQ(csv.wait(30.0), 0) << csv.err();
  std::size_t lines = 0, pickedLines = 0;
  std::istringstream in(csv.out());
  for (std::string line; std::getline(in, line);) {
    ++lines;
    pickedLines += line.find(",picked,") != std::string::npos;
  }
  std::size_t inShift = 0;
  for (const auto& row : pa) inShift += row.front() == shift;
  EXPECT_EQ(lines, 1 + inShift);  // header + the shift's rows
  Child report;
  report.start(PICKLINE_CLI, {"history", live, "--shift", shift, "--report"}, false);
  ASSERT_EQ(report.wait(30.0), 0) << report.err();
  const json rep = json::parse(report.out());
  EXPECT_EQ(rep.at("workpieces").get<std::size_t>(), inShift);
  EXPECT_EQ(rep.at("picked").get<std::size_t>(), pickedLines);
  if (inShift == pa.size()) EXPECT_EQ(rep.at("picked"), summary.at("picked"));
  EXPECT_GT(rep.at("running_s").get<double>(), 0.0);
  EXPECT_GT(rep.at("availability").get<double>(), 0.0);
}

TEST(Replay, BadInputGetsAClearErrorAndExitTwo) {
  const std::string notRec = tempPath("not") + ".plrec";
  std::ofstream(notRec) << "hello";
  Child a;
  a.start(PICKLINE_CLI, {"replay", notRec}, false);
  EXPECT_EQ(a.wait(30.0), 2);
  EXPECT_NE(a.err().find("not a Pickline recording"), std::string::npos) << a.err();
  Child b;
  b.start(PICKLINE_CLI, {"replay", notRec, "--speed", "60"}, false);
  EXPECT_EQ(b.wait(30.0), 2);
  EXPECT_NE(b.err().find("--speed: must be in [0.1, 50], got 60"), std::string::npos) << b.err();
  Child c;
  c.start(PICKLINE_CLI, {"history", notRec}, false);
  EXPECT_EQ(c.wait(30.0), 2);
  EXPECT_NE(c.err().find("not an SQLite database"), std::string::npos) << c.err();
  Child d;
  d.start(PICKLINE_CLI, {"history", tempPath("missing") + ".sqlite"}, false);
  EXPECT_EQ(d.wait(30.0), 2);
  EXPECT_NE(d.err().find("no such file"), std::string::npos) << d.err();
  Child e;
  e.start(PICKLINE_CLI, {"history", notRec, "--outcome", "lost"}, false);
  EXPECT_EQ(e.wait(30.0), 2);
  EXPECT_NE(e.err().find("--outcome: must be picked, missed or unfinished, got 'lost'"), std::string::npos) << e.err();
  Child f;
  f.start(PICKLINE_CLI, {"run", "--robot", "127.0.0.1", "--encoder", "127.0.0.1:1", "--detections", "127.0.0.1:2",
                         "--history", "/nonexistent-dir/x.sqlite"},
          false);
  EXPECT_EQ(f.wait(30.0), 2);
  EXPECT_NE(f.err().find("--history"), std::string::npos) << f.err();
  Child g;
  g.start(PICKLINE_CLI, {"run", "--robot", "127.0.0.1", "--encoder", "127.0.0.1:1", "--detections", "127.0.0.1:2",
                         "--history", tempPath("h") + ".sqlite", "--shift-pattern", "6h"},
          false);
  EXPECT_EQ(g.wait(30.0), 2);
  EXPECT_NE(g.err().find("--shift-pattern: shift start '6h'"), std::string::npos) << g.err();
}

}  // namespace pickline::testing
