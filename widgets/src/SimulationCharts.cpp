#include "pickline/widgets/SimulationCharts.h"

#include <QHelpEvent>
#include <QPainter>
#include <QToolTip>
#include <algorithm>
#include <cmath>
#include <limits>

namespace pickline::widgets {

namespace {

QString num(double v) {
  if (std::abs(v - std::round(v)) < 1e-9 * std::max(1.0, std::abs(v))) return QString::number(v, 'f', 0);
  if (std::abs(v) >= 1000.0) return QString::number(v, 'f', 0);
  if (std::abs(v) >= 10.0) return QString::number(v, 'f', 1);
  return QString::number(v, 'g', 3);
}

// "Nice" upper bound for a y axis with about 5 ticks.
double niceStep(double max) {
  if (!(max > 0.0)) return 1.0;
  const double raw = max / 5.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10.0 * p;
}

}  // namespace

Histogram cycleTimeBins(const std::vector<sim::WorkpieceEvent>& events, int bins) {
  Histogram h;
  bins = std::max(1, bins);
  h.counts.assign(static_cast<std::size_t>(bins), 0);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& e : events)
    if (e.outcome == sim::Outcome::Picked) {
      lo = std::min(lo, e.cycle_time);
      hi = std::max(hi, e.cycle_time);
    }
  if (!(hi >= lo)) return h;  // no picks
  if (!(hi > lo)) hi = lo + 1.0;
  h.lo = lo;
  h.hi = hi;
  for (const auto& e : events) {
    if (e.outcome != sim::Outcome::Picked) continue;
    auto k = static_cast<int>(std::floor((e.cycle_time - lo) / (hi - lo) * bins));
    ++h.counts[static_cast<std::size_t>(std::clamp(k, 0, bins - 1))];
  }
  return h;
}

// ---- BarChartView -------------------------------------------------------------------------------

BarChartView::BarChartView(QWidget* parent) : QWidget(parent) { setMouseTracking(true); }

void BarChartView::setTitle(const QString& title) {
  m_title = title;
  update();
}

void BarChartView::setAxisTitles(const QString& x, const QString& y) {
  m_xTitle = x;
  m_yTitle = y;
  update();
}

void BarChartView::setBars(const QStringList& labels, const std::vector<double>& values) {
  m_histogram = false;
  m_labels = labels;
  m_values = values;
  update();
}

void BarChartView::setHistogram(const Histogram& h) {
  m_histogram = true;
  m_hist = h;
  m_values.assign(h.counts.begin(), h.counts.end());
  m_labels.clear();
  for (std::size_t i = 0; i < h.counts.size(); ++i)
    m_labels << QStringLiteral("%1–%2").arg(num(h.lo + h.binWidth() * static_cast<double>(i)),
                                             num(h.lo + h.binWidth() * static_cast<double>(i + 1)));
  update();
}

QRectF BarChartView::plotRect() const {
  const QFontMetricsF fm(font());
  const double left = fm.horizontalAdvance(QStringLiteral("00000")) + fm.height() + 10;
  return QRectF(left, fm.height() * 1.8, width() - left - 12, height() - fm.height() * 1.8 - fm.height() * 3.2);
}

double BarChartView::yMax() const {
  double m = 0.0;
  for (double v : m_values) m = std::max(m, v);
  const double step = niceStep(m);
  return std::max(step, std::ceil(m / step) * step);
}

QRectF BarChartView::barRect(int i) const {
  const int n = static_cast<int>(m_values.size());
  if (i < 0 || i >= n) return {};
  const QRectF r = plotRect();
  const double w = r.width() / n;
  const double gap = m_histogram ? 1.0 : w * 0.2;
  const double h = r.height() * m_values[static_cast<std::size_t>(i)] / yMax();
  return QRectF(r.left() + w * i + gap / 2, r.bottom() - h, w - gap, h);
}

