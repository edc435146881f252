// The line simulation tab: the run happens on a worker thread (the GUI's event loop keeps running,
// progress arrives), its figures equal the batch sim::simulate() of the same cell and config
// (the second method), cancel stops it, the miss-cause chart and the cycle-time histogram show
// the run's numbers (histogram counted here by hand), the CSV has the CLI's columns and reads back
// to the events, the sweep's heat map equals simulations of the cells set up here by hand.
#include <QFile>
#include <QLabel>
#include <QProgressBar>
#include <QTemporaryDir>
#include <QTimer>
#include <QtTest>
#include <cmath>

#include "SimulationPage.h"
#include "pickline/sim/line_simulation.hpp"
#include "pickline/widgets/EventLogModel.h"
#include "pickline/widgets/SimulationCharts.h"

using pickline::gui::SimulationPage;
using pickline::gui::SweepAxis;
using pickline::gui::SweepParameter;
namespace ps = pickline::sim;

class SimulationPageTest : public QObject {
  Q_OBJECT
 private slots:
  void runsOffTheGuiThreadAndEqualsTheBatchRun() {
    const auto cell = pickline::cell::default_cell();
    SimulationPage page([cell] { return cell; });
    page.resize(1200, 800);
    page.setCount(2500);
    page.setArrivalRate(50.0);
    page.setSeed(11);
    page.runner()->setSliceSeconds(1.0);
    QSignalSpy progress(page.runner(), &pickline::gui::SimulationRunner::progress);
    QSignalSpy finished(&page, &SimulationPage::runFinished);
    int ticks = 0;
    QTimer timer;
    connect(&timer, &QTimer::timeout, [&] { ++ticks; });
    timer.start(5);
    QVERIFY(page.run());
    QVERIFY(!page.run());  // one at a time
    QVERIFY(finished.wait(120000));
    timer.stop();
    QVERIFY2(ticks >= 2, qPrintable(QString::number(ticks)));  // the GUI thread was free meanwhile
    QVERIFY(progress.count() >= 2);
    QCOMPARE(progress.last().at(0).toDouble(), 1.0);

    auto cfg = page.config();
    QCOMPARE(cfg.count, std::size_t{2500});
    cfg.record_events = true;
    const auto batch = ps::simulate(cell, cfg);
    QVERIFY(batch.ok());
    const auto& r = page.runner()->result();
    QCOMPARE(r.stats.picked, batch.stats.picked);
    QCOMPARE(r.stats.missed, batch.stats.missed);
    QCOMPARE(r.stats.miss_causes, batch.stats.miss_causes);
    QCOMPARE(r.stats.picks_per_minute, batch.stats.picks_per_minute);
    QCOMPARE(r.events.size(), batch.events.size());
    QVERIFY(page.runner()->replay() && page.runner()->replay()->ok());
    QVERIFY(page.countersLabel()->text().contains(QStringLiteral("picked %1").arg(batch.stats.picked)));
    QCOMPARE(page.progressBar()->value(), 1000);
    QCOMPARE(page.eventLog()->rowCount(), 2500);

    // Charts: miss causes as counted here from the events; the histogram binned by hand.
    std::array<double, ps::kMissCauseCount> causes{};
    std::vector<double> cycles;
    for (const auto& e : batch.events) {
      if (e.outcome == ps::Outcome::Missed)
        causes[static_cast<std::size_t>(e.cause)] += 1.0;
      else
        cycles.push_back(e.cycle_time);
    }
    const auto& bars = page.missChart()->values();
    QCOMPARE(bars.size(), ps::kMissCauseCount);
    for (std::size_t i = 0; i < ps::kMissCauseCount; ++i) QCOMPARE(bars[i], causes[i]);
    const double lo = *std::min_element(cycles.begin(), cycles.end());
    const double hi = *std::max_element(cycles.begin(), cycles.end());
    std::vector<double> hist(20, 0.0);
    for (double c : cycles) hist[std::min<std::size_t>(19, static_cast<std::size_t>((c - lo) / (hi - lo) * 20.0))] += 1.0;
    QCOMPARE(page.cycleChart()->values(), hist);
  }

  void cancelStopsTheRun() {
    const auto cell = pickline::cell::default_cell();
    SimulationPage page([cell] { return cell; });
    page.setCount(100000);
    page.setArrivalRate(60.0);
    page.runner()->setSliceSeconds(0.5);
    QSignalSpy progress(page.runner(), &pickline::gui::SimulationRunner::progress);
    QSignalSpy cancelled(page.runner(), &pickline::gui::SimulationRunner::cancelled);
    QSignalSpy finished(page.runner(), &pickline::gui::SimulationRunner::finished);
    QVERIFY(page.run());
    QVERIFY(progress.wait(30000));
    const double fraction = progress.last().at(0).toDouble();
    QVERIFY(fraction < 1.0);
    page.cancel();
    QVERIFY(cancelled.wait(30000));
    QVERIFY(!page.runner()->isRunning());
    QCOMPARE(finished.count(), 0);
    QVERIFY(page.runner()->replay() == nullptr);
    QVERIFY(page.run());  // usable again
    page.cancel();
    QVERIFY(cancelled.wait(30000));
  }

  void invalidInputIsReportedWithTheField() {
    auto cell = pickline::cell::default_cell();
    cell.conveyor.speed = -5.0;
    SimulationPage page([cell] { return cell; });
    page.setCount(10);
    QVERIFY(!page.run());
    QVERIFY2(page.runner()->error().field.find("conveyor") != std::string::npos, page.runner()->error().field.c_str());
  }

