// The workpiece D (a square, as seen from above) and the effector E, the two draggable objects.
#include <QPainter>

#include "workspace/WorkspaceLayer.h"

namespace pickline::widgets::workspace {

namespace {

class EffectorWorkpieceLayer final : public WorkspaceLayer {
 public:
  void paint(QPainter& p, const LayerContext& ctx) const override {
    const QPointF d = ctx.px(ctx.scene.input.workpiece);
    p.setPen(QPen(QColor(0x20, 0x20, 0x20), 1.5));
    p.setBrush(QColor(0xf2, 0xc1, 0x4e));
    p.drawRect(QRectF(d - QPointF(8, 8), QSizeF(16, 16)));
    ctx.label(QStringLiteral("D"), ctx.bold, QColor(0x20, 0x20, 0x20), d + QPointF(-22, 5));

    const QPointF e = ctx.px(ctx.scene.input.effector);
    p.setPen(QPen(Qt::white, 2));
    p.setBrush(QColor(0x1d, 0x35, 0x57));
    p.drawEllipse(e, 8, 8);
    ctx.label(QStringLiteral("E"), ctx.bold, QColor(0x1d, 0x35, 0x57), e + QPointF(10, -10));
  }
};

}  // namespace

std::unique_ptr<WorkspaceLayer> makeEffectorWorkpieceLayer() {
  return std::make_unique<EffectorWorkpieceLayer>();
}

}  // namespace pickline::widgets::workspace
