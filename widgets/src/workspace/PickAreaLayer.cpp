// The pick area (workspace annulus x conveyor pick window) and the window's limits.
#include <QObject>
#include <QPainter>
#include <QPainterPath>

#include "workspace/WorkspaceLayer.h"

namespace pickline::widgets::workspace {

namespace {

class PickAreaLayer final : public WorkspaceLayer {
 public:
  void paint(QPainter& p, const LayerContext& ctx) const override {
    const auto& a = ctx.scene.input.area;
    const QPointF base = ctx.px(a.base);
    QPainterPath annulus;
    annulus.setFillRule(Qt::OddEvenFill);
    annulus.addEllipse(base, ctx.viewport.toPixels(a.r_max), ctx.viewport.toPixels(a.r_max));
    annulus.addEllipse(base, ctx.viewport.toPixels(a.r_min), ctx.viewport.toPixels(a.r_min));
    QPainterPath window;
    window.addRect(
        QRectF(ctx.px(a.x_min, a.base.y + a.r_max + 10), ctx.px(a.x_max, a.base.y - a.r_max - 10)));
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(0x8c, 0xc0, 0x6b, 70));
    p.drawPath(annulus.intersected(window));
    p.setPen(QPen(QColor(0xd0, 0x80, 0x20), 1.5, Qt::DashLine));
    for (double x : {a.x_min, a.x_max})
      p.drawLine(ctx.px(x, a.base.y - a.r_max - 30), ctx.px(x, a.base.y + a.r_max + 30));
    ctx.label(QObject::tr("pick window"), ctx.small, QColor(0xb0, 0x60, 0x10),
              ctx.px(a.x_min, a.base.y - a.r_max - 30) + QPointF(4, 14));
  }
};

}  // namespace

std::unique_ptr<WorkspaceLayer> makePickAreaLayer() { return std::make_unique<PickAreaLayer>(); }

}  // namespace pickline::widgets::workspace
