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
#include <QSignalBlocker>
#include <QSvgGenerator>
#include <QToolButton>
#include <QVBoxLayout>
#include <QValueAxis>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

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
  ProfilePlotData pinned;  // A of an A/B comparison (empty: none)
  QLabel* summary{nullptr};
  QLabel* readout{nullptr};  // cursors and A/B, under the summary
  QLabel* staleBanner{nullptr};  // an input is invalid: the plots are of the last valid plan
  QString staleReason;
  QToolButton* cursorsButton{nullptr};
  QToolButton* pinButton{nullptr};
  QToolButton* fitButton{nullptr};
  QWidget* header{nullptr};
  bool cursorsOn{false};
  std::array<double, 2> cursorT{0.0, 0.0};
  int draggedCursor{-1};
  double timeCursorT{std::numeric_limits<double>::quiet_NaN()};
  bool fitLimits{false};
  QString caption;
  std::optional<ExecutedMoveReadout> executed;  // the last executed move (app layer measured it)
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
  [[nodiscard]] static double interpolateIn(const std::vector<motion::ProfileState>& s, int q, double t);
  void updateReadout();
  void updateCursors();
  bool grabCursor(int plot, double chartX);
};

void ProfilePlotWidget::Private::build() {
  auto* layout = new QVBoxLayout(q);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(0);

  header = new QWidget(q);
  auto* hv = new QVBoxLayout(header);
  hv->setContentsMargins(8, 4, 8, 0);
  hv->setSpacing(2);
  auto* hl = new QHBoxLayout;
  hl->setContentsMargins(0, 0, 0, 0);
  hv->addLayout(hl);
  summary = new QLabel(header);
  summary->setObjectName(QStringLiteral("profileSummary"));
  summary->setTextFormat(Qt::RichText);
  summary->setTextInteractionFlags(Qt::TextSelectableByMouse);
  // A new summary on every slider step must not re-lay out the widget.
  summary->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
  summary->setFixedHeight(summary->fontMetrics().height() * 3 / 2 + 4);
  hl->addWidget(summary, 1);
  const auto tool = [&](const QString& text, const QString& tip, const char* name) {
    auto* b = new QToolButton(header);
    b->setText(text);
    b->setToolTip(tip);
    b->setObjectName(QString::fromLatin1(name));
    b->setAutoRaise(false);
    hl->addWidget(b);
    return b;
  };
  cursorsButton = tool(tr("Cursors A/B"),
                       tr("Two measurement cursors: drag the lines; the bar below shows Δt, Δv, Δa between them"),
                       "cursorsButton");
  cursorsButton->setCheckable(true);
  QObject::connect(cursorsButton, &QToolButton::toggled, q, [this](bool on) { q->setCursorsEnabled(on); });
  pinButton = tool(tr("Pin as A"),
                   tr("Pin the profile shown (A, grey dashed) and compare the next ones (B) with it"),
                   "pinButton");
  pinButton->setCheckable(true);
  QObject::connect(pinButton, &QToolButton::toggled, q, [this](bool on) {
    if (on && pinned.moves.empty()) q->pinCurrent();
    if (!on && !pinned.moves.empty()) q->clearPinned();
  });
  fitButton = tool(tr("y: fit limits"),
                   tr("Checked: the y axes show the limits (F, ±a_max, ±J_max, L) too; unchecked: fitted to the "
                      "curves, a limit off the scale is named in the plot's corner"),
                   "fitLimitsButton");
  fitButton->setCheckable(true);
  QObject::connect(fitButton, &QToolButton::toggled, q, [this](bool on) { q->setFitToLimits(on); });
  auto* reset = tool(tr("Reset zoom"), tr("Show the whole profile (double-click a plot, or press 0)"), "resetZoom");
  QObject::connect(reset, &QToolButton::clicked, q, [this] { q->resetZoom(); });
  readout = new QLabel(header);
  readout->setObjectName(QStringLiteral("plotReadout"));
  readout->setTextFormat(Qt::RichText);
  readout->setTextInteractionFlags(Qt::TextSelectableByMouse);
  readout->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
  readout->setFixedHeight(readout->fontMetrics().height() + 4);
  readout->hide();
  hv->addWidget(readout);
  staleBanner = new QLabel(header);
  staleBanner->setObjectName(QStringLiteral("staleBanner"));
  staleBanner->setWordWrap(true);
  staleBanner->setStyleSheet(QStringLiteral(
      "QLabel { color: #805000; background: #fff0c8; border: 1px solid #d09020; border-radius: 3px; padding: 3px; }"));
  staleBanner->hide();
  hv->addWidget(staleBanner);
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
    view->onCursorGrab = [this, i](double x) { return grabCursor(i, x); };
    view->onCursorDrag = [this](double t) {
      if (draggedCursor < 0) return;
      cursorT[static_cast<std::size_t>(draggedCursor)] = std::clamp(t, axisX()->min(), axisX()->max());
      updateCursors();
      emit q->cursorsChanged();
    };
    view->onCursorRelease = [this] { draggedCursor = -1; };
    view->onLayout = [this, i] {
      plots[i]->applyYRange();  // the number of y ticks follows the plot's height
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

double ProfilePlotWidget::Private::interpolateIn(const std::vector<motion::ProfileState>& s, int qi, double t) {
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

double ProfilePlotWidget::Private::interpolate(int qi, double t) const { return interpolateIn(data.samples, qi, t); }

bool ProfilePlotWidget::Private::grabCursor(int plot, double chartX) {
  if (!cursorsOn) return false;
  const QRectF area = plots[static_cast<std::size_t>(plot)]->chart()->plotArea();
  const double a = axisX()->min(), b = axisX()->max();
  if (!(b > a) || area.width() <= 0) return false;
  int best = -1;
  double bestDist = 6.0;  // px
  for (int k = 0; k < 2; ++k) {
    const double x = area.left() + (cursorT[static_cast<std::size_t>(k)] - a) / (b - a) * area.width();
    if (std::abs(x - chartX) <= bestDist) {
      bestDist = std::abs(x - chartX);
      best = k;
    }
  }
  draggedCursor = best;
  return best >= 0;
}

void ProfilePlotWidget::Private::updateCursors() {
  const double a = axisX()->min(), b = axisX()->max();
  for (int i = 0; i < kPlots; ++i)
    for (int k = 0; k < 2; ++k)
      plots[i]->overlay().placeCursor(k, cursorsOn ? cursorT[static_cast<std::size_t>(k)]
                                                   : std::numeric_limits<double>::quiet_NaN(),
                                      a, b, i == 0);
  updateReadout();
}

void ProfilePlotWidget::Private::updateReadout() {
  QStringList parts;
  const QString c = q->cursorReadout();
  if (!c.isEmpty()) parts << c;
  const QString p = q->pinnedReadout();
  if (!p.isEmpty()) parts << p;
  const QString e = q->executedReadout();
  if (!e.isEmpty()) parts << e;
  const QString html = parts.join(QStringLiteral(" &nbsp;&nbsp;|&nbsp;&nbsp; "));
  if (readout->text() != html) readout->setText(html);
  readout->setVisible(!html.isEmpty());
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

  if (!pinned.samples.empty()) {
    t0 = std::min(t0, pinned.samples.front().t);
    t1 = std::max(t1, pinned.samples.back().t);
  }

  // y ranges: the samples, planned and pinned (one pass over each for all four plots), and the
  // limits (shown by the axes only when fitLimits).
  std::array<double, kPlots> dataMin{}, dataMax{};
  std::vector<const std::vector<motion::ProfileState>*> sets{&data.samples, &pinned.samples};
  std::vector<const std::vector<motion::ProfileState>*> extra;  // tracking mode: y, z
  for (std::size_t k = 1; k < data.axes.size(); ++k) {
    sets.push_back(&data.axes[k].samples);
    extra.push_back(&data.axes[k].samples);
  }
  for (const std::vector<motion::ProfileState>* set : sets)
    for (const auto& s : *set)
      for (int i = 0; i < kPlots; ++i) {
        const double v = valueOf(s, i);
        dataMin[i] = std::min(dataMin[i], v);
        dataMax[i] = std::max(dataMax[i], v);
      }
  for (int i = 0; i < kPlots; ++i) {
    auto& plot = *plots[i];
    plot.setSamples(&data.samples);
    plot.setExtraSamples(extra);
    plot.setPinnedSamples(pinned.samples.empty() ? nullptr : &pinned.samples);
    const auto [up, lo] = profile::limitLines(data, i);
    plot.setLimits(up, lo);
    double lmin = 0.0, lmax = 0.0;
    for (const auto& p : up) lmax = std::max(lmax, p.y());
    for (const auto& p : lo) lmin = std::min(lmin, p.y());
    plot.setExtent(dataMin[i], dataMax[i]);
    plot.setLimitExtent(lmin, lmax);
    plot.setFitToLimits(fitLimits);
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
  // Tracking mode has no level move to segment: the plots get the bar's room.
  if (segBar->isHidden() != !data.axes.empty()) segBar->setHidden(!data.axes.empty());
  // A/B pinning compares S-curve moves; a tracking profile has none.
  pinButton->setEnabled(data.axes.empty() || !pinned.moves.empty());
  pinButton->setToolTip(data.axes.empty() ? tr("Pin the profile shown (A, grey dashed) and compare the next ones (B) with it")
                                          : tr("Pinning takes S-curve and door-path profiles, not the tracking pick"));
  const QString html = profile::summaryHtml(data);
  if (summary->text() != html) summary->setText(html);
  flush();
  updateReadout();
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
  for (auto& plot : plots) {
    plot->overlay().placeBoundaries(marks.times, a, b);
    plot->placeYAxis();
    plot->overlay().placeTimeCursor(timeCursorT, a, b);
  }
  plots[0]->overlay().placeLabels(marks.labels, marks.spans, a, b);
  plots[kPlots - 1]->overlay().placeTimeTitle(tr("t [s]"));
  updateCrosshair();
  updateCursors();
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

bool ProfilePlotWidget::isTrackingMode() const { return !d->data.axes.empty(); }

QList<QPointF> ProfilePlotWidget::axisSeriesPoints(Quantity quantity, int axis) const {
  const auto& plot = *d->plots[static_cast<int>(quantity)];
  if (axis == 0) return plot.series()->points();
  const auto* line = axis > 0 ? plot.extraLine(static_cast<std::size_t>(axis - 1)) : nullptr;
  return line && axis < static_cast<int>(d->data.axes.size()) ? line->points() : QList<QPointF>{};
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

void ProfilePlotWidget::setFitToLimits(bool on) {
  if (d->fitLimits == on) return;
  d->fitLimits = on;
  {
    QSignalBlocker b(d->fitButton);
    d->fitButton->setChecked(on);
  }
  for (auto& plot : d->plots) {
    plot->setFitToLimits(on);
    plot->applyYRange();
  }
  d->seriesDirty = true;
  d->flush();
}

bool ProfilePlotWidget::fitToLimits() const { return d->fitLimits; }

QStringList ProfilePlotWidget::yTickLabels(Quantity quantity) const {
  return d->plots[static_cast<int>(quantity)]->yTickLabels();
}

QString ProfilePlotWidget::limitNote(Quantity quantity) const {
  return d->plots[static_cast<int>(quantity)]->limitNote();
}

void ProfilePlotWidget::setCursorsEnabled(bool on) {
  if (on == d->cursorsOn) return;
  d->cursorsOn = on;
  {
    QSignalBlocker b(d->cursorsButton);
    d->cursorsButton->setChecked(on);
  }
  if (on) {
    const double a = d->axisX()->min(), b = d->axisX()->max();
    for (std::size_t k = 0; k < 2; ++k)
      if (!(d->cursorT[k] >= a && d->cursorT[k] <= b) || d->cursorT[0] == d->cursorT[1])
        d->cursorT = {a + (b - a) / 3.0, a + 2.0 * (b - a) / 3.0};
  }
  d->updateCursors();
  emit cursorsChanged();
}

bool ProfilePlotWidget::cursorsEnabled() const { return d->cursorsOn; }

void ProfilePlotWidget::setCursorTimes(double tA, double tB) {
  if (!std::isfinite(tA) || !std::isfinite(tB)) return;
  d->cursorT = {tA, tB};
  d->updateCursors();
  emit cursorsChanged();
}

QPointF ProfilePlotWidget::cursorTimes() const { return {d->cursorT[0], d->cursorT[1]}; }

double ProfilePlotWidget::valueAt(Quantity quantity, double t) const {
  return d->interpolate(static_cast<int>(quantity), t);
}

QString ProfilePlotWidget::cursorReadout() const {
  if (!d->cursorsOn || d->data.samples.empty()) return {};
  const double ta = d->cursorT[0], tb = d->cursorT[1];
  QStringList parts;
  parts << QStringLiteral("<b style='color:%1'>A</b> %2 s").arg(profile::kCursorColors[0].name()).arg(ta, 0, 'f', 4)
        << QStringLiteral("<b style='color:%1'>B</b> %2 s").arg(profile::kCursorColors[1].name()).arg(tb, 0, 'f', 4)
        << QStringLiteral("Δt = %1 s").arg(tb - ta, 0, 'f', 4);
  // Δa and Δv first: what the users read most.
  for (int i : {2, 1, 3, 0}) {
    const double dv = d->interpolate(i, tb) - d->interpolate(i, ta);
    parts << QStringLiteral("Δ%1 = %2 %3")
                 .arg(QString::fromLatin1(styles()[i].symbol), profile::formatValue(dv), QString::fromUtf8(styles()[i].unit));
  }
  return parts.join(QStringLiteral(" &nbsp; "));
}

void ProfilePlotWidget::pinCurrent() {
  if (d->data.moves.empty()) return;
  d->pinned = d->data;
  {
    QSignalBlocker b(d->pinButton);
    d->pinButton->setChecked(true);
    d->pinButton->setText(tr("Unpin A"));
  }
  d->applyData(true);
  emit pinnedChanged(true);
}

void ProfilePlotWidget::clearPinned() {
  if (d->pinned.moves.empty()) return;
  d->pinned = ProfilePlotData{};
  {
    QSignalBlocker b(d->pinButton);
    d->pinButton->setChecked(false);
    d->pinButton->setText(tr("Pin as A"));
  }
  for (auto& plot : d->plots) plot->setPinnedSamples(nullptr);
  d->applyData(true);
  emit pinnedChanged(false);
}

bool ProfilePlotWidget::hasPinned() const { return !d->pinned.moves.empty(); }
const ProfilePlotData& ProfilePlotWidget::pinnedData() const { return d->pinned; }

QList<QPointF> ProfilePlotWidget::pinnedSeriesPoints(Quantity quantity) const {
  return d->plots[static_cast<int>(quantity)]->pinnedLine()->points();
}

QString ProfilePlotWidget::pinnedReadout() const {
  if (d->pinned.moves.empty()) return {};
  const auto describe = [](const ProfilePlotData& data) {
    double vPeak = 0.0;
    for (const auto& s : data.samples) vPeak = std::max(vPeak, std::abs(s.v));
    return QStringLiteral("T = %1 s, v<sub>peak</sub> = %2 mm/s")
        .arg(profile::totalDuration(data), 0, 'f', 4)
        .arg(vPeak, 0, 'f', 1);
  };
  const double dT = profile::totalDuration(d->data) - profile::totalDuration(d->pinned);
  return tr("<span style='color:#777'>A (pinned, dashed): %1</span> &nbsp; B (now): %2 &nbsp; <b>ΔT = %3 s</b>")
      .arg(describe(d->pinned), describe(d->data))
      .arg(dT, 0, 'f', 4);
}

void ProfilePlotWidget::setExecutedMove(const ExecutedMoveReadout& move) {
  d->executed = move;
  d->updateReadout();
}

void ProfilePlotWidget::clearExecutedMove() {
  if (!d->executed) return;
  d->executed.reset();
  d->updateReadout();
}

bool ProfilePlotWidget::hasExecutedMove() const { return d->executed.has_value(); }

QString ProfilePlotWidget::executedReadout() const {
  if (!d->executed) return {};
  const ExecutedMoveReadout& e = *d->executed;
  const double dT = e.measuredDuration - e.plannedDuration;
  const double dV = e.measuredPeak - e.plannedPeak;
  const QString color = std::abs(dT) < 0.002 ? QStringLiteral("#1e8c3a") : QStringLiteral("#8e44ad");
  return tr("<span style='color:%1'>Executed %2: T = %3 s (planned %4 s), <b>ΔT = %5 ms</b>; v<sub>peak</sub> = %6 mm/s "
            "(planned %7), <b>Δv = %8 mm/s</b> (executed − planned)</span>")
      .arg(color, e.label.toHtmlEscaped())
      .arg(e.measuredDuration, 0, 'f', 4)
      .arg(e.plannedDuration, 0, 'f', 4)
      .arg(QStringLiteral("%1%2").arg(dT >= 0.0 ? QStringLiteral("+") : QString()).arg(1e3 * dT, 0, 'f', 1))
      .arg(e.measuredPeak, 0, 'f', 1)
      .arg(e.plannedPeak, 0, 'f', 1)
      .arg(QStringLiteral("%1%2").arg(dV >= 0.0 ? QStringLiteral("+") : QString()).arg(dV, 0, 'f', 1));
}

void ProfilePlotWidget::setTimeCursor(double t) {
  d->timeCursorT = t;
  const double a = d->axisX()->min(), b = d->axisX()->max();
  for (auto& plot : d->plots) plot->overlay().placeTimeCursor(t, a, b);
}

double ProfilePlotWidget::timeCursor() const { return d->timeCursorT; }

void ProfilePlotWidget::setStale(const QString& reason) {
  if (reason == d->staleReason) return;
  d->staleReason = reason;
  d->staleBanner->setText(tr("STALE — the plots show the last valid plan. %1").arg(reason));
  d->staleBanner->setVisible(!reason.isEmpty());
  // Greyed plot areas as well: a glance at any plot tells that it is not of the panel's values.
  for (auto& plot : d->plots) {
    plot->chart()->setPlotAreaBackgroundBrush(reason.isEmpty() ? QBrush(Qt::white) : QBrush(QColor(0xf1, 0xec, 0xe0)));
    plot->chart()->setPlotAreaBackgroundVisible(!reason.isEmpty());
  }
}

QString ProfilePlotWidget::staleReason() const { return d->staleReason; }

void ProfilePlotWidget::setExportCaption(const QString& text) { d->caption = text; }

QString ProfilePlotWidget::exportCaption() const {
  const QString moves = profile::captionText(d->data);
  return d->caption.isEmpty() ? moves : d->caption + QLatin1Char('\n') + moves;
}

bool ProfilePlotWidget::exportImage(const QString& fileName, int quantity) {
  // What is exported: the plot(s) (and the segmentation bar with all four) under a caption with
  // the parameters; the header with its buttons stays on screen.
  std::vector<QWidget*> parts;
  if (quantity >= 0 && quantity < kPlots) {
    parts.push_back(d->plots[quantity]->view());
  } else {
    if (!d->segBar->isHidden()) parts.push_back(d->segBar);
    for (auto& plot : d->plots) parts.push_back(plot->view());
  }
  const QString text = exportCaption();
  QFont captionFont = font();
  captionFont.setPointSizeF(captionFont.pointSizeF() * 0.9);
  const QFontMetrics fm(captionFont);
  int width = 0, plotsHeight = 0;
  for (auto* w : parts) {
    width = std::max(width, w->width());
    plotsHeight += w->height();
  }
  const QRect textRect = fm.boundingRect(QRect(0, 0, width - 16, 10000), Qt::TextWordWrap, text);
  const int top = textRect.height() + 12;
  const QSize size(width, top + plotsHeight);
  const auto paint = [&](QPainter& painter) {
    painter.fillRect(QRect(QPoint(0, 0), size), Qt::white);
    painter.setFont(captionFont);
    painter.setPen(QColor(0x20, 0x20, 0x20));
    painter.drawText(QRect(8, 6, width - 16, textRect.height()), Qt::TextWordWrap, text);
    int y = top;
    for (auto* w : parts) {
      w->render(&painter, QPoint(0, y), QRegion(), QWidget::DrawChildren);
      y += w->height();
    }
  };
  const bool svg = QFileInfo(fileName).suffix().compare(QStringLiteral("svg"), Qt::CaseInsensitive) == 0;
  if (svg) {
    QSvgGenerator gen;
    gen.setFileName(fileName);
    gen.setSize(size);
    gen.setViewBox(QRect(QPoint(0, 0), size));
    gen.setTitle(tr("Pickline profile"));
    gen.setDescription(text);
    QPainter painter;
    if (!painter.begin(&gen)) return false;
    paint(painter);
    return painter.end();
  }
  const qreal dpr = 2.0;
  QImage img(size * dpr, QImage::Format_ARGB32_Premultiplied);
  img.setDevicePixelRatio(dpr);
  {
    QPainter painter(&img);
    paint(painter);
  }
  img.setText(QStringLiteral("Description"), text);
  return img.save(fileName);
}

void ProfilePlotWidget::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  d->flush();
}

}  // namespace pickline::widgets
