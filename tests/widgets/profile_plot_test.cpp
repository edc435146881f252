// ProfilePlotWidget: the series are the samples of the planned profile, the boundaries are the
// profile's segment ends, the crosshair reads the same values on all four plots.
#include "pickline/cell/cell.hpp"
#include "pickline/cell/pick_problem.hpp"
#include "pickline/motion/scurve.hpp"
#include "pickline/pick/tracking_prediction.hpp"
#include "pickline/widgets/ProfilePlotWidget.h"

#include <QGraphicsView>
#include <QToolButton>
#include <QtTest>

#include <algorithm>
#include <cmath>
#include <vector>

using pickline::motion::PlanResult;
using pickline::motion::ScurveInput;
using pickline::widgets::PlotMove;
using pickline::widgets::ProfilePlotData;
using pickline::widgets::ProfilePlotWidget;
using Q = ProfilePlotWidget::Quantity;

namespace {

PlanResult planOk(double distance, double vs, double ve, double F, double a, double J) {
  ScurveInput in;
  in.distance = distance;
  in.start_velocity = vs;
  in.end_velocity = ve;
  in.limits = {F, a, J};
  PlanResult r = pickline::motion::plan_scurve(in);
  if (!r.ok()) qFatal("plan failed: %s", r.error.message.c_str());
  return r;
}

ProfilePlotData dataOf(const PlanResult& r, double period) {
  ProfilePlotData d;
  d.moves.push_back(PlotMove{"level", 0.0, 0.0, r.profile});
  d.samples = r.profile.sample(period);
  return d;
}

}  // namespace

class ProfilePlotTest : public QObject {
  Q_OBJECT
 private slots:
  void seriesMatchTheProfileAtSampleTimes() {
    ProfilePlotWidget w;
    w.resize(900, 700);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    const auto r = planOk(300.0, 20.0, 50.0, 450.0, 1000.0, 15000.0);
    w.setData(dataOf(r, 0.001));
    const auto v = w.samplePoints(Q::Velocity);
    const auto a = w.samplePoints(Q::Acceleration);
    const auto s = w.samplePoints(Q::Position);
    const auto samples = r.profile.sample(0.001);
    QCOMPARE(v.size(), static_cast<qsizetype>(samples.size()));
    QCOMPARE(s.size(), v.size());
    for (qsizetype k = 0; k < v.size(); k += 37) {
      const auto at = r.profile.at(v[k].x());
      QVERIFY2(std::abs(v[k].y() - at.v) < 1e-9, qPrintable(QString("v at t=%1").arg(v[k].x())));
      QVERIFY(std::abs(a[k].y() - at.a) < 1e-9);
      QVERIFY(std::abs(s[k].y() - at.s) < 1e-9);
    }
    // What is drawn is a subset of the samples, from the first to the last, with exact values,
    // and the dropped samples lie within a pixel of the drawn line.
    for (Q q : {Q::Acceleration, Q::Velocity, Q::Position}) {
      const auto drawn = w.seriesPoints(q);
      const auto all = w.samplePoints(q);
      QVERIFY(drawn.size() >= 2 && drawn.size() <= all.size());
      QCOMPARE(drawn.front(), all.front());
      QCOMPARE(drawn.back(), all.back());
      qsizetype j = 0;
      for (const auto& p : drawn) {
        while (j < all.size() && all[j] != p) ++j;
        QVERIFY2(j < all.size(), "a drawn point is not a sample");
      }
    }
    {
      const auto drawn = w.seriesPoints(Q::Velocity);
      QVERIFY2(drawn.size() < v.size() / 3, qPrintable(QString::number(drawn.size())));
      qsizetype seg = 0;
      double worst = 0.0;
      for (const auto& p : v) {
        while (seg + 1 < drawn.size() && drawn[seg + 1].x() < p.x()) ++seg;
        if (seg + 1 >= drawn.size()) break;
        const QPointF a0 = drawn[seg], a1 = drawn[seg + 1];
        const double u = a1.x() > a0.x() ? (p.x() - a0.x()) / (a1.x() - a0.x()) : 0.0;
        worst = std::max(worst, std::abs(p.y() - (a0.y() + u * (a1.y() - a0.y()))));
      }
      QVERIFY2(worst < 2.0, qPrintable(QString("a dropped sample is %1 mm/s off the drawn line").arg(worst)));
    }
    QCOMPARE(v.front().y(), 20.0);
    QVERIFY(std::abs(v.back().y() - 50.0) < 1e-9);
    QVERIFY(std::abs(s.back().y() - 300.0) < 1e-9);
    QVERIFY(std::abs(s.back().x() - r.profile.duration) < 1e-12);
    // Jerk is drawn as steps: every value is one of the profile's segment jerks.
    for (const auto& p : w.seriesPoints(Q::Jerk)) {
      bool known = false;
      for (double j : r.profile.jerks) known = known || std::abs(p.y() - j) < 1e-9;
      QVERIFY2(known, qPrintable(QString("jerk %1 at t=%2").arg(p.y()).arg(p.x())));
    }
  }