  void csvHasTheCliColumnsAndReadsBack() {
    const auto cell = pickline::cell::default_cell();
    SimulationPage page([cell] { return cell; });
    QTemporaryDir dir;
    const QString file = dir.filePath(QStringLiteral("events.csv"));
    QVERIFY(!page.exportCsv(file));  // nothing to export yet
    QVERIFY(!page.lastError().isEmpty());
    page.setCount(60);
    page.setArrivalRate(40.0);
    QSignalSpy finished(&page, &SimulationPage::runFinished);
    QVERIFY(page.run());
    QVERIFY(finished.wait(60000));
    QVERIFY2(page.exportCsv(file), qPrintable(page.lastError()));
    QFile f(file);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QStringList lines = QString::fromUtf8(f.readAll()).split('\n', Qt::SkipEmptyParts);
    QCOMPARE(lines.size(), 61);
    QCOMPARE(lines.front(), QStringLiteral(
                                "id,kind,arrival_time,y,orientation,detected,detection_time,outcome,cause,decision_time,"
                                "pick_time,pick_x,pick_y,wait_time,place_done_time,place_index,cycle_time,time_scale,"
                                "iterations,pick_z,piece_x_at_pick,piece_y_at_pick,piece_z_at_pick"));
    const auto& events = page.eventLog()->events();
    int picked = 0;
    for (int i = 1; i < lines.size(); ++i) {
      const QStringList c = lines[i].split(',');
      QCOMPARE(c.size(), 23);
      const auto& e = events[static_cast<std::size_t>(i - 1)];
      QCOMPARE(c[0].toULongLong(), static_cast<qulonglong>(e.id));
      QCOMPARE(c[2].toDouble(), e.arrival_time);  // shortest round-trip text: exact
      QCOMPARE(c[3].toDouble(), e.y);
      QCOMPARE(c[7], e.outcome == ps::Outcome::Picked ? QStringLiteral("picked") : QStringLiteral("missed"));
      if (e.outcome == ps::Outcome::Picked) {
        ++picked;
        QCOMPARE(c[10].toDouble(), e.pick_time);
        QCOMPARE(c[11].toDouble(), e.pick_x);
        QCOMPARE(c[16].toDouble(), e.cycle_time);
        // The piece is under the tool at the pick instant: the belt carried it to the pick point.
        QVERIFY(std::abs(c[20].toDouble() - e.pick_x) < 0.05);
      }
    }
    QVERIFY(picked > 10);
  }

  void sweepHeatMapEqualsHandSetCells() {
    const auto cell = pickline::cell::default_cell();
    SimulationPage page([cell] { return cell; });
    page.setCount(30);
    page.setArrivalRate(40.0);
    page.setSweepAxes({SweepParameter::MaxVelocity, 300.0, 600.0, 2}, {SweepParameter::ConveyorSpeed, 80.0, 120.0, 2});
    QSignalSpy done(&page, &SimulationPage::sweepFinished);
    QVERIFY(page.runSweep());
    QVERIFY(done.wait(120000));
    auto cfg = page.config();
    cfg.record_events = false;
    for (int iy = 0; iy < 2; ++iy)
      for (int ix = 0; ix < 2; ++ix) {
        auto c = cell;
        c.motion.max_velocity = ix == 0 ? 300.0 : 600.0;
        c.conveyor.speed = iy == 0 ? 80.0 : 120.0;
        const auto r = ps::simulate(c, cfg);
        QVERIFY(r.ok());
        QCOMPARE(page.heatMap()->value(ix, iy), r.stats.picks_per_minute);
        QCOMPARE(page.runner()->sweep().at(ix, iy), r.stats.picks_per_minute);
      }
    // Row 0 is drawn at the bottom, column 0 on the left.
    page.heatMap()->resize(500, 400);
    QVERIFY(page.heatMap()->cellRect(0, 0).top() > page.heatMap()->cellRect(0, 1).top());
    QVERIFY(page.heatMap()->cellRect(0, 0).left() < page.heatMap()->cellRect(1, 0).left());
    // Same parameter on both axes is refused.
    page.setSweepAxes({SweepParameter::MaxJerk, 1e4, 2e4, 2}, {SweepParameter::MaxJerk, 1e4, 2e4, 2});
    QVERIFY(!page.runSweep());
  }

  void heatMapColoursAndHistogramBins() {
    pickline::widgets::HeatMapView h;
    h.resize(400, 300);
    h.setGrid(3, 1, {1.0, 2.0, std::nan("")}, {0, 1, 2}, {0}, QStringLiteral("x"), QStringLiteral("y"), QStringLiteral("v"));
    QVERIFY(h.colorOf(1.0) != h.colorOf(2.0));
    QCOMPARE(h.colorOf(std::nan("")), QColor(0xbb, 0xbb, 0xbb));
    QVERIFY(h.colorOf(2.0).lightnessF() > h.colorOf(1.0).lightnessF());  // max is the bright end
    QVERIFY(h.toolTipAt(h.cellRect(2, 0).center()).contains(QStringLiteral("not evaluated")));
    std::vector<ps::WorkpieceEvent> ev(4);
    const double t[4] = {1.0, 2.0, 2.0, 3.0};
    for (int i = 0; i < 4; ++i) {
      ev[static_cast<std::size_t>(i)].outcome = ps::Outcome::Picked;
      ev[static_cast<std::size_t>(i)].cycle_time = t[i];
    }
    const auto b = pickline::widgets::cycleTimeBins(ev, 2);  // [1, 2) and [2, 3]
    QCOMPARE(b.lo, 1.0);
    QCOMPARE(b.hi, 3.0);
    QCOMPARE(b.counts, (std::vector<int>{1, 3}));
  }
};

QTEST_MAIN(SimulationPageTest)
#include "simulation_page_test.moc"
