#include "pickline/widgets/ProfilePlotWidget.h"

#include <QApplication>
#include <QBrush>
#include <QChart>
#include <QChartView>
#include <QContextMenuEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QGraphicsLayout>
#include <QGraphicsLineItem>
#include <QGraphicsRectItem>
#include <QGraphicsSimpleTextItem>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineSeries>
#include <QMenu>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QSvgGenerator>
#include <QToolButton>
#include <QValueAxis>
#include <QVBoxLayout>
#include <QWheelEvent>

#include <algorithm>
#include <functional>
#include <array>
#include <cmath>
#include <limits>

namespace pickline::widgets {

namespace {

constexpr int kPlots = 4;
constexpr int kTopLabelRoom = 26;     // px above the jerk plot for the t1..t7 labels
constexpr double kLeftMargin = 84.0;  // x of the plot areas in the segmentation bar's drawing
constexpr double kRightMargin = 16.0;

struct PlotStyle {
  const char* title;
  const char* symbol;
  const char* unit;
  QColor color;
};

const std::array<PlotStyle, kPlots>& styles() {
  static const std::array<PlotStyle, kPlots> s{{
      {"jerk", "j", "mm/s³", QColor(0x7b, 0x32, 0x94)},
      {"acceleration", "a", "mm/s²", QColor(0xe6, 0x61, 0x01)},
      {"velocity", "v", "mm/s", QColor(0x1f, 0x78, 0xb4)},
      {"position", "s", "mm", QColor(0x2c, 0x8c, 0x2c)},
  }};
  return s;
}

double valueOf(const motion::ProfileState& s, int q) {
  switch (q) {
    case 0: return s.j;
    case 1: return s.a;
    case 2: return s.v;
    default: return s.s;
  }
}

QString formatValue(double v) {
  const double a = std::abs(v);
  if (a >= 1000.0) return QString::number(v, 'f', 0);
  if (a >= 10.0) return QString::number(v, 'f', 1);
  return QString::number(v, 'f', 3);
}

const QColor kLimitColor(0xd6, 0x27, 0x28);
const QColor kBoundaryColor(0x70, 0x70, 0x70);
const QColor kCrosshairColor(0x20, 0x20, 0x20);

}  // namespace

//! One of the four plots: zoom with the wheel, rubber band or keys, pan with the middle button
//! or Shift+drag, reset with a double-click, crosshair on hover, context menu for export.
class PlotView : public QChartView {
 public:
  PlotView(QChart* chart, QWidget* parent) : QChartView(chart, parent) {
    setRubberBand(QChartView::HorizontalRubberBand);
    setRenderHint(QPainter::Antialiasing, true);
    setMouseTracking(true);
    setFrameShape(QFrame::NoFrame);
    setMinimumHeight(110);
  }
  std::function<void(double)> onHover;           // time [s], NaN on leave
  std::function<void(double, double)> onZoom;    // zoom about time [s] by factor
  std::function<void(double)> onPanPixels;       // dx [px]
  std::function<void()> onReset;
  std::function<void(QPoint)> onContextMenu;
  std::function<void()> onLayout;
  bool first{false};

  //! Margins before alignment: room for the t1..t7 labels above the top plot.
  [[nodiscard]] QMargins baseMargins() const { return {2, first ? kTopLabelRoom : 2, 14, 2}; }

