// The workpiece D (a square, as seen from above) and the effector E, the two draggable objects.
#include <QObject>
#include <QPainter>

#include "workspace/WorkspaceLayer.h"

namespace pickline::widgets::workspace {

namespace {

class EffectorWorkpieceLayer final : public WorkspaceLayer {
 public:
  void paint(QPainter& p, const LayerContext& ctx) const override {
    const QPointF d = ctx.px(ctx.scene.input.workpiece);
    // D off conveyor I cannot be picked: drawn red and crossed.
    const auto span = cell::belt_span(ctx.scene.cell.conveyor);
    const double dy = ctx.scene.input.workpiece.y;
    const bool offBelt = dy < span.y_min || dy > span.y_max;
    p.setPen(QPen(offBelt ? QColor(0xc0, 0x10, 0x10) : QColor(0x20, 0x20, 0x20), 1.5));
    p.setBrush(offBelt ? QColor(0xf5, 0xb0, 0xb0) : QColor(0xf2, 0xc1, 0x4e));
    p.drawRect(QRectF(d - QPointF(8, 8), QSizeF(16, 16)));
    if (offBelt) {
      p.setPen(QPen(QColor(0xc0, 0x10, 0x10), 2.0));
      p.drawLine(d + QPointF(-11, -11), d + QPointF(11, 11));
      p.drawLine(d + QPointF(-11, 11), d + QPointF(11, -11));
    }
    ctx.obstacle(QRectF(d - QPointF(9, 9), QSizeF(18, 18)));
    ctx.label(offBelt ? QObject::tr("D (off the belt)") : QStringLiteral("D"), ctx.bold,
              offBelt ? QColor(0xc0, 0x10, 0x10) : QColor(0x20, 0x20, 0x20), d + QPointF(-22, 5), 50, d);

    const QPointF e = ctx.px(ctx.scene.input.effector);
    p.setPen(QPen(Qt::white, 2));
    p.setBrush(QColor(0x1d, 0x35, 0x57));
    p.drawEllipse(e, 8, 8);
    ctx.obstacle(QRectF(e - QPointF(9, 9), QSizeF(18, 18)));
    ctx.label(QStringLiteral("E"), ctx.bold, QColor(0x1d, 0x35, 0x57), e + QPointF(10, -10), 60, e);
  }
};

}  // namespace

std::unique_ptr<WorkspaceLayer> makeEffectorWorkpieceLayer() {
  return std::make_unique<EffectorWorkpieceLayer>();
}

}  // namespace pickline::widgets::workspace
