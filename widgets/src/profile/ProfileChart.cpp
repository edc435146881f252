#include "profile/ProfileChart.h"

#include <QChart>
#include <QFontMetricsF>
#include <QObject>
#include <QGraphicsLayout>
#include <QLineSeries>
#include <QValueAxis>
#include <algorithm>
#include <cmath>

#include "profile/PlotStyle.h"
#include "profile/ProfileSummary.h"

namespace pickline::widgets::profile {

namespace {

// The samples within [t0, t1] plus one on each side, so that the line runs to the plot's edges.
std::pair<std::size_t, std::size_t> visibleStretch(const std::vector<motion::ProfileState>& s, double t0,
                                                   double t1) {
  const auto byTime = [](const motion::ProfileState& p, double t) { return p.t < t; };
  const auto first = std::lower_bound(s.begin(), s.end(), t0, byTime);
  const auto last =
      std::upper_bound(first, s.end(), t1, [](double t, const motion::ProfileState& p) { return t < p.t; });
  return {static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, (first - s.begin()) - 1)),
          static_cast<std::size_t>(
              std::min<std::ptrdiff_t>(static_cast<std::ptrdiff_t>(s.size()), (last - s.begin()) + 1))};
}

}  // namespace

ProfileChart::ProfileChart(int index, QWidget* parent)
    : m_chart(new QChart()),
      m_series(new QLineSeries()),
      m_liveLine(new QLineSeries()),
      m_pinnedLine(new QLineSeries()),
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
  m_pinnedLine->setPen(QPen(kPinnedColor, 2.0, Qt::DashLine));
  // Paint order: limits, the pinned profile, the planned series, the live series on top.
  chart->addSeries(m_limitUpper);
  chart->addSeries(m_limitLower);
  chart->addSeries(m_pinnedLine);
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
  // The y labels and the title are the overlay's, in a column of fixed width (QtCharts elides
  // its own labels to "..." when its layout gives them too little room).
  ay->setLabelsVisible(false);
  ay->setTitleVisible(false);
  ay->setLineVisible(false);
  QFont tf = ay->titleFont();
  tf.setPointSizeF(std::max(7.0, tf.pointSizeF() * 0.85));
  tf.setBold(false);
  const bool bottom = index == kPlots - 1;
  ax->setLabelsVisible(bottom);
  ax->setTruncateLabels(false);
  // The time axis is titled by the overlay ("t [s]" left of its labels): QtCharts elides its own
  // title when the plot is short.
  chart->addAxis(ax, Qt::AlignBottom);
  chart->addAxis(ay, Qt::AlignLeft);
  for (auto* s : {m_limitUpper, m_limitLower, m_pinnedLine, m_series, m_liveLine}) {
    s->attachAxis(ax);
    s->attachAxis(ay);
  }

  m_view = new PlotView(chart, parent);
  m_view->first = index == 0;
  m_column = labelColumnWidth(m_view->font());
  m_view->leftRoom = static_cast<int>(std::ceil(m_column + QFontMetricsF(tf).height() + 10.0));
  m_overlay = std::make_unique<PlotOverlay>(chart, st.color);
}

void ProfileChart::setExtraSamples(std::vector<const std::vector<motion::ProfileState>*> samples) {
  m_extra = std::move(samples);
  while (m_extraLines.size() < m_extra.size()) {
    const int k = static_cast<int>(m_extraLines.size()) + 1;
    auto* line = new QLineSeries();
    line->setPen(QPen(axisColor(k), 1.6, k == 1 ? Qt::DashLine : Qt::DotLine));
    m_chart->addSeries(line);
    line->attachAxis(m_axisX);
    line->attachAxis(m_axisY);
    m_extraLines.push_back(line);
  }
  for (std::size_t k = m_extra.size(); k < m_extraLines.size(); ++k)
    if (m_extraLines[k]->count() > 0) m_extraLines[k]->clear();
}

