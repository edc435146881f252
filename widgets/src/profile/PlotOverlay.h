#pragma once
// Internal to pickline_widgets: what is drawn over one profile chart besides its series: the
// dashed boundary lines (segment or move ends), the labels above the top chart (t1..t7 or up /
// level / down), the y tick labels and the axis title in a fixed-width column, a note for limits
// off the y scale, the crosshair (line, dot, value box), the two measurement cursors A and B and
// the shared time cursor (playback). Items live in the chart's scene and are positioned from
// times [s] on the visible range; the owner decides what to show.
#include <QColor>
#include <QPointF>
#include <QStringList>
#include <utility>
#include <vector>

class QChart;
class QGraphicsEllipseItem;
class QGraphicsLineItem;
class QGraphicsRectItem;
class QGraphicsSimpleTextItem;

namespace pickline::widgets::profile {

class PlotOverlay {
 public:
  //! Items for `chart`; `dotColor` fills the crosshair's dot and colours the axis title.
  PlotOverlay(QChart* chart, const QColor& dotColor);

  //! Dashed vertical lines at `times` [s] inside the visible range [t0, t1].
  void placeBoundaries(const std::vector<double>& times, double t0, double t1);
  //! Labels centred over their time spans [s] above the plot area, in two rows when they would
  //! collide (top chart only).
  void placeLabels(const QStringList& labels, const std::vector<std::pair<double, double>>& spans, double t0,
                   double t1);
  //! The y tick labels at `values` (the visible y range is [y0, y1]) right-aligned in the
  //! `columnWidth` px left of the plot area, and the rotated axis `title` left of them.
  void placeYAxis(const std::vector<double>& values, const QStringList& labels, double y0, double y1,
                  const QString& title, double columnWidth);
  //! The time axis' title left of its tick labels, under the plot area (bottom chart).
  void placeTimeTitle(const QString& text);
  //! A note in the plot area's top right corner (e.g. a limit off the y scale); empty hides it.
  void setNote(const QString& text);
  //! Crosshair at pixel column x (chart coordinates) with the dot at `dot` and the value box text.
  void showCrosshair(double x, QPointF dot, bool dotVisible, const QString& text);
  void hideCrosshair();
  //! Measurement cursor 0 (A) or 1 (B) at time t [s] of [t0, t1]; NaN or outside hides it. The
  //! tag ("A", "B") is drawn above the plot area when `tagged` (top chart).
  void placeCursor(int index, double t, double t0, double t1, bool tagged);
  //! The shared time cursor (playback, section 3 of issue 13) at t [s]; NaN hides it.
  void placeTimeCursor(double t, double t0, double t1);

  //! Texts and positions, for tests.
  [[nodiscard]] QStringList yLabelTexts() const;
  [[nodiscard]] QString note() const;
  [[nodiscard]] bool cursorVisible(int index) const;

 private:
  QChart* m_chart;
  std::vector<QGraphicsLineItem*> m_boundaryLines;
  std::vector<QGraphicsSimpleTextItem*> m_labels;
  std::vector<QGraphicsSimpleTextItem*> m_yLabels;
  QGraphicsSimpleTextItem* m_yTitle;
  QGraphicsSimpleTextItem* m_note;
  QGraphicsLineItem* m_crossLine;
  QGraphicsEllipseItem* m_crossDot;
  QGraphicsRectItem* m_crossBox;
  QGraphicsSimpleTextItem* m_crossText;
  QGraphicsLineItem* m_cursorLines[2];
  QGraphicsSimpleTextItem* m_cursorTags[2];
  QGraphicsLineItem* m_timeCursor;
  QGraphicsSimpleTextItem* m_timeTitle{nullptr};
};

}  // namespace pickline::widgets::profile
