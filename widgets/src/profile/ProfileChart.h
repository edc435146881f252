#pragma once
// Internal to pickline_widgets: one of the four stacked profile plots with everything it owns:
// the chart and its view, the planned series (all samples, thinned to what is drawn), the live
// series, the dashed limits, the axes and the overlay. ProfilePlotWidget links four of them on
// one time axis.
#include <QList>
#include <QPointF>
#include <QStringList>
#include <memory>
#include <utility>
#include <vector>

#include "pickline/motion/scurve.hpp"
#include "pickline/widgets/LineThinning.h"
#include "profile/PlotOverlay.h"
#include "profile/PlotView.h"

class QChart;
class QFont;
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
  //! The pinned samples drawn grey behind the planned ones (A/B comparison), or nullptr.
  void setPinnedSamples(const std::vector<motion::ProfileState>* samples) { m_pinned = samples; }
  //! Tracking mode: the other axes' samples (y, z), drawn beside the planned series in
  //! axisColor(k + 1), thinned like it; empty: none. The pointers stay the caller's.
  void setExtraSamples(std::vector<const std::vector<motion::ProfileState>*> samples);
  //! The drawn series of extra axis k (0: y, 1: z), or nullptr.
  [[nodiscard]] QLineSeries* extraLine(std::size_t k) const { return k < m_extraLines.size() ? m_extraLines[k] : nullptr; }
  //! The dashed limit lines (upper, and lower for two-sided limits).
  void setLimits(const QList<QPointF>& upper, const QList<QPointF>& lower);
  //! Extent of the samples (planned and pinned) and of the limit lines [the plot's unit]. The y
  //! axis fits the samples (and the live series) with a margin, and the limits too only when
  //! fitToLimits(); a limit off the scale is named in a note in the plot's corner.
  void setExtent(double ymin, double ymax) { m_extent = {ymin, ymax}; }
  void setLimitExtent(double ymin, double ymax) { m_limitExtent = {ymin, ymax}; }
  void setFitToLimits(bool on) { m_fitLimits = on; }
  [[nodiscard]] bool fitToLimits() const { return m_fitLimits; }
  void applyYRange();
  //! The y ticks drawn (values and labels) and the text of the off-scale note (empty if none).
  [[nodiscard]] const std::vector<double>& yTickValues() const { return m_tickValues; }
  [[nodiscard]] const QStringList& yTickLabels() const { return m_tickLabels; }
  [[nodiscard]] const QString& limitNote() const { return m_note; }
  //! Places the y labels, the axis title and the note for the current plot area.
  void placeYAxis();
  //! Width of the fixed y label column for the widget font `font` [px] (kWidestTickLabel).
  [[nodiscard]] static double labelColumnWidth(const QFont& font);
  //! Visible time range [s] with ticks every `step` [s] labelled with `format`.
  void setTimeRange(double t0, double t1, double step, const QString& format);

  //! Data -> pixel mapping of the plot area.
  [[nodiscard]] PixelScale pixelScale() const;
  //! Thins the visible samples into the drawn series and refreshes the live series. Only the
  //! visible samples (and one on each side) are converted to points, into a reused buffer.
  void rebuildSeries();
  void rebuildLive();
  void rebuildPinned();
  void applyLiveScale();

  [[nodiscard]] RollingSeries& live() { return m_live; }
  [[nodiscard]] const RollingSeries& live() const { return m_live; }
  //! Appends to the live series; true when the y axis had to grow for them.
  bool appendLive(std::span<const QPointF> points);
  void clearLive();
  [[nodiscard]] QLineSeries* liveLine() const { return m_liveLine; }
  [[nodiscard]] QLineSeries* pinnedLine() const { return m_pinnedLine; }

 private:
  QChart* m_chart;
  PlotView* m_view;
  QLineSeries* m_series;
  QLineSeries* m_liveLine;
  QLineSeries* m_pinnedLine;
  QLineSeries* m_limitUpper;
  QLineSeries* m_limitLower;
  QValueAxis* m_axisX;
  QValueAxis* m_axisY;
  std::unique_ptr<PlotOverlay> m_overlay;
  int m_index;
  const std::vector<motion::ProfileState>* m_samples{nullptr};
  const std::vector<motion::ProfileState>* m_pinned{nullptr};
  std::vector<QPointF> m_visible;
  std::vector<const std::vector<motion::ProfileState>*> m_extra;
  std::vector<QLineSeries*> m_extraLines;
  void rebuildExtra();
  RollingSeries m_live;
  std::pair<double, double> m_extent{0.0, 1.0};
  std::pair<double, double> m_limitExtent{0.0, 0.0};
  bool m_fitLimits{false};
  std::vector<double> m_tickValues;
  QStringList m_tickLabels;
  QString m_note;
  double m_column{0.0};
};

}  // namespace pickline::widgets::profile
