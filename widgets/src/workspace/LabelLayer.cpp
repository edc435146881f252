// Every text the layers below asked for, drawn above all shapes in the order they were added.
// The one place where label placement can be changed (collision avoidance is issue 13).
#include <QPainter>

#include "workspace/WorkspaceLayer.h"

namespace pickline::widgets::workspace {

namespace {

class LabelLayer final : public WorkspaceLayer {
 public:
  void paint(QPainter& p, const LayerContext& ctx) const override {
    for (const Label& l : ctx.labels) {
      p.setFont(l.font);
      p.setPen(l.color);
      if (l.boxed)
        p.drawText(l.rect, l.flags, l.text);
      else
        p.drawText(l.baseline, l.text);
    }
  }
};

}  // namespace

std::unique_ptr<WorkspaceLayer> makeLabelLayer() { return std::make_unique<LabelLayer>(); }

}  // namespace pickline::widgets::workspace
