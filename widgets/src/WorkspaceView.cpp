#include "MethodStyle.h"
#include "pickline/widgets/WorkspaceView.h"

#include <QHelpEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QToolTip>
#include <QWheelEvent>

#include <algorithm>
#include <array>
#include <cmath>

namespace pickline::widgets {

namespace {

using style::methodColor;

QColor partColor(motion::Part part) {
  switch (part) {
    case motion::Part::I: return {0xe7, 0x6f, 0x51};
    case motion::Part::I_II: return {0xe9, 0xc4, 0x6a};
    case motion::Part::II: return {0x2a, 0x9d, 0x8f};
    case motion::Part::III: return {0x3a, 0x6e, 0xa5};
  }
  return Qt::gray;
}

QString partName(motion::Part p) {
  const auto s = motion::to_string(p);
  return QString::fromLatin1(s.data(), static_cast<qsizetype>(s.size()));
}

QString kindName(pick::CriticalKind k) {
  switch (k) {
    case pick::CriticalKind::AreaEntry: return QStringLiteral("enters the pick area");
    case pick::CriticalKind::AreaExit: return QStringLiteral("leaves the pick area");
    case pick::CriticalKind::CircleR2: return QStringLiteral("crosses the R2 circle (part I | II)");
    case pick::CriticalKind::CircleR3: return QStringLiteral("crosses the R3 circle (part II | III)");
    case pick::CriticalKind::Closest: return QStringLiteral("closest approach to E (G)");
  }
  return {};
}

double niceLength(double maxMm) {
  const double p = std::pow(10.0, std::floor(std::log10(std::max(maxMm, 1e-9))));
  for (double m : {5.0, 2.0, 1.0})
    if (m * p <= maxMm) return m * p;
  return p;
}

double distancePointSegment(QPointF p, QPointF a, QPointF b) {
  const QPointF ab = b - a;
  const double len2 = QPointF::dotProduct(ab, ab);
  double u = len2 > 0 ? QPointF::dotProduct(p - a, ab) / len2 : 0.0;
  u = std::clamp(u, 0.0, 1.0);
  const QPointF c = a + u * ab;
  return std::hypot(p.x() - c.x(), p.y() - c.y());
}

}  // namespace

struct WorkspaceView::Private {
  WorkspaceView* q{nullptr};
  WorkspaceScene scene;
  double cx{0.0}, cy{200.0};  // world point at the widget centre [mm]
  double s{0.5};              // px per mm
  bool fitted{false};
  bool userAdjusted{false};  // zoomed or panned since the last fit: resizing keeps the view
  enum class Drag { None, Effector, Workpiece, Pan } drag{Drag::None};
  QPointF lastPos;
  QPointF grabOffset;  // world offset between the grabbed object and the cursor

  [[nodiscard]] QPointF toPx(double x, double y) const {
    return {q->width() / 2.0 + (x - cx) * s, q->height() / 2.0 - (y - cy) * s};
  }
  [[nodiscard]] QPointF toPx(pick::Point2 p) const { return toPx(p.x, p.y); }
  [[nodiscard]] pick::Point2 toWorld(QPointF px) const {
    return {cx + (px.x() - q->width() / 2.0) / s, cy - (px.y() - q->height() / 2.0) / s};
  }

