// CellView3D (VTK in a native Qt 6 GL window inside the widget, on xcb / Xvfb): the arm posed by its
// joints is where the SCARA's closed-form forward kinematics puts it (hand-written here, and
// kinematics::forward()), the drawn links are where the pixels say they are, workpieces of every
// kind are drawn, the door move is a tube, camera presets look where they say; the live arm is
// drawn where its joints put it and greys when its pose goes stale.
#include <QApplication>
#include <QSet>
#include <QWheelEvent>
#include <QWindow>
#include <QtTest>
#include <cmath>
#include <numbers>
#include <random>

#include "pickline/cell/cell.hpp"
#include "pickline/kinematics/scara.hpp"
#include "pickline/path/door_path.hpp"
#include "pickline/widgets/CellView3D.h"
#include "pickline/widgets/DoorPathView3D.h"
#include "property_env.hpp"
#include "scara_closed_form.hpp"

using pickline::widgets::CellView3D;
namespace kin = pickline::kinematics;

namespace {

using pickline::testing::handForward;
using pickline::testing::handElbow;

// The arm's links are light grey (0.90, 0.91, 0.93 shaded): bright, nearly neutral.
bool isLinkColour(QColor c) {
  return c.red() > 150 && std::abs(c.red() - c.blue()) < 40 && std::abs(c.red() - c.green()) < 30;
}

bool waitFrame(CellView3D& view) {
  const int before = view.frameCount();
  view.update();
  return QTest::qWaitFor([&] { return view.frameCount() > before; }, 5000);
}

// Majority of link-coloured pixels in a 5x5 patch around a widget point.
bool linkAt(const QImage& img, QPointF p, double dpr) {
  int n = 0, total = 0;
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      const int x = static_cast<int>(p.x() * dpr) + dx, y = static_cast<int>(p.y() * dpr) + dy;
      if (x < 0 || y < 0 || x >= img.width() || y >= img.height()) continue;
      ++total;
      if (isLinkColour(img.pixelColor(x, y))) ++n;
    }
  return total > 0 && n * 2 > total;
}

}  // namespace

class CellView3DTest : public QObject {
  Q_OBJECT
 private slots:
  void toolTipFollowsTheClosedFormKinematics() {
    CellView3D view;
    const auto cell = pickline::cell::default_cell();
    view.setCell(cell);
    const auto& robot = cell.robot;
    std::mt19937_64 rng(pickline::testing::property_seed());
    const int cases = static_cast<int>(pickline::testing::property_cases(200));
    for (int i = 0; i < cases; ++i) {
      kin::JointVector q;
      for (int j = 0; j < 4; ++j) {
        const auto& lim = robot.joint_limits[static_cast<std::size_t>(j)];
        q[j] = std::uniform_real_distribution<double>(lim.min, lim.max)(rng);
      }
      pickline::widgets::CellFrame f;
      f.joints = q;
      view.setFrame(f);
      const auto tip = view.drawnToolTip();
      const auto hand = handForward(robot, q);
      const auto fk = kin::forward(robot, q);
      QVERIFY2(std::abs(tip.x - hand.x) < 1e-6 && std::abs(tip.y - hand.y) < 1e-6 && std::abs(tip.z - hand.z) < 1e-6,
               qPrintable(QStringLiteral("case %1: drawn (%2, %3, %4) vs closed form (%5, %6, %7)")
                              .arg(i).arg(tip.x).arg(tip.y).arg(tip.z).arg(hand.x).arg(hand.y).arg(hand.z)));
      QVERIFY(std::abs(fk.x - hand.x) < 1e-6 && std::abs(fk.y - hand.y) < 1e-6);
      const auto axes = view.drawnJointAxes();
      const auto elbow = handElbow(robot, q);
      QVERIFY(std::abs(axes[0].x - robot.base.x) < 1e-6 && std::abs(axes[0].y - robot.base.y) < 1e-6);
      QVERIFY(std::abs(axes[1].x - elbow.x) < 1e-6 && std::abs(axes[1].y - elbow.y) < 1e-6);
      QVERIFY(std::abs(axes[2].x - hand.x) < 1e-6 && std::abs(axes[2].y - hand.y) < 1e-6);
    }
    // The live arm is a second chain with its own joints.
    const kin::JointVector live{0.3, -0.8, -40.0, 0.2};
    pickline::widgets::LiveRobotPose pose;
    pose.valid = true;
    pose.joints = {live[0], live[1], live[2], live[3]};
    view.setLivePose(pose);
    const auto lt = view.drawnLiveToolTip(), lh = handForward(robot, live);
    QVERIFY(std::abs(lt.x - lh.x) < 1e-6 && std::abs(lt.y - lh.y) < 1e-6 && std::abs(lt.z - lh.z) < 1e-6);
    QVERIFY(view.liveJoints().has_value());
    view.setLivePose({});
    QVERIFY(!view.liveJoints().has_value());
  }