  void boundariesAreTheSegmentEndsLabelledT1ToT7() {
    ProfilePlotWidget w;
    w.resize(900, 700);
    // Long move with a low a_max: all seven segments are present.
    const auto r = planOk(1200.0, 0.0, 0.0, 450.0, 1000.0, 15000.0);
    for (double dt : r.profile.durations) QVERIFY(dt > 0.0);
    w.setData(dataOf(r, 0.001));
    QCOMPARE(w.segmentLabels(), QStringList({"t1", "t2", "t3", "t4", "t5", "t6", "t7"}));
    const auto b = w.boundaryTimes();
    QCOMPARE(b.size(), std::size_t{6});
    for (std::size_t k = 0; k < 6; ++k) QVERIFY(std::abs(b[k] - r.profile.boundaries[k + 1].t) < 1e-9);
    QVERIFY(w.summaryText().contains("part <b>III</b>"));
    QVERIFY(w.summaryText().contains(QString("T = <b>%1 s</b>").arg(r.profile.duration, 0, 'f', 4)));
  }

  void zeroLengthSegmentsGetNoLabel() {
    ProfilePlotWidget w;
    const auto r = planOk(5.0, 0.0, 0.0, 450.0, 1000.0, 15000.0);  // part I: no t2, t4, t6
    w.setData(dataOf(r, 0.001));
    QVERIFY(!w.segmentLabels().contains("t4"));
    QVERIFY(w.segmentLabels().contains("t1"));
  }

  void crosshairReadsTheProfile() {
    ProfilePlotWidget w;
    w.resize(900, 700);
    const auto r = planOk(300.0, 0.0, 0.0, 450.0, 1000.0, 15000.0);
    w.setData(dataOf(r, 0.001));
    QSignalSpy spy(&w, &ProfilePlotWidget::crosshairMoved);
    w.setCrosshairTime(0.25);
    QCOMPARE(spy.count(), 1);
    const QString text = w.crosshairReadout();
    const auto at = r.profile.at(0.25);
    QVERIFY2(text.contains(QString("v = %1 mm/s").arg(at.v, 0, 'f', 1)), qPrintable(text));
    w.setCrosshairTime(std::numeric_limits<double>::quiet_NaN());
    QVERIFY(w.crosshairReadout().isEmpty());
  }

  void zoomAndResetKeepTheAxesLinked() {
    ProfilePlotWidget w;
    w.resize(900, 700);
    const auto r = planOk(300.0, 0.0, 0.0, 450.0, 1000.0, 15000.0);
    w.setData(dataOf(r, 0.001));
    QSignalSpy spy(&w, &ProfilePlotWidget::timeRangeChanged);
    w.setTimeRange(0.1, 0.2);
    QCOMPARE(spy.count(), 1);
    QCOMPARE(w.timeRange(), QPointF(0.1, 0.2));
    // A new plan of the same duration keeps the zoom; reset shows everything.
    w.setData(dataOf(r, 0.002));
    QCOMPARE(w.timeRange(), QPointF(0.1, 0.2));
    w.resetZoom();
    QCOMPARE(w.timeRange().x(), 0.0);
    QVERIFY(std::abs(w.timeRange().y() - r.profile.duration) < 1e-12);
  }

