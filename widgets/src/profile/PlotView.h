#pragma once
// Internal to pickline_widgets: one of the four profile plots. It turns mouse and keys into
// requests (hover at time t, zoom about t, pan by pixels, reset, context menu) and leaves what
// they do to its owner, so the four plots stay linked.
#include <QChartView>
#include <functional>

namespace pickline::widgets::profile {

class PlotView : public QChartView {
 public:
  PlotView(QChart* chart, QWidget* parent);

  std::function<void(double)> onHover;         // time [s], NaN on leave
  std::function<void(double, double)> onZoom;  // zoom about time [s] (NaN: the middle) by factor
  std::function<void(double)> onPanPixels;     // dx [px]
  std::function<void()> onReset;
  std::function<void(QPoint)> onContextMenu;  // global position
  std::function<void()> onLayout;             // the view was resized
  bool first{false};                          // the top plot (room for the t1..t7 labels)
  int leftRoom{60};                           // the y label column and the axis title [px]
  //! Measurement cursors: grab a cursor line at a pixel x of the chart (true if one was hit),
  //! then drag it to time t [s], then release.
  std::function<bool(double)> onCursorGrab;
  std::function<void(double)> onCursorDrag;
  std::function<void()> onCursorRelease;

  //! Margins before alignment: room for the t1..t7 labels above the top plot.
  [[nodiscard]] QMargins baseMargins() const;

 protected:
  void resizeEvent(QResizeEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void leaveEvent(QEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void mouseDoubleClickEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void contextMenuEvent(QContextMenuEvent* e) override;
  void keyPressEvent(QKeyEvent* e) override;

 private:
  bool m_panning{false};
  bool m_cursorDrag{false};
  QPointF m_lastPan;
};

}  // namespace pickline::widgets::profile
