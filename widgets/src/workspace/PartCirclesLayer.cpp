// The parts around the effector E: disc R2 (part I), ring R2..R3 (part II), outside R3 (part III).
#include <QPainter>
#include <QPainterPath>

#include "workspace/WorkspaceLayer.h"

namespace pickline::widgets::workspace {

namespace {

class PartCirclesLayer final : public WorkspaceLayer {
 public:
  void paint(QPainter& p, const LayerContext& ctx) const override {
    if (!ctx.scene.criticalValid) return;
    const QPointF e = ctx.px(ctx.scene.input.effector);
    const double r2 = ctx.viewport.toPixels(ctx.scene.critical.R2_radius);
    const double r3 = ctx.viewport.toPixels(ctx.scene.critical.R3_radius);
    QPainterPath ring;
    ring.setFillRule(Qt::OddEvenFill);
    ring.addEllipse(e, r3, r3);
    ring.addEllipse(e, r2, r2);
    p.setPen(Qt::NoPen);
    QColor c2 = partColor(motion::Part::II);
    c2.setAlpha(35);
    p.setBrush(c2);
    p.drawPath(ring);
    QColor c1 = partColor(motion::Part::I);
    c1.setAlpha(45);
    p.setBrush(c1);
    p.drawEllipse(e, r2, r2);
    p.setBrush(Qt::NoBrush);
    p.setPen(QPen(partColor(motion::Part::I), 1.2, Qt::DashLine));
    p.drawEllipse(e, r2, r2);
    p.setPen(QPen(partColor(motion::Part::II), 1.2, Qt::DashLine));
    p.drawEllipse(e, r3, r3);
    // Labels at the lower left of each circle (the belt is above E, the base usually below right).
    // On each circle at its lower left; moved along by the label layer if something is there.
    const QPointF on2 = e + QPointF(-r2 * 0.71, r2 * 0.71), on3 = e + QPointF(-r3 * 0.71, r3 * 0.71);
    ctx.label(QStringLiteral("R2"), ctx.small, partColor(motion::Part::I).darker(130), on2 + QPointF(-20, 12), 5, on2);
    ctx.label(QStringLiteral("R3"), ctx.small, partColor(motion::Part::II).darker(130), on3 + QPointF(-22, 12), 5, on3);
  }
};

}  // namespace

std::unique_ptr<WorkspaceLayer> makePartCirclesLayer() { return std::make_unique<PartCirclesLayer>(); }

}  // namespace pickline::widgets::workspace
