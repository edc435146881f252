#pragma once
// Internal to pickline_widgets: the four stacked profile plots' names, units and colours, and how
// a sample's value is read and formatted for each of them.
#include <QColor>
#include <QString>
#include <QStringList>
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "pickline/motion/scurve.hpp"

namespace pickline::widgets::profile {

inline constexpr int kPlots = 4;             // jerk, acceleration, velocity, position (top to bottom)
inline constexpr int kTopLabelRoom = 26;     // px above the jerk plot for the t1..t7 labels
inline constexpr double kLeftMargin = 84.0;  // default x of the plot areas (segmentation bar)
inline constexpr double kRightMargin = 16.0;
//! The widest y tick label any plot draws: the label column has this fixed width, so labels are
//! never elided and the four plot areas start at the same x whatever their values.
inline constexpr const char* kWidestTickLabel = "-888.8k";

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

//! Tracking mode: the colour of axis k >= 1 (y, z; axis 0 is drawn in the plot's own colour) and
//! the dash of every axis as the summary's legend writes it.
inline QColor axisColor(int k) {
  return k == 1 ? QColor(0x55, 0x55, 0x55) : QColor(0xc0, 0x30, 0x80);
}
inline const char* axisDash(int k) { return k == 0 ? "━" : k == 1 ? "╍" : "┈"; }

inline const QColor kLimitColor(0xd6, 0x27, 0x28);
inline const QColor kBoundaryColor(0x70, 0x70, 0x70);
inline const QColor kCrosshairColor(0x20, 0x20, 0x20);
//! The live (executed) series drawn over the planned one.
inline const QColor kLiveColor(0x11, 0x11, 0x11);
//! The pinned profile (A/B comparison): grey behind the current one.
inline const QColor kPinnedColor(0x9a, 0x9a, 0x9a);
//! Measurement cursors A and B, and the shared time cursor (playback).
inline const std::array<QColor, 2> kCursorColors{QColor(0x1d, 0x35, 0x57), QColor(0xb3, 0x58, 0x06)};
inline const QColor kTimeCursorColor(0x2c, 0xa0, 0x2c);

//! Round tick step (1, 2 or 5 x 10^k) for about `span / divisions` per tick.
inline double niceStep(double span, double divisions) {
  const double raw = span / divisions;
  const double p10 = std::pow(10.0, std::floor(std::log10(std::max(raw, 1e-300))));
  return raw <= p10 ? p10 : raw <= 2 * p10 ? 2 * p10 : raw <= 5 * p10 ? 5 * p10 : 10 * p10;
}

//! Labels of y ticks at `values` spaced `step` apart: plain numbers below 10,000, else in
//! thousands ("15k") or millions ("1.5M") for the whole axis, with the decimals the step needs.
//! Never wider than kWidestTickLabel for |values| < 1e9.
inline QStringList tickLabels(const std::vector<double>& values, double step) {
  double top = 0.0;
  for (double v : values) top = std::max(top, std::abs(v));
  const double scale = top >= 1e6 ? 1e6 : top >= 1e4 ? 1e3 : 1.0;
  const QString suffix = scale == 1e6 ? QStringLiteral("M") : scale == 1e3 ? QStringLiteral("k") : QString();
  const double scaled = step / scale;
  const int decimals = scaled > 0.0 ? std::max(0, static_cast<int>(-std::floor(std::log10(scaled) + 1e-9))) : 0;
  QStringList out;
  for (double v : values) {
    double x = v / scale;
    if (std::abs(x) < 0.5 * std::pow(10.0, -decimals)) x = 0.0;  // no "-0"
    out << QString::number(x, 'f', decimals) + (x == 0.0 ? QString() : suffix);
  }
  return out;
}

//! Tick values k * step (k integer) within [lo, hi].
inline std::vector<double> tickValues(double lo, double hi, double step) {
  std::vector<double> out;
  if (!(step > 0.0) || !(hi >= lo)) return out;
  const double k0 = std::ceil(lo / step - 1e-9), k1 = std::floor(hi / step + 1e-9);
  for (double k = k0; k <= k1 && out.size() < 64; k += 1.0) out.push_back(k * step);
  return out;
}

}  // namespace pickline::widgets::profile
