// Issue 13, section 1: the workspace's labels do not overlap each other (nor the markers of E, D
// and the base), and the critical points are named c1, c2, ... so they cannot be read as the
// effector E or the workpiece D. Checked on the painted view of the default cell for several
// positions of E and D, at 1280x720-like sizes.
#include "pickline/cell/cell.hpp"
#include "pickline/kinematics/scara.hpp"
#include "pickline/pick/critical_points.hpp"
#include "pickline/pick/prediction.hpp"
#include "pickline/widgets/WorkspaceView.h"

#include <QtTest>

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

class WorkspaceLabelsTest : public QObject {
  Q_OBJECT
 private slots:
  void labelsDoNotOverlap_data() {
    QTest::addColumn<double>("ex");
    QTest::addColumn<double>("ey");
    QTest::addColumn<double>("dx");
    QTest::addColumn<int>("width");
    const auto c = pickline::cell::default_cell();
    const Point2 p0{c.output.place_points.front().x, c.output.place_points.front().y};
    QTest::newRow("default, 900x520") << p0.x << p0.y << c.camera.fov_x_max << 900;
    QTest::newRow("default, 1200x640") << p0.x << p0.y << c.camera.fov_x_max << 1200;
    QTest::newRow("D in the window") << p0.x << p0.y << c.pick_window.x_min + 60.0 << 900;
    QTest::newRow("E near the base") << c.robot.base.x + 120.0 << c.robot.base.y + 200.0 << c.camera.fov_x_max << 900;
  }

  void labelsDoNotOverlap() {
    QFETCH(double, ex);
    QFETCH(double, ey);
    QFETCH(double, dx);
    QFETCH(int, width);
    const auto c = pickline::cell::default_cell();
    WorkspaceView v;
    v.resize(width, width * 4 / 7);
    v.setScene(sceneFor({ex, ey}, {dx, c.conveyor.center_y}));
    v.fitToCell();
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    v.repaint();
    const auto labels = v.labelRects();
    QVERIFY(labels.size() >= 6);
    for (qsizetype i = 0; i < labels.size(); ++i)
      for (qsizetype j = i + 1; j < labels.size(); ++j) {
        const QRectF a = labels[i].second.adjusted(0.5, 0.5, -0.5, -0.5);
        const QRectF b = labels[j].second.adjusted(0.5, 0.5, -0.5, -0.5);
        // The label boxes inside the conveyor bands are the bands' own titles; the rest are free.
        QVERIFY2(!a.intersects(b), qPrintable(QStringLiteral("'%1' overlaps '%2'").arg(labels[i].first, labels[j].first)));
      }
    // E and D's labels are clear of the other object's marker (9 px about its centre).
    const QPointF e = v.mapFromWorld({ex, ey}), d = v.mapFromWorld({dx, c.conveyor.center_y});
    for (const auto& [text, rect] : labels) {
      if (text != QStringLiteral("E")) QVERIFY2(!rect.intersects(QRectF(e - QPointF(8, 8), QSizeF(16, 16))), qPrintable(text));
      if (!text.startsWith(QLatin1Char('D'))) QVERIFY2(!rect.intersects(QRectF(d - QPointF(8, 8), QSizeF(16, 16))), qPrintable(text));
    }
  }

  void criticalPointsAreNotNamedLikeEorD() {
    const auto c = pickline::cell::default_cell();
    WorkspaceView v;
    v.resize(1000, 600);
    v.setScene(sceneFor({c.output.place_points.front().x, c.output.place_points.front().y},
                        {c.camera.fov_x_max, c.conveyor.center_y}));
    v.fitToCell();
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    v.repaint();
    const auto& cp = v.scene().critical;
    QVERIFY(cp.point_count >= 2);
    int named = 0;
    for (const auto& [text, rect] : v.labelRects()) {
      // One-letter labels are E and D only.
      if (text.size() == 1) QVERIFY2(text == QStringLiteral("E") || text == QStringLiteral("D"), qPrintable(text));
      if (QRegularExpression(QStringLiteral("^c[0-9]+$")).match(text).hasMatch()) ++named;
    }
    QCOMPARE(named, static_cast<int>(cp.point_count));
  }
};

QTEST_MAIN(WorkspaceLabelsTest)
#include "workspace_labels_test.moc"
