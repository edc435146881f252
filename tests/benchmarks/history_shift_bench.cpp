// Issue 10, section 6: an 8-hour shift at 30 picks/min (14,400 picks) in a real SQLite history
// file: the shift query (every pick row of the shift) and the shift report. Targets: query
// <= 100 ms, report <= 1 s. The file is written once per process through HistoryWriter (the
// path `run --history` takes), with a few misses, alarms and line events in it. With the GUI
// built, also the history browser's shift query (HistoryPickModel: the ids of the shift and the
// first page of rows, what the window shows) and the shift report drawn as PDF and PNG.
#include <benchmark/benchmark.h>

#include <QCoreApplication>
#include <QDir>
#ifdef PICKLINE_HISTORY_BENCH_GUI
#include <QGuiApplication>
#include "HistoryPickModel.h"
#include "ShiftReportPainter.h"
#endif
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

#ifdef PICKLINE_HISTORY_BENCH_GUI
// The browser's shift query: the model's id query of the whole shift (sorted by time) and the
// rows of the first page, which a view shows at once.
void BM_HistoryBrowserShiftQuery(benchmark::State& state) {
  HistoryDatabase db;
  QString why;
  if (!db.open(shiftFile(), &why)) std::abort();
  pickline::gui::HistoryPickModel model;
  model.setDatabase(&db);
  PickQuery q;
  q.shift = "2026-12-15.1";
  int rows = 0;
  for (auto _ : state) {
    model.setQuery(q);
    rows = model.rowCount();
    benchmark::DoNotOptimize(model.pickAt(0).workpieceId);
    benchmark::DoNotOptimize(model.pickAt(pickline::gui::HistoryPickModel::kPageRows - 1).workpieceId);
  }
  if (rows != kPicks) state.SkipWithError("wrong row count");
  state.counters["rows"] = rows;
}
BENCHMARK(BM_HistoryBrowserShiftQuery)->Unit(benchmark::kMillisecond);

// The same, sorted by a column without an index (timing error, descending).
void BM_HistoryBrowserShiftQuerySortedByTimingError(benchmark::State& state) {
  HistoryDatabase db;
  QString why;
  if (!db.open(shiftFile(), &why)) std::abort();
  pickline::gui::HistoryPickModel model;
  model.setDatabase(&db);
  model.sort(static_cast<int>(PickColumn::TimingErrorMs), Qt::DescendingOrder);
  PickQuery q;
  q.shift = "2026-12-15.1";
  for (auto _ : state) {
    model.setQuery(q);
    benchmark::DoNotOptimize(model.pickAt(0).workpieceId);
  }
}
BENCHMARK(BM_HistoryBrowserShiftQuerySortedByTimingError)->Unit(benchmark::kMillisecond);

// The report as the GUI writes it: computed from the file, drawn, written (PDF or PNG).
void reportToFile(benchmark::State& state, const char* suffix) {
  HistoryDatabase db;
  QString why;
  if (!db.open(shiftFile(), &why)) std::abort();
  const QString out = QDir::temp().filePath(QStringLiteral("pickline-history-bench-report-%1%2").arg(QCoreApplication::applicationPid()).arg(suffix));
  for (auto _ : state) {
    const auto r = db.shiftReport("2026-12-15.1");
    if (!r || !pickline::gui::writeShiftReport(*r, out, {shiftFile(), {}}, &why)) state.SkipWithError("report not written");
  }
  QFile::remove(out);
}
void BM_HistoryShiftReportPdf(benchmark::State& state) { reportToFile(state, ".pdf"); }
void BM_HistoryShiftReportPng(benchmark::State& state) { reportToFile(state, ".png"); }
BENCHMARK(BM_HistoryShiftReportPdf)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HistoryShiftReportPng)->Unit(benchmark::kMillisecond);
#endif

}  // namespace

int main(int argc, char** argv) {
#ifdef PICKLINE_HISTORY_BENCH_GUI
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QGuiApplication app(argc, argv);  // fonts for the report
#else
  QCoreApplication app(argc, argv);
#endif
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::filesystem::remove(shiftFile().toStdString());
  return 0;
}
