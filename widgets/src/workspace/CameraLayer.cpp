// The camera's field of view across conveyor I.
#include <QObject>
#include <QPainter>
#include <algorithm>

#include "workspace/WorkspaceLayer.h"

namespace pickline::widgets::workspace {

namespace {

class CameraLayer final : public WorkspaceLayer {
 public:
  void paint(QPainter& p, const LayerContext& ctx) const override {
    const auto& c = ctx.scene.cell;
    const auto span = cell::belt_span(c.conveyor);
    const QRectF r(ctx.px(c.camera.fov_x_min, span.y_max + 10), ctx.px(c.camera.fov_x_max, span.y_min - 10));
    p.setPen(QPen(QColor(0x1f, 0x77, 0xb4), 1.5, Qt::DashLine));
    p.setBrush(QColor(0x1f, 0x77, 0xb4, 30));
    p.drawRect(r);
    ctx.label(QObject::tr("camera"), ctx.small, QColor(0x1f, 0x5f, 0x94),
              QRectF(r.left(), r.bottom() + 2, std::max(r.width(), 60.0), 16), Qt::AlignLeft);
  }
};

}  // namespace

std::unique_ptr<WorkspaceLayer> makeCameraLayer() { return std::make_unique<CameraLayer>(); }

}  // namespace pickline::widgets::workspace