  void mouseHoverZoomAndResetOnThePlots() {
    ProfilePlotWidget w;
    w.resize(900, 700);
    const auto r = planOk(300.0, 0.0, 0.0, 450.0, 1000.0, 15000.0);
    w.setData(dataOf(r, 0.001));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QApplication::processEvents();
    const auto views = w.findChildren<QGraphicsView*>();
    QCOMPARE(views.size(), 4);
    auto* vp = views[2]->viewport();  // the velocity plot
    // Hovering the middle of a plot puts the crosshair near the middle of the time span, on all four.
    QTest::mouseMove(vp, QPoint(vp->width() / 2, vp->height() / 2));
    const double t = w.crosshairTime();
    QVERIFY2(std::isfinite(t), "no crosshair after hovering");
    QVERIFY(std::abs(t - r.profile.duration / 2) < 0.15 * r.profile.duration);
    QVERIFY(w.crosshairReadout().contains(QString("v = %1").arg(r.profile.at(t).v, 0, 'f', 1)));
    // A horizontal rubber band zooms the time axis of every plot.
    QTest::mousePress(vp, Qt::LeftButton, Qt::NoModifier, QPoint(vp->width() / 3, vp->height() / 2));
    QTest::mouseMove(vp, QPoint(vp->width() / 2, vp->height() / 2));
    QTest::mouseRelease(vp, Qt::LeftButton, Qt::NoModifier, QPoint(vp->width() / 2, vp->height() / 2));
    const QPointF zoomed = w.timeRange();
    QVERIFY2(zoomed.y() - zoomed.x() < 0.5 * r.profile.duration, qPrintable(QString("%1..%2").arg(zoomed.x()).arg(zoomed.y())));
    // Double-click resets.
    QTest::mouseDClick(vp, Qt::LeftButton, Qt::NoModifier, QPoint(vp->width() / 2, vp->height() / 2));
    QCOMPARE(w.timeRange().x(), 0.0);
    QVERIFY(std::abs(w.timeRange().y() - r.profile.duration) < 1e-12);
  }

  void doorPathModeLabelsTheMoves() {
    ProfilePlotWidget w;
    const auto up = planOk(80.0, 0.0, 0.0, 450.0, 1000.0, 15000.0);
    const auto level = planOk(300.0, 0.0, 0.0, 450.0, 1000.0, 15000.0);
    ProfilePlotData d;
    d.moves.push_back({"up", 0.0, 0.0, up.profile});
    d.moves.push_back({"level", up.profile.duration, 80.0, level.profile});
    d.moves.push_back({"down", up.profile.duration + level.profile.duration, 380.0, up.profile});
    for (const auto& m : d.moves)
      for (auto s : m.profile.sample(0.001)) {
        s.t += m.timeOffset;
        s.s += m.positionOffset;
        d.samples.push_back(s);
      }
    w.setData(d);
    QVERIFY(w.isDoorPathMode());
    QCOMPARE(w.segmentLabels(), QStringList({"up", "level", "down"}));
    QVERIFY(w.summaryText().contains("Door path"));
    QVERIFY(std::abs(w.seriesPoints(Q::Position).back().y() - 460.0) < 1e-9);
    QCOMPARE(w.samplePoints(Q::Position).size(), static_cast<qsizetype>(d.samples.size()));
  }

