// WorkspaceView: world <-> pixel mapping, dragging E and D emits the new world positions, the
// selected prediction and the tooltips come from the scene it was given.
#include "pickline/cell/cell.hpp"
#include "pickline/kinematics/scara.hpp"
#include "pickline/pick/critical_points.hpp"
#include "pickline/pick/prediction.hpp"
#include "pickline/widgets/WorkspaceView.h"

#include <QtTest>

#include <algorithm>
#include <cmath>

using pickline::pick::Point2;
using pickline::widgets::WorkspaceScene;
using pickline::widgets::WorkspaceView;

namespace {

WorkspaceScene sceneFor(Point2 e, Point2 d) {
  WorkspaceScene s;
  s.cell = pickline::cell::default_cell();
  s.input.effector = e;
  s.input.workpiece = d;
  s.input.conveyor_velocity = s.cell.conveyor.speed;
  s.input.limits.level = s.cell.motion;
  const auto ws = pickline::kinematics::workspace(s.cell.robot);
  s.input.area.base = {s.cell.robot.base.x, s.cell.robot.base.y};
  s.input.area.r_min = ws.r_min;
  s.input.area.r_max = ws.r_max;
  s.input.area.x_min = s.cell.pick_window.x_min;
  s.input.area.x_max = s.cell.pick_window.x_max;
  s.criticalValid = s.input.validate().ok();
  if (s.criticalValid) s.critical = pickline::pick::find_critical_points(s.input);
  for (auto m : {pickline::pick::Method::Proposed, pickline::pick::Method::Ni, pickline::pick::Method::Exhaustive})
    s.predictions.push_back(pickline::pick::predict(s.input, m));
  return s;
}

}  // namespace

class WorkspaceViewTest : public QObject {
  Q_OBJECT
 private slots:
  // A new live pose (8 ms feedback) repaints only the live layer over the cached static layers;
  // the scene, a zoom and a resize repaint them. The picture equals the uncached one: the live arm
  // is drawn (pixels under its links change) and nothing else differs from a frame without it
  // except around the arm and its label.
  void livePoseRepaintsOnlyTheLiveLayer() {
    WorkspaceView v;
    v.resize(900, 600);
    v.setScene(sceneFor({-150, 200}, {-700, 400}));
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    const QImage without = v.grab().toImage();
    const quint64 painted = v.staticPaintCount();
    QVERIFY(painted >= 1);
    pickline::widgets::LiveRobotPose pose;
    pose.valid = true;
    pose.elbow = {0.0, 325.0};
    pose.tool = {275.0, 325.0};
    pose.condition = "idle";
    for (int i = 0; i < 20; ++i) {
      pose.tool.x = 275.0 - 5.0 * i;  // a moving arm
      v.setLivePose(pose);
      v.repaint();
    }
    QCOMPARE(v.staticPaintCount(), painted);
    const QImage with = v.grab().toImage();
    QCOMPARE(v.staticPaintCount(), painted);
    QCOMPARE(with.size(), without.size());
    // Pixels that differ lie near the arm (links from the base to the elbow to the tool) or its label.
    const QPointF base = v.mapFromWorld({0.0, 0.0}), elbow = v.mapFromWorld(pose.elbow), tool = v.mapFromWorld(pose.tool);
    const auto nearSegment = [](QPointF p, QPointF a, QPointF b, double r) {
      const QPointF ab = b - a;
      const double len2 = QPointF::dotProduct(ab, ab);
      const double t = len2 > 0 ? std::clamp(QPointF::dotProduct(p - a, ab) / len2, 0.0, 1.0) : 0.0;
      const QPointF c = a + t * ab;
      return std::hypot(p.x() - c.x(), p.y() - c.y()) <= r;
    };
    QRectF liveLabel;
    for (const auto& [text, rect] : v.labelRects())
      if (text.contains(QStringLiteral("idle"))) liveLabel = rect;
    QVERIFY2(!liveLabel.isNull(), "the live pose's label was not placed");
    int changed = 0, farAway = 0;
    const qreal dpr = with.devicePixelRatio();
    for (int y = 0; y < with.height(); ++y)
      for (int x = 0; x < with.width(); ++x) {
        if (with.pixel(x, y) == without.pixel(x, y)) continue;
        ++changed;
        const QPointF p(x / dpr, y / dpr);
        if (!nearSegment(p, base, elbow, 14) && !nearSegment(p, elbow, tool, 14) &&
            !liveLabel.adjusted(-3, -3, 3, 3).contains(p))
          ++farAway;
      }
    QVERIFY2(changed > 200, qPrintable(QString::number(changed)));
    QVERIFY2(farAway == 0, qPrintable(QStringLiteral("%1 of %2 changed pixels away from the arm").arg(farAway).arg(changed)));
    // The live label overlaps no static label.
    for (const auto& [text, rect] : v.labelRects())
      if (rect != liveLabel) QVERIFY2(!rect.intersects(liveLabel), qPrintable(text));
    // Scene, zoom and resize repaint the static layers once each.
    v.setScene(sceneFor({-150, 200}, {-650, 400}));
    v.repaint();
    QCOMPARE(v.staticPaintCount(), painted + 1);
    v.zoomAt(QPointF(450, 300), 1.25);
    v.repaint();
    QCOMPARE(v.staticPaintCount(), painted + 2);
    v.resize(800, 600);
    v.repaint();
    QCOMPARE(v.staticPaintCount(), painted + 3);
  }

