// The live robot in the 3D cell (issue 9 section 5), in the real main window on xcb (Xvfb) against
// the real pickline-robot-sim process on 127.0.0.1 (tests/app/robot_sim harness): the pose comes
// through the same LiveOverlay as the 2D workspace's, so both views hold the same pose; the live
// arm's drawn tool tip is the closed-form forward kinematics of the controller's joints and the
// simulator's own GetPose; after a move it stands at the new place (pixels turn orange there);
// a stalled feedback (heartbeat timeout) greys it, and it is orange again when packets come back.
#include <QApplication>
#include <QStandardPaths>
#include <QtTest>
#include <cmath>

#include "CellPage.h"
#include "ConnectionPanel.h"
#include "LiveConnections.h"
#include "MainWindow.h"
#include "WorkbenchModel.h"
#include "pickline/widgets/CellView3D.h"
#include "pickline/widgets/DoorPathView3D.h"
#include "pickline/widgets/WorkspaceView.h"
#include "live_settings_for_sim.h"
#include "robot_sim_harness.h"
#include "scara_closed_form.hpp"

using pickline::gui::ConnectionPanel;
using pickline::gui::LiveSettings;
using pickline::gui::LiveSource;
using pickline::gui::MainWindow;
using pickline::testing::SimProcess;
using pickline::testing::TcpClient;
using pickline::widgets::CellView3D;
namespace kin = pickline::kinematics;

namespace {

using pickline::testing::handForward;
using pickline::testing::handElbow;

LiveSettings fastHeartbeatSettings(const SimProcess& sim) {
  LiveSettings s = pickline::testing::settingsFor(sim);
  s.heartbeatMs = 300;
  s.backoffInitialMs = 50;
  return s;
}

bool waitFrame(CellView3D& view) {
  const int before = view.frameCount();
  view.update();
  return QTest::qWaitFor([&] { return view.frameCount() > before; }, 5000);
}

int redOverBlue(const QColor& c) { return c.red() - c.blue(); }

}  // namespace

class LivePose3DGlTest : public QObject {
  Q_OBJECT
 private slots:
  void livePoseInTheCellView() {
    SimProcess sim;
    sim.start({});
    MainWindow::Options o;
    o.useSettings = false;
    MainWindow w(o);
    w.resize(1500, 950);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.model()->waitForPlan());
    w.showView(MainWindow::View::Cell3D);
    auto* view = w.cellPage()->view();
    QVERIFY(view);
    view->setAxesVisible(false);
    view->setGridVisible(false);
    view->setCameraPreset(CellView3D::CameraPreset::Top);
    const auto robot = w.model()->plan().cell.robot;
    QVERIFY(!view->livePose().valid && !view->liveJoints());

    auto* panel = w.findChild<ConnectionPanel*>();
    QVERIFY(panel);
    panel->setSettings(fastHeartbeatSettings(sim));
    panel->toggle(LiveSource::Robot);
    QTRY_COMPARE_WITH_TIMEOUT(panel->stateText(LiveSource::Robot), QStringLiteral("connected"), 5000);
    QTRY_VERIFY_WITH_TIMEOUT(view->livePose().valid, 3000);

    TcpClient dash(sim.port("dashboard_port")), motion(sim.port("motion_port"));
    QCOMPARE(dash.request("EnableRobot()").error_id, 0);
    // Moves to A, then to B; at each the view's pose is the workspace's, its drawn tool tip the
    // closed form of the controller's joints and the simulator's GetPose.
    const auto moveTo = [&](const char* cmd, double x, double y) {
      if (motion.request(cmd).error_id != 0 || motion.request("Sync()", 20000).error_id != 0) return false;
      return QTest::qWaitFor(
          [&] {
            const auto& p = view->livePose();
            return std::abs(p.tool.x - x) < 1e-6 && std::abs(p.tool.y - y) < 1e-6 && p.condition == "idle";
          },
          3000);
    };
    const auto check = [&]() -> QString {
      const auto& p = view->livePose();
      if (!(p == w.workspaceView()->livePose())) return QStringLiteral("3D and 2D poses differ");
      const auto reply = dash.request("GetPose(1,0)");
      const auto simPose = pickline::testing::replyNumbers(reply);
      if (reply.error_id != 0 || simPose.size() != 4) return QStringLiteral("GetPose failed");
      const auto tip = view->drawnLiveToolTip(), hand = handForward(robot, p.joints);
      if (std::abs(tip.x - hand.x) > 1e-6 || std::abs(tip.y - hand.y) > 1e-6 || std::abs(tip.z - hand.z) > 1e-6)
        return QStringLiteral("drawn (%1, %2, %3) vs closed form (%4, %5, %6)")
            .arg(tip.x).arg(tip.y).arg(tip.z).arg(hand.x).arg(hand.y).arg(hand.z);
      // GetPose(1, 0) is in the simulator's user frame 1, the cell frame (as the MovL targets).
      if (std::abs(tip.x - simPose[0]) > 1e-3 || std::abs(tip.y - simPose[1]) > 1e-3 ||
          std::abs(tip.z - simPose[2]) > 1e-3 || std::abs(tip.z - p.z) > 1e-3)
        return QStringLiteral("drawn (%1, %2, %3) vs GetPose (%4, %5, %6), 2D z %7, base z %8")
            .arg(tip.x, 0, 'g', 12).arg(tip.y, 0, 'g', 12).arg(tip.z, 0, 'g', 12).arg(simPose[0], 0, 'g', 12)
            .arg(simPose[1], 0, 'g', 12).arg(simPose[2], 0, 'g', 12).arg(p.z, 0, 'g', 12).arg(robot.base.z);
      return {};
    };
    QVERIFY(moveTo("MovL(150,200,0,0,User=1)", 150.0, 200.0));
    QString err = check();
    QVERIFY2(err.isEmpty(), qPrintable(err));
    const auto qa = view->livePose().joints;
    QVERIFY(!view->livePose().stale);
    QVERIFY(view->liveText().contains(QStringLiteral("idle")));

