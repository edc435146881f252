#pragma once
// Internal to pickline_widgets: one of the four stacked profile plots with everything it owns:
// the chart and its view, the planned series (all samples, thinned to what is drawn), the live
// series, the dashed limits, the axes and the overlay. ProfilePlotWidget links four of them on
// one time axis.
#include <QList>
#include <QPointF>
#include <memory>
#include <utility>
#include <vector>

#include "pickline/motion/scurve.hpp"
#include "pickline/widgets/LineThinning.h"
#include "profile/PlotOverlay.h"
#include "profile/PlotView.h"

class QChart;
class QLineSeries;
class QValueAxis;
class QWidget;

namespace pickline::widgets::profile {

class ProfileChart {
 public:
  //! Plot `index` (0 jerk .. 3 position) with its view as a child of `parent`.
  ProfileChart(int index, QWidget* parent);
  ProfileChart(const ProfileChart&) = delete;
  ProfileChart& operator=(const ProfileChart&) = delete;

  [[nodiscard]] QChart* chart() const { return m_chart; }
  [[nodiscard]] PlotView* view() const { return m_view; }
  [[nodiscard]] QValueAxis* axisX() const { return m_axisX; }
  [[nodiscard]] QValueAxis* axisY() const { return m_axisY; }
  [[nodiscard]] QLineSeries* series() const { return m_series; }
  [[nodiscard]] PlotOverlay& overlay() { return *m_overlay; }

  //! The planned samples (owned by the caller, valid until the next call; t non-decreasing).
  void setSamples(const std::vector<motion::ProfileState>* samples) { m_samples = samples; }
  //! The dashed limit lines (upper, and lower for two-sided limits).
  void setLimits(const QList<QPointF>& upper, const QList<QPointF>& lower);
  //! Data and limits extent of the plot; the y axis shows it (and the live series) with a margin.
  void setExtent(double ymin, double ymax) { m_extent = {ymin, ymax}; }
  void applyYRange();
  //! Visible time range [s] with ticks every `step` [s] labelled with `format`.
  void setTimeRange(double t0, double t1, double step, const QString& format);

  //! Data -> pixel mapping of the plot area.
  [[nodiscard]] PixelScale pixelScale() const;
  //! Thins the visible samples into the drawn series and refreshes the live series. Only the
  //! visible samples (and one on each side) are converted to points, into a reused buffer.
  void rebuildSeries();
  void rebuildLive();
  void applyLiveScale();

  [[nodiscard]] RollingSeries& live() { return m_live; }
  [[nodiscard]] const RollingSeries& live() const { return m_live; }
  //! Appends to the live series; true when the y axis had to grow for them.
  bool appendLive(std::span<const QPointF> points);
  void clearLive();
  [[nodiscard]] QLineSeries* liveLine() const { return m_liveLine; }

 private:
  QChart* m_chart;
  PlotView* m_view;
  QLineSeries* m_series;
  QLineSeries* m_liveLine;
  QLineSeries* m_limitUpper;
  QLineSeries* m_limitLower;
  QValueAxis* m_axisX;
  QValueAxis* m_axisY;
  std::unique_ptr<PlotOverlay> m_overlay;
  int m_index;
  const std::vector<motion::ProfileState>* m_samples{nullptr};
  std::vector<QPointF> m_visible;
  RollingSeries m_live;
  std::pair<double, double> m_extent{0.0, 1.0};
};

}  // namespace pickline::widgets::profile
