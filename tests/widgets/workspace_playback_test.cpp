// The playback instant over the 2D workspace: the links are drawn where the planar closed-form
// kinematics (written here) put them, the workpieces in their kind's colour at their position;
// hiding the frame restores the plan's picture; setScene() keeps the frame.
#include <QtTest>
#include <cmath>

#include "pickline/cell/cell.hpp"
#include "pickline/widgets/WorkspaceView.h"

using pickline::widgets::CellFrame;
using pickline::widgets::WorkspaceScene;
using pickline::widgets::WorkspaceView;

namespace {

// Light, nearly neutral: the links' fill (#e6e8ec / #f4f5f7).
bool linkColour(QColor c) { return c.red() > 215 && c.green() > 215 && c.blue() > 220 && std::abs(c.red() - c.blue()) < 20; }

}  // namespace

class WorkspacePlaybackTest : public QObject {
  Q_OBJECT
 private slots:
  void armAndWorkpiecesAreDrawnWhereTheFrameSays() {
    WorkspaceScene s;
    s.cell = pickline::cell::default_cell();
    s.input.area.base = {s.cell.robot.base.x, s.cell.robot.base.y};
    WorkspaceView view;
    view.resize(1000, 700);
    view.setScene(s);
    view.fitToCell();
    const auto& r = s.cell.robot;
    const pickline::kinematics::JointVector q{0.9, -1.4, -20.0, 0.0};
    const double c = std::cos(r.base.yaw), sn = std::sin(r.base.yaw);
    const double ex = r.link_lengths[0] * std::cos(q[0]), ey = r.link_lengths[0] * std::sin(q[0]);
    const pickline::pick::Point2 elbow{r.base.x + c * ex - sn * ey, r.base.y + sn * ex + c * ey};
    const double wx = r.link_lengths[1] * std::cos(q[0] + q[1]), wy = r.link_lengths[1] * std::sin(q[0] + q[1]);
    const pickline::pick::Point2 tool{elbow.x + c * wx - sn * wy, elbow.y + sn * wx + c * wy};
    const pickline::pick::Point2 mid1{0.5 * (r.base.x + elbow.x), 0.5 * (r.base.y + elbow.y)};
    const pickline::pick::Point2 mid2{0.5 * (elbow.x + tool.x), 0.5 * (elbow.y + tool.y)};

    CellFrame f;
    f.joints = q;
    pickline::widgets::FrameWorkpiece w;
    w.kind = pickline::sim::WorkpieceKind::RedSquare;
    w.position = {-700.0, s.cell.conveyor.center_y, s.cell.conveyor.surface_z};
    w.status = pickline::sim::WorkpieceStatus::Queued;
    f.workpieces.push_back(w);
    f.caption = "run  t = 1.000 s";

    const QImage before = view.grab().toImage();
    const auto px = [&](const QImage& img, pickline::pick::Point2 p) {
      const QPointF v = view.mapFromWorld(p);
      return img.pixelColor(static_cast<int>(v.x()), static_cast<int>(v.y()));
    };
    QVERIFY(!linkColour(px(before, mid1)) || !linkColour(px(before, mid2)));
    view.setPlaybackFrame(f);
    const QImage img = view.grab().toImage();
    QVERIFY2(linkColour(px(img, mid1)), qPrintable(px(img, mid1).name()));
    QVERIFY2(linkColour(px(img, mid2)), qPrintable(px(img, mid2).name()));
    const QColor red = px(img, {w.position.x, w.position.y});
    QVERIFY2(red.red() > 180 && red.green() < 90 && red.blue() < 90, qPrintable(red.name()));
    // setScene keeps the frame; nullopt hides it.
    view.setScene(s);
    QVERIFY(view.playbackFrame().has_value());
    view.setPlaybackFrame(std::nullopt);
    QCOMPARE(view.grab().toImage(), before);
  }
};

QTEST_MAIN(WorkspacePlaybackTest)
#include "workspace_playback_test.moc"