 protected:
  void resizeEvent(QResizeEvent* e) override {
    QChartView::resizeEvent(e);
    if (onLayout) onLayout();
  }
  void mouseMoveEvent(QMouseEvent* e) override {
    if (m_panning) {
      const double dx = e->position().x() - m_lastPan.x();
      m_lastPan = e->position();
      if (onPanPixels) onPanPixels(dx);
      e->accept();
      return;
    }
    if (onHover) {
      const QPointF scenePos = mapToScene(e->position().toPoint());
      const QPointF chartPos = chart()->mapFromScene(scenePos);
      if (chart()->plotArea().adjusted(0, -4, 0, 4).contains(chartPos))
        onHover(chart()->mapToValue(chartPos).x());
      else
        onHover(std::numeric_limits<double>::quiet_NaN());
    }
    QChartView::mouseMoveEvent(e);
  }
  void leaveEvent(QEvent* e) override {
    if (onHover) onHover(std::numeric_limits<double>::quiet_NaN());
    QChartView::leaveEvent(e);
  }
  void mousePressEvent(QMouseEvent* e) override {
    if (e->button() == Qt::MiddleButton ||
        (e->button() == Qt::LeftButton && (e->modifiers() & Qt::ShiftModifier))) {
      m_panning = true;
      m_lastPan = e->position();
      setCursor(Qt::ClosedHandCursor);
      e->accept();
      return;
    }
    if (e->button() == Qt::RightButton) {  // the context menu, not QChartView's zoom-out
      e->accept();
      return;
    }
    QChartView::mousePressEvent(e);
  }
  void mouseReleaseEvent(QMouseEvent* e) override {
    if (m_panning) {
      m_panning = false;
      unsetCursor();
      e->accept();
      return;
    }
    if (e->button() == Qt::RightButton) {
      e->accept();
      return;
    }
    QChartView::mouseReleaseEvent(e);
  }
  void mouseDoubleClickEvent(QMouseEvent* e) override {
    if (e->button() == Qt::LeftButton && onReset) onReset();
    e->accept();
  }
  void wheelEvent(QWheelEvent* e) override {
    const QPointF chartPos = chart()->mapFromScene(mapToScene(e->position().toPoint()));
    const double t = chart()->mapToValue(chartPos).x();
    const double steps = e->angleDelta().y() / 120.0;
    if (onZoom && steps != 0.0) onZoom(t, std::pow(0.8, steps));
    e->accept();
  }
  void contextMenuEvent(QContextMenuEvent* e) override {
    if (onContextMenu) onContextMenu(e->globalPos());
    e->accept();
  }
  void keyPressEvent(QKeyEvent* e) override {
    switch (e->key()) {
      case Qt::Key_Plus:
      case Qt::Key_Equal:
        if (onZoom) onZoom(std::numeric_limits<double>::quiet_NaN(), 0.8);
        return;
      case Qt::Key_Minus:
        if (onZoom) onZoom(std::numeric_limits<double>::quiet_NaN(), 1.25);
        return;
      case Qt::Key_Left:
        if (onPanPixels) onPanPixels(40.0);
        return;
      case Qt::Key_Right:
        if (onPanPixels) onPanPixels(-40.0);
        return;
      case Qt::Key_0:
      case Qt::Key_Home:
        if (onReset) onReset();
        return;
      default:
        QChartView::keyPressEvent(e);
    }
  }

 private:
  bool m_panning{false};
  QPointF m_lastPan;
};

//! Above the plots: where L falls among R1, R2, R3 (the paper's parts I, II, III).
class SegmentationBar : public QWidget {
 public:
  explicit SegmentationBar(QWidget* parent) : QWidget(parent) {
    setMinimumHeight(38);
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
  }
  void setProfile(const motion::ScurveProfile* p) {
    m_valid = p != nullptr;
    if (p) m_profile = *p;
    update();
  }
  QSize sizeHint() const override { return {400, 38}; }
  void setPlotSpan(double left, double right) {
    m_left = left;
    m_right = right;
    update();
  }

 protected:
  void paintEvent(QPaintEvent*) override {
    if (!m_valid) return;
    QPainter p(this);
    p.setRenderHint(QPainter::Antialiasing);
    const auto& sg = m_profile.segmentation;
    const double L = m_profile.input.distance;
    const double maxD = std::max({sg.R3 * 1.15, L * 1.08, 1e-9});
    const QRectF bar(m_left, 8, std::max(10.0, width() - m_left - m_right), 12);
    const auto xOf = [&](double dist) { return bar.left() + bar.width() * std::clamp(dist / maxD, 0.0, 1.0); };
    struct Band {
      double from, to;
      QColor color;
      const char* name;
    };
    const std::array<Band, 4> bands{{{0.0, sg.R1, QColor(0xfd, 0xe0, 0xc0), "I"},
                                     {sg.R1, sg.R2, QColor(0xf0, 0xe6, 0xa0), "I-II"},
                                     {sg.R2, sg.R3, QColor(0xc8, 0xe6, 0xc0), "II"},
                                     {sg.R3, maxD, QColor(0xc0, 0xd8, 0xf0), "III"}}};
    QFont f = font();
    f.setPointSizeF(f.pointSizeF() * 0.85);
    p.setFont(f);
    for (const auto& b : bands) {
      if (b.to <= b.from) continue;
      const QRectF r(QPointF(xOf(b.from), bar.top()), QPointF(xOf(b.to), bar.bottom()));
      p.fillRect(r, b.color);
      if (r.width() > 24) {
        p.setPen(QColor(0x40, 0x40, 0x40));
        p.drawText(r, Qt::AlignCenter, QString::fromLatin1(b.name));
      }
    }
    p.setPen(QPen(QColor(0x90, 0x90, 0x90), 1));
    p.setBrush(Qt::NoBrush);
    p.drawRect(bar);
    const std::array<std::pair<double, const char*>, 3> marks{{{sg.R1, "R1"}, {sg.R2, "R2"}, {sg.R3, "R3"}}};
    double lastX = -1e9;
    for (const auto& [dist, name] : marks) {
      const double x = xOf(dist);
      p.setPen(QPen(QColor(0x50, 0x50, 0x50), 1));
      p.drawLine(QPointF(x, bar.top() - 2), QPointF(x, bar.bottom() + 3));
      const QString text = QStringLiteral("%1 %2").arg(QString::fromLatin1(name)).arg(dist, 0, 'f', 1);
      const double w = p.fontMetrics().horizontalAdvance(text);
      double tx = std::max(x - w / 2, lastX + 4);
      p.drawText(QPointF(tx, bar.bottom() + 15), text);
      lastX = tx + w;
    }
    // L, the move's distance, as a triangle marker.
    const double xl = xOf(L);
    QPainterPath tri;
    tri.moveTo(xl, bar.top() + 1);
    tri.lineTo(xl - 6, bar.top() - 5);
    tri.lineTo(xl + 6, bar.top() - 5);
    tri.closeSubpath();
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(0x20, 0x20, 0x20));
    p.drawPath(tri);
    p.setPen(QPen(QColor(0x20, 0x20, 0x20), 2));
    p.drawLine(QPointF(xl, bar.top()), QPointF(xl, bar.bottom()));
    QFont bf = p.font();
    bf.setBold(true);
    p.setFont(bf);
    const QString lText = QStringLiteral("L");
    const double lw = p.fontMetrics().horizontalAdvance(lText);
    p.drawText(QPointF(xl + 8 + lw > width() ? xl - 8 - lw : xl + 8, bar.top() - 0.5), lText);
    p.setFont(f);
    p.setPen(QColor(0x20, 0x20, 0x20));
    p.drawText(QRectF(0, bar.top() - 4, m_left - 6, 20), Qt::AlignRight | Qt::AlignVCenter, QStringLiteral("parts"));
  }