  void liveSeriesIsDrawnOverThePlannedProfile() {
    ProfilePlotWidget w;
    w.resize(900, 700);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    const auto r = planOk(300.0, 0.0, 0.0, 450.0, 1000.0, 15000.0);
    w.setData(dataOf(r, 0.001));
    QApplication::processEvents();
    const auto planned = w.seriesPoints(Q::Velocity);
    const QPointF range0 = w.valueRange(Q::Velocity);
    // The executed speed from an 8 ms feedback: the plan with a +-2 mm/s ripple, one packet at a time.
    std::vector<QPointF> fb;
    for (int k = 0; k * 0.008 <= r.profile.duration; ++k) {
      const double t = k * 0.008;
      fb.emplace_back(t, r.profile.at(t).v + 2.0 * std::sin(50.0 * t));
    }
    const auto work0 = w.liveSeries(Q::Velocity).decimationWork();
    for (const auto& p : fb) w.appendLiveSample(Q::Velocity, p.x(), p.y());
    QCOMPARE(w.liveSeries(Q::Velocity).size(), fb.size());  // all within the 10 s window
    // Each packet went through the decimator once: nothing was re-thinned.
    QCOMPARE(w.liveSeries(Q::Velocity).decimationWork() - work0, static_cast<std::uint64_t>(fb.size()));
    const auto drawn = w.liveSeriesPoints(Q::Velocity);
    QVERIFY(drawn.size() >= 2 && drawn.size() <= static_cast<qsizetype>(fb.size()));
    QCOMPARE(drawn.front(), fb.front());
    QCOMPARE(drawn.back(), fb.back());
    for (const auto& p : drawn) QVERIFY2(std::find(fb.begin(), fb.end(), p) != fb.end(), "a drawn point is not a sample");
    // The planned line and the axes are untouched; the other plots have no live series.
    QCOMPARE(w.seriesPoints(Q::Velocity), planned);
    QCOMPARE(w.valueRange(Q::Velocity), range0);
    QVERIFY(w.liveSeriesPoints(Q::Acceleration).isEmpty());
    // A new plan keeps the live series (the app clears it when a new move starts).
    w.setData(dataOf(r, 0.002));
    QCOMPARE(w.liveSeries(Q::Velocity).size(), fb.size());
    w.clearLiveSeries();
    QVERIFY(w.liveSeriesPoints(Q::Velocity).isEmpty());
  }

  void liveValuesBeyondThePlanGrowTheAxis() {
    ProfilePlotWidget w;
    w.resize(900, 700);
    const auto r = planOk(300.0, 0.0, 0.0, 450.0, 1000.0, 15000.0);
    w.setData(dataOf(r, 0.001));
    const QPointF range0 = w.valueRange(Q::Velocity);
    QVERIFY(range0.y() < 1.5 * 450.0);
    w.appendLiveSample(Q::Velocity, 0.5, 1.5 * 450.0);  // an overshoot the plan does not have
    QVERIFY2(w.valueRange(Q::Velocity).y() >= 1.5 * 450.0, qPrintable(QString::number(w.valueRange(Q::Velocity).y())));
    w.appendLiveSample(Q::Velocity, 0.6, -100.0);
    QVERIFY(w.valueRange(Q::Velocity).x() <= -100.0);
    w.clearLiveSeries(Q::Velocity);
    QCOMPARE(w.valueRange(Q::Velocity), range0);
  }

  void liveWindowKeepsTheLastSeconds() {
    ProfilePlotWidget w;
    w.resize(900, 700);
    w.setData(dataOf(planOk(300.0, 0.0, 0.0, 450.0, 1000.0, 15000.0), 0.001));
    w.setLiveWindow(1.0);
    QCOMPARE(w.liveWindow(), 1.0);
    for (int k = 0; k <= 625; ++k) w.appendLiveSample(Q::Acceleration, k * 0.008, 100.0 * std::cos(k * 0.05));  // 5 s
    const auto& live = w.liveSeries(Q::Acceleration);
    QVERIFY2(live.size() <= 126, qPrintable(QString::number(live.size())));
    QVERIFY(live.samples().front().x() >= 5.0 - 1.0 - 1e-12);
    QCOMPARE(live.samples().back().x(), 5.0);
    QVERIFY(w.liveSeriesPoints(Q::Acceleration).size() <= static_cast<qsizetype>(live.size()));
  }

