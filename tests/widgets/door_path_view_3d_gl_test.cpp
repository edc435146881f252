// DoorPathView3D (VTK in a native Qt 6 GL window inside the widget): renders the cell and the door path into the
// widget's framebuffer, rotates with the mouse. Needs an X server (xcb, Xvfb): a *_gl_test.
#include "pickline/cell/cell.hpp"
#include "pickline/kinematics/scara.hpp"
#include "pickline/path/door_path.hpp"
#include "pickline/pick/critical_points.hpp"
#include "pickline/pick/prediction.hpp"
#include "pickline/widgets/DoorPathView3D.h"

#include <QApplication>
#include <QSet>
#include <QtTest>

using pickline::widgets::DoorPathView3D;

namespace {

pickline::widgets::WorkspaceScene scene() {
  pickline::widgets::WorkspaceScene s;
  s.cell = pickline::cell::default_cell();
  s.input.effector = {-150, 200};
  s.input.workpiece = {-700, 400};
  s.input.conveyor_velocity = s.cell.conveyor.speed;
  s.input.limits.level = s.cell.motion;
  const auto ws = pickline::kinematics::workspace(s.cell.robot);
  s.input.area = {{s.cell.robot.base.x, s.cell.robot.base.y}, ws.r_min, ws.r_max, s.cell.pick_window.x_min,
                  s.cell.pick_window.x_max};
  s.criticalValid = true;
  s.critical = pickline::pick::find_critical_points(s.input);
  s.predictions.push_back(pickline::pick::predict(s.input, pickline::pick::Method::Proposed));
  return s;
}

// Pixels of the door path's "up" colour (orange-red, shaded): r well above g and b.
int reddish(const QImage& img) {
  int n = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const QColor c = img.pixelColor(x, y);
      if (c.red() > c.green() + 50 && c.red() > c.blue() + 60) ++n;
    }
  return n;
}

}  // namespace

class DoorPathView3DTest : public QObject {
  Q_OBJECT
 private slots:
  void rendersThePathAndRotates() {
    QVERIFY(DoorPathView3D::platformSupported());
    const auto s = scene();
    QVERIFY(s.predictions.front().reachable);
    const auto planned = pickline::path::plan_door_path(pickline::pick::door_path_for(s.input, s.predictions.front()));
    QVERIFY(planned.ok());

    DoorPathView3D view;
    view.resize(800, 600);
    QSignalSpy frames(&view, &DoorPathView3D::frameRendered);
    view.setScene(s, planned.path, true);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    QVERIFY(frames.count() > 0 || frames.wait(5000));
    QVERIFY(view.pathPointCount() > 100);
    const auto b = view.sceneBounds();
    QVERIFY(b[5] >= planned.path.p2.z);  // the path rises above the belt

    const QImage first = view.grabFramebuffer();
    QCOMPARE(first.size(), QSize(800, 600) * view.devicePixelRatio());
    QSet<QRgb> colours;
    for (int y = 0; y < first.height(); y += 3)
      for (int x = 0; x < first.width(); x += 3) colours.insert(first.pixel(x, y));
    QVERIFY2(colours.size() > 50, qPrintable(QString::number(colours.size())));
    QVERIFY2(reddish(first) > 30, "the orange up move / red pick point is not visible");
    QCOMPARE(qAlpha(first.pixel(10, 10)), 255);

    // A left drag rotates the camera: the next frame differs.
    const int before = view.frameCount();
    QTest::mousePress(&view, Qt::LeftButton, Qt::NoModifier, QPoint(400, 300));
    QTest::mouseMove(&view, QPoint(520, 330));
    QTest::mouseMove(&view, QPoint(600, 360));
    QTest::mouseRelease(&view, Qt::LeftButton, Qt::NoModifier, QPoint(600, 360));
    QTRY_VERIFY(view.frameCount() > before);
    QVERIFY(view.grabFramebuffer() != first);
  }
};

int main(int argc, char** argv) {
  DoorPathView3D::setDefaultSurfaceFormat();  // before the QApplication
  QApplication app(argc, argv);
  DoorPathView3DTest test;
  return QTest::qExec(&test, argc, argv);
}
#include "door_path_view_3d_gl_test.moc"
