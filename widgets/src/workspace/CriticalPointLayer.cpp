// The critical points on the workpiece's path (area entries and exits, R2 / R3 crossings, G).
#include <QPainter>

#include "workspace/WorkspaceLayer.h"

namespace pickline::widgets::workspace {

namespace {

class CriticalPointLayer final : public WorkspaceLayer {
 public:
  void paint(QPainter& p, const LayerContext& ctx) const override {
    if (!ctx.scene.criticalValid) return;
    const auto& cp = ctx.scene.critical;
    QFont font = ctx.small;
    font.setItalic(true);
    for (std::size_t i = 0; i < cp.point_count; ++i) {
      const auto& pt = cp.points[i];
      const QPointF px = ctx.px(pt.x, pt.y);
      p.setPen(QPen(QColor(0x20, 0x20, 0x20), 1.2));
      p.setBrush(Qt::white);
      p.drawEllipse(px, 4, 4);
      ctx.obstacle(QRectF(px - QPointF(4.5, 4.5), QSizeF(9, 9)));
      // Above the point; the label layer moves it where it would cover another label or marker.
      ctx.label(criticalName(cp, pt.label), font, QColor(0x30, 0x30, 0x30), px + QPointF(-5, -8), 10, px);
    }
  }
};

}  // namespace

std::unique_ptr<WorkspaceLayer> makeCriticalPointLayer() { return std::make_unique<CriticalPointLayer>(); }

}  // namespace pickline::widgets::workspace