  struct Bounds {
    double x0, x1, y0, y1;
  };
  // Conveyor I from its entry past the camera and the pick area (either direction of travel).
  [[nodiscard]] bool beltForward() const { return scene.cell.conveyor.direction == cell::BeltDirection::PositiveX; }
  [[nodiscard]] double beltInX0() const {
    const auto& a = scene.input.area;
    return beltForward() ? std::min(scene.cell.conveyor.entry_x, scene.cell.camera.fov_x_min - 100.0)
                         : std::min(a.x_min, a.base.x - a.r_max) - 200.0;
  }
  [[nodiscard]] double beltInX1() const {
    const auto& a = scene.input.area;
    return beltForward() ? std::max(a.x_max, a.base.x + a.r_max) + 200.0
                         : std::max(scene.cell.conveyor.entry_x, scene.cell.camera.fov_x_max + 100.0);
  }
  [[nodiscard]] std::pair<double, double> beltOutX() const {
    double lo = 1e300, hi = -1e300;
    for (const auto& p : scene.cell.output.place_points) {
      lo = std::min(lo, p.x);
      hi = std::max(hi, p.x);
    }
    if (lo > hi) lo = hi = scene.input.area.base.x;
    return {lo - 300.0, hi + 300.0};
  }
  [[nodiscard]] Bounds bounds() const {
    const auto& a = scene.input.area;
    Bounds b{a.base.x - a.r_max, a.base.x + a.r_max, a.base.y - a.r_max, a.base.y + a.r_max};
    const auto span = cell::belt_span(scene.cell.conveyor);
    b.x0 = std::min(b.x0, beltInX0());
    b.x1 = std::max(b.x1, beltInX1());
    b.y0 = std::min(b.y0, span.y_min);
    b.y1 = std::max(b.y1, span.y_max);
    for (const auto& p : {scene.input.effector, scene.input.workpiece}) {
      b.x0 = std::min(b.x0, p.x);
      b.x1 = std::max(b.x1, p.x);
      b.y0 = std::min(b.y0, p.y);
      b.y1 = std::max(b.y1, p.y);
    }
    return b;
  }
  void fit() {
    const Bounds b = bounds();
    const double w = std::max(b.x1 - b.x0, 1.0), h = std::max(b.y1 - b.y0, 1.0);
    cx = 0.5 * (b.x0 + b.x1);
    cy = 0.5 * (b.y0 + b.y1);
    s = std::min((q->width() - 40.0) / w, (q->height() - 40.0) / h);
    if (!std::isfinite(s) || s <= 0) s = 0.5;
    fitted = true;
    userAdjusted = false;
  }

  [[nodiscard]] const pick::PredictionResult* prediction(pick::Method m) const {
    for (const auto& p : scene.predictions)
      if (p.method == m) return &p;
    return nullptr;
  }

