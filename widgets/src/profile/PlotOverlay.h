#pragma once
// Internal to pickline_widgets: what is drawn over one profile chart besides its series: the
// dashed boundary lines (segment or move ends), the labels above the top chart (t1..t7 or up /
// level / down) and the crosshair (line, dot, value box). Items live in the chart's scene and
// are positioned from times [s] on the visible range; the owner decides what to show. A time
// cursor (playback) belongs here too.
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
  //! Items for `chart`; `dotColor` fills the crosshair's dot.
  PlotOverlay(QChart* chart, const QColor& dotColor);

  //! Dashed vertical lines at `times` [s] inside the visible range [t0, t1].
  void placeBoundaries(const std::vector<double>& times, double t0, double t1);
  //! Labels centred over their time spans [s] above the plot area, in two rows when they would
  //! collide (top chart only).
  void placeLabels(const QStringList& labels, const std::vector<std::pair<double, double>>& spans, double t0,
                   double t1);
  //! Crosshair at pixel column x (chart coordinates) with the dot at `dot` and the value box text.
  void showCrosshair(double x, QPointF dot, bool dotVisible, const QString& text);
  void hideCrosshair();

 private:
  QChart* m_chart;
  std::vector<QGraphicsLineItem*> m_boundaryLines;
  std::vector<QGraphicsSimpleTextItem*> m_labels;
  QGraphicsLineItem* m_crossLine;
  QGraphicsEllipseItem* m_crossDot;
  QGraphicsRectItem* m_crossBox;
  QGraphicsSimpleTextItem* m_crossText;
};

}  // namespace pickline::widgets::profile