void ProfileChart::rebuildExtra() {
  const QRectF area = m_chart->plotArea();
  const double t0 = m_axisX->min(), t1 = m_axisX->max();
  const bool laidOut = t1 > t0 && m_axisY->max() > m_axisY->min() && area.width() >= 2 && area.height() >= 2;
  std::vector<QPointF> pts;
  for (std::size_t k = 0; k < m_extra.size(); ++k) {
    const auto* s = m_extra[k];
    if (!s || s->empty()) {
      m_extraLines[k]->clear();
      continue;
    }
    const auto [b, e] = laidOut ? visibleStretch(*s, t0, t1) : std::pair<std::size_t, std::size_t>{0, s->size()};
    pts.clear();
    appendSamplePoints(*s, m_index, b, e, pts);
    if (laidOut)
      m_extraLines[k]->replace(thinPolyline(pts, pixelScale(), 0.25));
    else
      m_extraLines[k]->replace(QList<QPointF>(pts.begin(), pts.end()));
  }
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
  const auto [lmin, lmax] = m_limitExtent;
  if (m_fitLimits) {
    ymin = std::min(ymin, lmin);
    ymax = std::max(ymax, lmax);
  }
  // Round-off in the samples (v = -1e-13) must not add a negative half to the axis.
  const double scale = std::max(std::abs(ymin), std::abs(ymax));
  if (ymin > -1e-9 * scale) ymin = 0.0;
  if (ymax - ymin <= 0.0) ymax = ymin + 1.0;
  const double pad = 0.06 * (ymax - ymin);
  const double yLo = ymin < 0.0 ? ymin - pad : ymin, yHi = ymax + pad;
  // Ticks at round values (1, 2 or 5 x 10^k), about one per 26 px of the plot's height (three to
  // eight of them), so that a short plot still has labelled ticks between its edges.
  const double divisions = std::clamp(m_view->height() / 26.0, 3.0, 8.0);
  const double step = niceStep(yHi - yLo, divisions);
  auto* ay = m_axisY;
  if (ay->tickType() != QValueAxis::TicksDynamic) ay->setTickType(QValueAxis::TicksDynamic);
  if (ay->tickAnchor() != 0.0) ay->setTickAnchor(0.0);
  if (ay->tickInterval() != step) ay->setTickInterval(step);
  // The range is the data's with the margin (not rounded out to ticks): the curve fills the plot
  // and the tick labels stay clear of the plot's top and bottom edges.
  const double y0 = yLo, y1 = yHi;
  if (ay->min() != y0 || ay->max() != y1) ay->setRange(y0, y1);
  m_tickValues = tickValues(y0, y1, step);
  m_tickLabels = tickLabels(m_tickValues, step);
  // A limit the axis does not reach is named, so that "the curve is below F" stays visible.
  m_note.clear();
  const auto& st = styles()[m_index];
  const bool twoSided = m_index <= 1;
  const bool above = lmax > y1 * (1.0 + 1e-12) + 1e-12, below = twoSided && lmin < y0 * (1.0 + 1e-12) - 1e-12;
  if (above || below) {
    m_note = twoSided ? QObject::tr("limits ±%1 %2 off scale").arg(formatValue(lmax), QString::fromUtf8(st.unit))
                      : QObject::tr("limit %1 %2 above").arg(formatValue(lmax), QString::fromUtf8(st.unit));
  }
}

void ProfileChart::placeYAxis() {
  const auto& st = styles()[m_index];
  m_overlay->placeYAxis(m_tickValues, m_tickLabels, m_axisY->min(), m_axisY->max(),
                        QStringLiteral("%1 [%2]").arg(QString::fromLatin1(st.symbol), QString::fromUtf8(st.unit)),
                        m_column);
  m_overlay->setNote(m_note);
}

double ProfileChart::labelColumnWidth(const QFont& font) {
  QFont f = font;
  f.setPointSizeF(std::max(6.5, f.pointSizeF() * 0.85));
  return QFontMetricsF(f).horizontalAdvance(QString::fromLatin1(kWidestTickLabel));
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
    const auto [b, e] = laidOut ? visibleStretch(s, t0, t1) : std::pair<std::size_t, std::size_t>{0, s.size()};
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
  rebuildExtra();
  rebuildPinned();
  rebuildLive();
}

void ProfileChart::rebuildPinned() {
  if (!m_pinned || m_pinned->empty()) {
    if (m_pinnedLine->count() > 0) m_pinnedLine->clear();
    return;
  }
  const QRectF area = m_chart->plotArea();
  const bool laidOut = area.width() >= 2 && area.height() >= 2 && m_axisX->max() > m_axisX->min();
  const auto [b, e] = laidOut ? visibleStretch(*m_pinned, m_axisX->min(), m_axisX->max())
                              : std::pair<std::size_t, std::size_t>{0, m_pinned->size()};
  std::vector<QPointF> pts;
  pts.reserve((e - b) * (m_index == 0 ? 2 : 1));
  appendSamplePoints(*m_pinned, m_index, b, e, pts);
  if (laidOut)
    m_pinnedLine->replace(thinPolyline(pts, pixelScale(), 0.25));
  else
    m_pinnedLine->replace(QList<QPointF>(pts.begin(), pts.end()));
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
