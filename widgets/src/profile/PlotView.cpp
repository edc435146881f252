#include "profile/PlotView.h"

#include <QContextMenuEvent>
#include <QMouseEvent>
#include <QWheelEvent>
#include <cmath>
#include <limits>

#include "profile/PlotStyle.h"

namespace pickline::widgets::profile {

PlotView::PlotView(QChart* chart, QWidget* parent) : QChartView(chart, parent) {
  setRubberBand(QChartView::HorizontalRubberBand);
  setRenderHint(QPainter::Antialiasing, true);
  setMouseTracking(true);
  setFrameShape(QFrame::NoFrame);
  setMinimumHeight(64);  // four of them fit a 1280x720 screen with the docks open
}

QMargins PlotView::baseMargins() const { return {leftRoom, first ? kTopLabelRoom : 2, 14, 2}; }

void PlotView::resizeEvent(QResizeEvent* e) {
  QChartView::resizeEvent(e);
  if (onLayout) onLayout();
}

void PlotView::mouseMoveEvent(QMouseEvent* e) {
  if (m_cursorDrag) {
    const QPointF chartPos = chart()->mapFromScene(mapToScene(e->position().toPoint()));
    if (onCursorDrag) onCursorDrag(chart()->mapToValue(chartPos).x());
    if (onHover) onHover(chart()->mapToValue(chartPos).x());
    e->accept();
    return;
  }
  if (m_panning) {
    const double dx = e->position().x() - m_lastPan.x();
    m_lastPan = e->position();
    if (onPanPixels) onPanPixels(dx);
    e->accept();
    return;
  }
  if (onHover) {
    const QPointF chartPos = chart()->mapFromScene(mapToScene(e->position().toPoint()));
    if (chart()->plotArea().adjusted(0, -4, 0, 4).contains(chartPos))
      onHover(chart()->mapToValue(chartPos).x());
    else
      onHover(std::numeric_limits<double>::quiet_NaN());
  }
  QChartView::mouseMoveEvent(e);
}

void PlotView::leaveEvent(QEvent* e) {
  if (onHover) onHover(std::numeric_limits<double>::quiet_NaN());
  QChartView::leaveEvent(e);
}

void PlotView::mousePressEvent(QMouseEvent* e) {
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
  if (e->button() == Qt::LeftButton && onCursorGrab) {
    const QPointF chartPos = chart()->mapFromScene(mapToScene(e->position().toPoint()));
    if (onCursorGrab(chartPos.x())) {  // a cursor line was hit: drag it, no rubber band
      m_cursorDrag = true;
      setCursor(Qt::SizeHorCursor);
      e->accept();
      return;
    }
  }
  QChartView::mousePressEvent(e);
}

void PlotView::mouseReleaseEvent(QMouseEvent* e) {
  if (m_cursorDrag) {
    m_cursorDrag = false;
    unsetCursor();
    if (onCursorRelease) onCursorRelease();
    e->accept();
    return;
  }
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
  // The rubber band is a child widget: the strip of viewport under its border is repainted only
  // partly when it hides, which left 1-px marks. Repaint the whole viewport once.
  viewport()->update();
  scene()->update();
}

void PlotView::mouseDoubleClickEvent(QMouseEvent* e) {
  if (e->button() == Qt::LeftButton && onReset) onReset();
  e->accept();
}

void PlotView::wheelEvent(QWheelEvent* e) {
  const QPointF chartPos = chart()->mapFromScene(mapToScene(e->position().toPoint()));
  const double t = chart()->mapToValue(chartPos).x();
  const double steps = e->angleDelta().y() / 120.0;
  if (onZoom && steps != 0.0) onZoom(t, std::pow(0.8, steps));
  e->accept();
}

void PlotView::contextMenuEvent(QContextMenuEvent* e) {
  if (onContextMenu) onContextMenu(e->globalPos());
  e->accept();
}

void PlotView::keyPressEvent(QKeyEvent* e) {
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

}  // namespace pickline::widgets::profile
