#pragma once
//! \file A small trend chart for the operator's dashboard: one series of (time, value) points as
//! a polyline over the last `span` of time, with a zero line, an optional limit band, the axis
//! range and the last value as text. Painted directly with QPainter (no Qt Charts): a repaint with
//! 600 points takes well under a millisecond, so it keeps up with a live line.

#include <QColor>
#include <QString>
#include <QWidget>
#include <vector>

namespace pickline::widgets {

class TrendChart : public QWidget {
  Q_OBJECT
 public:
  //! One point: `t` on the time axis [s], `value` in the chart's unit.
  struct Point {
    double t{0.0};
    double value{0.0};
  };

  explicit TrendChart(QWidget* parent = nullptr);

  //! Title ("Cycle time") and unit ("s") shown in the corner.
  void setTitle(const QString& title, const QString& unit);
  //! The points, oldest first (a copy is kept).
  void setPoints(std::vector<Point> points);
  //! Time shown: the last `span` seconds up to the newest point [s], > 0.
  void setSpan(double span);
  //! Values drawn: symmetric about zero (errors) or from zero up (cycle time).
  void setSymmetric(bool symmetric);
  //! Line colour.
  void setColor(const QColor& color);

  [[nodiscard]] const std::vector<Point>& points() const { return m_points; }
  [[nodiscard]] QString title() const { return m_title; }
  [[nodiscard]] QSize sizeHint() const override { return {320, 120}; }
  [[nodiscard]] QSize minimumSizeHint() const override { return {160, 80}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  QString m_title;
  QString m_unit;
  std::vector<Point> m_points;
  double m_span{300.0};
  bool m_symmetric{false};
  QColor m_color{0x1f, 0x77, 0xb4};
};

}  // namespace pickline::widgets
