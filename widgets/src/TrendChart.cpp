#include "pickline/widgets/TrendChart.h"

#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>

namespace pickline::widgets {

TrendChart::TrendChart(QWidget* parent) : QWidget(parent) {
  setAttribute(Qt::WA_OpaquePaintEvent);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
}

void TrendChart::setTitle(const QString& title, const QString& unit) {
  m_title = title;
  m_unit = unit;
  update();
}

void TrendChart::setPoints(std::vector<Point> points) {
  m_points = std::move(points);
  update();
}

void TrendChart::setSpan(double span) {
  if (span > 0.0) m_span = span;
  update();
}

void TrendChart::setSymmetric(bool symmetric) {
  m_symmetric = symmetric;
  update();
}

void TrendChart::setColor(const QColor& color) {
  m_color = color;
  update();
}

namespace {
// 1, 2, 5 x 10^n at or above v (v > 0).
double niceCeil(double v) {
  const double e = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * e >= v) return m * e;
  return 10.0 * e;
}
}  // namespace

void TrendChart::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), palette().base());
  const QFontMetrics fm(font());
  const int top = fm.height() + 4;
  const int left = fm.horizontalAdvance(QStringLiteral("-0000")) + 6;
  const QRect plot(left, top, std::max(width() - left - 6, 10), std::max(height() - top - fm.height() - 6, 10));
  p.setPen(palette().mid().color());
  p.drawRect(plot.adjusted(0, 0, -1, -1));

  const double tEnd = m_points.empty() ? m_span : m_points.back().t;
  const double tStart = tEnd - m_span;
  double vmax = 0.0;
  for (const Point& pt : m_points)
    if (pt.t >= tStart) vmax = std::max(vmax, std::abs(pt.value));
  vmax = vmax > 0.0 ? niceCeil(vmax * 1.05) : 1.0;
  const double vmin = m_symmetric ? -vmax : 0.0;
  auto x = [&](double t) { return plot.left() + (t - tStart) / m_span * plot.width(); };
  auto y = [&](double v) { return plot.bottom() - (v - vmin) / (vmax - vmin) * plot.height(); };

  p.setPen(palette().text().color());
  p.drawText(QRect(0, 0, width(), top), Qt::AlignLeft | Qt::AlignVCenter,
             m_unit.isEmpty() ? m_title : QStringLiteral("%1 [%2]").arg(m_title, m_unit));
  if (!m_points.empty())
    p.drawText(QRect(0, 0, width() - 6, top), Qt::AlignRight | Qt::AlignVCenter,
               QStringLiteral("last %1").arg(m_points.back().value, 0, 'g', 3));
  p.setPen(palette().mid().color());
  const auto axis = [&](double v) { return QString::number(v, 'g', 3); };
  p.drawText(QRect(0, plot.top() - fm.height() / 2, left - 4, fm.height()), Qt::AlignRight, axis(vmax));
  p.drawText(QRect(0, plot.bottom() - fm.height() / 2, left - 4, fm.height()), Qt::AlignRight, axis(vmin));
  if (m_symmetric) {
    p.setPen(QPen(palette().mid().color(), 1, Qt::DashLine));
    p.drawLine(QPointF(plot.left(), y(0.0)), QPointF(plot.right(), y(0.0)));
  }
  p.setPen(palette().mid().color());
  p.drawText(QRect(plot.left(), plot.bottom() + 2, plot.width(), fm.height()), Qt::AlignLeft,
             QStringLiteral("-%1 s").arg(m_span, 0, 'f', 0));
  p.drawText(QRect(plot.left(), plot.bottom() + 2, plot.width(), fm.height()), Qt::AlignRight, QStringLiteral("now"));
  if (m_points.empty()) {
    p.drawText(plot, Qt::AlignCenter, tr("no data yet"));
    return;
  }
  QPainterPath path;
  bool started = false;
  for (const Point& pt : m_points) {
    if (pt.t < tStart) continue;
    const QPointF q(x(pt.t), y(pt.value));
    if (!started) {
      path.moveTo(q);
      started = true;
    } else {
      path.lineTo(q);
    }
  }
  p.setRenderHint(QPainter::Antialiasing, true);
  p.setClipRect(plot);
  p.setPen(QPen(m_color, 1.5));
  p.drawPath(path);
}

}  // namespace pickline::widgets
