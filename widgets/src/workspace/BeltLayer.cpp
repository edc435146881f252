// Conveyor II (output, with the place points) and conveyor I (input, chevrons pointing
// downstream, the belt speed).
#include <QObject>
#include <QPainter>

#include "workspace/WorkspaceLayer.h"

namespace pickline::widgets::workspace {

namespace {

class BeltLayer final : public WorkspaceLayer {
 public:
  void paint(QPainter& p, const LayerContext& ctx) const override {
    const auto& c = ctx.scene.cell;
    {
      const auto [x0, x1] = outputBeltX(ctx.scene);
      const double y0 = c.output.center_y - c.output.belt_width / 2,
                   y1 = c.output.center_y + c.output.belt_width / 2;
      const QRectF r(ctx.px(x0, y1), ctx.px(x1, y0));
      p.setPen(QPen(QColor(0x88, 0x88, 0x88), 1));
      p.setBrush(QColor(0xd8, 0xd8, 0xd0));
      p.drawRect(r);
      const QColor text(0x55, 0x55, 0x55);
      ctx.label(QObject::tr("conveyor II (pallet)"), ctx.small, text, r.adjusted(6, 2, -6, -2),
                Qt::AlignLeft | Qt::AlignTop);
      p.setBrush(Qt::NoBrush);
      for (std::size_t i = 0; i < c.output.place_points.size(); ++i) {
        const auto& pp = c.output.place_points[i];
        const QPointF px = ctx.px(pp.x, pp.y);
        p.setPen(QPen(text, 1.2));
        p.drawRect(QRectF(px - QPointF(6, 6), QSizeF(12, 12)));
        ctx.obstacle(QRectF(px - QPointF(7, 7), QSizeF(14, 14)));
        ctx.label(QStringLiteral("P%1").arg(i + 1), ctx.small, text, px + QPointF(8, 12), 30, px);
      }
    }
    const auto span = cell::belt_span(c.conveyor);
    const double xIn0 = inputBeltStartX(ctx.scene), xIn1 = inputBeltEndX(ctx.scene);
    const QRectF r(ctx.px(xIn0, span.y_max), ctx.px(xIn1, span.y_min));
    p.setPen(QPen(QColor(0x70, 0x70, 0x70), 1.2));
    p.setBrush(QColor(0xcf, 0xcf, 0xc8));
    p.drawRect(r);
    p.setPen(QPen(QColor(0xbb, 0xbb, 0xb4), 1));
    const double step = 50.0;
    const double sign = c.conveyor.direction == cell::BeltDirection::PositiveX ? 1.0 : -1.0;
    const double yc = c.conveyor.center_y, hw = c.conveyor.belt_width * 0.35;
    for (double x = xIn0 + step; x < xIn1; x += step) {
      p.drawLine(ctx.px(x - sign * 12, yc + hw), ctx.px(x, yc));
      p.drawLine(ctx.px(x, yc), ctx.px(x - sign * 12, yc - hw));
    }
    ctx.label(QObject::tr("conveyor I  %1  v_c = %2 mm/s")
                  .arg(sign > 0 ? QStringLiteral("→") : QStringLiteral("←"))
                  .arg(ctx.scene.input.conveyor_velocity, 0, 'f', 0),
              ctx.small, QColor(0x40, 0x40, 0x40), r.adjusted(6, 2, -6, -2), Qt::AlignLeft | Qt::AlignTop);
  }
};

}  // namespace

std::unique_ptr<WorkspaceLayer> makeBeltLayer() { return std::make_unique<BeltLayer>(); }

}  // namespace pickline::widgets::workspace
