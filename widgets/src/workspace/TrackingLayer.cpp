// The tracking pick (scene.tracking): the tool's path from E (intercept, thin), the follow along
// the belt from the meeting point M to the leave point (thick), the grip on it, and the leave to
// its end (dashed), with M and the leave point labelled with their times.
#include <QObject>
#include <QPainter>
#include <QPainterPath>

#include "workspace/WorkspaceLayer.h"

namespace pickline::widgets::workspace {

namespace {

const QColor kTrackColor(0x00, 0x7a, 0x87);

class TrackingLayer final : public WorkspaceLayer {
 public:
  void paint(QPainter& p, const LayerContext& ctx) const override {
    if (!ctx.scene.tracking || !ctx.scene.tracking->planned) return;
    const TrackingOverlay& t = *ctx.scene.tracking;
    p.setRenderHint(QPainter::Antialiasing, true);
    // The path split at the meeting and the leave by the samples' order (time increases along it).
    const auto n = t.path.size();
    if (n >= 2) {
      const double dt = t.duration / static_cast<double>(n - 1);
      const auto stroke = [&](double from, double to, const QPen& pen) {
        QPainterPath path;
        bool first = true;
        for (std::size_t k = 0; k < n; ++k) {
          const double tk = std::min(static_cast<double>(k) * dt, t.duration);
          if (tk < from - 1e-12 || tk > to + 1e-12) continue;
          const QPointF q = ctx.px(t.path[k]);
          if (first) path.moveTo(q); else path.lineTo(q);
          first = false;
        }
        p.setPen(pen);
        p.setBrush(Qt::NoBrush);
        p.drawPath(path);
      };
      stroke(0.0, t.meetTime, QPen(kTrackColor, 2.0, Qt::SolidLine, Qt::RoundCap));
      stroke(t.leaveStart, t.duration, QPen(kTrackColor, 1.6, Qt::DashLine, Qt::RoundCap));
    }
    // The follow on the belt: M -> leave point, exactly along the belt (thick).
    const QPointF m = ctx.px(t.meeting), g = ctx.px(t.grip), l = ctx.px(t.leave), e = ctx.px(t.end);
    p.setPen(QPen(kTrackColor.darker(130), 5.0, Qt::SolidLine, Qt::FlatCap));
    p.drawLine(m, l);
    // Grip tick across the follow.
    p.setPen(QPen(Qt::white, 2.0));
    p.drawLine(g + QPointF(0, -6), g + QPointF(0, 6));
    // M: a filled diamond; leave point: a square; end: a small ring.
    p.setPen(QPen(Qt::white, 1.5));
    p.setBrush(kTrackColor);
    QPolygonF diamond;
    diamond << m + QPointF(0, -7) << m + QPointF(7, 0) << m + QPointF(0, 7) << m + QPointF(-7, 0);
    p.drawPolygon(diamond);
    p.drawRect(QRectF(l - QPointF(5, 5), QSizeF(10, 10)));
    p.setBrush(Qt::white);
    p.setPen(QPen(kTrackColor, 1.5));
    p.drawEllipse(e, 4, 4);
    for (const QPointF& q : {m, l}) ctx.obstacle(QRectF(q - QPointF(8, 8), QSizeF(16, 16)));
    const QColor text = kTrackColor.darker(150);
    ctx.label(QObject::tr("M  meet T_m = %1 s").arg(t.meetTime, 0, 'f', 3), ctx.small, text,
              m + QPointF(-20, -14), 40, m);
    ctx.label(QObject::tr("leave %1 s").arg(t.leaveStart, 0, 'f', 3), ctx.small, text, l + QPointF(10, 18), 35, l);
  }
};

}  // namespace

std::unique_ptr<WorkspaceLayer> makeTrackingLayer() { return std::make_unique<TrackingLayer>(); }

}  // namespace pickline::widgets::workspace
