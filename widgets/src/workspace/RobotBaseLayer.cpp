// The robot's base (the centre of the workspace annulus).
#include <QObject>
#include <QPainter>

#include "workspace/WorkspaceLayer.h"

namespace pickline::widgets::workspace {

namespace {

class RobotBaseLayer final : public WorkspaceLayer {
 public:
  void paint(QPainter& p, const LayerContext& ctx) const override {
    const QPointF base = ctx.px(ctx.scene.input.area.base);
    p.setPen(QPen(QColor(0x30, 0x30, 0x30), 1.5));
    p.setBrush(QColor(0x60, 0x60, 0x60));
    p.drawEllipse(base, 9, 9);
    p.setPen(QPen(Qt::white, 1.5));
    p.drawLine(base + QPointF(-6, 0), base + QPointF(6, 0));
    p.drawLine(base + QPointF(0, -6), base + QPointF(0, 6));
    ctx.obstacle(QRectF(base - QPointF(10, 10), QSizeF(20, 20)));
    ctx.label(QObject::tr("base"), ctx.small, QColor(0x30, 0x30, 0x30), base + QPointF(12, 16), 40, base);
  }
};

}  // namespace

std::unique_ptr<WorkspaceLayer> makeRobotBaseLayer() { return std::make_unique<RobotBaseLayer>(); }

}  // namespace pickline::widgets::workspace