QString BarChartView::toolTipAt(QPointF pos) const {
  const QRectF r = plotRect();
  const int n = static_cast<int>(m_values.size());
  if (n == 0 || !r.contains(pos)) return {};
  const int i = std::clamp(static_cast<int>((pos.x() - r.left()) / r.width() * n), 0, n - 1);
  const QString label = i < m_labels.size() ? m_labels[i] : QString();
  return QStringLiteral("%1: %2").arg(label, num(m_values[static_cast<std::size_t>(i)]));
}

bool BarChartView::event(QEvent* e) {
  if (e->type() == QEvent::ToolTip) {
    auto* h = static_cast<QHelpEvent*>(e);
    const QString t = toolTipAt(h->pos());
    if (t.isEmpty())
      QToolTip::hideText();
    else
      QToolTip::showText(h->globalPos(), t, this);
    return true;
  }
  return QWidget::event(e);
}

void BarChartView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), Qt::white);
  p.setRenderHint(QPainter::Antialiasing, true);
  const QFontMetricsF fm(font());
  QFont bold = font();
  bold.setBold(true);
  p.setFont(bold);
  p.setPen(QColor(0x22, 0x22, 0x22));
  p.drawText(QRectF(0, 2, width(), fm.height() * 1.5), Qt::AlignCenter, m_title);
  p.setFont(font());
  const QRectF r = plotRect();
  const double ym = yMax(), step = niceStep(ym);
  p.setPen(QColor(0xdd, 0xdd, 0xdd));
  for (double y = 0.0; y <= ym + 1e-9; y += step) {
    const double py = r.bottom() - r.height() * y / ym;
    p.setPen(QColor(0xe4, 0xe4, 0xe4));
    p.drawLine(QPointF(r.left(), py), QPointF(r.right(), py));
    p.setPen(QColor(0x44, 0x44, 0x44));
    p.drawText(QRectF(0, py - fm.height() / 2, r.left() - 6, fm.height()), Qt::AlignRight | Qt::AlignVCenter, num(y));
  }
  const int n = static_cast<int>(m_values.size());
  for (int i = 0; i < n; ++i) {
    const QRectF b = barRect(i);
    p.fillRect(b, m_histogram ? QColor(0x3a, 0x6e, 0xa5) : QColor(0xe7, 0x6f, 0x51));
    if (!m_histogram) {
      p.setPen(QColor(0x22, 0x22, 0x22));
      p.drawText(QRectF(b.left() - 10, b.top() - fm.height() - 2, b.width() + 20, fm.height()), Qt::AlignCenter,
                 num(m_values[static_cast<std::size_t>(i)]));
      const double w = r.width() / n;
      p.setPen(QColor(0x33, 0x33, 0x33));
      p.drawText(QRectF(r.left() + w * i, r.bottom() + 3, w, fm.height() * 1.2), Qt::AlignCenter,
                 fm.elidedText(i < m_labels.size() ? m_labels[i] : QString(), Qt::ElideRight, w));
    }
  }
  p.setPen(QColor(0x44, 0x44, 0x44));
  p.drawLine(r.bottomLeft(), r.bottomRight());
  p.drawLine(r.bottomLeft(), r.topLeft());
  if (m_histogram && n > 0) {
    // Numeric x axis: about 6 tick labels over [lo, hi].
    const int ticks = std::min(n, 6);
    for (int k = 0; k <= ticks; ++k) {
      const double x = r.left() + r.width() * k / ticks;
      const double v = m_hist.lo + (m_hist.hi - m_hist.lo) * k / ticks;
      p.drawLine(QPointF(x, r.bottom()), QPointF(x, r.bottom() + 4));
      p.drawText(QRectF(x - 40, r.bottom() + 5, 80, fm.height()), Qt::AlignCenter, num(v));
    }
  }
  if (n == 0) p.drawText(r, Qt::AlignCenter, tr("no data yet"));
  p.drawText(QRectF(r.left(), height() - fm.height() * 1.3, r.width(), fm.height() * 1.2), Qt::AlignCenter, m_xTitle);
  p.save();
  p.translate(fm.height() * 0.2, r.center().y());
  p.rotate(-90);
  p.drawText(QRectF(-r.height() / 2, 0, r.height(), fm.height() * 1.2), Qt::AlignCenter, m_yTitle);
  p.restore();
}

