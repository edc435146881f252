#include "profile/PlotOverlay.h"

#include <QBrush>
#include <QChart>
#include <QFont>
#include <QGraphicsEllipseItem>
#include <QGraphicsLineItem>
#include <QGraphicsRectItem>
#include <QGraphicsSimpleTextItem>
#include <QPen>
#include <initializer_list>

#include "profile/PlotStyle.h"

namespace pickline::widgets::profile {

PlotOverlay::PlotOverlay(QChart* chart, const QColor& dotColor)
    : m_chart(chart),
      m_crossLine(new QGraphicsLineItem(chart)),
      m_crossDot(new QGraphicsEllipseItem(-4, -4, 8, 8, chart)),
      m_crossBox(new QGraphicsRectItem(chart)),
      m_crossText(new QGraphicsSimpleTextItem(m_crossBox)) {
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
    QFont f = t->font();
    f.setPointSizeF(f.pointSizeF() * 0.9);
    t->setFont(f);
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

}  // namespace pickline::widgets::profile