  void trackingModeDrawsEveryAxisOfTheCoresPlan() {
    // A tracking pick of the default cell (no joint check), planned by the core.
    const auto c = pickline::cell::default_cell();
    const auto& p0 = c.output.place_points.front();
    pickline::pick::TrackingPickInput in;
    in.problem = pickline::cell::prediction_input(
        c, pickline::cell::EffectorState{{p0.x, p0.y, p0.z}, std::nullopt},
        pickline::cell::WorkpieceState{{c.pick_window.x_min - 50.0, c.conveyor.center_y, c.conveyor.surface_z}});
    in.effector_z = p0.z;
    const auto plan = pickline::pick::plan_tracking_pick(in);
    QVERIFY2(plan.planned(), pickline::pick::to_string(plan.status).data());
    ProfilePlotWidget w;
    w.resize(1000, 700);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.setData(pickline::widgets::trackingPlotData(plan, 1e-3));
    QCoreApplication::processEvents();
    QVERIFY(w.isTrackingMode());
    QVERIFY(!w.isDoorPathMode());
    QCOMPARE(w.segmentLabels(), (QStringList{"rise", "intercept", "descent", "grip", "lift", "leave"}));
    QVERIFY(w.axisSeriesPoints(Q::Velocity, 3).isEmpty());
    double lo = 0.0, hi = 0.0;
    for (int axis = 0; axis < 3; ++axis) {
      const auto pts = w.axisSeriesPoints(Q::Velocity, axis);
      QVERIFY2(pts.size() >= 2, qPrintable(QString("axis %1").arg(axis)));
      for (const auto& p : pts) {
        const auto s = plan.at(p.x());
        const double v = axis == 0 ? s.vx : axis == 1 ? s.vy : s.vz;
        QVERIFY2(std::abs(p.y() - v) < 1e-9, qPrintable(QString("axis %1 t %2").arg(axis).arg(p.x())));
      }
    }
    for (double t = 0.0; t <= plan.duration; t += 1e-3) {
      const auto s = plan.at(t);
      lo = std::min({lo, s.vx, s.vy, s.vz});
      hi = std::max({hi, s.vx, s.vy, s.vz});
    }
    const auto range = w.valueRange(Q::Velocity);
    QVERIFY(range.x() <= lo && range.y() >= hi);
    const QString summary = w.summaryText();
    QVERIFY(summary.contains(QStringLiteral("x (belt)")) && summary.contains(QStringLiteral("T<sub>m</sub>")));
    QVERIFY(summary.contains(QString::number(plan.meet_time, 'f', 3)));
    auto* pin = w.findChild<QToolButton*>(QStringLiteral("pinButton"));
    QVERIFY(pin && !pin->isEnabled());
    // Back to an S-curve: one series per plot, the pin button usable again.
    w.setData(dataOf(planOk(300.0, 0.0, 0.0, 450.0, 1000.0, 15000.0), 1e-3));
    QCoreApplication::processEvents();
    QVERIFY(!w.isTrackingMode());
    QVERIFY(w.axisSeriesPoints(Q::Velocity, 1).isEmpty());
    QVERIFY(pin->isEnabled());
  }

  void exportWritesPngAndSvg() {
    ProfilePlotWidget w;
    w.resize(800, 600);
    w.setData(dataOf(planOk(300.0, 0.0, 0.0, 450.0, 1000.0, 15000.0), 0.001));
    QTemporaryDir dir;
    QVERIFY(w.exportImage(dir.filePath("all.png")));
    QVERIFY(w.exportImage(dir.filePath("v.svg"), static_cast<int>(Q::Velocity)));
    QImage img(dir.filePath("all.png"));
    QVERIFY(!img.isNull());
    QFile svg(dir.filePath("v.svg"));
    QVERIFY(svg.open(QIODevice::ReadOnly));
    QVERIFY(svg.readAll().contains("<svg"));
  }
};

QTEST_MAIN(ProfilePlotTest)
#include "profile_plot_test.moc"