// ---- HeatMapView --------------------------------------------------------------------------------

HeatMapView::HeatMapView(QWidget* parent) : QWidget(parent) { setMouseTracking(true); }

void HeatMapView::setGrid(int nx, int ny, const std::vector<double>& values, const std::vector<double>& xValues,
                          const std::vector<double>& yValues, const QString& xTitle, const QString& yTitle,
                          const QString& valueTitle) {
  m_nx = std::max(0, nx);
  m_ny = std::max(0, ny);
  m_values = values;
  m_values.resize(static_cast<std::size_t>(m_nx * m_ny), std::numeric_limits<double>::quiet_NaN());
  m_x = xValues;
  m_y = yValues;
  m_xTitle = xTitle;
  m_yTitle = yTitle;
  m_valueTitle = valueTitle;
  update();
}

void HeatMapView::setValue(int ix, int iy, double value) {
  if (ix < 0 || iy < 0 || ix >= m_nx || iy >= m_ny) return;
  m_values[static_cast<std::size_t>(iy * m_nx + ix)] = value;
  update();
}

double HeatMapView::value(int ix, int iy) const {
  if (ix < 0 || iy < 0 || ix >= m_nx || iy >= m_ny) return std::numeric_limits<double>::quiet_NaN();
  return m_values[static_cast<std::size_t>(iy * m_nx + ix)];
}

QRectF HeatMapView::plotRect() const {
  const QFontMetricsF fm(font());
  const double left = fm.horizontalAdvance(QStringLiteral("000000")) + fm.height() + 12;
  const double right = 70 + fm.horizontalAdvance(QStringLiteral("000.0"));
  return QRectF(left, fm.height() * 0.8, width() - left - right, height() - fm.height() * 0.8 - fm.height() * 3.0);
}

QRectF HeatMapView::cellRect(int ix, int iy) const {
  if (m_nx == 0 || m_ny == 0) return {};
  const QRectF r = plotRect();
  const double w = r.width() / m_nx, h = r.height() / m_ny;
  // y grows upwards: row 0 at the bottom.
  return QRectF(r.left() + w * ix, r.bottom() - h * (iy + 1), w, h);
}

std::pair<double, double> HeatMapView::range() const {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : m_values)
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (!(hi >= lo)) return {0.0, 1.0};
  if (!(hi > lo)) hi = lo + 1e-9;
  return {lo, hi};
}

QColor HeatMapView::colorOf(double value) const {
  if (!std::isfinite(value)) return QColor(0xbb, 0xbb, 0xbb);
  const auto [lo, hi] = range();
  const double f = std::clamp((value - lo) / (hi - lo), 0.0, 1.0);
  // A viridis-like ramp: dark blue -> teal -> green -> yellow.
  static const QColor stops[] = {QColor(0x44, 0x01, 0x54), QColor(0x3b, 0x52, 0x8b), QColor(0x21, 0x90, 0x8d),
                                 QColor(0x5d, 0xc8, 0x63), QColor(0xfd, 0xe7, 0x25)};
  const double x = f * 4.0;
  const int i = std::min(3, static_cast<int>(x));
  const double u = x - i;
  const QColor& a = stops[i];
  const QColor& b = stops[i + 1];
  return QColor::fromRgbF(static_cast<float>(a.redF() + (b.redF() - a.redF()) * u),
                          static_cast<float>(a.greenF() + (b.greenF() - a.greenF()) * u),
                          static_cast<float>(a.blueF() + (b.blueF() - a.blueF()) * u));
}

QString HeatMapView::toolTipAt(QPointF pos) const {
  for (int iy = 0; iy < m_ny; ++iy)
    for (int ix = 0; ix < m_nx; ++ix)
      if (cellRect(ix, iy).contains(pos)) {
        const double v = value(ix, iy);
        const QString xs = ix < static_cast<int>(m_x.size()) ? num(m_x[static_cast<std::size_t>(ix)]) : QString();
        const QString ys = iy < static_cast<int>(m_y.size()) ? num(m_y[static_cast<std::size_t>(iy)]) : QString();
        return QStringLiteral("%1 = %2, %3 = %4: %5 %6")
            .arg(m_xTitle, xs, m_yTitle, ys, std::isfinite(v) ? num(v) : tr("not evaluated / invalid"), m_valueTitle);
      }
  return {};
}