  void paint(QPainter& p);
  void paintLegend(QPainter& p);
  void paintScaleBar(QPainter& p);
};

void WorkspaceView::Private::paint(QPainter& p) {
  const auto& c = scene.cell;
  const auto& in = scene.input;
  const auto& a = in.area;
  p.fillRect(q->rect(), QColor(0xf7, 0xf7, 0xf4));
  p.setRenderHint(QPainter::Antialiasing, true);

  // Grid every 100 mm (or 500 mm when zoomed out).
  {
    const double step = s * 100.0 > 12.0 ? 100.0 : 500.0;
    const pick::Point2 w0 = toWorld(QPointF(0, q->height())), w1 = toWorld(QPointF(q->width(), 0));
    p.setPen(QPen(QColor(0xe6, 0xe6, 0xe0), 1));
    for (double x = std::floor(w0.x / step) * step; x <= w1.x; x += step)
      p.drawLine(toPx(x, w0.y), toPx(x, w1.y));
    for (double y = std::floor(w0.y / step) * step; y <= w1.y; y += step)
      p.drawLine(toPx(w0.x, y), toPx(w1.x, y));
  }

  QFont small = q->font();
  small.setPointSizeF(small.pointSizeF() * 0.9);
  QFont bold = q->font();
  bold.setBold(true);

  // Conveyor II (output) with the place points.
  {
    const auto [x0, x1] = beltOutX();
    const double y0 = c.output.center_y - c.output.belt_width / 2, y1 = c.output.center_y + c.output.belt_width / 2;
    const QRectF r(toPx(x0, y1), toPx(x1, y0));
    p.setPen(QPen(QColor(0x88, 0x88, 0x88), 1));
    p.setBrush(QColor(0xd8, 0xd8, 0xd0));
    p.drawRect(r);
    p.setFont(small);
    p.setPen(QColor(0x55, 0x55, 0x55));
    p.drawText(r.adjusted(6, 2, -6, -2), Qt::AlignLeft | Qt::AlignTop, QObject::tr("conveyor II (pallet)"));
    p.setBrush(Qt::NoBrush);
    for (std::size_t i = 0; i < c.output.place_points.size(); ++i) {
      const auto& pp = c.output.place_points[i];
      const QPointF px = toPx(pp.x, pp.y);
      p.setPen(QPen(QColor(0x55, 0x55, 0x55), 1.2));
      p.drawRect(QRectF(px - QPointF(6, 6), QSizeF(12, 12)));
      p.drawText(px + QPointF(8, 12), QStringLiteral("P%1").arg(i + 1));
    }
  }

  // Conveyor I with the direction of travel.
  const auto span = cell::belt_span(c.conveyor);
  {
    const QRectF r(toPx(beltInX0(), span.y_max), toPx(beltInX1(), span.y_min));
    p.setPen(QPen(QColor(0x70, 0x70, 0x70), 1.2));
    p.setBrush(QColor(0xcf, 0xcf, 0xc8));
    p.drawRect(r);
    p.setPen(QPen(QColor(0xbb, 0xbb, 0xb4), 1));
    const double step = 50.0;
    const double sign = c.conveyor.direction == cell::BeltDirection::PositiveX ? 1.0 : -1.0;
    for (double x = beltInX0() + step; x < beltInX1(); x += step) {
      // chevrons pointing downstream
      const double yc = c.conveyor.center_y, hw = c.conveyor.belt_width * 0.35;
      p.drawLine(toPx(x - sign * 12, yc + hw), toPx(x, yc));
      p.drawLine(toPx(x, yc), toPx(x - sign * 12, yc - hw));
    }
    p.setFont(small);
    p.setPen(QColor(0x40, 0x40, 0x40));
    p.drawText(r.adjusted(6, 2, -6, -2), Qt::AlignLeft | Qt::AlignTop,
               QObject::tr("conveyor I  %1  v_c = %2 mm/s")
                   .arg(sign > 0 ? QStringLiteral("→") : QStringLiteral("←"))
                   .arg(in.conveyor_velocity, 0, 'f', 0));
  }

  // Camera field of view.
  {
    const QRectF r(toPx(c.camera.fov_x_min, span.y_max + 10), toPx(c.camera.fov_x_max, span.y_min - 10));
    p.setPen(QPen(QColor(0x1f, 0x77, 0xb4), 1.5, Qt::DashLine));
    p.setBrush(QColor(0x1f, 0x77, 0xb4, 30));
    p.drawRect(r);
    p.setPen(QColor(0x1f, 0x5f, 0x94));
    p.setFont(small);
    p.drawText(QRectF(r.left(), r.bottom() + 2, std::max(r.width(), 60.0), 16), Qt::AlignLeft, QObject::tr("camera"));
  }

  // Workspace annulus and pick area (annulus x window).
  const QPointF basePx = toPx(a.base);
  QPainterPath annulus;
  annulus.setFillRule(Qt::OddEvenFill);
  annulus.addEllipse(basePx, a.r_max * s, a.r_max * s);
  annulus.addEllipse(basePx, a.r_min * s, a.r_min * s);
  p.setPen(QPen(QColor(0x9a, 0x9a, 0x80), 1));
  p.setBrush(QColor(0xe9, 0xe4, 0xc0, 110));
  p.drawPath(annulus);
  {
    QPainterPath window;
    window.addRect(QRectF(toPx(a.x_min, a.base.y + a.r_max + 10), toPx(a.x_max, a.base.y - a.r_max - 10)));
    QPainterPath area = annulus.intersected(window);
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(0x8c, 0xc0, 0x6b, 70));
    p.drawPath(area);
    p.setPen(QPen(QColor(0xd0, 0x80, 0x20), 1.5, Qt::DashLine));
    for (double x : {a.x_min, a.x_max}) p.drawLine(toPx(x, a.base.y - a.r_max - 30), toPx(x, a.base.y + a.r_max + 30));
    p.setFont(small);
    p.setPen(QColor(0xb0, 0x60, 0x10));
    p.drawText(toPx(a.x_min, a.base.y - a.r_max - 30) + QPointF(4, 14), QObject::tr("pick window"));
  }

  // Robot base.
  p.setPen(QPen(QColor(0x30, 0x30, 0x30), 1.5));
  p.setBrush(QColor(0x60, 0x60, 0x60));
  p.drawEllipse(basePx, 9, 9);
  p.setPen(QPen(Qt::white, 1.5));
  p.drawLine(basePx + QPointF(-6, 0), basePx + QPointF(6, 0));
  p.drawLine(basePx + QPointF(0, -6), basePx + QPointF(0, 6));
  p.setPen(QColor(0x30, 0x30, 0x30));
  p.setFont(small);
  p.drawText(basePx + QPointF(12, 16), QObject::tr("base"));

