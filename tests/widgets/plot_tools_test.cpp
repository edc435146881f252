// Issue 13, section 2, plot tools: the measurement cursors A/B read the profile's values (checked
// against the core's closed-form ScurveProfile::at), the pinned profile A is drawn behind the
// current one B with the duration difference of the two core plans, the export has the
// parameters and no header buttons, and the y tick labels are never elided.
#include "pickline/motion/scurve.hpp"
#include "pickline/widgets/ProfilePlotWidget.h"
#include "pickline/widgets/SegmentTable.h"

#include <QTemporaryDir>
#include <QToolButton>
#include <QtTest>

#include <cmath>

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

// The number after "<label> = " in a readout (HTML tags stripped).
double numberAfter(QString text, const QString& label) {
  text.remove(QRegularExpression(QStringLiteral("<[^>]*>")));
  const QRegularExpression re(QRegularExpression::escape(label) + QStringLiteral(" = (-?[0-9.]+)(k|M)?"));
  const auto m = re.match(text);
  if (!m.hasMatch()) return std::nan("");
  double v = m.captured(1).toDouble();
  if (m.captured(2) == QStringLiteral("k")) v *= 1e3;
  if (m.captured(2) == QStringLiteral("M")) v *= 1e6;
  return v;
}

}  // namespace

class PlotToolsTest : public QObject {
  Q_OBJECT
 private slots:
  void cursorsReadTheProfileBetweenAandB() {
    ProfilePlotWidget w;
    w.resize(1000, 700);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    const auto r = planOk(400.0, 0.0, 0.0, 500.0, 2000.0, 20000.0);
    w.setData(dataOf(r, 0.001));
    QVERIFY(w.cursorReadout().isEmpty());
    w.setCursorsEnabled(true);
    QVERIFY(w.cursorsEnabled());
    const double ta = 0.1234, tb = 0.6789;
    w.setCursorTimes(ta, tb);
    // Values at the cursors: linear between 1 ms samples, so within a_max * h^2 of the core's.
    for (auto q : {Q::Velocity, Q::Position}) {
      const double exact = q == Q::Velocity ? r.profile.at(tb).v : r.profile.at(tb).s;
      QVERIFY2(std::abs(w.valueAt(q, tb) - exact) < 1e-2, qPrintable(QString::number(w.valueAt(q, tb) - exact)));
    }
    const QString text = w.cursorReadout();
    QVERIFY(text.contains(QStringLiteral("Δt = %1 s").arg(tb - ta, 0, 'f', 4)));
    const double dv = numberAfter(text, QStringLiteral("Δv"));
    const double dvCore = r.profile.at(tb).v - r.profile.at(ta).v;
    QVERIFY2(std::abs(dv - dvCore) < 0.05 * std::max(1.0, std::abs(dvCore)) + 0.1,
             qPrintable(QStringLiteral("%1 vs %2 in %3").arg(dv).arg(dvCore).arg(text)));
    const double da = numberAfter(text, QStringLiteral("Δa"));
    const double daCore = r.profile.at(tb).a - r.profile.at(ta).a;
    QVERIFY2(std::abs(da - daCore) < 0.01 * 2000.0 + 1.0, qPrintable(text));
    w.setCursorsEnabled(false);
    QVERIFY(w.cursorReadout().isEmpty());
  }

