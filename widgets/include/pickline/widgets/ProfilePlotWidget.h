#pragma once
//! \file Jerk, acceleration, velocity and position against time: four stacked Qt Charts with one
//! linked time axis, the segment boundaries t1..t7, the limits dashed, a crosshair across all four,
//! zoom/pan/reset, and a door-path mode (up, level, down on one time axis).
//!
//! The widget draws what the app layer planned and sampled; it never plans.

#include "pickline/motion/scurve.hpp"

#include <QList>
#include <QPointF>
#include <QWidget>

#include <memory>
#include <string>
#include <vector>

namespace pickline::widgets {

//! One planned move placed on the plots' common time axis.
struct PlotMove {
  std::string label;             //!< "level", "up", "down"
  double timeOffset{0.0};        //!< start of the move on the common axis [s]
  double positionOffset{0.0};    //!< path length already covered at its start [mm]
  motion::ScurveProfile profile; //!< the move as planned by the core
};

//! What the plots show: one move (S-curve mode) or several (door-path mode), and the samples.
struct ProfilePlotData {
  std::vector<PlotMove> moves;                //!< one: S-curve mode; more: door-path mode
  std::vector<motion::ProfileState> samples;  //!< t [s] on the common axis, j, a, v, s (s cumulative)
};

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

  //! Visible time range [s] (the same on all four plots).
  [[nodiscard]] QPointF timeRange() const;
  void setTimeRange(double t0, double t1);
  void resetZoom();

  //! Puts the crosshair at time t [s] on all four plots (as hovering does); NaN hides it.
  void setCrosshairTime(double t);
  [[nodiscard]] double crosshairTime() const;
  //! "t = … s, j = …, a = …, v = …, s = …" at the crosshair, empty when hidden.
  [[nodiscard]] QString crosshairReadout() const;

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