  // Parts around E: disc R2 (part I), ring R2..R3 (part II), outside R3 (part III).
  const QPointF ePx = toPx(in.effector);
  if (scene.criticalValid) {
    const double r2 = scene.critical.R2_radius * s, r3 = scene.critical.R3_radius * s;
    QPainterPath ring;
    ring.setFillRule(Qt::OddEvenFill);
    ring.addEllipse(ePx, r3, r3);
    ring.addEllipse(ePx, r2, r2);
    p.setPen(Qt::NoPen);
    QColor c2 = partColor(motion::Part::II);
    c2.setAlpha(35);
    p.setBrush(c2);
    p.drawPath(ring);
    QColor c1 = partColor(motion::Part::I);
    c1.setAlpha(45);
    p.setBrush(c1);
    p.drawEllipse(ePx, r2, r2);
    p.setBrush(Qt::NoBrush);
    p.setPen(QPen(partColor(motion::Part::I), 1.2, Qt::DashLine));
    p.drawEllipse(ePx, r2, r2);
    p.setPen(QPen(partColor(motion::Part::II), 1.2, Qt::DashLine));
    p.drawEllipse(ePx, r3, r3);
    p.setFont(small);
    p.setPen(partColor(motion::Part::I).darker(130));
    // Labels at the lower left of each circle (the belt is above E, the base usually below right).
    p.drawText(ePx + QPointF(-r2 * 0.71 - 20, r2 * 0.71 + 12), QStringLiteral("R2"));
    p.setPen(partColor(motion::Part::II).darker(130));
    p.drawText(ePx + QPointF(-r3 * 0.71 - 22, r3 * 0.71 + 12), QStringLiteral("R3"));
  }

  // Workpiece path, intervals by part, critical points.
  const QPointF dPx = toPx(in.workpiece);
  {
    // Downstream of D to the end of the belt.
    const double xEnd = beltForward() ? std::max(beltInX1(), in.workpiece.x + 10.0)
                                      : std::min(beltInX0(), in.workpiece.x - 10.0);
    p.setPen(QPen(QColor(0x50, 0x50, 0x50), 1.2, Qt::DashLine));
    p.drawLine(dPx, toPx(xEnd, in.workpiece.y));
  }
  if (scene.criticalValid) {
    const auto& cp = scene.critical;
    for (std::size_t i = 0; i < cp.interval_count; ++i) {
      const auto& iv = cp.intervals[i];
      QPen pen(partColor(iv.part), 6, Qt::SolidLine, Qt::FlatCap);
      p.setPen(pen);
      p.drawLine(toPx(iv.x_begin, in.workpiece.y), toPx(iv.x_end, in.workpiece.y));
    }
    QFont pointFont = small;
    pointFont.setItalic(true);
    p.setFont(pointFont);
    double lastLabelX = -1e9;
    int row = 0;
    for (std::size_t i = 0; i < cp.point_count; ++i) {
      const auto& pt = cp.points[i];
      const QPointF px = toPx(pt.x, pt.y);
      p.setPen(QPen(QColor(0x20, 0x20, 0x20), 1.2));
      p.setBrush(Qt::white);
      p.drawEllipse(px, 4, 4);
      row = (px.x() - lastLabelX < 14) ? (row + 1) % 2 : 0;
      lastLabelX = px.x();
      p.setPen(QColor(0x30, 0x30, 0x30));
      p.drawText(px + QPointF(-3, -8 - row * 12), QString(QChar::fromLatin1(pt.label)));
    }
  }

  // Predictions: ghosts first, the selected method on top.
  auto drawPick = [&](const pick::PredictionResult& r, bool selected) {
    if (!r.reachable) return;
    QColor col = methodColor(r.method);
    if (!selected) col.setAlpha(110);
    const QPointF fPx = toPx(r.pick_point);
    p.setPen(QPen(col, selected ? 2.2 : 1.4, selected ? Qt::SolidLine : Qt::DashLine));
    p.drawLine(ePx, fPx);
    // arrow head
    const QPointF dir = fPx - ePx;
    const double len = std::hypot(dir.x(), dir.y());
    if (len > 16) {
      const QPointF u = dir / len, n(-u.y(), u.x());
      QPolygonF head;
      head << fPx - u * 10.0 + n * 4.5 << fPx - u * 2.0 << fPx - u * 10.0 - n * 4.5;
      p.setBrush(col);
      p.drawPolygon(head);
    }
    p.setBrush(selected ? col : QColor(255, 255, 255, 150));
    p.setPen(QPen(selected ? Qt::white : col, 1.5));
    const double rr = selected ? 7 : 5.5;
    p.drawEllipse(fPx, rr, rr);
    p.setPen(QPen(selected ? Qt::white : col, 1.5));
    p.drawLine(fPx + QPointF(-rr + 2, 0), fPx + QPointF(rr - 2, 0));
    p.drawLine(fPx + QPointF(0, -rr + 2), fPx + QPointF(0, rr - 2));
  };
  for (const auto& r : scene.predictions)
    if (r.method != scene.selected) drawPick(r, false);
  if (const auto* sel = prediction(scene.selected)) {
    drawPick(*sel, true);
    if (sel->reachable) {
      p.setFont(small);
      p.setPen(methodColor(sel->method).darker(120));
      const QPointF fPx = toPx(sel->pick_point);
      p.drawText(fPx + QPointF(10, 18), QObject::tr("F  T = %1 s").arg(sel->pick_time, 0, 'f', 3));
    }
  }