 private:
  motion::ScurveProfile m_profile;
  bool m_valid{false};
  double m_left{kLeftMargin};
  double m_right{kRightMargin};
};

struct ProfilePlotWidget::Private {
  ProfilePlotWidget* q{nullptr};
  ProfilePlotData data;
  QLabel* summary{nullptr};
  SegmentationBar* segBar{nullptr};
  std::array<QChart*, kPlots> charts{};
  std::array<PlotView*, kPlots> views{};
  std::array<QLineSeries*, kPlots> series{};
  std::array<QLineSeries*, kPlots> limitUpper{};
  std::array<QLineSeries*, kPlots> limitLower{};
  std::array<QValueAxis*, kPlots> axisX{};
  std::array<QValueAxis*, kPlots> axisY{};
  // Overlays in each chart's scene: boundary lines, crosshair line, marker and value box.
  std::array<std::vector<QGraphicsLineItem*>, kPlots> boundaryLines;
  std::vector<QGraphicsSimpleTextItem*> boundaryLabels;  // on the top plot only
  std::array<QGraphicsLineItem*, kPlots> crossLine{};
  std::array<QGraphicsEllipseItem*, kPlots> crossDot{};
  std::array<QGraphicsRectItem*, kPlots> crossBox{};
  std::array<QGraphicsSimpleTextItem*, kPlots> crossText{};
  std::vector<double> boundaries;  // times [s] of the dashed lines
  std::vector<std::pair<double, double>> labelSpans;  // label i centered over [a, b]
  QStringList labels;
  double crossT{std::numeric_limits<double>::quiet_NaN()};
  double fullT0{0.0}, fullT1{1.0};
  bool syncing{false};

  void build();
  void rebuildSeries();
  std::array<QList<QPointF>, kPlots> fullPoints;  // every sample (jerk with its steps)
  bool alignPlotAreas();
  void scheduleAlign();
  bool alignPending{false};
  QList<double> alignKey;
  void applyData(bool keepZoom);
  void syncRange(double t0, double t1);
  void zoomAbout(double t, double factor);
  void panPixels(double dx);
  void updateOverlays();
  void updateCrosshair();
  void showContextMenu(int plot, QPoint globalPos);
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

  segBar = new SegmentationBar(q);
  segBar->setToolTip(tr("Displacement segmentation of the level move: parts I, II, III by R1, R2, R3 "
                        "(the paper's Figures 4 and 5); the marker is L"));
  layout->addWidget(segBar);

