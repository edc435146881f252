#pragma once
// Internal to pickline_widgets: the bar above the profile plots that shows where the move's
// distance L falls among R1, R2, R3 (the paper's parts I, I-II, II, III, Figures 4 and 5).
#include <QWidget>

#include "pickline/motion/scurve.hpp"

namespace pickline::widgets::profile {

class SegmentationBar : public QWidget {
 public:
  explicit SegmentationBar(QWidget* parent);

  //! The profile whose segmentation is shown; nullptr shows nothing.
  void setProfile(const motion::ScurveProfile* profile);
  //! Left and right ends of the bar [px], aligned with the plot areas below.
  void setPlotSpan(double left, double right);
  QSize sizeHint() const override { return {400, 38}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  motion::ScurveProfile m_profile;
  bool m_valid{false};
  double m_left;
  double m_right;
};

}  // namespace pickline::widgets::profile