  // Workpiece D (a square, as seen from above) and effector E.
  p.setPen(QPen(QColor(0x20, 0x20, 0x20), 1.5));
  p.setBrush(QColor(0xf2, 0xc1, 0x4e));
  p.drawRect(QRectF(dPx - QPointF(8, 8), QSizeF(16, 16)));
  p.setFont(bold);
  p.setPen(QColor(0x20, 0x20, 0x20));
  p.drawText(dPx + QPointF(-22, 5), QStringLiteral("D"));

  p.setPen(QPen(Qt::white, 2));
  p.setBrush(QColor(0x1d, 0x35, 0x57));
  p.drawEllipse(ePx, 8, 8);
  p.setPen(QColor(0x1d, 0x35, 0x57));
  p.drawText(ePx + QPointF(10, -10), QStringLiteral("E"));

  paintLegend(p);
  paintScaleBar(p);

  // Status (selected method) top right, and a message if any.
  p.setFont(q->font());
  QString status;
  if (const auto* sel = prediction(scene.selected)) {
    if (sel->reachable)
      status = QObject::tr("%1: T = %2 s (T_total %3 s, wait %4 s)  part %5  interval %6  case %7")
                   .arg(style::methodLabel(sel->method))
                   .arg(sel->pick_time, 0, 'f', 3)
                   .arg(sel->t_total, 0, 'f', 3)
                   .arg(sel->wait_time, 0, 'f', 3)
                   .arg(partName(sel->part))
                   .arg(sel->interval)
                   .arg(QString::fromLatin1(pick::to_string(sel->trajectory_case).data()));
    else
      status = QObject::tr("%1: %2").arg(style::methodLabel(sel->method), QString::fromStdString(std::string(sel->reason())));
  }
  if (!status.isEmpty()) {
    const QRectF tr = p.fontMetrics().boundingRect(status).adjusted(-8, -4, 8, 4);
    const QRectF box(q->width() - tr.width() - 10, 10, tr.width(), tr.height());
    p.setPen(QPen(QColor(0xb0, 0xb0, 0xb0), 1));
    p.setBrush(QColor(255, 255, 255, 230));
    p.drawRoundedRect(box, 4, 4);
    p.setPen(QColor(0x20, 0x20, 0x20));
    p.drawText(box, Qt::AlignCenter, status);
  }
  if (!scene.message.empty()) {
    const QString msg = QString::fromStdString(scene.message);
    const QRectF tr = p.fontMetrics().boundingRect(QRect(0, 0, q->width() - 60, 200), Qt::TextWordWrap, msg).adjusted(-8, -4, 8, 4);
    const QRectF box((q->width() - tr.width()) / 2, q->height() - tr.height() - 40, tr.width(), tr.height());
    p.setPen(QPen(QColor(0xe0, 0xa0, 0xa0), 1));
    p.setBrush(QColor(0xfd, 0xe8, 0xe8, 240));
    p.drawRoundedRect(box, 4, 4);
    p.setPen(QColor(0xa4, 0x00, 0x00));
    p.drawText(box.adjusted(8, 4, -8, -4), Qt::AlignCenter | Qt::TextWordWrap, msg);
  }
}

