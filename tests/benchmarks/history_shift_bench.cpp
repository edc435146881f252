// Issue 10, section 6: an 8-hour shift at 30 picks/min (14,400 picks) in a real SQLite history
// file: the shift query (every pick row of the shift) and the shift report. Targets: query
// <= 100 ms, report <= 1 s. The file is written once per process through HistoryWriter (the
// path `run --history` takes), with a few misses, alarms and line events in it.
#include <benchmark/benchmark.h>

#include <QCoreApplication>
#include <QDateTime>
#include <filesystem>
#include <random>

#include "History.h"

using namespace pickline::history;

namespace {

constexpr int kPicks = 14'400;  // 8 h x 60 min x 30 picks/min

const QString& shiftFile() {
  static const QString path = [] {
    std::random_device rd;
    const auto file = std::filesystem::temp_directory_path() / ("pickline-history-bench-" + std::to_string(rd()) + ".sqlite");
    HistoryWriter w(QString::fromStdString(file.string()), {});
    QString why;
    if (!w.start(&why)) std::abort();
    const double start = static_cast<double>(QDateTime::fromString("2026-12-15T06:00:00Z", Qt::ISODate).toSecsSinceEpoch());
    RunRow run;
    run.uuid = "bench";
    run.source = "live";
    run.startedUtc = start;
    w.beginRun(run);
    LinkEventRow e;
    e.utc = start;
    e.link = "line";
    e.event = "running";
    w.addLinkEvent("bench", e);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> err(-3.0, 3.0);
    for (int i = 0; i < kPicks; ++i) {
      PickRow p;
      p.workpieceId = static_cast<quint64>(i);
      p.kind = i % 3 == 0 ? "black_square" : "white_round";
      p.detected = true;
      p.detectionTime = i * 2.0;
      p.detectionX = 120.0;
      p.detectionY = err(rng) * 30.0;
      p.decisionTime = i * 2.0 + 0.5;
      const bool miss = i % 97 == 0;
      p.committed = !miss;
      p.predictedPickTime = i * 2.0 + 1.5;
      p.predictedX = 400.0;
      p.predictedY = p.detectionY;
      p.measured = !miss;
      p.executedPickTime = p.predictedPickTime + err(rng) * 1e-3;
      p.timingErrorMs = err(rng);
      p.positionErrorMm = std::abs(err(rng)) * 0.2;
      p.outcome = miss ? "missed" : "picked";
      p.cause = miss ? "left_while_busy" : "";
      p.decidedUtc = start + i * 2.0;  // 30 per minute
      w.addPick("bench", p);
      if (i % 2000 == 1999) {
        AlarmRow a;
        a.utc = p.decidedUtc;
        a.alarmId = 22;
        a.text = "servo overcurrent";
        w.addAlarm("bench", a);
      }
    }
    e.utc = start + 8 * 3600.0 - 1.0;
    e.event = "stopped";
    w.addLinkEvent("bench", e);
    w.endRun("bench", start + 8 * 3600.0 - 1.0, "completed", "{}");
    w.stop();
    return QString::fromStdString(file.string());
  }();
  return path;
}

void BM_HistoryShiftQuery(benchmark::State& state) {
  HistoryDatabase db;
  QString why;
  if (!db.open(shiftFile(), &why)) std::abort();
  PickQuery q;
  q.shift = "2026-12-15.1";
  std::size_t rows = 0;
  for (auto _ : state) {
    const auto picks = db.picks(q);
    rows = static_cast<std::size_t>(picks.size());
    benchmark::DoNotOptimize(picks.data());
  }
  if (rows != kPicks) state.SkipWithError("wrong row count");
  state.counters["rows"] = static_cast<double>(rows);
}
BENCHMARK(BM_HistoryShiftQuery)->Unit(benchmark::kMillisecond);

void BM_HistoryShiftQueryMissedOnly(benchmark::State& state) {
  HistoryDatabase db;
  QString why;
  if (!db.open(shiftFile(), &why)) std::abort();
  PickQuery q;
  q.shift = "2026-12-15.1";
  q.outcomes = {"missed"};
  for (auto _ : state) benchmark::DoNotOptimize(db.picks(q).size());
}
BENCHMARK(BM_HistoryShiftQueryMissedOnly)->Unit(benchmark::kMillisecond);

void BM_HistoryShiftReport(benchmark::State& state) {
  HistoryDatabase db;
  QString why;
  if (!db.open(shiftFile(), &why)) std::abort();
  double availability = 0.0;
  for (auto _ : state) {
    const auto r = db.shiftReport("2026-12-15.1");
    availability = r->availability;
    benchmark::DoNotOptimize(r->picked);
  }
  state.counters["availability"] = availability;
}
BENCHMARK(BM_HistoryShiftReport)->Unit(benchmark::kMillisecond);

void BM_HistoryShiftCsv(benchmark::State& state) {
  HistoryDatabase db;
  QString why;
  if (!db.open(shiftFile(), &why)) std::abort();
  PickQuery q;
  q.shift = "2026-12-15.1";
  for (auto _ : state) benchmark::DoNotOptimize(db.picksCsv(q).size());
}
BENCHMARK(BM_HistoryShiftCsv)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  QCoreApplication app(argc, argv);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::filesystem::remove(shiftFile().toStdString());
  return 0;
}
