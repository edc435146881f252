// The robot's workspace: the annulus r_min <= |p - base| <= r_max.
#include <QPainter>
#include <QPainterPath>

#include "workspace/WorkspaceLayer.h"

namespace pickline::widgets::workspace {

namespace {

class WorkspaceAnnulusLayer final : public WorkspaceLayer {
 public:
  void paint(QPainter& p, const LayerContext& ctx) const override {
    const auto& a = ctx.scene.input.area;
    const QPointF base = ctx.px(a.base);
    QPainterPath annulus;
    annulus.setFillRule(Qt::OddEvenFill);
    annulus.addEllipse(base, ctx.viewport.toPixels(a.r_max), ctx.viewport.toPixels(a.r_max));
    annulus.addEllipse(base, ctx.viewport.toPixels(a.r_min), ctx.viewport.toPixels(a.r_min));
    p.setPen(QPen(QColor(0x9a, 0x9a, 0x80), 1));
    p.setBrush(QColor(0xe9, 0xe4, 0xc0, 110));
    p.drawPath(annulus);
  }
};

}  // namespace

std::unique_ptr<WorkspaceLayer> makeWorkspaceAnnulusLayer() {
  return std::make_unique<WorkspaceAnnulusLayer>();
}

}  // namespace pickline::widgets::workspace
