#include "profile/ProfileChart.h"

#include <QChart>
#include <QGraphicsLayout>
#include <QLineSeries>
#include <QValueAxis>
#include <algorithm>
#include <cmath>

#include "profile/PlotStyle.h"
#include "profile/ProfileSummary.h"

namespace pickline::widgets::profile {

ProfileChart::ProfileChart(int index, QWidget* parent)
    : m_chart(new QChart()),
      m_series(new QLineSeries()),
      m_liveLine(new QLineSeries()),
      m_limitUpper(new QLineSeries()),
      m_limitLower(new QLineSeries()),
      m_axisX(new QValueAxis()),
      m_axisY(new QValueAxis()),
      m_index(index) {
  auto* chart = m_chart;
  chart->legend()->hide();
  chart->setAnimationOptions(QChart::NoAnimation);
  chart->setBackgroundRoundness(0);
  chart->setMargins(QMargins(0, 0, 0, 0));
  chart->layout()->setContentsMargins(0, 0, 0, 0);
  chart->setBackgroundBrush(Qt::white);
  chart->setPlotAreaBackgroundBrush(QColor(0xfb, 0xfb, 0xfb));
  chart->setPlotAreaBackgroundVisible(true);

  const auto& st = styles()[index];
  m_series->setPen(QPen(st.color, 2.0));
  const QPen dash(kLimitColor, 1.2, Qt::DashLine);
  m_limitUpper->setPen(dash);
  m_limitLower->setPen(dash);
  m_liveLine->setPen(QPen(kLiveColor, 1.5));
  // Paint order: limits, the planned series, the live series on top.
  chart->addSeries(m_limitUpper);
  chart->addSeries(m_limitLower);
  chart->addSeries(m_series);
  chart->addSeries(m_liveLine);

  auto* ax = m_axisX;
  auto* ay = m_axisY;
  ax->setLabelFormat(QStringLiteral("%.2f"));
  ax->setTickCount(11);
  ax->setMinorTickCount(1);
  ax->setGridLinePen(QPen(QColor(0xdd, 0xdd, 0xdd), 1));
  ax->setMinorGridLinePen(QPen(QColor(0xee, 0xee, 0xee), 1));
  ay->setGridLinePen(QPen(QColor(0xdd, 0xdd, 0xdd), 1));
  ay->setTitleText(QStringLiteral("%1 [%2]").arg(QString::fromLatin1(st.symbol), QString::fromUtf8(st.unit)));
  QFont tf = ay->titleFont();
  tf.setPointSizeF(std::max(7.0, tf.pointSizeF() * 0.85));
  tf.setBold(false);
  ay->setTitleFont(tf);
  ay->setTitleBrush(st.color);
  ay->setLabelFormat(QStringLiteral("%g"));
  const bool bottom = index == kPlots - 1;
  ax->setLabelsVisible(bottom);
  if (bottom) {
    ax->setTitleText(QObject::tr("time t [s]"));
    ax->setTitleFont(tf);
  }
  chart->addAxis(ax, Qt::AlignBottom);
  chart->addAxis(ay, Qt::AlignLeft);
  for (auto* s : {m_limitUpper, m_limitLower, m_series, m_liveLine}) {
    s->attachAxis(ax);
    s->attachAxis(ay);
  }

  m_view = new PlotView(chart, parent);
  m_view->first = index == 0;
  m_overlay = std::make_unique<PlotOverlay>(chart, st.color);
}

void ProfileChart::setLimits(const QList<QPointF>& upper, const QList<QPointF>& lower) {
  m_limitUpper->replace(upper);
  m_limitLower->replace(lower);
}

void ProfileChart::applyYRange() {
  auto [ymin, ymax] = m_extent;
  if (m_live.size() > 0) {
    ymin = std::min(ymin, m_live.lowest());
    ymax = std::max(ymax, m_live.highest());
  }
  // Round-off in the samples (v = -1e-13) must not add a negative half to the axis.
  const double scale = std::max(std::abs(ymin), std::abs(ymax));
  if (ymin > -1e-9 * scale) ymin = 0.0;
  if (ymax - ymin <= 0.0) ymax = ymin + 1.0;
  const double pad = 0.06 * (ymax - ymin);
  const double yLo = ymin < 0.0 ? ymin - pad : ymin, yHi = ymax + pad;
  // Ticks at round values (1, 2 or 5 x 10^k), three to six of them.
  const double step = niceStep(yHi - yLo, 4.0);
  auto* ay = m_axisY;
  if (ay->tickType() != QValueAxis::TicksDynamic) ay->setTickType(QValueAxis::TicksDynamic);
  if (ay->tickAnchor() != 0.0) ay->setTickAnchor(0.0);
  if (ay->tickInterval() != step) ay->setTickInterval(step);
  const double y0 = std::floor(yLo / step + 1e-9) * step, y1 = std::ceil(yHi / step - 1e-9) * step;
  if (ay->min() != y0 || ay->max() != y1) ay->setRange(y0, y1);
}

void ProfileChart::setTimeRange(double t0, double t1, double step, const QString& format) {
  // Each setter re-lays out the chart: only touch what changes (this runs on every slider step).
  auto* ax = m_axisX;
  if (ax->tickType() != QValueAxis::TicksDynamic) ax->setTickType(QValueAxis::TicksDynamic);
  if (ax->tickAnchor() != 0.0) ax->setTickAnchor(0.0);
  if (ax->tickInterval() != step) ax->setTickInterval(step);
  if (ax->labelFormat() != format) ax->setLabelFormat(format);
  if (ax->min() != t0 || ax->max() != t1) ax->setRange(t0, t1);
}

PixelScale ProfileChart::pixelScale() const {
  const QRectF area = m_chart->plotArea();
  const double t0 = m_axisX->min(), t1 = m_axisX->max();
  const double y0 = m_axisY->min(), y1 = m_axisY->max();
  return {t0, area.width() / (t1 - t0), y0, area.height() / (y1 - y0)};
}

void ProfileChart::rebuildSeries() {
  const QRectF area = m_chart->plotArea();
  const double t0 = m_axisX->min(), t1 = m_axisX->max();
  const double y0 = m_axisY->min(), y1 = m_axisY->max();
  m_visible.clear();
  if (m_samples && !m_samples->empty()) {
    const auto& s = *m_samples;
    const bool laidOut = t1 > t0 && y1 > y0 && area.width() >= 2 && area.height() >= 2;
    std::size_t b = 0, e = s.size();
    if (laidOut) {
      // The visible stretch plus one sample on each side, so the line runs to the plot's edges.
      const auto byTime = [](const motion::ProfileState& p, double t) { return p.t < t; };
      const auto first = std::lower_bound(s.begin(), s.end(), t0, byTime);
      const auto last = std::upper_bound(first, s.end(), t1,
                                         [](double t, const motion::ProfileState& p) { return t < p.t; });
      b = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, (first - s.begin()) - 1));
      e = static_cast<std::size_t>(
          std::min<std::ptrdiff_t>(static_cast<std::ptrdiff_t>(s.size()), (last - s.begin()) + 1));
    }
    m_visible.reserve((e - b) * (m_index == 0 ? 2 : 1));
    appendSamplePoints(s, m_index, b, e, m_visible);
    if (laidOut) {
      m_series->replace(thinPolyline(m_visible, pixelScale(), 0.25));
    } else {
      m_series->replace(QList<QPointF>(m_visible.begin(), m_visible.end()));
    }
  } else {
    m_series->clear();
  }
  rebuildLive();
}

// The live series is decimated per pixel column of the current view: a new view re-decimates
// its window once; appends never do.
void ProfileChart::applyLiveScale() {
  const QRectF area = m_chart->plotArea();
  const double t0 = m_axisX->min(), t1 = m_axisX->max();
  if (t1 > t0 && area.width() >= 2) m_live.setScale(t0, area.width() / (t1 - t0));
}

void ProfileChart::rebuildLive() {
  if (m_live.size() == 0) {
    if (m_liveLine->count() > 0) m_liveLine->clear();
    return;
  }
  applyLiveScale();
  m_liveLine->replace(m_live.points());
}

bool ProfileChart::appendLive(std::span<const QPointF> points) {
  if (m_live.size() == 0) applyLiveScale();  // before the first point: nothing to re-decimate
  if (m_live.append(points) == 0) return false;
  const bool grow = m_live.lowest() < m_axisY->min() || m_live.highest() > m_axisY->max();
  if (grow) applyYRange();
  m_liveLine->replace(m_live.points());
  return grow;
}

void ProfileChart::clearLive() {
  if (m_live.size() == 0) return;
  m_live.clear();
  m_liveLine->clear();
  applyYRange();  // back to the planned range
}

}  // namespace pickline::widgets::profile