  // The live arm (issue 9 section 5) seen from the top: at the projected mid-point of its link 2
  // the picture turns orange when a fresh pose comes (against the same picture without a live
  // pose), grey when the pose goes stale, and after a new pose the old spot is back to the
  // picture without a live arm while the new one is orange.
  void liveArmIsDrawnAndGreysWhenStale() {
    CellView3D view;
    view.resize(900, 700);
    const auto cell = pickline::cell::default_cell();
    const auto& robot = cell.robot;
    view.setCell(cell);
    view.setAxesVisible(false);
    view.setGridVisible(false);
    view.setCameraPreset(CellView3D::CameraPreset::Top);
    pickline::widgets::CellFrame f;
    f.joints = kin::JointVector{-1.3, -0.9, -20.0, 0.0};  // the planned arm, away from the live one
    view.setFrame(f);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    QVERIFY(waitFrame(view));
    const double dpr = view.devicePixelRatioF();
    const double zTop = view.drawnJointAxes()[1].z + 45.0;  // top face of link 2 (as above)
    // Mid-point of link 2 of joints q, from the closed form.
    const auto link2Mid = [&](const kin::JointVector& q) {
      const auto e = handElbow(robot, q), t = handForward(robot, q);
      return view.projectToWidget({0.5 * (e.x + t.x), 0.5 * (e.y + t.y), zTop});
    };
    const auto at = [&](const QImage& img, QPointF p) { return img.pixelColor((p * dpr).toPoint()); };
    const kin::JointVector qa{0.9, 1.1, -30.0, 0.0}, qb{1.9, -1.0, -30.0, 0.0};
    const QPointF a = link2Mid(qa), b = link2Mid(qb);
    const QImage none = view.grabFramebuffer();

    pickline::widgets::LiveRobotPose pose;
    pose.valid = true;
    pose.condition = "running";
    pose.joints = {qa[0], qa[1], qa[2], qa[3]};
    view.setLivePose(pose);
    QVERIFY(waitFrame(view));
    const QImage fresh = view.grabFramebuffer();
    const QColor n = at(none, a), c = at(fresh, a);
    // Orange over whatever is below: red up against blue by far more than without the arm.
    QVERIFY2((c.red() - c.blue()) - (n.red() - n.blue()) > 40,
             qPrintable(QStringLiteral("live link 2 at (%1, %2): %3, without it %4").arg(a.x()).arg(a.y())
                            .arg(c.name(), n.name())));
    QVERIFY(view.liveText().contains(QStringLiteral("running")));

    pose.stale = true;
    view.setLivePose(pose);
    QVERIFY(waitFrame(view));
    const QImage stale = view.grabFramebuffer();
    const QColor s = at(stale, a);
    QVERIFY2(std::abs(s.red() - s.blue()) < std::abs(n.red() - n.blue()) + 15 && s != n,
             qPrintable(QStringLiteral("stale live link 2: %1, fresh %2, without %3").arg(s.name(), c.name(), n.name())));
    QVERIFY(view.liveText().contains(QStringLiteral("no feedback")));
    QVERIFY(std::abs(view.drawnLiveToolTip().x - handForward(robot, qa).x) < 1e-6);  // still the last pose

    pose.stale = false;
    pose.joints = {qb[0], qb[1], qb[2], qb[3]};
    view.setLivePose(pose);
    QVERIFY(waitFrame(view));
    const QImage moved = view.grabFramebuffer();
    const QColor oldSpot = at(moved, a), newSpot = at(moved, b), newNone = at(none, b);
    QVERIFY2(std::abs(oldSpot.red() - n.red()) <= 6 && std::abs(oldSpot.green() - n.green()) <= 6 &&
                 std::abs(oldSpot.blue() - n.blue()) <= 6,
             qPrintable(QStringLiteral("old spot %1 vs %2 without a live arm").arg(oldSpot.name(), n.name())));
    QVERIFY((newSpot.red() - newSpot.blue()) - (newNone.red() - newNone.blue()) > 40);
    const auto tip = view.drawnLiveToolTip(), hand = handForward(robot, qb);
    QVERIFY(std::abs(tip.x - hand.x) < 1e-6 && std::abs(tip.y - hand.y) < 1e-6 && std::abs(tip.z - hand.z) < 1e-6);

    view.setLivePose({});  // the link closed: nothing drawn
    QVERIFY(waitFrame(view));
    const QColor gone = at(view.grabFramebuffer(), b);
    QVERIFY(std::abs(gone.red() - newNone.red()) <= 6 && std::abs(gone.blue() - newNone.blue()) <= 6);
    QVERIFY(view.liveText().isEmpty());
  }