void WorkspaceView::Private::paintLegend(QPainter& p) {
  QFont f = q->font();
  f.setPointSizeF(f.pointSizeF() * 0.9);
  p.setFont(f);
  const int lh = p.fontMetrics().height() + 3;
  struct Item {
    int kind;  // 0 line, 1 swatch, 2 dot
    QColor color;
    QString text;
    Qt::PenStyle style;
  };
  std::vector<Item> items{
      {2, QColor(0x1d, 0x35, 0x57), QObject::tr("effector E (drag)"), Qt::SolidLine},
      {1, QColor(0xf2, 0xc1, 0x4e), QObject::tr("workpiece D (drag) and path"), Qt::SolidLine},
      {1, QColor(0x8c, 0xc0, 0x6b, 140), QObject::tr("pick area"), Qt::SolidLine},
      {0, partColor(motion::Part::I), QObject::tr("part I  (within R2)"), Qt::SolidLine},
      {0, partColor(motion::Part::II), QObject::tr("part II (R2 to R3)"), Qt::SolidLine},
      {0, partColor(motion::Part::III), QObject::tr("part III (beyond R3)"), Qt::SolidLine},
  };
  for (auto m : {pick::Method::Proposed, pick::Method::Ni, pick::Method::Exhaustive}) {
    const bool sel = m == scene.selected;
    QColor col = methodColor(m);
    if (!sel) col.setAlpha(120);
    items.push_back({0, col, QObject::tr("%1%2").arg(style::methodLabel(m), sel ? QObject::tr(" (selected)") : QString()),
                     sel ? Qt::SolidLine : Qt::DashLine});
  }
  int w = 0;
  for (const auto& it : items) w = std::max(w, p.fontMetrics().horizontalAdvance(it.text));
  const double bh = lh * static_cast<int>(items.size()) + 10;
  const QRectF box(q->width() - w - 54, q->height() - bh - 10, w + 44, bh);
  p.setPen(QPen(QColor(0xb0, 0xb0, 0xb0), 1));
  p.setBrush(QColor(255, 255, 255, 225));
  p.drawRoundedRect(box, 4, 4);
  double y = box.top() + 5;
  for (const auto& it : items) {
    const QPointF a(box.left() + 8, y + lh / 2.0), b(box.left() + 28, y + lh / 2.0);
    switch (it.kind) {
      case 0:
        p.setPen(QPen(it.color, it.style == Qt::SolidLine ? 4 : 2, it.style, Qt::FlatCap));
        p.drawLine(a, b);
        break;
      case 1:
        p.setPen(QPen(QColor(0x60, 0x60, 0x60), 1));
        p.setBrush(it.color);
        p.drawRect(QRectF(a.x() + 4, a.y() - 5, 11, 10));
        break;
      default:
        p.setPen(Qt::NoPen);
        p.setBrush(it.color);
        p.drawEllipse(QPointF((a.x() + b.x()) / 2, a.y()), 5, 5);
    }
    p.setPen(QColor(0x20, 0x20, 0x20));
    p.drawText(QPointF(box.left() + 36, y + lh - 6), it.text);
    y += lh;
  }
}

void WorkspaceView::Private::paintScaleBar(QPainter& p) {
  const double len = niceLength(160.0 / s);
  const double px = len * s;
  const QPointF a(16, q->height() - 18), b(16 + px, q->height() - 18);
  p.setPen(QPen(QColor(0x20, 0x20, 0x20), 2));
  p.drawLine(a, b);
  p.drawLine(a + QPointF(0, -5), a + QPointF(0, 5));
  p.drawLine(b + QPointF(0, -5), b + QPointF(0, 5));
  p.setFont(q->font());
  p.drawText(QPointF(a.x(), a.y() - 8), QStringLiteral("%1 mm").arg(len, 0, 'g', 6));
}

WorkspaceView::WorkspaceView(QWidget* parent) : QWidget(parent), d(std::make_unique<Private>()) {
  d->q = this;
  setMouseTracking(true);
  setAttribute(Qt::WA_OpaquePaintEvent);
  setFocusPolicy(Qt::StrongFocus);
}

WorkspaceView::~WorkspaceView() = default;

void WorkspaceView::setScene(const WorkspaceScene& scene) {
  d->scene = scene;
  if (!d->fitted && width() > 50) d->fit();
  update();
}

const WorkspaceScene& WorkspaceView::scene() const { return d->scene; }
QPointF WorkspaceView::mapFromWorld(pick::Point2 p) const { return d->toPx(p); }
pick::Point2 WorkspaceView::mapToWorld(QPointF pixel) const { return d->toWorld(pixel); }
double WorkspaceView::scale() const { return d->s; }

void WorkspaceView::fitToCell() {
  d->fit();
  update();
}

