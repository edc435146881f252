// The predicted pick points with the path E -> pick: the other methods ghosted, the selected one
// solid on top with its pick time.
#include <QObject>
#include <QPainter>
#include <QPolygonF>
#include <cmath>

#include "MethodStyle.h"
#include "workspace/WorkspaceLayer.h"

namespace pickline::widgets::workspace {

namespace {

class PickLayer final : public WorkspaceLayer {
 public:
  void paint(QPainter& p, const LayerContext& ctx) const override {
    const QPointF e = ctx.px(ctx.scene.input.effector);
    // Tracking mode: the static picks are the comparison, all ghosted; the selected one labelled.
    const bool tracking = ctx.scene.tracking.has_value();
    for (const auto& r : ctx.scene.predictions)
      if (r.method != ctx.scene.selected || tracking) drawPick(p, ctx, e, r, false);
    const auto* sel = ctx.prediction(ctx.scene.selected);
    if (!sel) return;
    if (tracking) {
      if (sel->reachable)
        ctx.label(QObject::tr("F (static) T = %1 s").arg(sel->pick_time, 0, 'f', 3), ctx.small,
                  style::methodColor(sel->method), ctx.px(sel->pick_point) + QPointF(10, 18), 5);
      return;
    }
    drawPick(p, ctx, e, *sel, true);
    if (sel->reachable)
      ctx.label(QObject::tr("F  T = %1 s").arg(sel->pick_time, 0, 'f', 3), ctx.small,
                style::methodColor(sel->method).darker(120), ctx.px(sel->pick_point) + QPointF(10, 18));
  }

 private:
  static void drawPick(QPainter& p, const LayerContext& ctx, QPointF e, const pick::PredictionResult& r,
                       bool selected) {
    if (!r.reachable) return;
    QColor col = style::methodColor(r.method);
    if (!selected) col.setAlpha(110);
    const QPointF f = ctx.px(r.pick_point);
    p.setPen(QPen(col, selected ? 2.2 : 1.4, selected ? Qt::SolidLine : Qt::DashLine));
    p.drawLine(e, f);
    // arrow head
    const QPointF dir = f - e;
    const double len = std::hypot(dir.x(), dir.y());
    if (len > 16) {
      const QPointF u = dir / len, n(-u.y(), u.x());
      QPolygonF head;
      head << f - u * 10.0 + n * 4.5 << f - u * 2.0 << f - u * 10.0 - n * 4.5;
      p.setBrush(col);
      p.drawPolygon(head);
    }
    p.setBrush(selected ? col : QColor(255, 255, 255, 150));
    p.setPen(QPen(selected ? Qt::white : col, 1.5));
    const double rr = selected ? 7 : 5.5;
    p.drawEllipse(f, rr, rr);
    p.drawLine(f + QPointF(-rr + 2, 0), f + QPointF(rr - 2, 0));
    p.drawLine(f + QPointF(0, -rr + 2), f + QPointF(0, rr - 2));
  }
};

}  // namespace

std::unique_ptr<WorkspaceLayer> makePickLayer() { return std::make_unique<PickLayer>(); }

}  // namespace pickline::widgets::workspace