    // Link 2's mid-point at its top face (the arm's top: drawnJointAxes()[1].z + 45 mm, as the
    // widget test) in the widget, for joints q.
    const double dpr = view->devicePixelRatioF();
    const double zTop = view->drawnJointAxes()[1].z + 45.0;
    const auto link2Mid = [&](const std::array<double, 4>& q) {
      const auto e = handElbow(robot, q), t = handForward(robot, q);
      return view->projectToWidget({0.5 * (e.x + t.x), 0.5 * (e.y + t.y), zTop});
    };
    const auto at = [&](const QImage& img, QPointF p) { return img.pixelColor((p * dpr).toPoint()); };
    QVERIFY(waitFrame(*view));
    const QImage atA = view->grabFramebuffer();

    QVERIFY(moveTo("MovL(-150,250,0,0,User=1)", -150.0, 250.0));
    err = check();
    QVERIFY2(err.isEmpty(), qPrintable(err));
    const auto qb = view->livePose().joints;
    QVERIFY(std::abs(qb[0] - qa[0]) > 0.1);  // the arm turned
    QVERIFY(waitFrame(*view));
    const QImage atB = view->grabFramebuffer();
    const QPointF a = link2Mid(qa), b = link2Mid(qb);
    // The orange arm left A and stands at B.
    QVERIFY2(redOverBlue(at(atA, a)) - redOverBlue(at(atB, a)) > 40,
             qPrintable(QStringLiteral("A: %1 then %2").arg(at(atA, a).name(), at(atB, a).name())));
    QVERIFY2(redOverBlue(at(atB, b)) - redOverBlue(at(atA, b)) > 40,
             qPrintable(QStringLiteral("B: %1 then %2").arg(at(atA, b).name(), at(atB, b).name())));

    // A stalled feedback: after the heartbeat the pose is stale in both views and the 3D arm grey.
    QCOMPARE(dash.request("SimFault(stall,0)").error_id, 0);
    QTRY_VERIFY_WITH_TIMEOUT(view->livePose().stale, 3000);
    QVERIFY(w.workspaceView()->livePose().stale);
    QVERIFY(view->liveText().contains(QStringLiteral("no feedback")));
    QVERIFY(waitFrame(*view));
    const QImage stale = view->grabFramebuffer();
    QVERIFY2(redOverBlue(at(atB, b)) - redOverBlue(at(stale, b)) > 30,
             qPrintable(QStringLiteral("B fresh %1, stale %2").arg(at(atB, b).name(), at(stale, b).name())));
    const auto tip = view->drawnLiveToolTip();
    QVERIFY(std::abs(tip.x + 150.0) < 1e-3 && std::abs(tip.y - 250.0) < 1e-3);  // the last pose stays

    QCOMPARE(dash.request("SimFault(clear)").error_id, 0);
    QTRY_VERIFY_WITH_TIMEOUT(view->livePose().valid && !view->livePose().stale, 5000);
    QVERIFY(waitFrame(*view));
    QVERIFY(redOverBlue(at(view->grabFramebuffer(), b)) - redOverBlue(at(stale, b)) > 30);

    // Disconnect: the live arm is gone.
    panel->toggle(LiveSource::Robot);
    QTRY_VERIFY_WITH_TIMEOUT(!view->livePose().valid, 3000);
    QVERIFY(!view->liveJoints().has_value());
  }
};

int main(int argc, char** argv) {
  pickline::widgets::DoorPathView3D::setDefaultSurfaceFormat();  // before the QApplication
  QApplication app(argc, argv);
  QStandardPaths::setTestModeEnabled(true);
  LivePose3DGlTest test;
  return QTest::qExec(&test, argc, argv);
}
#include "live_pose_3d_gl_test.moc"
