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
    double lastLabelX = -1e9;
    int row = 0;
    for (std::size_t i = 0; i < cp.point_count; ++i) {
      const auto& pt = cp.points[i];
      const QPointF px = ctx.px(pt.x, pt.y);
      p.setPen(QPen(QColor(0x20, 0x20, 0x20), 1.2));
      p.setBrush(Qt::white);
      p.drawEllipse(px, 4, 4);
      // Points closer than 14 px alternate between two label rows.
      row = (px.x() - lastLabelX < 14) ? (row + 1) % 2 : 0;
      lastLabelX = px.x();
      ctx.label(QString(QChar::fromLatin1(pt.label)), font, QColor(0x30, 0x30, 0x30),
                px + QPointF(-3, -8 - row * 12));
    }
  }
};

}  // namespace

std::unique_ptr<WorkspaceLayer> makeCriticalPointLayer() { return std::make_unique<CriticalPointLayer>(); }

}  // namespace pickline::widgets::workspace
