#pragma once
//! \file Joint space of a move (issue 13, section 2): q1..q4, their velocities and accelerations
//! over the move from the 1 ms inverse-kinematics check, against the joint limits. Three plots
//! share the time axis; each joint is drawn as a fraction of its limit [%] (positions: of the
//! half range about its middle, so the limits are the lines at +-100 %), so the four joints fit
//! one axis and a value beyond a limit is beyond the red line. The summary gives the peaks in the
//! joints' own units (deg, deg/s, deg/s^2; mm.. for q3) and the check's first violation.

#include <QStringList>
#include <QWidget>
#include <memory>
#include <optional>
#include <vector>

#include "pickline/kinematics/joint_feasibility.hpp"

namespace pickline::widgets {

class JointPlotWidget : public QWidget {
  Q_OBJECT
 public:
  //! Position, velocity, acceleration.
  enum class Quantity { Position = 0, Velocity = 1, Acceleration = 2 };

  explicit JointPlotWidget(QWidget* parent = nullptr);
  ~JointPlotWidget() override;

  //! Shows the joints of a checked move (JointTrajectory) for `robot`'s limits; `title` names the move.
  void setTrajectory(const kinematics::JointTrajectory& trajectory, const kinematics::ScaraParameters& robot,
                     const QString& title = {});
  //! Nothing to show (`reason` in the summary).
  void clear(const QString& reason);

  //! Fraction of the limit [%] plotted for a joint's value (what the plots draw): positions
  //! 100 * (q - mid) / half range, rates 100 * value / limit.
  [[nodiscard]] static double percentOfLimit(const kinematics::ScaraParameters& robot, Quantity quantity, int joint,
                                             double value);
  //! The plotted points of one joint on one plot (t [s], % of the limit).
  [[nodiscard]] QList<QPointF> seriesPoints(Quantity quantity, int joint) const;
  [[nodiscard]] QString summaryText() const;

 private:
  struct Private;
  std::unique_ptr<Private> d;
};

}  // namespace pickline::widgets
