#include "profile/SegmentationBar.h"

#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <array>
#include <utility>

#include "profile/PlotStyle.h"

namespace pickline::widgets::profile {

SegmentationBar::SegmentationBar(QWidget* parent)
    : QWidget(parent), m_left(kLeftMargin), m_right(kRightMargin) {
  setMinimumHeight(38);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
}

void SegmentationBar::setProfile(const motion::ScurveProfile* p) {
  m_valid = p != nullptr;
  if (p) m_profile = *p;
  update();
}

void SegmentationBar::setPlotSpan(double left, double right) {
  m_left = left;
  m_right = right;
  update();
}

void SegmentationBar::paintEvent(QPaintEvent*) {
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
    const double tx = std::max(x - w / 2, lastX + 4);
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
  p.drawText(QRectF(0, bar.top() - 4, m_left - 6, 20), Qt::AlignRight | Qt::AlignVCenter,
             QStringLiteral("parts"));
}

}  // namespace pickline::widgets::profile
