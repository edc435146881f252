// The live arm from the controller's feedback: base -> elbow -> tool as two links, the tool
// with its rotation tick, and a label with the pose and the controller's condition. Greyed when
// the pose is the last one of a lost link.
#include <QObject>
#include <QPainter>
#include <cmath>

#include "workspace/WorkspaceLayer.h"

namespace pickline::widgets::workspace {

namespace {

class LivePoseLayer final : public WorkspaceLayer {
 public:
  void paint(QPainter& p, const LayerContext& ctx) const override {
    const auto& live = ctx.scene.live;
    if (!live.valid) return;
    const QColor arm = live.stale ? QColor(0x9a, 0x9a, 0x9a) : QColor(0xd6, 0x28, 0x28);
    const QPointF base = ctx.px(ctx.scene.cell.robot.base.x, ctx.scene.cell.robot.base.y);
    const QPointF elbow = ctx.px(live.elbow);
    const QPointF tool = ctx.px(live.tool);
    p.setRenderHint(QPainter::Antialiasing, true);
    QColor link = arm;
    link.setAlpha(150);
    p.setPen(QPen(link, 7, Qt::SolidLine, Qt::RoundCap));
    p.drawLine(base, elbow);
    p.drawLine(elbow, tool);
    p.setPen(QPen(Qt::white, 1.5));
    p.setBrush(arm);
    p.drawEllipse(elbow, 5, 5);
    p.drawEllipse(tool, 7, 7);
    // Rotation tick: the tool's x axis (r measured from the cell's +x, counter-clockwise).
    const QPointF tip = ctx.px(live.tool.x + 25.0 * std::cos(live.r), live.tool.y + 25.0 * std::sin(live.r));
    p.setPen(QPen(arm, 2));
    p.drawLine(tool, tip);
    const QString text = QObject::tr("live %1 (%2, %3, z %4) mm, %5 mm/s")
                             .arg(QString::fromStdString(live.condition))
                             .arg(live.tool.x, 0, 'f', 1)
                             .arg(live.tool.y, 0, 'f', 1)
                             .arg(live.z, 0, 'f', 1)
                             .arg(live.tcpSpeed, 0, 'f', 0);
    ctx.label(text, ctx.small, arm.darker(130), tool + QPointF(12, 18));
  }
};

}  // namespace

std::unique_ptr<WorkspaceLayer> makeLivePoseLayer() { return std::make_unique<LivePoseLayer>(); }

}  // namespace pickline::widgets::workspace