  for (int i = 0; i < kPlots; ++i) {
    auto* chart = new QChart();
    chart->legend()->hide();
    chart->setAnimationOptions(QChart::NoAnimation);
    chart->setBackgroundRoundness(0);
    chart->setMargins(QMargins(0, 0, 0, 0));
    chart->layout()->setContentsMargins(0, 0, 0, 0);
    chart->setBackgroundBrush(Qt::white);
    chart->setPlotAreaBackgroundBrush(QColor(0xfb, 0xfb, 0xfb));
    chart->setPlotAreaBackgroundVisible(true);

    const auto& st = styles()[i];
    auto* s = new QLineSeries();
    s->setPen(QPen(st.color, 2.0));
    auto* up = new QLineSeries();
    auto* lo = new QLineSeries();
    QPen dash(kLimitColor, 1.2, Qt::DashLine);
    up->setPen(dash);
    lo->setPen(dash);
    chart->addSeries(up);
    chart->addSeries(lo);
    chart->addSeries(s);

    auto* ax = new QValueAxis();
    auto* ay = new QValueAxis();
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
    ax->setLabelsVisible(i == kPlots - 1);
    if (i == kPlots - 1) {
      ax->setTitleText(tr("time t [s]"));
      ax->setTitleFont(tf);
    }
    chart->addAxis(ax, Qt::AlignBottom);
    chart->addAxis(ay, Qt::AlignLeft);
    for (auto* ser : {up, lo, s}) {
      ser->attachAxis(ax);
      ser->attachAxis(ay);
    }

    auto* view = new PlotView(chart, q);
    view->first = i == 0;
    view->setToolTip(tr("%1: wheel or drag to zoom time, Shift+drag or middle button to pan, "
                        "double-click to reset, right-click to export")
                         .arg(tr(st.title)));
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

    QObject::connect(ax, &QValueAxis::rangeChanged, q, [this](qreal a, qreal b) { syncRange(a, b); });
    QObject::connect(chart, &QChart::plotAreaChanged, q, [this](const QRectF&) { updateOverlays(); });

    auto* line = new QGraphicsLineItem(chart);
    line->setPen(QPen(kCrosshairColor, 1, Qt::SolidLine));
    line->setZValue(20);
    auto* dot = new QGraphicsEllipseItem(-4, -4, 8, 8, chart);
    dot->setBrush(st.color);
    dot->setPen(QPen(Qt::white, 1.5));
    dot->setZValue(21);
    auto* box = new QGraphicsRectItem(chart);
    box->setBrush(QColor(255, 255, 255, 230));
    box->setPen(QPen(QColor(0xa0, 0xa0, 0xa0), 1));
    box->setZValue(22);
    auto* text = new QGraphicsSimpleTextItem(box);
    text->setBrush(QColor(0x20, 0x20, 0x20));
    for (QGraphicsItem* it : std::initializer_list<QGraphicsItem*>{line, dot, box}) it->hide();

    charts[i] = chart;
    views[i] = view;
    series[i] = s;
    limitUpper[i] = up;
    limitLower[i] = lo;
    axisX[i] = ax;
    axisY[i] = ay;
    crossLine[i] = line;
    crossDot[i] = dot;
    crossBox[i] = box;
    crossText[i] = text;
  }
}

double ProfilePlotWidget::Private::interpolate(int qi, double t) const {
  const auto& s = data.samples;
  if (s.empty() || !std::isfinite(t)) return std::numeric_limits<double>::quiet_NaN();
  if (t <= s.front().t) return valueOf(s.front(), qi);
  if (t >= s.back().t) return valueOf(s.back(), qi);
  auto it = std::lower_bound(s.begin(), s.end(), t, [](const motion::ProfileState& a, double x) { return a.t < x; });
  const auto& b = *it;
  const auto& a = *(it - 1);
  if (qi == 0) return t - a.t < b.t - t ? a.j : b.j;  // jerk is piecewise constant: no ramps
  const double u = b.t > a.t ? (t - a.t) / (b.t - a.t) : 0.0;
  return valueOf(a, qi) + u * (valueOf(b, qi) - valueOf(a, qi));
}

