#include "profile/PlotOverlay.h"

#include <QBrush>
#include <QChart>
#include <QFont>
#include <QGraphicsEllipseItem>
#include <QGraphicsLineItem>
#include <QGraphicsRectItem>
#include <QGraphicsSimpleTextItem>
#include <QPen>
#include <cmath>
#include <initializer_list>

#include "profile/PlotStyle.h"

namespace pickline::widgets::profile {

namespace {

QFont smaller(QFont f, double factor) {
  f.setPointSizeF(std::max(6.5, f.pointSizeF() * factor));
  return f;
}

}  // namespace

PlotOverlay::PlotOverlay(QChart* chart, const QColor& dotColor)
    : m_chart(chart),
      m_yTitle(new QGraphicsSimpleTextItem(chart)),
      m_note(new QGraphicsSimpleTextItem(chart)),
      m_crossLine(new QGraphicsLineItem(chart)),
      m_crossDot(new QGraphicsEllipseItem(-4, -4, 8, 8, chart)),
      m_crossBox(new QGraphicsRectItem(chart)),
      m_crossText(new QGraphicsSimpleTextItem(m_crossBox)),
      m_cursorLines{new QGraphicsLineItem(chart), new QGraphicsLineItem(chart)},
      m_cursorTags{new QGraphicsSimpleTextItem(chart), new QGraphicsSimpleTextItem(chart)},
      m_timeCursor(new QGraphicsLineItem(chart)) {
  m_crossLine->setPen(QPen(kCrosshairColor, 1, Qt::SolidLine));
  m_crossLine->setZValue(20);
  m_crossDot->setBrush(dotColor);
  m_crossDot->setPen(QPen(Qt::white, 1.5));
  m_crossDot->setZValue(21);
  m_crossBox->setBrush(QColor(255, 255, 255, 230));
  m_crossBox->setPen(QPen(QColor(0xa0, 0xa0, 0xa0), 1));
  m_crossBox->setZValue(22);
  m_crossText->setBrush(QColor(0x20, 0x20, 0x20));
  for (QGraphicsItem* it : std::initializer_list<QGraphicsItem*>{m_crossLine, m_crossDot, m_crossBox})
    it->hide();
  m_yTitle->setBrush(dotColor);
  m_yTitle->setFont(smaller(m_yTitle->font(), 0.85));
  m_yTitle->setRotation(-90.0);
  m_note->setBrush(kLimitColor.darker(120));
  m_note->setFont(smaller(m_note->font(), 0.8));
  m_note->setZValue(15);
  m_note->hide();
  for (int i = 0; i < 2; ++i) {
    m_cursorLines[i]->setPen(QPen(kCursorColors[i], 1.5, Qt::SolidLine));
    m_cursorLines[i]->setZValue(18);
    m_cursorLines[i]->hide();
    m_cursorTags[i]->setText(i == 0 ? QStringLiteral("A") : QStringLiteral("B"));
    m_cursorTags[i]->setBrush(kCursorColors[i]);
    QFont f = m_cursorTags[i]->font();
    f.setBold(true);
    m_cursorTags[i]->setFont(f);
    m_cursorTags[i]->setZValue(18);
    m_cursorTags[i]->hide();
  }
  m_timeCursor->setPen(QPen(kTimeCursorColor, 2.0));
  m_timeCursor->setZValue(19);
  m_timeCursor->hide();
}

void PlotOverlay::placeBoundaries(const std::vector<double>& times, double t0, double t1) {
  while (m_boundaryLines.size() < times.size()) {
    auto* l = new QGraphicsLineItem(m_chart);
    l->setPen(QPen(kBoundaryColor, 1, Qt::DashLine));
    l->setZValue(5);
    m_boundaryLines.push_back(l);
  }
  const QRectF area = m_chart->plotArea();
  for (std::size_t k = 0; k < m_boundaryLines.size(); ++k) {
    auto* line = m_boundaryLines[k];
    if (k >= times.size() || times[k] < t0 || times[k] > t1 || t1 <= t0) {
      line->hide();
      continue;
    }
    const double x = area.left() + (times[k] - t0) / (t1 - t0) * area.width();
    line->setLine(x, area.top(), x, area.bottom());
    line->show();
  }
}

void PlotOverlay::placeLabels(const QStringList& labels, const std::vector<std::pair<double, double>>& spans,
                              double t0, double t1) {
  while (m_labels.size() < static_cast<std::size_t>(labels.size())) {
    auto* t = new QGraphicsSimpleTextItem(m_chart);
    t->setBrush(QColor(0x30, 0x30, 0x30));
    t->setFont(smaller(t->font(), 0.9));
    m_labels.push_back(t);
  }
  const QRectF area = m_chart->plotArea();
  double lastRight[2] = {-1e9, -1e9};
  for (std::size_t k = 0; k < m_labels.size(); ++k) {
    auto* item = m_labels[k];
    if (k >= static_cast<std::size_t>(labels.size()) || k >= spans.size() || t1 <= t0) {
      item->hide();
      continue;
    }
    const double mid = 0.5 * (spans[k].first + spans[k].second);
    if (mid < t0 || mid > t1) {
      item->hide();
      continue;
    }
    item->setText(labels[static_cast<int>(k)]);
    const double x = area.left() + (mid - t0) / (t1 - t0) * area.width();
    const double w = item->boundingRect().width();
    int row = (x - w / 2 > lastRight[0] + 2) ? 0 : 1;
    if (row == 1 && x - w / 2 <= lastRight[1] + 2) row = 0;  // both rows busy: overlap the top one
    item->setPos(x - w / 2, area.top() - (row == 0 ? 24 : 13));
    lastRight[row] = x + w / 2;
    item->show();
  }
}

void PlotOverlay::placeYAxis(const std::vector<double>& values, const QStringList& labels, double y0, double y1,
                             const QString& title, double columnWidth) {
  const QRectF area = m_chart->plotArea();
  while (m_yLabels.size() < values.size()) {
    auto* t = new QGraphicsSimpleTextItem(m_chart);
    t->setBrush(QColor(0x40, 0x40, 0x40));
    t->setFont(smaller(t->font(), 0.85));
    m_yLabels.push_back(t);
  }
  for (std::size_t k = 0; k < m_yLabels.size(); ++k) {
    auto* item = m_yLabels[k];
    if (k >= values.size() || k >= static_cast<std::size_t>(labels.size()) || !(y1 > y0)) {
      item->hide();
      continue;
    }
    if (item->text() != labels[static_cast<int>(k)]) item->setText(labels[static_cast<int>(k)]);
    const QRectF br = item->boundingRect();
    const double y = area.bottom() - (values[k] - y0) / (y1 - y0) * area.height();
    // A label crossing the plot's top or bottom edge would touch the neighbouring plot's labels.
    if (y - br.height() / 2.0 < area.top() - 1.5 || y + br.height() / 2.0 > area.bottom() + 1.5) {
      item->hide();
      continue;
    }
    item->setPos(area.left() - 5.0 - br.width(), y - br.height() / 2.0);
    item->show();
  }
  if (m_yTitle->text() != title) m_yTitle->setText(title);
  const QRectF tb = m_yTitle->boundingRect();
  // Rotated by -90 degrees about its origin: the text runs upwards, its height is now its width.
  const double x = std::max(0.0, area.left() - 5.0 - columnWidth - tb.height() - 2.0);
  m_yTitle->setPos(x, area.center().y() + tb.width() / 2.0);
}

void PlotOverlay::placeTimeTitle(const QString& text) {
  if (!m_timeTitle) {
    m_timeTitle = new QGraphicsSimpleTextItem(m_chart);
    m_timeTitle->setBrush(QColor(0x40, 0x40, 0x40));
    m_timeTitle->setFont(smaller(m_timeTitle->font(), 0.85));
  }
  if (m_timeTitle->text() != text) m_timeTitle->setText(text);
  const QRectF area = m_chart->plotArea();
  m_timeTitle->setPos(area.left() - 22.0 - m_timeTitle->boundingRect().width(), area.bottom() + 3.0);
}

void PlotOverlay::setNote(const QString& text) {
  if (text.isEmpty()) {
    m_note->hide();
    return;
  }
  if (m_note->text() != text) m_note->setText(text);
  const QRectF area = m_chart->plotArea();
  m_note->setPos(area.right() - m_note->boundingRect().width() - 4.0, area.top() + 1.0);
  m_note->show();
}

void PlotOverlay::showCrosshair(double x, QPointF dot, bool dotVisible, const QString& text) {
  const QRectF area = m_chart->plotArea();
  m_crossLine->setLine(x, area.top(), x, area.bottom());
  m_crossDot->setPos(dot);
  m_crossText->setText(text);
  const QRectF br = m_crossText->boundingRect();
  m_crossText->setPos(4, 2);
  m_crossBox->setRect(0, 0, br.width() + 8, br.height() + 4);
  double bx = x + 8;
  if (bx + br.width() + 8 > area.right()) bx = x - br.width() - 16;
  m_crossBox->setPos(bx, area.top() + 4);
  m_crossLine->show();
  m_crossDot->setVisible(dotVisible);
  m_crossBox->show();
}

void PlotOverlay::hideCrosshair() {
  m_crossLine->hide();
  m_crossDot->hide();
  m_crossBox->hide();
}

void PlotOverlay::placeCursor(int index, double t, double t0, double t1, bool tagged) {
  if (index < 0 || index > 1) return;
  auto* line = m_cursorLines[index];
  auto* tag = m_cursorTags[index];
  if (!std::isfinite(t) || t < t0 || t > t1 || !(t1 > t0)) {
    line->hide();
    tag->hide();
    return;
  }
  const QRectF area = m_chart->plotArea();
  const double x = area.left() + (t - t0) / (t1 - t0) * area.width();
  line->setLine(x, area.top(), x, area.bottom());
  line->show();
  if (tagged) {
    tag->setPos(x + 3.0, area.top() + 1.0);  // inside: the t1..t7 labels are above
    tag->show();
  } else {
    tag->hide();
  }
}

void PlotOverlay::placeTimeCursor(double t, double t0, double t1) {
  if (!std::isfinite(t) || t < t0 || t > t1 || !(t1 > t0)) {
    m_timeCursor->hide();
    return;
  }
  const QRectF area = m_chart->plotArea();
  const double x = area.left() + (t - t0) / (t1 - t0) * area.width();
  m_timeCursor->setLine(x, area.top(), x, area.bottom());
  m_timeCursor->show();
}

QStringList PlotOverlay::yLabelTexts() const {
  QStringList out;
  for (const auto* item : m_yLabels)
    if (item->isVisible()) out << item->text();
  return out;
}

QString PlotOverlay::note() const { return m_note->isVisible() ? m_note->text() : QString(); }

bool PlotOverlay::cursorVisible(int index) const {
  return index >= 0 && index < 2 && m_cursorLines[index]->isVisible();
}

}  // namespace pickline::widgets::profile
