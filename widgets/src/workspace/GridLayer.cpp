// A light grid every 100 mm (every 500 mm when zoomed out) in the cell frame.
#include <QPainter>
#include <cmath>

#include "workspace/WorkspaceLayer.h"

namespace pickline::widgets::workspace {

namespace {

class GridLayer final : public WorkspaceLayer {
 public:
  void paint(QPainter& p, const LayerContext& ctx) const override {
    const double step = ctx.viewport.scale() * 100.0 > 12.0 ? 100.0 : 500.0;
    const auto w = ctx.viewport.visibleWorld();
    p.setPen(QPen(QColor(0xe6, 0xe6, 0xe0), 1));
    for (double x = std::floor(w.x0 / step) * step; x <= w.x1; x += step)
      p.drawLine(ctx.px(x, w.y0), ctx.px(x, w.y1));
    for (double y = std::floor(w.y0 / step) * step; y <= w.y1; y += step)
      p.drawLine(ctx.px(w.x0, y), ctx.px(w.x1, y));
  }
};

}  // namespace

std::unique_ptr<WorkspaceLayer> makeGridLayer() { return std::make_unique<GridLayer>(); }

}  // namespace pickline::widgets::workspace