void ProfilePlotWidget::Private::applyData(bool keepZoom) {
  const auto& samples = data.samples;
  // Main series: jerk drawn as steps (it is piecewise constant), the others as polylines.
  for (int i = 0; i < kPlots; ++i) {
    QList<QPointF> pts;
    pts.reserve(static_cast<qsizetype>(samples.size()) * (i == 0 ? 2 : 1));
    for (std::size_t k = 0; k < samples.size(); ++k) {
      if (i == 0 && k > 0 && samples[k].j != samples[k - 1].j)
        pts.append(QPointF(samples[k].t, samples[k - 1].j));
      pts.append(QPointF(samples[k].t, valueOf(samples[k], i)));
    }
    fullPoints[i] = std::move(pts);
  }

  // Time span, boundaries and labels.
  double t0 = 0.0, t1 = 0.0;
  boundaries.clear();
  labelSpans.clear();
  labels.clear();
  const bool door = data.moves.size() > 1;
  for (const auto& m : data.moves) {
    t1 = std::max(t1, m.timeOffset + m.profile.duration);
    double t = m.timeOffset;
    for (int k = 0; k < 7; ++k) {
      const double dt = m.profile.durations[k];
      if (dt <= 0.0) continue;
      if (!door) {
        labelSpans.emplace_back(t, t + dt);
        labels << QStringLiteral("t%1").arg(k + 1);
      }
      t += dt;
      if (k < 6 || door) boundaries.push_back(t);
    }
    if (door) {
      labelSpans.emplace_back(m.timeOffset, m.timeOffset + m.profile.duration);
      labels << QString::fromStdString(m.label);
    }
  }
  if (!samples.empty()) {
    t0 = std::min(t0, samples.front().t);
    t1 = std::max(t1, samples.back().t);
  }
  if (t1 <= t0) t1 = t0 + 1e-3;

  // Limits as dashed lines; in door-path mode a step per move.
  for (int i = 0; i < kPlots; ++i) {
    QList<QPointF> up, lo;
    for (const auto& m : data.moves) {
      const auto& lim = m.profile.input.limits;
      const double a = m.timeOffset, b = m.timeOffset + m.profile.duration;
      double hi = 0.0;
      bool twoSided = true;
      switch (i) {
        case 0: hi = lim.max_jerk; break;
        case 1: hi = lim.max_acceleration; break;
        case 2: hi = lim.max_velocity; twoSided = false; break;
        default: hi = m.positionOffset + m.profile.input.distance; twoSided = false; break;
      }
      up << QPointF(a, hi) << QPointF(b, hi);
      if (twoSided) lo << QPointF(a, -hi) << QPointF(b, -hi);
    }
    limitUpper[i]->replace(up);
    limitLower[i]->replace(lo);

    // y range: data and limits, with a margin.
    double ymin = 0.0, ymax = 0.0;
    for (const auto& s : samples) {
      const double v = valueOf(s, i);
      ymin = std::min(ymin, v);
      ymax = std::max(ymax, v);
    }
    for (const auto& p : up) ymax = std::max(ymax, p.y());
    for (const auto& p : lo) ymin = std::min(ymin, p.y());
    // Round-off in the samples (v = -1e-13) must not add a negative half to the axis.
    const double scale = std::max(std::abs(ymin), std::abs(ymax));
    if (ymin > -1e-9 * scale) ymin = 0.0;
    if (ymax - ymin <= 0.0) ymax = ymin + 1.0;
    const double pad = 0.06 * (ymax - ymin);
    const double yLo = ymin < 0.0 ? ymin - pad : ymin, yHi = ymax + pad;
    // Ticks at round values (1, 2 or 5 x 10^k), three to six of them.
    const double raw = (yHi - yLo) / 4.0;
    const double p10 = std::pow(10.0, std::floor(std::log10(raw)));
    const double step = raw <= p10 ? p10 : raw <= 2 * p10 ? 2 * p10 : raw <= 5 * p10 ? 5 * p10 : 10 * p10;
    auto* ay = axisY[i];
    if (ay->tickType() != QValueAxis::TicksDynamic) ay->setTickType(QValueAxis::TicksDynamic);
    if (ay->tickAnchor() != 0.0) ay->setTickAnchor(0.0);
    if (ay->tickInterval() != step) ay->setTickInterval(step);
    const double y0 = std::floor(yLo / step + 1e-9) * step, y1 = std::ceil(yHi / step - 1e-9) * step;
    if (ay->min() != y0 || ay->max() != y1) ay->setRange(y0, y1);
  }

  const bool spanChanged = std::abs(fullT0 - t0) > 1e-12 || std::abs(fullT1 - t1) > 1e-12;
  fullT0 = t0;
  fullT1 = t1;
  if (!keepZoom || spanChanged)
    syncRange(t0, t1);
  else
    rebuildSeries();

  // Summary and segmentation bar.
  QString html;
  if (data.moves.empty()) {
    html = tr("<i>No profile</i>");
    segBar->setProfile(nullptr);
  } else if (!door) {
    const auto& p = data.moves.front().profile;
    QStringList ts;
    for (int k = 0; k < 7; ++k) ts << QStringLiteral("%1").arg(p.durations[k] * 1000.0, 0, 'f', 1);
    html = tr("<b>S-curve</b> &nbsp; L = %8 mm &nbsp; T = <b>%1 s</b> &nbsp; v<sub>peak</sub> = %2 mm/s &nbsp; part <b>%3</b> &nbsp; "
              "R1 = %4, R2 = %5, R3 = %6 mm &nbsp; <span style='color:#555'>t1..t7 [ms]: %7</span>")
               .arg(p.duration, 0, 'f', 4)
               .arg(p.v_peak, 0, 'f', 1)
               .arg(QString::fromLatin1(motion::to_string(p.part).data(),
                                        static_cast<qsizetype>(motion::to_string(p.part).size())))
               .arg(p.segmentation.R1, 0, 'f', 1)
               .arg(p.segmentation.R2, 0, 'f', 1)
               .arg(p.segmentation.R3, 0, 'f', 1)
               .arg(ts.join(QStringLiteral(" / ")))
               .arg(p.input.distance, 0, 'f', 1);
    segBar->setProfile(&p);
  } else {
    QStringList parts;
    double total = 0.0;
    const motion::ScurveProfile* level = nullptr;
    for (const auto& m : data.moves) {
      const auto pn = motion::to_string(m.profile.part);
      parts << QStringLiteral("T<sub>%1</sub> = %2 s (%3, part %4)")
                   .arg(QString::fromStdString(m.label))
                   .arg(m.profile.duration, 0, 'f', 4)
                   .arg(m.profile.input.distance, 0, 'f', 1)
                   .arg(QString::fromLatin1(pn.data(), static_cast<qsizetype>(pn.size())));
      total += m.profile.duration;
      if (m.label == "level") level = &m.profile;
    }
    html = tr("<b>Door path</b> &nbsp; T<sub>total</sub> = <b>%1 s</b> &nbsp; %2")
               .arg(total, 0, 'f', 4)
               .arg(parts.join(QStringLiteral(" &nbsp; ")));
    segBar->setProfile(level ? level : &data.moves.front().profile);
  }
  if (summary->text() != html) summary->setText(html);
  if (alignPlotAreas()) scheduleAlign();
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
      },
      Qt::QueuedConnection);
}

