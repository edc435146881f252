#pragma once
//! \file Jerk, acceleration, velocity and position against time: four stacked Qt Charts with one
//! linked time axis, the segment boundaries t1..t7, the limits dashed, a crosshair across all four,
//! zoom/pan/reset, and a door-path mode (up, level, down on one time axis).
//!
//! The widget draws what the app layer planned and sampled; it never plans. A live series per
//! plot (e.g. the executed TCP speed from an 8 ms feedback) can be appended over the planned
//! profile: a rolling window, thinned incrementally (pickline/widgets/LineThinning.h).

#include "pickline/widgets/LineThinning.h"
#include "pickline/widgets/ProfilePlotData.h"

#include <QList>
#include <QPointF>
#include <QWidget>

#include <memory>
#include <span>
#include <vector>

namespace pickline::widgets {

class ProfilePlotWidget : public QWidget {
  Q_OBJECT
 public:
  //! The four stacked plots, top to bottom.
  enum class Quantity { Jerk = 0, Acceleration = 1, Velocity = 2, Position = 3 };
  Q_ENUM(Quantity)

  explicit ProfilePlotWidget(QWidget* parent = nullptr);
  ~ProfilePlotWidget() override;

  //! Replaces what is drawn (keeps the zoom if the time span did not change).
  void setData(const ProfilePlotData& data);
  void setData(ProfilePlotData&& data);
  [[nodiscard]] const ProfilePlotData& data() const;
  [[nodiscard]] bool isDoorPathMode() const;

  //! Points drawn by the main series of one plot (t [s], value [unit]): the samples of the
  //! visible time range that the line needs to look like all of them (at most 0.25 px off).
  [[nodiscard]] QList<QPointF> seriesPoints(Quantity quantity) const;
  //! Every sample of one plot (jerk with the extra points of its steps).
  [[nodiscard]] QList<QPointF> samplePoints(Quantity quantity) const;
  //! Boundary times [s] drawn as dashed lines, and their labels ("t1".."t7", "up", ...).
  [[nodiscard]] std::vector<double> boundaryTimes() const;
  [[nodiscard]] QStringList segmentLabels() const;
  //! The summary line above the plots (duration, peak, part, R1..R3).
  [[nodiscard]] QString summaryText() const;

  //! y range of one plot [its unit]: the planned data and limits with a margin, grown to the live
  //! series.
  [[nodiscard]] QPointF valueRange(Quantity quantity) const;

  //! Visible time range [s] (the same on all four plots).
  [[nodiscard]] QPointF timeRange() const;
  void setTimeRange(double t0, double t1);
  void resetZoom();

  //! Puts the crosshair at time t [s] on all four plots (as hovering does); NaN hides it.
  void setCrosshairTime(double t);
  [[nodiscard]] double crosshairTime() const;
  //! "t = … s, j = …, a = …, v = …, s = …" at the crosshair, empty when hidden.
  [[nodiscard]] QString crosshairReadout() const;

  //! Appends points (t [s] on the plots' time axis, value [the plot's unit], t increasing) to the
  //! live series of one plot, drawn over the planned profile. Only the last liveWindow() seconds
  //! are kept; an append thins only the new points' pixel columns; the y axis grows to show
  //! them. setData() keeps the live series (clear it when a new move starts).
  void appendLiveSamples(Quantity quantity, std::span<const QPointF> samples);
  void appendLiveSample(Quantity quantity, double t, double value);
  void clearLiveSeries();
  void clearLiveSeries(Quantity quantity);
  //! Width of the live window [s] (default 10 s; > 0).
  void setLiveWindow(double seconds);
  [[nodiscard]] double liveWindow() const;
  //! The live samples held and the points drawn for them (t [s], value).
  [[nodiscard]] const RollingSeries& liveSeries(Quantity quantity) const;
  [[nodiscard]] QList<QPointF> liveSeriesPoints(Quantity quantity) const;

  //! Saves one plot (or, with quantity < 0, all four stacked) as PNG or SVG by the file's suffix.
  bool exportImage(const QString& fileName, int quantity = -1);

 signals:
  void crosshairMoved(double t);
  void timeRangeChanged(double t0, double t1);

 protected:
  void resizeEvent(QResizeEvent* event) override;

 private:
  struct Private;
  std::unique_ptr<Private> d;
};

}  // namespace pickline::widgets
