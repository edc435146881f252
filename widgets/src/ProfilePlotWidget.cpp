// The four linked profile plots. What is where:
//   profile/ProfileChart     one plot: chart, view, planned and live series, limits, axes
//   profile/PlotView         mouse and keys -> hover, zoom, pan, reset requests
//   profile/PlotOverlay      boundary lines, t1..t7 labels, crosshair over one chart
//   profile/SegmentationBar  parts I..III and R1..R3 above the plots
//   profile/ProfileSummary   summary line, boundaries, limits and sample points from the data
//   LineThinning             which samples are drawn (pure, tested on its own)
// This file links the four plots: one time range, aligned plot areas, one crosshair.
#include "pickline/widgets/ProfilePlotWidget.h"

#include <QChart>
#include <QFileDialog>
#include <QFileInfo>
#include <QGraphicsLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineSeries>
#include <QMenu>
#include <QPainter>
#include <QSvgGenerator>
#include <QToolButton>
#include <QVBoxLayout>
#include <QValueAxis>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "profile/PlotStyle.h"
#include "profile/ProfileChart.h"
#include "profile/ProfileSummary.h"
#include "profile/SegmentationBar.h"

namespace pickline::widgets {

using profile::kPlots;
using profile::styles;
using profile::valueOf;

struct ProfilePlotWidget::Private {
  ProfilePlotWidget* q{nullptr};
  ProfilePlotData data;
  QLabel* summary{nullptr};
  profile::SegmentationBar* segBar{nullptr};
  std::array<std::unique_ptr<profile::ProfileChart>, kPlots> plots;
  profile::Boundaries marks;  // dashed lines and labels
  double crossT{std::numeric_limits<double>::quiet_NaN()};
  double fullT0{0.0}, fullT1{1.0};
  bool syncing{false};
  bool alignPending{false};
  bool seriesDirty{true};  // the drawn series do not show the current data, range or plot areas
  QList<double> alignKey;
  std::array<QRectF, kPlots> lastAreas{};