void WorkspaceView::zoomAt(QPointF pixel, double factor) {
  const pick::Point2 before = d->toWorld(pixel);
  d->s = std::clamp(d->s * factor, 0.01, 50.0);
  d->userAdjusted = true;
  const pick::Point2 after = d->toWorld(pixel);
  d->cx += before.x - after.x;
  d->cy += before.y - after.y;
  update();
}

const pick::PredictionResult* WorkspaceView::selectedPrediction() const { return d->prediction(d->scene.selected); }

QString WorkspaceView::toolTipAt(QPointF pos) const {
  const auto& sc = d->scene;
  const auto near = [&](QPointF a, double r) { return std::hypot(a.x() - pos.x(), a.y() - pos.y()) <= r; };
  // Pick points, selected first.
  std::vector<const pick::PredictionResult*> order;
  if (const auto* s = selectedPrediction()) order.push_back(s);
  for (const auto& r : sc.predictions)
    if (r.method != sc.selected) order.push_back(&r);
  for (const auto* r : order) {
    if (!r->reachable || !near(d->toPx(r->pick_point), 10)) continue;
    QString iv;
    if (sc.criticalValid && r->interval >= 0 && static_cast<std::size_t>(r->interval) < sc.critical.interval_count) {
      const auto& it = sc.critical.intervals[static_cast<std::size_t>(r->interval)];
      iv = tr("interval %1 (%2→%3)").arg(r->interval).arg(QChar::fromLatin1(it.from)).arg(QChar::fromLatin1(it.to));
    } else {
      iv = tr("interval %1").arg(r->interval);
    }
    return tr("<b>%1</b>: pick at (%2, %3) mm<br>T = %4 s = T_total %5 s + wait %6 s<br>"
              "T_up %7 s, T_level %8 s, T_down %9 s<br>level distance %10 mm, part %11, %12<br>%13 iterations")
        .arg(style::methodLabel(r->method))
        .arg(r->pick_point.x, 0, 'f', 1)
        .arg(r->pick_point.y, 0, 'f', 1)
        .arg(r->pick_time, 0, 'f', 4)
        .arg(r->t_total, 0, 'f', 4)
        .arg(r->wait_time, 0, 'f', 4)
        .arg(r->t_up, 0, 'f', 4)
        .arg(r->t_level, 0, 'f', 4)
        .arg(r->t_down, 0, 'f', 4)
        .arg(r->level_distance, 0, 'f', 1)
        .arg(partName(r->part), iv)
        .arg(r->iterations);
  }
  if (near(d->toPx(sc.input.effector), 12))
    return tr("Effector E at (%1, %2) mm. Drag to move.").arg(sc.input.effector.x, 0, 'f', 1).arg(sc.input.effector.y, 0, 'f', 1);
  if (near(d->toPx(sc.input.workpiece), 12))
    return tr("Workpiece D at (%1, %2) mm, moving at %3 mm/s. Drag to move.")
        .arg(sc.input.workpiece.x, 0, 'f', 1)
        .arg(sc.input.workpiece.y, 0, 'f', 1)
        .arg(sc.input.conveyor_velocity, 0, 'f', 0);
  if (sc.criticalValid) {
    for (std::size_t i = 0; i < sc.critical.point_count; ++i) {
      const auto& pt = sc.critical.points[i];
      if (near(d->toPx(pt.x, pt.y), 7))
        return tr("<b>%1</b>: the workpiece %2<br>x = %3 mm, reached in %4 s, %5 mm from E")
            .arg(QChar::fromLatin1(pt.label))
            .arg(kindName(pt.kind))
            .arg(pt.x, 0, 'f', 1)
            .arg(pt.time, 0, 'f', 3)
            .arg(pt.distance, 0, 'f', 1);
    }
    for (std::size_t i = 0; i < sc.critical.interval_count; ++i) {
      const auto& it = sc.critical.intervals[i];
      if (distancePointSegment(pos, d->toPx(it.x_begin, sc.input.workpiece.y), d->toPx(it.x_end, sc.input.workpiece.y)) <= 5)
        return tr("Interval %1 (%2→%3): part %4, %5<br>x in [%6, %7] mm, t in [%8, %9] s")
            .arg(i)
            .arg(QChar::fromLatin1(it.from))
            .arg(QChar::fromLatin1(it.to))
            .arg(partName(it.part))
            .arg(it.approaching ? tr("approaching E") : tr("moving away from E"))
            .arg(it.x_begin, 0, 'f', 1)
            .arg(it.x_end, 0, 'f', 1)
            .arg(it.t_begin, 0, 'f', 3)
            .arg(it.t_end, 0, 'f', 3);
    }
  }
  if (near(d->toPx(sc.input.area.base), 10))
    return tr("Robot base at (%1, %2) mm; workspace r in [%3, %4] mm")
        .arg(sc.input.area.base.x, 0, 'f', 1)
        .arg(sc.input.area.base.y, 0, 'f', 1)
        .arg(sc.input.area.r_min, 0, 'f', 1)
        .arg(sc.input.area.r_max, 0, 'f', 1);
  return {};
}