namespace {

// Ramer-Douglas-Peucker in pixel space: drops the samples that lie within `tolerance` pixels of
// the polyline through the kept ones. What is drawn is a subset of the samples (exact values)
// that looks the same as all of them; a 3 s profile at 1 ms becomes a few hundred points.
QList<QPointF> simplify(const QList<QPointF>& pts, qsizetype begin, qsizetype end, double sx, double sy,
                        double tolerance) {
  const qsizetype n = end - begin;
  if (n <= 2) return pts.mid(begin, n);
  std::vector<char> keep(static_cast<std::size_t>(n), 0);
  keep.front() = keep.back() = 1;
  std::vector<std::pair<qsizetype, qsizetype>> stack{{0, n - 1}};
  const double tol2 = tolerance * tolerance;
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    if (b - a < 2) continue;
    const QPointF pa = pts[begin + a], pb = pts[begin + b];
    const double ax = pa.x() * sx, ay = pa.y() * sy;
    const double dx = pb.x() * sx - ax, dy = pb.y() * sy - ay;
    const double len2 = dx * dx + dy * dy;
    double worst = -1.0;
    qsizetype at = -1;
    for (qsizetype k = a + 1; k < b; ++k) {
      const QPointF& p = pts[begin + k];
      const double px = p.x() * sx - ax, py = p.y() * sy - ay;
      double d2;
      if (len2 <= 0.0) {
        d2 = px * px + py * py;
      } else {
        const double u = std::clamp((px * dx + py * dy) / len2, 0.0, 1.0);
        const double ex = px - u * dx, ey = py - u * dy;
        d2 = ex * ex + ey * ey;
      }
      if (d2 > worst) {
        worst = d2;
        at = k;
      }
    }
    if (worst > tol2) {
      keep[static_cast<std::size_t>(at)] = 1;
      stack.emplace_back(a, at);
      stack.emplace_back(at, b);
    }
  }
  QList<QPointF> out;
  for (qsizetype k = 0; k < n; ++k)
    if (keep[static_cast<std::size_t>(k)]) out.append(pts[begin + k]);
  return out;
}

}  // namespace

void ProfilePlotWidget::Private::rebuildSeries() {
  for (int i = 0; i < kPlots; ++i) {
    const auto& pts = fullPoints[i];
    const QRectF area = charts[i]->plotArea();
    const double t0 = axisX[i]->min(), t1 = axisX[i]->max();
    const double y0 = axisY[i]->min(), y1 = axisY[i]->max();
    if (pts.isEmpty() || t1 <= t0 || y1 <= y0 || area.width() < 2 || area.height() < 2) {
      series[i]->replace(pts);
      continue;
    }
    // The visible stretch plus one sample on each side, so the line runs to the plot's edges.
    auto first = std::lower_bound(pts.begin(), pts.end(), t0, [](const QPointF& p, double t) { return p.x() < t; });
    auto last = std::upper_bound(first, pts.end(), t1, [](double t, const QPointF& p) { return t < p.x(); });
    qsizetype b = std::max<qsizetype>(0, (first - pts.begin()) - 1);
    qsizetype e = std::min<qsizetype>(pts.size(), (last - pts.begin()) + 1);
    series[i]->replace(simplify(pts, b, e, area.width() / (t1 - t0), area.height() / (y1 - y0), 0.25));
  }
  updateOverlays();
}

