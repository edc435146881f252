#include "pickline/widgets/WorkspaceViewport.h"

#include <algorithm>
#include <cmath>

namespace pickline::widgets {

void WorkspaceViewport::setScale(double pixelsPerMm) {
  if (std::isfinite(pixelsPerMm) && pixelsPerMm > 0.0) m_scale = pixelsPerMm;
}

QPointF WorkspaceViewport::toPixel(double x, double y) const {
  return {m_size.width() / 2.0 + (x - m_center.x) * m_scale,
          m_size.height() / 2.0 - (y - m_center.y) * m_scale};
}

pick::Point2 WorkspaceViewport::toWorld(QPointF px) const {
  return {m_center.x + (px.x() - m_size.width() / 2.0) / m_scale,
          m_center.y - (px.y() - m_size.height() / 2.0) / m_scale};
}

WorkspaceViewport::WorldRect WorkspaceViewport::visibleWorld() const {
  const pick::Point2 a = toWorld(QPointF(0.0, m_size.height())), b = toWorld(QPointF(m_size.width(), 0.0));
  return {a.x, b.x, a.y, b.y};
}

void WorkspaceViewport::fit(const WorldRect& b, double marginPx) {
  const double w = std::max(b.x1 - b.x0, 1.0), h = std::max(b.y1 - b.y0, 1.0);
  m_center = {0.5 * (b.x0 + b.x1), 0.5 * (b.y0 + b.y1)};
  const double s = std::min((m_size.width() - 2.0 * marginPx) / w, (m_size.height() - 2.0 * marginPx) / h);
  m_scale = std::isfinite(s) && s > 0.0 ? s : 0.5;
}

void WorkspaceViewport::zoomAt(QPointF pixel, double factor) {
  if (!std::isfinite(factor) || factor <= 0.0) return;
  const pick::Point2 before = toWorld(pixel);
  m_scale = std::clamp(m_scale * factor, kMinScale, kMaxScale);
  const pick::Point2 after = toWorld(pixel);
  m_center.x += before.x - after.x;
  m_center.y += before.y - after.y;
}

void WorkspaceViewport::panByPixels(QPointF delta) {
  m_center.x -= delta.x() / m_scale;
  m_center.y += delta.y() / m_scale;
}

}  // namespace pickline::widgets
