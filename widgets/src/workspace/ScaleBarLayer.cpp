// A scale bar in mm in the lower left corner, about 160 px long at a round length.
#include <QPainter>
#include <algorithm>
#include <cmath>

#include "workspace/WorkspaceLayer.h"

namespace pickline::widgets::workspace {

namespace {

// The largest 1, 2 or 5 x 10^k not above maxMm.
double niceLength(double maxMm) {
  const double p = std::pow(10.0, std::floor(std::log10(std::max(maxMm, 1e-9))));
  for (double m : {5.0, 2.0, 1.0})
    if (m * p <= maxMm) return m * p;
  return p;
}

class ScaleBarLayer final : public WorkspaceLayer {
 public:
  void paint(QPainter& p, const LayerContext& ctx) const override {
    const double len = niceLength(160.0 / ctx.viewport.scale());
    const double px = ctx.viewport.toPixels(len);
    const double y = ctx.bounds.height() - 18;
    const QPointF a(16, y), b(16 + px, y);
    p.setPen(QPen(QColor(0x20, 0x20, 0x20), 2));
    p.drawLine(a, b);
    p.drawLine(a + QPointF(0, -5), a + QPointF(0, 5));
    p.drawLine(b + QPointF(0, -5), b + QPointF(0, 5));
    p.setFont(ctx.font);
    p.drawText(QPointF(a.x(), a.y() - 8), QStringLiteral("%1 mm").arg(len, 0, 'g', 6));
  }
};

}  // namespace

std::unique_ptr<WorkspaceLayer> makeScaleBarLayer() { return std::make_unique<ScaleBarLayer>(); }

}  // namespace pickline::widgets::workspace