  // Seen from the top, the pixels at the projected mid-points of link 1 and link 2 are the links'
  // colour; after turning q1 by 90 degrees the old mid-point of link 2 is not, the new one is.
  void drawnLinksAreWhereThePixelsAre() {
    QVERIFY(CellView3D::platformSupported());
    CellView3D view;
    view.resize(900, 700);
    const auto cell = pickline::cell::default_cell();
    view.setCell(cell);
    view.setAxesVisible(false);
    view.setCameraPreset(CellView3D::CameraPreset::Top);
    const kin::JointVector q0{0.2, 1.2, -30.0, 0.0};
    pickline::widgets::CellFrame f;
    f.joints = q0;
    view.setFrame(f);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    QVERIFY(waitFrame(view));
    const double dpr = view.devicePixelRatioF();
    const auto axes0 = view.drawnJointAxes();
    const auto top = [&](const pickline::path::Point3& a, const pickline::path::Point3& b, double z) {
      return view.projectToWidget({0.5 * (a.x + b.x), 0.5 * (a.y + b.y), z});
    };
    // Link 2 is the upper one: its top face is at the arm's highest z; link 1 below it.
    const double zTop = axes0[1].z + 45.0;
    const QPointF link2Mid0 = top(axes0[1], axes0[2], zTop);
    const QPointF link1Mid0 = top(axes0[0], axes0[1], axes0[1].z);
    QImage img = view.grabFramebuffer();
    QVERIFY2(linkAt(img, link2Mid0, dpr), qPrintable(QStringLiteral("link 2 at (%1, %2) is %3")
                                                         .arg(link2Mid0.x()).arg(link2Mid0.y())
                                                         .arg(img.pixelColor(link2Mid0.toPoint() * dpr).name())));
    QVERIFY(linkAt(img, link1Mid0, dpr));

    f.joints = kin::JointVector{0.2 + std::numbers::pi / 2.0, 1.2, -30.0, 0.0};
    view.setFrame(f);
    QVERIFY(waitFrame(view));
    img = view.grabFramebuffer();
    const auto axes1 = view.drawnJointAxes();
    const QPointF link2Mid1 = top(axes1[1], axes1[2], zTop);
    QVERIFY(linkAt(img, link2Mid1, dpr));
    QVERIFY2(!linkAt(img, link2Mid0, dpr), "the old pose of link 2 is still drawn");
  }

  void workpiecesOfEveryKindAndTheDoorMove() {
    CellView3D view;
    view.resize(800, 600);
    const auto cell = pickline::cell::default_cell();
    view.setCell(cell);
    pickline::widgets::CellFrame f;
    std::array<int, pickline::sim::kWorkpieceKindCount> expected{};
    // 200 pieces spread along the visible belt, kinds round robin; 10 more far upstream (hidden).
    for (std::size_t i = 0; i < 210; ++i) {
      pickline::widgets::FrameWorkpiece w;
      w.id = i;
      w.kind = static_cast<pickline::sim::WorkpieceKind>(i % pickline::sim::kWorkpieceKindCount);
      const bool hidden = i >= 200;
      w.position = {hidden ? -1e5 : -600.0 + 4.0 * static_cast<double>(i), cell.conveyor.center_y,
                    cell.conveyor.surface_z};
      w.status = pickline::sim::WorkpieceStatus::Queued;
      if (!hidden) ++expected[i % pickline::sim::kWorkpieceKindCount];
      f.workpieces.push_back(w);
    }
    // A door move: up 100, level 500 along -x, down 100.
    pickline::path::DoorPathInput req;
    req.start = {-100.0, 300.0, 0.0};
    req.target_x = -600.0;
    req.target_y = 300.0;
    req.up_height = req.down_height = 100.0;
    const auto planned = pickline::path::plan_door_path(req);
    QVERIFY2(planned.ok(), planned.error.message.c_str());
    f.move = pickline::widgets::FrameMove{std::make_shared<const pickline::path::DoorPath>(planned.path), 0.0};
    view.setFrame(f);
    QCOMPARE(view.drawnWorkpieces(), expected);
    QVERIFY(view.pathPointCount() > 100);
    f.move.reset();
    view.setFrame(f);
    QCOMPARE(view.pathPointCount(), 0);
  }

