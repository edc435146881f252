// Every text the layers below asked for, drawn above all shapes. Placement without overlap
// (issue 13): layoutLabels() moves a label that would cover another or a marker around the point
// it names.
#include <QFontMetricsF>
#include <QPainter>
#include <algorithm>
#include <numeric>

#include "workspace/WorkspaceLayer.h"

namespace pickline::widgets::workspace {

namespace {

QRectF textRect(const Label& l, QPointF baseline) {
  const QFontMetricsF fm(l.font);
  return QRectF(baseline.x(), baseline.y() - fm.ascent(), fm.horizontalAdvance(l.text), fm.height());
}

bool collides(const QRectF& r, const std::vector<QRectF>& placed, const std::vector<QRectF>& obstacles) {
  const QRectF grown = r.adjusted(-1.5, -1.0, 1.5, 1.0);
  for (const auto& o : placed)
    if (grown.intersects(o)) return true;
  for (const auto& o : obstacles)
    if (grown.intersects(o)) return true;
  return false;
}

}  // namespace

std::vector<PlacedLabel> layoutLabels(std::vector<Label>& labels, const std::vector<QRectF>& obstacles) {
  std::vector<PlacedLabel> out(labels.size());
  std::vector<std::size_t> order(labels.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return labels[a].priority > labels[b].priority; });
  std::vector<QRectF> placed;
  placed.reserve(labels.size());
  for (std::size_t k : order) {
    Label& l = labels[k];
    if (l.boxed) {
      const QRectF r = QFontMetricsF(l.font).boundingRect(l.rect, l.flags, l.text);
      placed.push_back(r);
      out[k] = {l.text, r};
      continue;
    }
    const QRectF preferred = textRect(l, l.baseline);
    QRectF best = preferred;
    if (collides(preferred, placed, obstacles)) {
      const double w = preferred.width(), h = preferred.height();
      const QPointF a = l.anchor;
      bool found = false;
      for (double r : {8.0, 14.0, 22.0, 32.0, 46.0}) {
        // Top-left corners of the candidate rectangles around the anchor.
        const QPointF corners[] = {
            {a.x() + r, a.y() - h / 2},     {a.x() - r - w, a.y() - h / 2}, {a.x() - w / 2, a.y() - r - h},
            {a.x() - w / 2, a.y() + r},     {a.x() + r, a.y() - r - h},     {a.x() - r - w, a.y() - r - h},
            {a.x() + r, a.y() + r},         {a.x() - r - w, a.y() + r},
        };
        for (const QPointF& c : corners) {
          const QRectF cand(c, QSizeF(w, h));
          if (!collides(cand, placed, obstacles)) {
            best = cand;
            found = true;
            break;
          }
        }
        if (found) break;
      }
    }
    l.baseline = QPointF(best.left(), best.top() + QFontMetricsF(l.font).ascent());
    placed.push_back(best);
    out[k] = {l.text, best};
  }
  return out;
}

namespace {

class LabelLayer final : public WorkspaceLayer {
 public:
  void paint(QPainter& p, const LayerContext& ctx) const override {
    layoutLabels(ctx.labels, ctx.obstacles);
    drawLabels(p, ctx.labels);
  }
};

}  // namespace

QRectF labelRect(const Label& l) {
  return l.boxed ? QFontMetricsF(l.font).boundingRect(l.rect, l.flags, l.text) : textRect(l, l.baseline);
}

void drawLabels(QPainter& p, const std::vector<Label>& labels) {
  for (const Label& l : labels) {
    p.setFont(l.font);
    p.setPen(l.color);
    if (l.boxed)
      p.drawText(l.rect, l.flags, l.text);
    else
      p.drawText(l.baseline, l.text);
  }
}

std::unique_ptr<WorkspaceLayer> makeLabelLayer() { return std::make_unique<LabelLayer>(); }

}  // namespace pickline::widgets::workspace