void WorkspaceView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  d->paint(p);
}

void WorkspaceView::resizeEvent(QResizeEvent* e) {
  QWidget::resizeEvent(e);
  if (!d->fitted || !d->userAdjusted) d->fit();
}

void WorkspaceView::mousePressEvent(QMouseEvent* e) {
  const QPointF pos = e->position();
  d->lastPos = pos;
  const auto hit = [&](pick::Point2 w) { return std::hypot(d->toPx(w).x() - pos.x(), d->toPx(w).y() - pos.y()) <= 12; };
  if (e->button() == Qt::LeftButton && hit(d->scene.input.workpiece)) {
    d->drag = Private::Drag::Workpiece;
    const auto w = d->toWorld(pos);
    d->grabOffset = QPointF(d->scene.input.workpiece.x - w.x, d->scene.input.workpiece.y - w.y);
    setCursor(Qt::ClosedHandCursor);
  } else if (e->button() == Qt::LeftButton && hit(d->scene.input.effector)) {
    d->drag = Private::Drag::Effector;
    const auto w = d->toWorld(pos);
    d->grabOffset = QPointF(d->scene.input.effector.x - w.x, d->scene.input.effector.y - w.y);
    setCursor(Qt::ClosedHandCursor);
  } else {
    d->drag = Private::Drag::Pan;
    setCursor(Qt::SizeAllCursor);
  }
  e->accept();
}

void WorkspaceView::mouseMoveEvent(QMouseEvent* e) {
  const QPointF pos = e->position();
  switch (d->drag) {
    case Private::Drag::Pan:
      d->cx -= (pos.x() - d->lastPos.x()) / d->s;
      d->cy += (pos.y() - d->lastPos.y()) / d->s;
      d->userAdjusted = true;
      update();
      break;
    case Private::Drag::Effector:
    case Private::Drag::Workpiece: {
      const auto w = d->toWorld(pos);
      const pick::Point2 target{w.x + d->grabOffset.x(), w.y + d->grabOffset.y()};
      if (d->drag == Private::Drag::Effector) {
        d->scene.input.effector = target;  // drawn at once; the app answers with a new scene
        emit effectorMoved(target);
      } else {
        d->scene.input.workpiece = target;
        emit workpieceMoved(target);
      }
      update();
      break;
    }
    case Private::Drag::None: {
      const auto hit = [&](pick::Point2 w) { return std::hypot(d->toPx(w).x() - pos.x(), d->toPx(w).y() - pos.y()) <= 12; };
      setCursor(hit(d->scene.input.effector) || hit(d->scene.input.workpiece) ? Qt::OpenHandCursor : Qt::ArrowCursor);
      break;
    }
  }
  d->lastPos = pos;
  emit cursorMoved(d->toWorld(pos));
  e->accept();
}

void WorkspaceView::mouseReleaseEvent(QMouseEvent* e) {
  const bool object = d->drag == Private::Drag::Effector || d->drag == Private::Drag::Workpiece;
  d->drag = Private::Drag::None;
  unsetCursor();
  if (object) emit dragFinished();
  e->accept();
}

void WorkspaceView::mouseDoubleClickEvent(QMouseEvent* e) {
  fitToCell();
  e->accept();
}

void WorkspaceView::wheelEvent(QWheelEvent* e) {
  zoomAt(e->position(), std::pow(1.2, e->angleDelta().y() / 120.0));
  e->accept();
}

bool WorkspaceView::event(QEvent* e) {
  if (e->type() == QEvent::ToolTip) {
    auto* he = static_cast<QHelpEvent*>(e);
    const QString text = toolTipAt(he->pos());
    if (text.isEmpty())
      QToolTip::hideText();
    else
      QToolTip::showText(he->globalPos(), text, this);
    return true;
  }
  return QWidget::event(e);
}

}  // namespace pickline::widgets
