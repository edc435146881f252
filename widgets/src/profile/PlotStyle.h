#pragma once
// Internal to pickline_widgets: the four stacked profile plots' names, units and colours, and how
// a sample's value is read and formatted for each of them.
#include <QColor>
#include <QString>
#include <array>
#include <cmath>

#include "pickline/motion/scurve.hpp"

namespace pickline::widgets::profile {

inline constexpr int kPlots = 4;             // jerk, acceleration, velocity, position (top to bottom)
inline constexpr int kTopLabelRoom = 26;     // px above the jerk plot for the t1..t7 labels
inline constexpr double kLeftMargin = 84.0;  // default x of the plot areas (segmentation bar)
inline constexpr double kRightMargin = 16.0;

struct PlotStyle {
  const char* title;
  const char* symbol;
  const char* unit;
  QColor color;
};

inline const std::array<PlotStyle, kPlots>& styles() {
  static const std::array<PlotStyle, kPlots> s{{
      {"jerk", "j", "mm/s³", QColor(0x7b, 0x32, 0x94)},
      {"acceleration", "a", "mm/s²", QColor(0xe6, 0x61, 0x01)},
      {"velocity", "v", "mm/s", QColor(0x1f, 0x78, 0xb4)},
      {"position", "s", "mm", QColor(0x2c, 0x8c, 0x2c)},
  }};
  return s;
}

//! The value plot `q` shows of one sample.
inline double valueOf(const motion::ProfileState& s, int q) {
  switch (q) {
    case 0:
      return s.j;
    case 1:
      return s.a;
    case 2:
      return s.v;
    default:
      return s.s;
  }
}

inline QString formatValue(double v) {
  const double a = std::abs(v);
  if (a >= 1000.0) return QString::number(v, 'f', 0);
  if (a >= 10.0) return QString::number(v, 'f', 1);
  return QString::number(v, 'f', 3);
}

inline const QColor kLimitColor(0xd6, 0x27, 0x28);
inline const QColor kBoundaryColor(0x70, 0x70, 0x70);
inline const QColor kCrosshairColor(0x20, 0x20, 0x20);
//! The live (executed) series drawn over the planned one.
inline const QColor kLiveColor(0x11, 0x11, 0x11);

//! Round tick step (1, 2 or 5 x 10^k) for about `span / divisions` per tick.
inline double niceStep(double span, double divisions) {
  const double raw = span / divisions;
  const double p10 = std::pow(10.0, std::floor(std::log10(std::max(raw, 1e-300))));
  return raw <= p10 ? p10 : raw <= 2 * p10 ? 2 * p10 : raw <= 5 * p10 ? 5 * p10 : 10 * p10;
}

}  // namespace pickline::widgets::profile