  void pinnedProfileIsDrawnBehindTheNextOne() {
    ProfilePlotWidget w;
    w.resize(1000, 700);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    const auto a = planOk(300.0, 0.0, 0.0, 450.0, 1000.0, 15000.0);
    const auto b = planOk(300.0, 0.0, 0.0, 450.0, 3000.0, 15000.0);
    w.setData(dataOf(a, 0.001));
    QVERIFY(!w.hasPinned());
    QVERIFY(w.pinnedSeriesPoints(Q::Velocity).isEmpty());
    w.pinCurrent();
    QVERIFY(w.hasPinned());
    w.setData(dataOf(b, 0.001));
    // A keeps the first plan's samples; B is the second's.
    QCOMPARE(w.pinnedData().samples.size(), a.profile.sample(0.001).size());
    const auto pinned = w.pinnedSeriesPoints(Q::Velocity);
    QVERIFY(pinned.size() >= 2);
    for (const auto& p : pinned) QVERIFY(std::abs(p.y() - a.profile.at(p.x()).v) < 1e-9);
    // Both fit the axes: the longer A stretches the time axis.
    QVERIFY(w.timeRange().y() >= a.profile.duration - 1e-9);
    const QString ro = w.pinnedReadout();
    QVERIFY(ro.contains(QStringLiteral("ΔT = %1 s").arg(b.profile.duration - a.profile.duration, 0, 'f', 4)));
    w.clearPinned();
    QVERIFY(!w.hasPinned());
    QVERIFY(w.pinnedReadout().isEmpty());
  }

  void exportHasTheParametersAndNoButtons() {
    QTemporaryDir dir;
    ProfilePlotWidget w;
    w.resize(1000, 700);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    const auto r = planOk(250.0, 10.0, 0.0, 450.0, 1234.0, 15000.0);
    w.setData(dataOf(r, 0.001));
    w.setExportCaption(QStringLiteral("cell: test"));
    const QString caption = w.exportCaption();
    QVERIFY(caption.startsWith(QStringLiteral("cell: test")));
    QVERIFY(caption.contains(QStringLiteral("a_max = 1234 mm/s²")));
    QVERIFY(caption.contains(QStringLiteral("T = %1 s").arg(r.profile.duration, 0, 'f', 4)));
    const QString file = dir.filePath("plots.png");
    QVERIFY(w.exportImage(file));
    QImage img(file);
    QVERIFY(!img.isNull());
    QCOMPARE(img.text(QStringLiteral("Description")), caption);
    // The header (summary and tool buttons) is not in the image: it is the plots, the bar and the
    // caption only, so it is shorter than the widget by about the header's height.
    auto* reset = w.findChild<QToolButton*>(QStringLiteral("resetZoom"));
    QVERIFY(reset);
    const int header = reset->parentWidget()->height();
    const int lines = static_cast<int>(caption.count(QLatin1Char('\n'))) + 1;
    const int captionBound = lines * (QFontMetrics(w.font()).height() + 2) + 16;
    const int logical = img.height() / 2;  // the PNG is written at a device pixel ratio of 2
    QVERIFY2(logical <= w.height() - header + captionBound,
             qPrintable(QStringLiteral("%1 > %2 - %3 + %4").arg(logical).arg(w.height()).arg(header).arg(captionBound)));
  }

  void tickLabelsFitTheirColumn() {
    ProfilePlotWidget w;
    w.resize(700, 420);  // short plots, as at 1280x720 with the docks open
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    const auto r = planOk(900.0, 0.0, 0.0, 2500.0, 45000.0, 1.9e6);
    w.setData(dataOf(r, 0.001));
    QTest::qWait(50);
    for (auto q : {Q::Jerk, Q::Acceleration, Q::Velocity, Q::Position}) {
      const auto labels = w.yTickLabels(q);
      QVERIFY(labels.size() >= 2);
      for (const auto& l : labels) {
        QVERIFY2(!l.contains(QStringLiteral("…")), qPrintable(l));
        QVERIFY2(l.size() <= 7, qPrintable(l));
      }
    }
    // Jerk in millions: "1.9M"-style labels, never "1900000".
    bool scaled = false;
    for (const auto& l : w.yTickLabels(Q::Jerk)) scaled |= l.endsWith(QLatin1Char('M')) || l.endsWith(QLatin1Char('k'));
    QVERIFY(scaled);
  }

  void segmentTableIsEmptyForNoData() {
    pickline::widgets::SegmentTable t;
    t.setData(ProfilePlotData{});
    QCOMPARE(t.rowCount(), 0);
    QCOMPARE(t.toCsv().count(QLatin1Char('\n')), 1);
  }
};

QTEST_MAIN(PlotToolsTest)
#include "plot_tools_test.moc"