// The four plots share one time axis, so their plot areas must start at the same x although
// their y labels differ in width: pad each chart's left margin up to the widest.
bool ProfilePlotWidget::Private::alignPlotAreas() {
  // Re-laying out eight charts costs milliseconds: only when the y labels or sizes changed.
  QList<double> key;
  for (int i = 0; i < kPlots; ++i)
    key << axisY[i]->min() << axisY[i]->max() << axisY[i]->tickInterval() << views[i]->width() << views[i]->height();
  if (key == alignKey) {
    updateOverlays();
    return false;
  }
  alignKey = key;
  std::array<double, kPlots> left{}, right{};
  double targetLeft = 0.0, targetRight = 1e300;
  for (int i = 0; i < kPlots; ++i) {
    charts[i]->setMargins(views[i]->baseMargins());
    charts[i]->layout()->activate();
    left[i] = charts[i]->plotArea().left();
    right[i] = charts[i]->plotArea().right();
    targetLeft = std::max(targetLeft, left[i]);
    targetRight = std::min(targetRight, right[i]);
  }
  for (int i = 0; i < kPlots; ++i) {
    QMargins m = views[i]->baseMargins();
    m.setLeft(m.left() + static_cast<int>(std::lround(targetLeft - left[i])));
    m.setRight(m.right() + static_cast<int>(std::lround(right[i] - targetRight)));
    charts[i]->setMargins(m);
    charts[i]->layout()->activate();
  }
  segBar->setPlotSpan(targetLeft, views[0]->width() - charts[0]->plotArea().right());
  rebuildSeries();
  return true;
}

void ProfilePlotWidget::Private::syncRange(double t0, double t1) {
  if (syncing) return;
  syncing = true;
  // Ticks at round times (1, 2 or 5 x 10^k s), about ten across the visible span.
  const double raw = (t1 - t0) / 10.0;
  const double p10 = std::pow(10.0, std::floor(std::log10(std::max(raw, 1e-9))));
  const double step = raw <= p10 ? p10 : raw <= 2 * p10 ? 2 * p10 : raw <= 5 * p10 ? 5 * p10 : 10 * p10;
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  const QString format = QStringLiteral("%.%1f").arg(decimals);
  for (auto* ax : axisX) {
    // Each setter re-lays out the chart: only touch what changes (this runs on every slider step).
    if (ax->tickType() != QValueAxis::TicksDynamic) ax->setTickType(QValueAxis::TicksDynamic);
    if (ax->tickAnchor() != 0.0) ax->setTickAnchor(0.0);
    if (ax->tickInterval() != step) ax->setTickInterval(step);
    if (ax->labelFormat() != format) ax->setLabelFormat(format);
    if (ax->min() != t0 || ax->max() != t1) ax->setRange(t0, t1);
  }
  syncing = false;
  rebuildSeries();
  emit q->timeRangeChanged(t0, t1);
}

void ProfilePlotWidget::Private::zoomAbout(double t, double factor) {
  const double a = axisX[0]->min(), b = axisX[0]->max();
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
  const double w = charts[0]->plotArea().width();
  if (w <= 0) return;
  const double a = axisX[0]->min(), b = axisX[0]->max();
  const double dt = -dx / w * (b - a);
  syncRange(a + dt, b + dt);
}

void ProfilePlotWidget::Private::updateOverlays() {
  for (int i = 0; i < kPlots; ++i) {
    auto* chart = charts[i];
    auto& lines = boundaryLines[i];
    while (lines.size() < boundaries.size()) {
      auto* l = new QGraphicsLineItem(chart);
      l->setPen(QPen(kBoundaryColor, 1, Qt::DashLine));
      l->setZValue(5);
      lines.push_back(l);
    }
    const QRectF area = chart->plotArea();
    const double a = axisX[i]->min(), b = axisX[i]->max();
    for (std::size_t k = 0; k < lines.size(); ++k) {
      if (k >= boundaries.size() || boundaries[k] < a || boundaries[k] > b || b <= a) {
        lines[k]->hide();
        continue;
      }
      const double x = area.left() + (boundaries[k] - a) / (b - a) * area.width();
      lines[k]->setLine(x, area.top(), x, area.bottom());
      lines[k]->show();
    }
  }
  // Labels centered over their spans above the top plot; narrow ones go to a second row.
  auto* top = charts[0];
  while (boundaryLabels.size() < static_cast<std::size_t>(labels.size())) {
    auto* t = new QGraphicsSimpleTextItem(top);
    t->setBrush(QColor(0x30, 0x30, 0x30));
    QFont f = t->font();
    f.setPointSizeF(f.pointSizeF() * 0.9);
    t->setFont(f);
    boundaryLabels.push_back(t);
  }
  const QRectF area = top->plotArea();
  const double a = axisX[0]->min(), b = axisX[0]->max();
  double lastRight[2] = {-1e9, -1e9};
  for (std::size_t k = 0; k < boundaryLabels.size(); ++k) {
    auto* item = boundaryLabels[k];
    if (k >= static_cast<std::size_t>(labels.size()) || b <= a) {
      item->hide();
      continue;
    }
    const double mid = 0.5 * (labelSpans[k].first + labelSpans[k].second);
    if (mid < a || mid > b) {
      item->hide();
      continue;
    }
    item->setText(labels[static_cast<int>(k)]);
    const double x = area.left() + (mid - a) / (b - a) * area.width();
    const double w = item->boundingRect().width();
    int row = (x - w / 2 > lastRight[0] + 2) ? 0 : 1;
    if (row == 1 && x - w / 2 <= lastRight[1] + 2) row = 0;  // both rows busy: overlap the top one
    item->setPos(x - w / 2, area.top() - (row == 0 ? 24 : 13));
    lastRight[row] = x + w / 2;
    item->show();
  }
  updateCrosshair();
}

