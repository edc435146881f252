#pragma once
//! \file The line simulation's charts, painted with QPainter (cheap to update while a run reports
//! progress): a bar chart (miss causes; the histogram of cycle times) and a heat map (picks/min
//! over two swept parameters). They draw the numbers they are given; binning is cycleTimeBins().

#include <QString>
#include <QStringList>
#include <QWidget>
#include <vector>

#include "pickline/sim/line_simulation.hpp"

namespace pickline::widgets {

//! A histogram of values: `bins` equal bins over [lo, hi] (hi = lo + 1 when all values are
//! equal); a value equal to hi falls into the last bin.
struct Histogram {
  double lo{0.0};
  double hi{1.0};
  std::vector<int> counts;
  [[nodiscard]] double binWidth() const { return counts.empty() ? 0.0 : (hi - lo) / static_cast<double>(counts.size()); }
};
//! The cycle times [s] of the picked workpieces of `events`, in `bins` bins.
[[nodiscard]] Histogram cycleTimeBins(const std::vector<sim::WorkpieceEvent>& events, int bins = 20);

class BarChartView : public QWidget {
  Q_OBJECT
 public:
  explicit BarChartView(QWidget* parent = nullptr);
  void setTitle(const QString& title);
  void setAxisTitles(const QString& x, const QString& y);
  //! Categories with their values (labels under the bars).
  void setBars(const QStringList& labels, const std::vector<double>& values);
  //! A histogram: bars side by side over a numeric x axis.
  void setHistogram(const Histogram& h);
  [[nodiscard]] const std::vector<double>& values() const { return m_values; }
  [[nodiscard]] const QStringList& labels() const { return m_labels; }
  //! The rectangle bar i is drawn in [px] (empty when there is no bar i).
  [[nodiscard]] QRectF barRect(int i) const;
  [[nodiscard]] QString toolTipAt(QPointF pos) const;
  QSize sizeHint() const override { return {420, 260}; }
  QSize minimumSizeHint() const override { return {220, 150}; }

 protected:
  void paintEvent(QPaintEvent* event) override;
  bool event(QEvent* e) override;

 private:
  [[nodiscard]] QRectF plotRect() const;
  [[nodiscard]] double yMax() const;
  QString m_title, m_xTitle, m_yTitle;
  QStringList m_labels;
  std::vector<double> m_values;
  bool m_histogram{false};
  Histogram m_hist;
};

class HeatMapView : public QWidget {
  Q_OBJECT
 public:
  explicit HeatMapView(QWidget* parent = nullptr);
  //! A grid of nx x ny values, row-major over (y, x) (NaN: not evaluated / invalid, drawn grey),
  //! with the axes' values and titles.
  void setGrid(int nx, int ny, const std::vector<double>& values, const std::vector<double>& xValues,
               const std::vector<double>& yValues, const QString& xTitle, const QString& yTitle,
               const QString& valueTitle);
  void setValue(int ix, int iy, double value);
  [[nodiscard]] double value(int ix, int iy) const;
  //! The cell of grid point (ix, iy) [px].
  [[nodiscard]] QRectF cellRect(int ix, int iy) const;
  //! The colour of a value on the present scale (min of the finite values: dark blue, max: yellow).
  [[nodiscard]] QColor colorOf(double value) const;
  [[nodiscard]] QString toolTipAt(QPointF pos) const;
  QSize sizeHint() const override { return {520, 360}; }
  QSize minimumSizeHint() const override { return {260, 180}; }

 protected:
  void paintEvent(QPaintEvent* event) override;
  bool event(QEvent* e) override;

 private:
  [[nodiscard]] QRectF plotRect() const;
  [[nodiscard]] std::pair<double, double> range() const;
  int m_nx{0}, m_ny{0};
  std::vector<double> m_values, m_x, m_y;
  QString m_xTitle, m_yTitle, m_valueTitle;
};

}  // namespace pickline::widgets
