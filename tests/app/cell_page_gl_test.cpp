// The 3D cell tab in the real main window (xcb, Xvfb): one playback clock drives the 3D view, the
// 2D workspace and the profile plots' cursor; playing advances in real time and renders frames;
// the drawn arm is where the closed-form kinematics puts the joints and where the door path (pick
// cycle) or the core's timeline (run) says the tool is; a run from the simulation tab plays.
#include <QElapsedTimer>
#include <QtTest>
#include <algorithm>
#include <cmath>

#include "CellPage.h"
#include "HeadlessModes.h"
#include "MainWindow.h"
#include "SimulationPage.h"
#include "WorkbenchModel.h"
#include "pickline/widgets/CellView3D.h"
#include "pickline/widgets/DoorPathView3D.h"
#include "pickline/widgets/PlaybackClock.h"
#include "pickline/widgets/ProfilePlotWidget.h"
#include "pickline/widgets/WorkspaceView.h"
#include "scara_closed_form.hpp"

using pickline::gui::CellPage;
using pickline::gui::MainWindow;
namespace kin = pickline::kinematics;

namespace {

using pickline::testing::handForward;

double dist(const pickline::path::Point3& a, const pickline::path::Point3& b) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
}

}  // namespace

class CellPageGlTest : public QObject {
  Q_OBJECT
 private slots:
  void pickCyclePlaybackDrivesEveryView() {
    MainWindow::Options o;
    o.useSettings = false;
    MainWindow w(o);
    w.resize(1400, 900);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.model()->waitForPlan());
    QVERIFY(w.hasView(MainWindow::View::Cell3D));
    // No 3D view exists before a 3D tab is shown.
    QVERIFY(w.findChild<pickline::widgets::CellView3D*>() == nullptr);
    w.showView(MainWindow::View::Cell3D);
    // ... and none is a QOpenGLWidget (one would make Qt compose the whole window through OpenGL
    // for every frame: docs/cell3d-and-simulation.md, frame time); the view is a native GL window.
    const auto all = w.findChildren<QWidget*>();
    QVERIFY(std::none_of(all.begin(), all.end(), [](QWidget* c) { return c->inherits("QOpenGLWidget"); }));
    QCOMPARE(w.currentView(), MainWindow::View::Cell3D);
    QVERIFY(w.findChild<pickline::widgets::CellView3D*>() != nullptr);
    QVERIFY(w.findChild<pickline::widgets::DoorPathView3D*>() == nullptr);
    auto* page = w.cellPage();
    auto* view = page->view();
    QVERIFY(view);
    QCOMPARE(page->source(), CellPage::Source::PickCycle);
    auto* clock = page->clock();
    const auto& plan = w.model()->plan();
    QVERIFY(std::abs(clock->end() - plan.selectedPrediction().pick_time) < 1e-9);  // T_total + wait

    // Seek: the arm's drawn tool tip is the closed-form FK of the frame's joints and the door
    // path's point at t (cell frame).
    w.setDoorPathMode(true);
    const double t = 0.4 * plan.doorPath.times.t_total;  // before the hold: path time = t
    clock->seek(t);
    const auto& f = page->frame();
    QVERIFY(f.joints.has_value());
    const auto drawn = view->drawnToolTip();
    const auto s = plan.doorPath.at(t);
    QVERIFY(dist(drawn, handForward(plan.cell.robot, *f.joints)) < 1e-6);
    QVERIFY(dist(drawn, {s.x, s.y, s.z}) < 1e-6);
    // The same instant in the 2D workspace and on the plots' time axis.
    QVERIFY(w.workspaceView()->playbackFrame().has_value());
    QCOMPARE(w.workspaceView()->playbackFrame()->time, t);
    QCOMPARE(w.profilePlot()->crosshairTime(), t);
    // Back at the start (paused) the workspace shows the plan alone.
    clock->seek(clock->start());
    QVERIFY(!w.workspaceView()->playbackFrame().has_value());

