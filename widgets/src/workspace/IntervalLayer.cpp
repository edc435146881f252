// The workpiece's path downstream of D and its intervals, coloured by the S-curve part a pick in
// them would use.
#include <QPainter>
#include <algorithm>

#include "workspace/WorkspaceLayer.h"

namespace pickline::widgets::workspace {

namespace {

class IntervalLayer final : public WorkspaceLayer {
 public:
  void paint(QPainter& p, const LayerContext& ctx) const override {
    const auto& in = ctx.scene.input;
    // Downstream of D to the end of the belt (either direction of travel).
    const bool forward = ctx.scene.cell.conveyor.direction == cell::BeltDirection::PositiveX;
    const double xEnd = forward ? std::max(inputBeltDownstreamX(ctx.scene), in.workpiece.x + 10.0)
                                : std::min(inputBeltDownstreamX(ctx.scene), in.workpiece.x - 10.0);
    p.setPen(QPen(QColor(0x50, 0x50, 0x50), 1.2, Qt::DashLine));
    p.drawLine(ctx.px(in.workpiece), ctx.px(xEnd, in.workpiece.y));
    if (!ctx.scene.criticalValid) return;
    const auto& cp = ctx.scene.critical;
    for (std::size_t i = 0; i < cp.interval_count; ++i) {
      const auto& iv = cp.intervals[i];
      p.setPen(QPen(partColor(iv.part), 6, Qt::SolidLine, Qt::FlatCap));
      p.drawLine(ctx.px(iv.x_begin, in.workpiece.y), ctx.px(iv.x_end, in.workpiece.y));
    }
  }
};

}  // namespace

std::unique_ptr<WorkspaceLayer> makeIntervalLayer() { return std::make_unique<IntervalLayer>(); }

}  // namespace pickline::widgets::workspace
