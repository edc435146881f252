#pragma once
//! \file Jerk, acceleration, velocity and position against time: four stacked Qt Charts with one
//! linked time axis, the segment boundaries t1..t7, the limits dashed, a crosshair across all four,
//! zoom/pan/reset, a door-path mode (up, level, down on one time axis) and a tracking mode (the
//! tracking pick's axes x, y, z on one time axis, its phases as the labelled spans).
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
  //! Tracking mode: the data has several axes (x along the belt as the main series, y, z beside it).
  [[nodiscard]] bool isTrackingMode() const;
  //! Points drawn for axis `axis` of the data (0: the main series, as seriesPoints(); 1, 2: y, z in
  //! tracking mode; empty for an axis the data does not have).
  [[nodiscard]] QList<QPointF> axisSeriesPoints(Quantity quantity, int axis) const;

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

  //! One executed move measured from the controller's feedback against its plan (the app layer
  //! measures and plans; the widget shows it in the readout bar under the summary).
  struct ExecutedMoveReadout {
    QString label;                //!< what was measured, e.g. "level move, L = 312.4 mm"
    double plannedDuration{0.0};  //!< [s]
    double measuredDuration{0.0};  //!< [s]
    double plannedPeak{0.0};      //!< planned peak speed [mm/s]
    double measuredPeak{0.0};     //!< measured peak speed [mm/s]
  };
  //! Shows the executed move in the readout bar: "executed - planned" duration and peak speed.
  void setExecutedMove(const ExecutedMoveReadout& move);
  void clearExecutedMove();
  [[nodiscard]] bool hasExecutedMove() const;
  //! The readout's text for it (rich text, empty when none is set).
  [[nodiscard]] QString executedReadout() const;

  //! y axes: fitted to the samples (default; a limit off the scale is named in the plot's corner)
  //! or to the samples and the limit lines.
  void setFitToLimits(bool on);
  [[nodiscard]] bool fitToLimits() const;
  //! The y tick labels drawn on one plot, and its note about limits off the scale.
  [[nodiscard]] QStringList yTickLabels(Quantity quantity) const;
  [[nodiscard]] QString limitNote(Quantity quantity) const;

  //! Two measurement cursors A and B (vertical lines on all four plots, dragged with the mouse).
  //! Enabling puts them at 1/3 and 2/3 of the visible range unless they are inside it already.
  void setCursorsEnabled(bool on);
  [[nodiscard]] bool cursorsEnabled() const;
  void setCursorTimes(double tA, double tB);
  [[nodiscard]] QPointF cursorTimes() const;
  //! Value of a plot at time t [s] (linear between samples, jerk piecewise constant).
  [[nodiscard]] double valueAt(Quantity quantity, double t) const;
  //! "A 0.2000 s  B 0.6000 s  Δt = 0.4000 s  Δj = …  Δa = …  Δv = …  Δs = …", empty when off.
  [[nodiscard]] QString cursorReadout() const;

  //! A/B comparison: pins the current data (A), drawn grey dashed behind every later profile (B).
  void pinCurrent();
  void clearPinned();
  [[nodiscard]] bool hasPinned() const;
  //! The pinned data (empty when nothing is pinned).
  [[nodiscard]] const ProfilePlotData& pinnedData() const;
  //! Points drawn for the pinned profile on one plot.
  [[nodiscard]] QList<QPointF> pinnedSeriesPoints(Quantity quantity) const;
  //! "A (pinned): T = … s … | B (now): T = … s … | ΔT = … s", empty when nothing is pinned.
  [[nodiscard]] QString pinnedReadout() const;

  //! The shared time cursor (playback of a pick cycle, issue 13 section 3) at t [s] on the plots'
  //! time axis; NaN hides it.
  void setTimeCursor(double t);
  [[nodiscard]] double timeCursor() const;

  //! Marks the plots as stale: an input is invalid and they show the last valid plan; `reason`
  //! (the invalid field) is shown in a banner over them. Empty clears it.
  void setStale(const QString& reason);
  [[nodiscard]] QString staleReason() const;

  //! A line added under the plotted moves' parameters in exports (e.g. the cell, v_c, T_s).
  void setExportCaption(const QString& text);
  //! The caption of an export: the app's line and the parameters of every plotted move.
  [[nodiscard]] QString exportCaption() const;
  //! Saves one plot (or, with quantity < 0, all four stacked with the segmentation bar) as PNG or
  //! SVG by the file's suffix, under the caption; without the header and its buttons.
  bool exportImage(const QString& fileName, int quantity = -1);

 signals:
  void crosshairMoved(double t);
  void timeRangeChanged(double t0, double t1);
  void cursorsChanged();
  void pinnedChanged(bool pinned);

 protected:
  void resizeEvent(QResizeEvent* event) override;

 private:
  struct Private;
  std::unique_ptr<Private> d;
};

}  // namespace pickline::widgets
