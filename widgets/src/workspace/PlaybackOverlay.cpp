#include "workspace/PlaybackOverlay.h"

#include <QPainter>
#include <QPainterPath>
#include <cmath>

#include "WorkpieceOutline.h"

namespace pickline::widgets::workspace {

std::array<pick::Point2, 3> armPlan(const kinematics::ScaraParameters& r, const kinematics::JointVector& q) {
  const double c = std::cos(r.base.yaw), s = std::sin(r.base.yaw);
  const auto rot = [&](double x, double y) { return pick::Point2{c * x - s * y, s * x + c * y}; };
  const pick::Point2 base{r.base.x, r.base.y};
  const auto e = rot(r.link_lengths[0] * std::cos(q[0]), r.link_lengths[0] * std::sin(q[0]));
  const auto w = rot(r.link_lengths[1] * std::cos(q[0] + q[1]), r.link_lengths[1] * std::sin(q[0] + q[1]));
  const pick::Point2 elbow{base.x + e.x, base.y + e.y};
  return {base, elbow, pick::Point2{elbow.x + w.x, elbow.y + w.y}};
}

void paintPlaybackFrame(QPainter& p, const LayerContext& ctx, const CellFrame& frame) {
  p.save();
  p.setRenderHint(QPainter::Antialiasing, true);
  // Door move: its ground track, dashed.
  if (frame.move && frame.move->path) {
    const auto& path = *frame.move->path;
    p.setPen(QPen(QColor(0x3a, 0x6e, 0xa5, 170), 1.5, Qt::DashLine));
    p.setBrush(Qt::NoBrush);
    p.drawLine(ctx.px(path.p1.x, path.p1.y), ctx.px(path.p4.x, path.p4.y));
  }
  // Workpieces: outlines rotated by their orientation, missed ones grey.
  const double mm = ctx.viewport.scale();
  for (const auto& w : frame.workpieces) {
    const auto outline = workpieceOutline(w.kind, 24);
    QPolygonF poly;
    const double c = std::cos(w.orientation), s = std::sin(w.orientation);
    for (const auto& v : outline) poly << ctx.px(w.position.x + c * v.x - s * v.y, w.position.y + s * v.x + c * v.y);
    Rgb col = workpieceColor(w.kind);
    QColor fill(col.r, col.g, col.b);
    if (w.status == sim::WorkpieceStatus::Missed) fill = QColor(0xa0, 0xa0, 0xa0);
    p.setPen(QPen(QColor(0x30, 0x30, 0x30), mm > 0.3 ? 1.0 : 0.5));
    p.setBrush(fill);
    p.drawPolygon(poly);
  }
  // The arm: two links as thick rounded strokes, joints as discs.
  if (frame.joints) {
    const auto a = armPlan(ctx.scene.cell.robot, *frame.joints);
    const QPointF b = ctx.px(a[0]), e = ctx.px(a[1]), t = ctx.px(a[2]);
    const double w1 = std::max(6.0, 60.0 * mm), w2 = std::max(5.0, 48.0 * mm);
    p.setPen(QPen(QColor(0x55, 0x5b, 0x66, 210), w1 + 2, Qt::SolidLine, Qt::RoundCap));
    p.drawLine(b, e);
    p.setPen(QPen(QColor(0xe6, 0xe8, 0xec, 230), w1, Qt::SolidLine, Qt::RoundCap));
    p.drawLine(b, e);
    p.setPen(QPen(QColor(0x55, 0x5b, 0x66, 210), w2 + 2, Qt::SolidLine, Qt::RoundCap));
    p.drawLine(e, t);
    p.setPen(QPen(QColor(0xf4, 0xf5, 0xf7, 240), w2, Qt::SolidLine, Qt::RoundCap));
    p.drawLine(e, t);
    p.setPen(QPen(QColor(0x30, 0x30, 0x30), 1.2));
    p.setBrush(QColor(0x6a, 0x70, 0x7a));
    p.drawEllipse(e, 4, 4);
    p.setBrush(QColor(0x20, 0x20, 0x22));
    p.drawEllipse(t, 4.5, 4.5);
  }
  if (!frame.caption.empty()) {
    const QString text = QString::fromStdString(frame.caption);
    const QFontMetricsF fm(ctx.font);
    const QRectF box(10, ctx.bounds.bottom() - fm.height() - 70, fm.horizontalAdvance(text) + 12, fm.height() + 6);
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(255, 255, 255, 215));
    p.drawRoundedRect(box, 3, 3);
    p.setPen(QColor(0x22, 0x22, 0x22));
    p.setFont(ctx.font);
    p.drawText(box, Qt::AlignCenter, text);
  }
  p.restore();
}

}  // namespace pickline::widgets::workspace
