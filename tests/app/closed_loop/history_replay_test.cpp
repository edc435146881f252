// Issue 10, sections 2, 3 and 6 end to end: `pickline-cli run --history --record` against the real
// pickline-robot-sim (child processes on loopback), a kill -9 of the client mid-run, and
// `pickline-cli replay` of a recording. The history file is read with the sqlite3 C library,
// not with the code under test; the expectations are the client's own stdout/stderr/--events
// (what it reported before it died) and the summary the recorded run printed.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <regex>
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
}

}  // namespace pickline::testing