    // Play at 0.25x until three new frames are rendered: the playback time is a quarter of the
    // wall time between play and pause (bounded by the wall time measured outside and inside).
    clock->setSpeed(0.25);
    const int frames = view->frameCount();
    QElapsedTimer outer;
    outer.start();
    clock->play();
    QElapsedTimer inner;
    inner.start();
    QTRY_VERIFY_WITH_TIMEOUT(view->frameCount() >= frames + 3, 20000);
    const double innerS = static_cast<double>(inner.nsecsElapsed()) * 1e-9;
    clock->pause();
    const double outerS = static_cast<double>(outer.nsecsElapsed()) * 1e-9;
    const double t1 = clock->time();
    QVERIFY2(t1 <= std::min(clock->end(), 0.25 * outerS + 1e-9) && t1 >= std::min(clock->end(), 0.25 * innerS) - 1e-9,
             qPrintable(QStringLiteral("t = %1 after %2..%3 s").arg(t1).arg(innerS).arg(outerS)));
    QVERIFY(view->lastFrameMs() > 0.0);

    // A window screenshot (--screenshot) has the 3D picture where the view is: QWidget::grab()
    // cannot see the native GL window, grabWindow() paints the view's framebuffer in.
    const QImage shot = pickline::gui::grabWindow(w);
    const QImage frame = view->grabFramebuffer();
    QCOMPARE(shot.size(), w.size() * w.devicePixelRatio());
    QVERIFY(pickline::gui::blankReason(frame).isEmpty());
    if (w.devicePixelRatio() == 1.0) {
      const QRect r(view->mapTo(&w, QPoint(0, 0)), view->size());
      QCOMPARE(shot.copy(r).convertToFormat(QImage::Format_RGB32), frame.convertToFormat(QImage::Format_RGB32));
    }
  }

  void simulatedRunPlaysInTheCell() {
    MainWindow::Options o;
    o.useSettings = false;
    MainWindow w(o);
    w.resize(1400, 900);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.model()->waitForPlan());
    auto* sim = w.simulationPage();
    w.showView(MainWindow::View::Simulation);
    sim->setCount(50);
    sim->setArrivalRate(40.0);
    QSignalSpy done(sim, &pickline::gui::SimulationPage::runFinished);
    QVERIFY(sim->run());
    QVERIFY(done.wait(60000));
    const auto replay = sim->runner()->replay();
    QVERIFY(replay);
    emit sim->playRequested(replay);  // what "Play in 3D" does
    QCOMPARE(w.currentView(), MainWindow::View::Cell3D);
    auto* page = w.cellPage();
    QCOMPARE(page->source(), CellPage::Source::Run);
    QCOMPARE(page->clock()->end(), replay->end_time());
    const auto& robot = replay->record().cell.robot;
    int busy = 0;
    for (double t : {5.0, 17.3, 31.1, 44.4, 58.0}) {
      page->clock()->seek(t);
      const auto sample = replay->robot(t);
      const auto tip = page->view()->drawnToolTip();
      QVERIFY(dist(tip, handForward(robot, sample.q)) < 1e-6);
      // The core's TCP comes from the door path, the drawn tip from the joints: they agree.
      QVERIFY2(dist(tip, {sample.tcp.x, sample.tcp.y, sample.tcp.z}) < 1e-3,
               qPrintable(QStringLiteral("t = %1: %2 mm").arg(t).arg(dist(tip, {sample.tcp.x, sample.tcp.y, sample.tcp.z}))));
      if (sample.workpiece) ++busy;
      int drawn = 0;
      for (int n : page->view()->drawnWorkpieces()) drawn += n;
      QVERIFY(drawn > 0);
    }
    QVERIFY(busy > 0);
    QVERIFY(w.workspaceView()->playbackFrame().has_value());
  }
};

int main(int argc, char** argv) {
  pickline::widgets::DoorPathView3D::setDefaultSurfaceFormat();
  QApplication app(argc, argv);
  CellPageGlTest test;
  return QTest::qExec(&test, argc, argv);
}
#include "cell_page_gl_test.moc"