  void build();
  void applyData(bool keepZoom);
  void rebuildSeries();
  bool alignPlotAreas();
  void scheduleAlign();
  void flush();
  void setTimeAxes(double t0, double t1);
  void syncRange(double t0, double t1);
  void zoomAbout(double t, double factor);
  void panPixels(double dx);
  void updateOverlays();
  void updateCrosshair();
  void showContextMenu(int plot, QPoint globalPos);
  [[nodiscard]] QValueAxis* axisX() const { return plots[0]->axisX(); }
  [[nodiscard]] double interpolate(int q, double t) const;
};

void ProfilePlotWidget::Private::build() {
  auto* layout = new QVBoxLayout(q);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(0);

  auto* header = new QWidget(q);
  auto* hl = new QHBoxLayout(header);
  hl->setContentsMargins(8, 4, 8, 0);
  summary = new QLabel(header);
  summary->setObjectName(QStringLiteral("profileSummary"));
  summary->setTextFormat(Qt::RichText);
  summary->setTextInteractionFlags(Qt::TextSelectableByMouse);
  // A new summary on every slider step must not re-lay out the widget.
  summary->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
  summary->setFixedHeight(summary->fontMetrics().height() * 3 / 2 + 4);
  hl->addWidget(summary, 1);
  auto* reset = new QToolButton(header);
  reset->setText(tr("Reset zoom"));
  reset->setToolTip(tr("Show the whole profile (double-click a plot, or press 0)"));
  QObject::connect(reset, &QToolButton::clicked, q, [this] { q->resetZoom(); });
  hl->addWidget(reset);
  layout->addWidget(header);

  segBar = new profile::SegmentationBar(q);
  segBar->setToolTip(
      tr("Displacement segmentation of the level move: parts I, II, III by R1, R2, R3 "
         "(the paper's Figures 4 and 5); the marker is L"));
  layout->addWidget(segBar);

  for (int i = 0; i < kPlots; ++i) {
    plots[i] = std::make_unique<profile::ProfileChart>(i, q);
    auto* view = plots[i]->view();
    view->setToolTip(tr("%1: wheel or drag to zoom time, Shift+drag or middle button to pan, "
                        "double-click to reset, right-click to export")
                         .arg(tr(styles()[i].title)));
    view->onHover = [this](double t) { q->setCrosshairTime(t); };
    view->onZoom = [this](double t, double f) { zoomAbout(t, f); };
    view->onPanPixels = [this](double dx) { panPixels(dx); };
    view->onReset = [this] { q->resetZoom(); };
    view->onContextMenu = [this, i](QPoint p) { showContextMenu(i, p); };
    view->onLayout = [this] {
      updateOverlays();
      scheduleAlign();  // a new size changes the plot areas and the decimation
    };
    layout->addWidget(view, i == kPlots - 1 ? 12 : 10);
    QObject::connect(plots[i]->axisX(), &QValueAxis::rangeChanged, q,
                     [this](qreal a, qreal b) { syncRange(a, b); });
    QObject::connect(plots[i]->chart(), &QChart::plotAreaChanged, q,
                     [this](const QRectF&) { updateOverlays(); });
  }
}

double ProfilePlotWidget::Private::interpolate(int qi, double t) const {
  const auto& s = data.samples;
  if (s.empty() || !std::isfinite(t)) return std::numeric_limits<double>::quiet_NaN();
  if (t <= s.front().t) return valueOf(s.front(), qi);
  if (t >= s.back().t) return valueOf(s.back(), qi);
  auto it = std::lower_bound(s.begin(), s.end(), t,
                             [](const motion::ProfileState& a, double x) { return a.t < x; });
  const auto& b = *it;
  const auto& a = *(it - 1);
  if (qi == 0) return t - a.t < b.t - t ? a.j : b.j;  // jerk is piecewise constant: no ramps
  const double u = b.t > a.t ? (t - a.t) / (b.t - a.t) : 0.0;
  return valueOf(a, qi) + u * (valueOf(b, qi) - valueOf(a, qi));
}

void ProfilePlotWidget::Private::applyData(bool keepZoom) {
  const auto& samples = data.samples;
  marks = profile::boundariesOf(data);
  double t0 = 0.0, t1 = marks.end;
  if (!samples.empty()) {
    t0 = std::min(t0, samples.front().t);
    t1 = std::max(t1, samples.back().t);
  }
  if (t1 <= t0) t1 = t0 + 1e-3;

  // y ranges: data (one pass over the samples for all four plots) and limits.
  std::array<double, kPlots> dataMin{}, dataMax{};
  for (const auto& s : samples)
    for (int i = 0; i < kPlots; ++i) {
      const double v = valueOf(s, i);
      dataMin[i] = std::min(dataMin[i], v);
      dataMax[i] = std::max(dataMax[i], v);
    }
  for (int i = 0; i < kPlots; ++i) {
    auto& plot = *plots[i];
    plot.setSamples(&data.samples);
    const auto [up, lo] = profile::limitLines(data, i);
    plot.setLimits(up, lo);
    double ymin = dataMin[i], ymax = dataMax[i];
    for (const auto& p : up) ymax = std::max(ymax, p.y());
    for (const auto& p : lo) ymin = std::min(ymin, p.y());
    plot.setExtent(ymin, ymax);
    plot.applyYRange();
  }

  const bool spanChanged = std::abs(fullT0 - t0) > 1e-12 || std::abs(fullT1 - t1) > 1e-12;
  fullT0 = t0;
  fullT1 = t1;
  if (!keepZoom || spanChanged) {
    setTimeAxes(t0, t1);
    emit q->timeRangeChanged(t0, t1);
  }
  seriesDirty = true;

  // Summary and segmentation bar (the level move's, also in door-path mode).
  const motion::ScurveProfile* level = nullptr;
  for (const auto& m : data.moves)
    if (m.label == "level" || data.moves.size() == 1) level = &m.profile;
  if (!level && !data.moves.empty()) level = &data.moves.front().profile;
  segBar->setProfile(level);
  const QString html = profile::summaryHtml(data);
  if (summary->text() != html) summary->setText(html);
  flush();
}

// Thinning costs O(visible samples): the series are rebuilt once per change of the data, the
// time range or the plot areas, however many of those a step brings.
void ProfilePlotWidget::Private::flush() {
  if (alignPlotAreas()) scheduleAlign();
  if (seriesDirty)
    rebuildSeries();
  else
    updateOverlays();
}

// The charts lay out new axis labels lazily; align once more after they did.
void ProfilePlotWidget::Private::scheduleAlign() {
  if (alignPending) return;
  alignPending = true;
  QMetaObject::invokeMethod(
      q,
      [this] {
        alignPending = false;
        alignKey.clear();  // the labels may have been laid out since: measure again
        alignPlotAreas();
        if (seriesDirty)
          rebuildSeries();
        else
          updateOverlays();
      },
      Qt::QueuedConnection);
}

void ProfilePlotWidget::Private::rebuildSeries() {
  for (auto& plot : plots) plot->rebuildSeries();
  seriesDirty = false;
  updateOverlays();
}

// The four plots share one time axis, so their plot areas must start at the same x although
// their y labels differ in width: pad each chart's left margin up to the widest.
bool ProfilePlotWidget::Private::alignPlotAreas() {
  // Re-laying out eight charts costs milliseconds: only when the y labels or sizes changed.
  QList<double> key;
  for (const auto& plot : plots)
    key << plot->axisY()->min() << plot->axisY()->max() << plot->axisY()->tickInterval()
        << plot->view()->width() << plot->view()->height();
  if (key == alignKey) return false;
  alignKey = key;
  std::array<double, kPlots> left{}, right{};
  double targetLeft = 0.0, targetRight = 1e300;
  for (int i = 0; i < kPlots; ++i) {
    auto* chart = plots[i]->chart();
    chart->setMargins(plots[i]->view()->baseMargins());
    chart->layout()->activate();
    left[i] = chart->plotArea().left();
    right[i] = chart->plotArea().right();
    targetLeft = std::max(targetLeft, left[i]);
    targetRight = std::min(targetRight, right[i]);
  }
  for (int i = 0; i < kPlots; ++i) {
    auto* chart = plots[i]->chart();
    QMargins m = plots[i]->view()->baseMargins();
    m.setLeft(m.left() + static_cast<int>(std::lround(targetLeft - left[i])));
    m.setRight(m.right() + static_cast<int>(std::lround(right[i] - targetRight)));
    chart->setMargins(m);
    chart->layout()->activate();
  }
  segBar->setPlotSpan(targetLeft, plots[0]->view()->width() - plots[0]->chart()->plotArea().right());
  for (int i = 0; i < kPlots; ++i) {
    const QRectF area = plots[i]->chart()->plotArea();
    if (area != lastAreas[i]) seriesDirty = true;  // other pixels: thin again
    lastAreas[i] = area;
  }
  return true;
}

void ProfilePlotWidget::Private::setTimeAxes(double t0, double t1) {
  syncing = true;  // the axes' rangeChanged must not come back here
  // Ticks at round times (1, 2 or 5 x 10^k s), about ten across the visible span.
  const double step = profile::niceStep(t1 - t0, 10.0);
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  const QString format = QStringLiteral("%.%1f").arg(decimals);
  for (auto& plot : plots) plot->setTimeRange(t0, t1, step, format);
  syncing = false;
}

// Zoom, pan, reset, or one axis changed by the chart itself (rubber band): all four follow.
void ProfilePlotWidget::Private::syncRange(double t0, double t1) {
  if (syncing) return;
  setTimeAxes(t0, t1);
  rebuildSeries();
  emit q->timeRangeChanged(t0, t1);
}

void ProfilePlotWidget::Private::zoomAbout(double t, double factor) {
  const double a = axisX()->min(), b = axisX()->max();
  if (!std::isfinite(t)) t = 0.5 * (a + b);
  double na = t - (t - a) * factor, nb = t + (b - t) * factor;
  const double minSpan = 1e-4;
  if (nb - na < minSpan) return;
  const double span = fullT1 - fullT0;
  if (nb - na > span) {  // zooming out stops at the whole profile
    na = fullT0;
    nb = fullT1;
  }
  syncRange(na, nb);
}

void ProfilePlotWidget::Private::panPixels(double dx) {
  const double w = plots[0]->chart()->plotArea().width();
  if (w <= 0) return;
  const double a = axisX()->min(), b = axisX()->max();
  const double dt = -dx / w * (b - a);
  syncRange(a + dt, b + dt);
}

void ProfilePlotWidget::Private::updateOverlays() {
  const double a = axisX()->min(), b = axisX()->max();
  for (auto& plot : plots) plot->overlay().placeBoundaries(marks.times, a, b);
  plots[0]->overlay().placeLabels(marks.labels, marks.spans, a, b);
  updateCrosshair();
}

void ProfilePlotWidget::Private::updateCrosshair() {
  const double a = axisX()->min(), b = axisX()->max();
  const bool visible = std::isfinite(crossT) && !data.samples.empty() && crossT >= a && crossT <= b;
  for (int i = 0; i < kPlots; ++i) {
    auto& plot = *plots[i];
    if (!visible) {
      plot.overlay().hideCrosshair();
      continue;
    }
    const QRectF area = plot.chart()->plotArea();
    const double x = area.left() + (crossT - a) / (b - a) * area.width();
    const double v = interpolate(i, crossT);
    const QPointF p = plot.chart()->mapToPosition(QPointF(crossT, v), plot.series());
    const auto& st = styles()[i];
    QString text =
        QStringLiteral("%1 = %2 %3")
            .arg(QString::fromLatin1(st.symbol), profile::formatValue(v), QString::fromUtf8(st.unit));
    if (i == kPlots - 1) text.prepend(QStringLiteral("t = %1 s   ").arg(crossT, 0, 'f', 4));
    plot.overlay().showCrosshair(x, p, std::isfinite(v), text);
  }
}

void ProfilePlotWidget::Private::showContextMenu(int plot, QPoint globalPos) {
  QMenu menu(q);
  auto* reset = menu.addAction(tr("Reset zoom"));
  menu.addSeparator();
  menu.addAction(tr("Export this plot as PNG…"));
  auto* svg = menu.addAction(tr("Export this plot as SVG…"));
  auto* all = menu.addAction(tr("Export all four plots…"));
  QAction* chosen = menu.exec(globalPos);
  if (!chosen) return;
  if (chosen == reset) {
    q->resetZoom();
    return;
  }
  const QString base = chosen == all ? QStringLiteral("profile") : QString::fromLatin1(styles()[plot].title);
  const QString suffix = chosen == svg ? QStringLiteral("svg") : QStringLiteral("png");
  const QString name = QFileDialog::getSaveFileName(q, tr("Export plot"), base + QLatin1Char('.') + suffix,
                                                    tr("PNG image (*.png);;SVG drawing (*.svg)"));
  if (!name.isEmpty()) q->exportImage(name, chosen == all ? -1 : plot);
}

ProfilePlotWidget::ProfilePlotWidget(QWidget* parent) : QWidget(parent), d(std::make_unique<Private>()) {
  d->q = this;
  d->build();
  d->applyData(false);
}

ProfilePlotWidget::~ProfilePlotWidget() = default;

void ProfilePlotWidget::setData(const ProfilePlotData& data) {
  d->data = data;
  d->applyData(true);
}

void ProfilePlotWidget::setData(ProfilePlotData&& data) {
  d->data = std::move(data);
  d->applyData(true);
}

const ProfilePlotData& ProfilePlotWidget::data() const { return d->data; }
bool ProfilePlotWidget::isDoorPathMode() const { return d->data.moves.size() > 1; }

QList<QPointF> ProfilePlotWidget::seriesPoints(Quantity quantity) const {
  return d->plots[static_cast<int>(quantity)]->series()->points();
}

QList<QPointF> ProfilePlotWidget::samplePoints(Quantity quantity) const {
  return profile::samplePoints(d->data, static_cast<int>(quantity));
}

std::vector<double> ProfilePlotWidget::boundaryTimes() const { return d->marks.times; }
QStringList ProfilePlotWidget::segmentLabels() const { return d->marks.labels; }
QString ProfilePlotWidget::summaryText() const { return d->summary->text(); }

QPointF ProfilePlotWidget::valueRange(Quantity quantity) const {
  const auto* ay = d->plots[static_cast<int>(quantity)]->axisY();
  return {ay->min(), ay->max()};
}

QPointF ProfilePlotWidget::timeRange() const { return {d->axisX()->min(), d->axisX()->max()}; }
void ProfilePlotWidget::setTimeRange(double t0, double t1) {
  if (t1 > t0) d->syncRange(t0, t1);
}
void ProfilePlotWidget::resetZoom() { d->syncRange(d->fullT0, d->fullT1); }

void ProfilePlotWidget::setCrosshairTime(double t) {
  const bool changed = !(std::isnan(t) && std::isnan(d->crossT)) && t != d->crossT;
  d->crossT = t;
  d->updateCrosshair();
  if (changed) emit crosshairMoved(t);
}

double ProfilePlotWidget::crosshairTime() const { return d->crossT; }

QString ProfilePlotWidget::crosshairReadout() const {
  if (!std::isfinite(d->crossT) || d->data.samples.empty()) return {};
  QStringList parts{QStringLiteral("t = %1 s").arg(d->crossT, 0, 'f', 4)};
  for (int i = 0; i < kPlots; ++i)
    parts << QStringLiteral("%1 = %2 %3")
                 .arg(QString::fromLatin1(styles()[i].symbol),
                      profile::formatValue(d->interpolate(i, d->crossT)),
                      QString::fromUtf8(styles()[i].unit));
  return parts.join(QStringLiteral(", "));
}

void ProfilePlotWidget::appendLiveSamples(Quantity quantity, std::span<const QPointF> samples) {
  // Rare: the executed motion leaves the planned range; the axis grew and the plots re-align.
  if (!d->plots[static_cast<int>(quantity)]->appendLive(samples)) return;
  d->seriesDirty = true;  // a new y scale: the planned line is thinned again
  d->flush();
}

void ProfilePlotWidget::appendLiveSample(Quantity quantity, double t, double value) {
  const QPointF p(t, value);
  appendLiveSamples(quantity, std::span<const QPointF>(&p, 1));
}

void ProfilePlotWidget::clearLiveSeries() {
  for (int i = 0; i < kPlots; ++i) clearLiveSeries(static_cast<Quantity>(i));
}

void ProfilePlotWidget::clearLiveSeries(Quantity quantity) {
  auto& plot = *d->plots[static_cast<int>(quantity)];
  if (plot.live().size() == 0) return;
  plot.clearLive();
  d->seriesDirty = true;
  d->flush();
}

void ProfilePlotWidget::setLiveWindow(double seconds) {
  if (!(seconds > 0.0) || !std::isfinite(seconds)) return;
  for (auto& plot : d->plots) {
    plot->live().setWindow(seconds);
    if (plot->live().size() > 0) plot->liveLine()->replace(plot->live().points());
  }
}

double ProfilePlotWidget::liveWindow() const { return d->plots[0]->live().window(); }
const RollingSeries& ProfilePlotWidget::liveSeries(Quantity quantity) const {
  return d->plots[static_cast<int>(quantity)]->live();
}
QList<QPointF> ProfilePlotWidget::liveSeriesPoints(Quantity quantity) const {
  return d->plots[static_cast<int>(quantity)]->liveLine()->points();
}

bool ProfilePlotWidget::exportImage(const QString& fileName, int quantity) {
  QWidget* source =
      quantity >= 0 && quantity < kPlots ? static_cast<QWidget*>(d->plots[quantity]->view()) : this;
  const bool svg = QFileInfo(fileName).suffix().compare(QStringLiteral("svg"), Qt::CaseInsensitive) == 0;
  if (svg) {
    QSvgGenerator gen;
    gen.setFileName(fileName);
    gen.setSize(source->size());
    gen.setViewBox(QRect(QPoint(0, 0), source->size()));
    gen.setTitle(tr("Pickline profile"));
    QPainter painter;
    if (!painter.begin(&gen)) return false;
    source->render(&painter, QPoint(), QRegion(), QWidget::DrawChildren);
    return painter.end();
  }
  const qreal dpr = 2.0;
  QPixmap pm(source->size() * dpr);
  pm.setDevicePixelRatio(dpr);
  pm.fill(Qt::white);
  source->render(&pm, QPoint(), QRegion(), QWidget::DrawChildren);
  return pm.save(fileName);
}

void ProfilePlotWidget::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  d->flush();
}

}  // namespace pickline::widgets