  void mappingRoundTrips() {
    WorkspaceView v;
    v.resize(900, 600);
    v.setScene(sceneFor({-150, 200}, {-700, 400}));
    v.fitToCell();
    const Point2 w{123.0, -45.0};
    const Point2 back = v.mapToWorld(v.mapFromWorld(w));
    QVERIFY(std::abs(back.x - w.x) < 1e-9 && std::abs(back.y - w.y) < 1e-9);
    // y grows upwards on screen (top-down view, cell frame).
    QVERIFY(v.mapFromWorld({0, 100}).y() < v.mapFromWorld({0, 0}).y());
  }

  void draggingDEmitsItsNewPosition() {
    WorkspaceView v;
    v.resize(900, 600);
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    v.setScene(sceneFor({-150, 200}, {-700, 400}));
    v.fitToCell();
    QSignalSpy moved(&v, &WorkspaceView::workpieceMoved);
    QSignalSpy finished(&v, &WorkspaceView::dragFinished);
    const QPoint start = v.mapFromWorld({-700, 400}).toPoint();
    const QPoint end = start + QPoint(60, 0);
    QTest::mousePress(&v, Qt::LeftButton, Qt::NoModifier, start);
    QTest::mouseMove(&v, start + QPoint(30, 0));
    QTest::mouseMove(&v, end);
    QTest::mouseRelease(&v, Qt::LeftButton, Qt::NoModifier, end);
    QVERIFY(moved.count() >= 2);
    QCOMPARE(finished.count(), 1);
    const auto last = moved.last().at(0).value<Point2>();
    QVERIFY2(std::abs(last.x - (-700.0 + 60.0 / v.scale())) < 1.5 / v.scale(), qPrintable(QString::number(last.x)));
    QVERIFY(std::abs(last.y - 400.0) < 1.5 / v.scale());
  }

  void draggingEmptySpacePansWithoutMovingObjects() {
    WorkspaceView v;
    v.resize(900, 600);
    v.setScene(sceneFor({-150, 200}, {-700, 400}));
    v.fitToCell();
    QSignalSpy e(&v, &WorkspaceView::effectorMoved);
    QSignalSpy d(&v, &WorkspaceView::workpieceMoved);
    const QPoint p = v.mapFromWorld({300, -250}).toPoint();
    const Point2 before = v.mapToWorld(QPointF(100, 100));
    QTest::mousePress(&v, Qt::LeftButton, Qt::NoModifier, p);
    QTest::mouseMove(&v, p + QPoint(40, 25));
    QTest::mouseRelease(&v, Qt::LeftButton, Qt::NoModifier, p + QPoint(40, 25));
    QCOMPARE(e.count() + d.count(), 0);
    const Point2 after = v.mapToWorld(QPointF(100, 100));
    QVERIFY(std::abs(after.x - (before.x - 40.0 / v.scale())) < 1e-6);
  }

  void tooltipShowsTheSelectedPick() {
    WorkspaceView v;
    v.resize(900, 600);
    auto scene = sceneFor({-150, 200}, {-700, 400});
    v.setScene(scene);
    v.fitToCell();
    const auto* sel = v.selectedPrediction();
    QVERIFY(sel);
    QVERIFY(sel->reachable);
    const QString tip = v.toolTipAt(v.mapFromWorld(sel->pick_point));
    QVERIFY2(tip.contains(QString::number(sel->t_total, 'f', 4)), qPrintable(tip));
    QVERIFY(tip.contains("part"));
    QVERIFY(v.toolTipAt(v.mapFromWorld({-150, 200})).contains("Effector E"));
  }

  void zoomKeepsThePointUnderTheCursor() {
    WorkspaceView v;
    v.resize(900, 600);
    v.setScene(sceneFor({-150, 200}, {-700, 400}));
    const QPointF px(300, 200);
    const Point2 w = v.mapToWorld(px);
    const double s = v.scale();
    v.zoomAt(px, 2.0);
    QVERIFY(std::abs(v.scale() - 2.0 * s) < 1e-12);
    const Point2 w2 = v.mapToWorld(px);
    QVERIFY(std::abs(w2.x - w.x) < 1e-9 && std::abs(w2.y - w.y) < 1e-9);
  }
};

QTEST_MAIN(WorkspaceViewTest)
#include "workspace_view_test.moc"