void ProfilePlotWidget::Private::updateCrosshair() {
  const double a = axisX[0]->min(), b = axisX[0]->max();
  const bool visible = std::isfinite(crossT) && !data.samples.empty() && crossT >= a && crossT <= b;
  for (int i = 0; i < kPlots; ++i) {
    if (!visible) {
      crossLine[i]->hide();
      crossDot[i]->hide();
      crossBox[i]->hide();
      continue;
    }
    auto* chart = charts[i];
    const QRectF area = chart->plotArea();
    const double x = area.left() + (crossT - a) / (b - a) * area.width();
    crossLine[i]->setLine(x, area.top(), x, area.bottom());
    const double v = interpolate(i, crossT);
    const QPointF p = chart->mapToPosition(QPointF(crossT, v), series[i]);
    crossDot[i]->setPos(p);
    const auto& st = styles()[i];
    QString text = QStringLiteral("%1 = %2 %3").arg(QString::fromLatin1(st.symbol), formatValue(v), QString::fromUtf8(st.unit));
    if (i == kPlots - 1) text.prepend(QStringLiteral("t = %1 s   ").arg(crossT, 0, 'f', 4));
    crossText[i]->setText(text);
    const QRectF br = crossText[i]->boundingRect();
    crossText[i]->setPos(4, 2);
    crossBox[i]->setRect(0, 0, br.width() + 8, br.height() + 4);
    double bx = x + 8;
    if (bx + br.width() + 8 > area.right()) bx = x - br.width() - 16;
    crossBox[i]->setPos(bx, area.top() + 4);
    crossLine[i]->show();
    crossDot[i]->setVisible(std::isfinite(v));
    crossBox[i]->show();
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
  const bool isSvg = chosen == svg;
  const QString name = QFileDialog::getSaveFileName(
      q, tr("Export plot"), QStringLiteral("%1.%2").arg(chosen == all ? QStringLiteral("profile") : QString::fromLatin1(styles()[plot].title), isSvg ? QStringLiteral("svg") : QStringLiteral("png")),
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

const ProfilePlotData& ProfilePlotWidget::data() const { return d->data; }
bool ProfilePlotWidget::isDoorPathMode() const { return d->data.moves.size() > 1; }

QList<QPointF> ProfilePlotWidget::seriesPoints(Quantity quantity) const {
  return d->series[static_cast<int>(quantity)]->points();
}

QList<QPointF> ProfilePlotWidget::samplePoints(Quantity quantity) const { return d->fullPoints[static_cast<int>(quantity)]; }

std::vector<double> ProfilePlotWidget::boundaryTimes() const { return d->boundaries; }
QStringList ProfilePlotWidget::segmentLabels() const { return d->labels; }
QString ProfilePlotWidget::summaryText() const { return d->summary->text(); }

QPointF ProfilePlotWidget::timeRange() const { return {d->axisX[0]->min(), d->axisX[0]->max()}; }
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
                 .arg(QString::fromLatin1(styles()[i].symbol), formatValue(d->interpolate(i, d->crossT)),
                      QString::fromUtf8(styles()[i].unit));
  return parts.join(QStringLiteral(", "));
}

bool ProfilePlotWidget::exportImage(const QString& fileName, int quantity) {
  QWidget* source = quantity >= 0 && quantity < kPlots ? static_cast<QWidget*>(d->views[quantity]) : this;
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
  if (d->alignPlotAreas()) d->scheduleAlign();
}

}  // namespace pickline::widgets
