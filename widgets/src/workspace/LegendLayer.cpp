// The legend in the lower right corner: E, D, the pick area, the parts and the methods.
#include <QObject>
#include <QPainter>
#include <algorithm>

#include "MethodStyle.h"
#include "workspace/WorkspaceLayer.h"

namespace pickline::widgets::workspace {

namespace {

class LegendLayer final : public WorkspaceLayer {
 public:
  void paint(QPainter& p, const LayerContext& ctx) const override {
    p.setFont(ctx.small);
    const int lh = p.fontMetrics().height() + 3;
    enum class Kind { Line, Swatch, Dot };
    struct Item {
      Kind kind;
      QColor color;
      QString text;
      Qt::PenStyle style;
    };
    std::vector<Item> items{
        {Kind::Dot, QColor(0x1d, 0x35, 0x57), QObject::tr("effector E (drag)"), Qt::SolidLine},
        {Kind::Swatch, QColor(0xf2, 0xc1, 0x4e), QObject::tr("workpiece D (drag) and path"), Qt::SolidLine},
        {Kind::Swatch, QColor(0x8c, 0xc0, 0x6b, 140), QObject::tr("pick area"), Qt::SolidLine},
        {Kind::Line, partColor(motion::Part::I), QObject::tr("part I  (within R2)"), Qt::SolidLine},
        {Kind::Line, partColor(motion::Part::II), QObject::tr("part II (R2 to R3)"), Qt::SolidLine},
        {Kind::Line, partColor(motion::Part::III), QObject::tr("part III (beyond R3)"), Qt::SolidLine},
        {Kind::Dot, QColor(0xff, 0xff, 0xff), QObject::tr("c1, c2, …: critical points on D's path"), Qt::SolidLine},
    };
    for (auto m : {pick::Method::Proposed, pick::Method::Ni, pick::Method::Exhaustive}) {
      const bool sel = m == ctx.scene.selected;
      QColor col = style::methodColor(m);
      if (!sel) col.setAlpha(120);
      items.push_back(
          {Kind::Line, col,
           QObject::tr("%1%2").arg(style::methodLabel(m), !sel                 ? QString()
                                                          : ctx.scene.tracking ? QObject::tr(" (static, compared)")
                                                                               : QObject::tr(" (selected)")),
           sel && !ctx.scene.tracking ? Qt::SolidLine : Qt::DashLine});
    }
    if (ctx.scene.tracking)
      items.push_back({Kind::Line, QColor(0x00, 0x7a, 0x87), QObject::tr("tracking pick: E → M, follow, leave"),
                       Qt::SolidLine});
    int w = 0;
    for (const auto& it : items) w = std::max(w, p.fontMetrics().horizontalAdvance(it.text));
    const double bh = lh * static_cast<int>(items.size()) + 10;
    const QRectF box(ctx.bounds.width() - w - 54, ctx.bounds.height() - bh - 10, w + 44, bh);
    p.setPen(QPen(QColor(0xb0, 0xb0, 0xb0), 1));
    p.setBrush(QColor(255, 255, 255, 225));
    p.drawRoundedRect(box, 4, 4);
    double y = box.top() + 5;
    for (const auto& it : items) {
      const QPointF a(box.left() + 8, y + lh / 2.0), b(box.left() + 28, y + lh / 2.0);
      switch (it.kind) {
        case Kind::Line:
          p.setPen(QPen(it.color, it.style == Qt::SolidLine ? 4 : 2, it.style, Qt::FlatCap));
          p.drawLine(a, b);
          break;
        case Kind::Swatch:
          p.setPen(QPen(QColor(0x60, 0x60, 0x60), 1));
          p.setBrush(it.color);
          p.drawRect(QRectF(a.x() + 4, a.y() - 5, 11, 10));
          break;
        case Kind::Dot: {
          const bool hollow = it.color == QColor(0xff, 0xff, 0xff);  // a critical point
          p.setPen(hollow ? QPen(QColor(0x20, 0x20, 0x20), 1.2) : QPen(Qt::NoPen));
          p.setBrush(it.color);
          p.drawEllipse(QPointF((a.x() + b.x()) / 2, a.y()), hollow ? 4 : 5, hollow ? 4 : 5);
        }
      }
      p.setPen(QColor(0x20, 0x20, 0x20));
      p.drawText(QPointF(box.left() + 36, y + lh - 6), it.text);
      y += lh;
    }
  }
};

}  // namespace

std::unique_ptr<WorkspaceLayer> makeLegendLayer() { return std::make_unique<LegendLayer>(); }

}  // namespace pickline::widgets::workspace