  // The fixed scenery is drawn once and its picture (colour and depth) reused while only the frame
  // changes. A frame shown after another one must be pixel for pixel the picture of a view that
  // draws everything afresh (forced here by toggling the grid, which redraws the scenery), with
  // nothing left of the other frame; a camera change or a scenery change draws the scenery again.
  void reusedSceneryEqualsAFreshDraw() {
    CellView3D view;
    view.resize(800, 600);
    const auto cell = pickline::cell::default_cell();
    view.setCell(cell);
    const auto frameWith = [&](double x0, double q1) {
      pickline::widgets::CellFrame f;
      f.joints = kin::JointVector{q1, 1.0, -20.0, 0.3};
      for (std::size_t i = 0; i < 40; ++i) {
        pickline::widgets::FrameWorkpiece w;
        w.id = i;
        w.kind = static_cast<pickline::sim::WorkpieceKind>(i % pickline::sim::kWorkpieceKindCount);
        w.position = {x0 + 25.0 * static_cast<double>(i), cell.conveyor.center_y, cell.conveyor.surface_z};
        w.status = pickline::sim::WorkpieceStatus::Queued;
        f.workpieces.push_back(w);
      }
      f.caption = "frame";
      return f;
    };
    const auto a = frameWith(-700.0, 0.1), b = frameWith(-650.0, 0.9);
    view.setFrame(a);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    QVERIFY(waitFrame(view));
    const int drawn0 = view.sceneryRenderCount();
    QVERIFY(drawn0 >= 1);
    const QImage imgA = view.grabFramebuffer();
    view.setFrame(b);
    QVERIFY(waitFrame(view));
    const QImage imgB = view.grabFramebuffer();
    view.setFrame(a);
    QVERIFY(waitFrame(view));
    const QImage imgA2 = view.grabFramebuffer();
    QCOMPARE(view.sceneryRenderCount(), drawn0);  // three frames, five renders: scenery reused
    QVERIFY(imgB != imgA);                        // the frames differ (arm, pieces)
    QVERIFY2(imgA2 == imgA, "frame a after frame b differs from frame a");
    // Everything drawn afresh: the same picture.
    view.setGridVisible(false);
    view.setGridVisible(true);
    const QImage fresh = view.grabFramebuffer();
    QCOMPARE(view.sceneryRenderCount(), drawn0 + 1);
    QVERIFY2(fresh == imgA, "the reused scenery differs from a fresh draw");
    // A scenery change and a camera change draw it again, and the picture changes.
    view.setGridVisible(false);
    const QImage noGrid = view.grabFramebuffer();
    QCOMPARE(view.sceneryRenderCount(), drawn0 + 2);
    QVERIFY(noGrid != imgA);
    view.setCameraPreset(CellView3D::CameraPreset::Top);
    const QImage top = view.grabFramebuffer();
    QCOMPARE(view.sceneryRenderCount(), drawn0 + 3);
    QVERIFY(top != noGrid);
  }

  void cameraPresets() {
    CellView3D view;
    view.setCell(pickline::cell::default_cell());
    view.setCameraPreset(CellView3D::CameraPreset::Top);
    auto c = view.cameraPose();
    // Top: looking straight down (position above the focal point, same x and y).
    QVERIFY(c[2] > c[5] + 100.0);
    QVERIFY(std::abs(c[0] - c[3]) < 1e-6 && std::abs(c[1] - c[4]) < 1e-6);
    view.setCameraPreset(CellView3D::CameraPreset::Front);
    c = view.cameraPose();
    QVERIFY(c[1] < c[4] - 100.0);           // in front (-y) of the cell
    QVERIFY(std::abs(c[0] - c[3]) < 1e-6);  // straight on
    view.setCameraPreset(CellView3D::CameraPreset::Iso);
    c = view.cameraPose();
    QVERIFY(c[0] > c[3] && c[1] < c[4] && c[2] > c[5]);
    QCOMPARE(view.cameraPreset(), CellView3D::CameraPreset::Iso);
  }