bool HeatMapView::event(QEvent* e) {
  if (e->type() == QEvent::ToolTip) {
    auto* h = static_cast<QHelpEvent*>(e);
    const QString t = toolTipAt(h->pos());
    if (t.isEmpty())
      QToolTip::hideText();
    else
      QToolTip::showText(h->globalPos(), t, this);
    return true;
  }
  return QWidget::event(e);
}

void HeatMapView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), Qt::white);
  const QFontMetricsF fm(font());
  const QRectF r = plotRect();
  if (m_nx == 0 || m_ny == 0) {
    p.setPen(QColor(0x55, 0x55, 0x55));
    p.drawText(rect(), Qt::AlignCenter, tr("Run a sweep to fill the heat map"));
    return;
  }
  const auto [lo, hi] = range();
  for (int iy = 0; iy < m_ny; ++iy)
    for (int ix = 0; ix < m_nx; ++ix) {
      const QRectF c = cellRect(ix, iy);
      const double v = value(ix, iy);
      const QColor col = colorOf(v);
      p.fillRect(c.adjusted(0, 0, -1, -1), col);
      if (c.width() > fm.horizontalAdvance(QStringLiteral("000.0")) + 4 && c.height() > fm.height()) {
        const double luma = 0.299 * col.redF() + 0.587 * col.greenF() + 0.114 * col.blueF();
        p.setPen(luma > 0.5 ? Qt::black : Qt::white);
        p.drawText(c, Qt::AlignCenter, std::isfinite(v) ? QString::number(v, 'f', 1) : QStringLiteral("–"));
      }
    }
  p.setPen(QColor(0x33, 0x33, 0x33));
  for (int ix = 0; ix < m_nx && ix < static_cast<int>(m_x.size()); ++ix) {
    const QRectF c = cellRect(ix, 0);
    p.drawText(QRectF(c.left(), r.bottom() + 3, c.width(), fm.height()), Qt::AlignCenter, num(m_x[static_cast<std::size_t>(ix)]));
  }
  for (int iy = 0; iy < m_ny && iy < static_cast<int>(m_y.size()); ++iy) {
    const QRectF c = cellRect(0, iy);
    p.drawText(QRectF(0, c.top(), r.left() - 6, c.height()), Qt::AlignRight | Qt::AlignVCenter,
               num(m_y[static_cast<std::size_t>(iy)]));
  }
  p.drawText(QRectF(r.left(), height() - fm.height() * 1.4, r.width(), fm.height() * 1.2), Qt::AlignCenter, m_xTitle);
  p.save();
  p.translate(fm.height() * 0.2, r.center().y());
  p.rotate(-90);
  p.drawText(QRectF(-r.height() / 2, 0, r.height(), fm.height() * 1.2), Qt::AlignCenter, m_yTitle);
  p.restore();
  // Colour scale.
  const QRectF scale(r.right() + 16, r.top(), 16, r.height());
  for (int k = 0; k < static_cast<int>(scale.height()); ++k) {
    const double v = lo + (hi - lo) * (1.0 - k / scale.height());
    p.fillRect(QRectF(scale.left(), scale.top() + k, scale.width(), 1.0), colorOf(v));
  }
  p.setPen(QColor(0x33, 0x33, 0x33));
  p.drawRect(scale);
  p.drawText(QRectF(scale.right() + 4, scale.top() - fm.height() / 2, 60, fm.height()), Qt::AlignLeft, num(hi));
  p.drawText(QRectF(scale.right() + 4, scale.bottom() - fm.height() / 2, 60, fm.height()), Qt::AlignLeft, num(lo));
  p.save();
  p.translate(scale.right() + 4 + fm.height(), r.center().y());
  p.rotate(-90);
  p.drawText(QRectF(-r.height() / 2, 0, r.height(), fm.height() * 1.2), Qt::AlignCenter, m_valueTitle);
  p.restore();
}

}  // namespace pickline::widgets