  // The picture is a native GL window inside the view: input that reaches that window (as a real
  // mouse does) orbits, zooms, pans and sets presets. Orbit turns the camera about its focal point
  // (distance kept), the wheel dollies towards it (focal point kept, distance shorter), a middle
  // drag shifts camera and focal point together.
  void inputThroughTheNativeWindow() {
    CellView3D view;
    view.resize(800, 600);
    view.setCell(pickline::cell::default_cell());
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    QVERIFY(waitFrame(view));
    QWindow* gl = nullptr;
    for (QWindow* w : QGuiApplication::allWindows())
      if (w->inherits("QOpenGLWindow") && w->isVisible()) gl = w;
    QVERIFY(gl);
    QCOMPARE(gl->size(), view.size());
    const auto dist = [](const std::array<double, 6>& c) { return std::hypot(c[0] - c[3], c[1] - c[4], c[2] - c[5]); };
    const auto c0 = view.cameraPose();

    int before = view.frameCount();
    QTest::mousePress(gl, Qt::LeftButton, Qt::NoModifier, QPoint(400, 300));
    QTest::mouseMove(gl, QPoint(480, 320));
    QTest::mouseMove(gl, QPoint(560, 340));
    QTest::mouseRelease(gl, Qt::LeftButton, Qt::NoModifier, QPoint(560, 340));
    QTRY_VERIFY(view.frameCount() > before);
    const auto c1 = view.cameraPose();
    QVERIFY(std::hypot(c1[0] - c0[0], c1[1] - c0[1], c1[2] - c0[2]) > 10.0);  // it moved
    for (int i = 3; i < 6; ++i) QVERIFY(std::abs(c1[i] - c0[i]) < 1e-6);      // about the focal point
    QVERIFY(std::abs(dist(c1) - dist(c0)) < 1e-6 * dist(c0));

    // Moves without a button do not render (as a widget without mouse tracking).
    QTest::qWait(100);
    before = view.frameCount();
    QTest::mouseMove(gl, QPoint(300, 200));
    QTest::mouseMove(gl, QPoint(320, 220));
    QTest::qWait(200);
    QCOMPARE(view.frameCount(), before);
    QCOMPARE(view.cameraPose(), c1);

    QWheelEvent wheel(QPointF(400, 300), gl->mapToGlobal(QPointF(400, 300)), QPoint(), QPoint(0, 120), Qt::NoButton,
                      Qt::NoModifier, Qt::NoScrollPhase, false);
    QCoreApplication::sendEvent(gl, &wheel);
    const auto c2 = view.cameraPose();
    for (int i = 3; i < 6; ++i) QVERIFY(std::abs(c2[i] - c1[i]) < 1e-6);
    QVERIFY(dist(c2) < 0.99 * dist(c1));

    // A middle drag pans: camera and focal point move by the same vector (view direction kept).
    QTest::mousePress(gl, Qt::MiddleButton, Qt::NoModifier, QPoint(400, 300));
    QTest::mouseMove(gl, QPoint(450, 330));
    QTest::mouseMove(gl, QPoint(500, 360));
    QTest::mouseRelease(gl, Qt::MiddleButton, Qt::NoModifier, QPoint(500, 360));
    const auto c3 = view.cameraPose();
    QVERIFY(std::hypot(c3[3] - c2[3], c3[4] - c2[4], c3[5] - c2[5]) > 1.0);
    for (int i = 0; i < 3; ++i) QVERIFY(std::abs((c3[i] - c3[i + 3]) - (c2[i] - c2[i + 3])) < 1e-6 * dist(c2));

    QTest::keyClick(gl, Qt::Key_T);
    QCOMPARE(view.cameraPreset(), CellView3D::CameraPreset::Top);
    QTest::mouseDClick(gl, Qt::LeftButton, Qt::NoModifier, QPoint(400, 300));
    QCOMPARE(view.cameraPreset(), CellView3D::CameraPreset::Iso);
    // The grab is the view's size and not one colour.
    const QImage img = view.grabFramebuffer();
    QCOMPARE(img.size(), view.size() * view.devicePixelRatio());
    QSet<QRgb> colours;
    for (int y = 0; y < img.height(); y += 7)
      for (int x = 0; x < img.width(); x += 7) colours.insert(img.pixel(x, y));
    QVERIFY(colours.size() > 50);
  }
};

int main(int argc, char** argv) {
  pickline::widgets::DoorPathView3D::setDefaultSurfaceFormat();  // before the QApplication
  QApplication app(argc, argv);
  CellView3DTest test;
  return QTest::qExec(&test, argc, argv);
}
#include "cell_view_3d_gl_test.moc"
