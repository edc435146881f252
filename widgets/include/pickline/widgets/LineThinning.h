#pragma once
//! \file Which samples of a plotted line to draw so that it looks like all of them. Pure
//! functions and a plain class on QtCore value types (QPointF, QList); no widgets, no painting,
//! safe on any thread. docs/gui.md ("Line thinning") states the guarantees; the tests check them
//! against brute force.
//!
//! Points are (x, y) in data units with x non-decreasing (time series) and finite values.

#include <QList>
#include <QPointF>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <span>
#include <vector>

namespace pickline::widgets {

//! Data -> pixel mapping of one plot: px = (x - x0) * sx, py = (y - y0) * sy.
struct PixelScale {
  double x0{0.0};  //!< data x at the left edge of the plot area [x unit]
  double sx{1.0};  //!< pixels per x unit (> 0)
  double y0{0.0};  //!< data y at the bottom edge of the plot area [y unit]
  double sy{1.0};  //!< pixels per y unit (> 0)

  //! Pixel column of x: floor((x - x0) * sx), clamped to +-2^62.
  [[nodiscard]] std::int64_t column(double x) const noexcept;
  bool operator==(const PixelScale&) const = default;
};

//! A pixel column holding more than this many samples is dense: it is first reduced to its
//! first, lowest, highest and last sample (the M4 rule, raster-identical at 1 px), so thinning
//! costs O(n) however many samples there are.
inline constexpr double kDenseSamplesPerColumn = 4.0;

//! Indices (ascending) of the points to draw:
//!  - the first and the last point;
//!  - in every pixel column, the highest local maximum and the lowest local minimum of the
//!    series (a point not below / above both neighbours and strictly above / below one of them:
//!    peaks, valleys and the ends of plateaus, so a step or a spike is never cut);
//!  - enough others that every dropped point lies within `tolerancePx` pixels of the drawn
//!    polyline (Ramer-Douglas-Peucker in pixel space between the kept points above). In dense
//!    columns the dropped points lie within the column's drawn vertical extent instead.
[[nodiscard]] std::vector<std::size_t> thinPolylineIndices(std::span<const QPointF> points,
                                                           const PixelScale& scale,
                                                           double tolerancePx = 0.25);
//! The points at thinPolylineIndices().
[[nodiscard]] QList<QPointF> thinPolyline(std::span<const QPointF> points, const PixelScale& scale,
                                          double tolerancePx = 0.25);

//! Indices (ascending, unique) of the first, lowest, highest and last point of every pixel
//! column (M4 decimation; the lowest / highest is the first one when several are equal).
[[nodiscard]] std::vector<std::size_t> columnExtremaIndices(std::span<const QPointF> points, double x0,
                                                            double pixelsPerUnit);

//! A live series (e.g. the executed TCP speed every 8 ms) held for the last `window` x units and
//! decimated incrementally: each appended point updates only its own pixel column, so appending
//! k points costs O(k), not O(window). What it draws is, per pixel column, the first, lowest,
//! highest and last point (columnExtremaIndices() of the held samples, which the tests check).
class RollingSeries {
 public:
  //! Most samples held whatever the window (memory bound: 16 bytes each).
  static constexpr std::size_t kDefaultMaxSamples = 1'000'000;

  //! Keeps points with x >= last x - width [x unit] (width > 0; others are ignored).
  void setWindow(double width);
  [[nodiscard]] double window() const noexcept { return m_window; }
  //! Hard cap on the samples held (>= 2).
  void setMaxSamples(std::size_t count);
  [[nodiscard]] std::size_t maxSamples() const noexcept { return m_maxSamples; }
  //! The pixel columns: column(x) = floor((x - x0) * pixelsPerUnit). A change re-decimates the
  //! held samples once (zoom, pan, resize); appending never does.
  void setScale(double x0, double pixelsPerUnit);

  //! Appends points in order. A point with a non-finite coordinate or an x below the last one is
  //! rejected (counted in rejected()). Returns the number accepted.
  std::size_t append(std::span<const QPointF> points);
  void clear();

  //! Samples held, oldest first.
  [[nodiscard]] const std::deque<QPointF>& samples() const noexcept { return m_samples; }
  [[nodiscard]] std::size_t size() const noexcept { return m_samples.size(); }
  //! The points to draw, in x order.
  [[nodiscard]] QList<QPointF> points() const;
  //! Pixel columns currently held (points() has at most 4 per column).
  [[nodiscard]] std::size_t columnCount() const noexcept { return m_columns.size(); }
  //! Lowest and highest y appended since the last clear() (the plot's y axis grows to them).
  [[nodiscard]] double lowest() const noexcept { return m_lowest; }
  [[nodiscard]] double highest() const noexcept { return m_highest; }
  [[nodiscard]] std::size_t rejected() const noexcept { return m_rejected; }
  //! Samples fed through the decimator so far (appends, re-decimations and the partial column
  //! recomputed when the window cuts it): shows that appending does not re-thin everything.
  [[nodiscard]] std::uint64_t decimationWork() const noexcept { return m_work; }

 private:
  struct Column {
    std::int64_t index{0};
    std::uint64_t first{0}, low{0}, high{0}, last{0};  // sample sequence numbers
    double lowY{0.0}, highY{0.0};
  };
  void feed(std::uint64_t seq, const QPointF& p);
  void trim();
  void redecimate();
  [[nodiscard]] std::int64_t columnOf(double x) const noexcept;
  [[nodiscard]] const QPointF& sampleAt(std::uint64_t seq) const {
    return m_samples[static_cast<std::size_t>(seq - m_frontSeq)];
  }

  std::deque<QPointF> m_samples;
  std::deque<Column> m_columns;
  std::uint64_t m_frontSeq{0};  // sequence number of m_samples.front()
  double m_window{10.0};
  std::size_t m_maxSamples{kDefaultMaxSamples};
  double m_x0{0.0};
  double m_pixelsPerUnit{1.0};
  double m_lowest{0.0}, m_highest{0.0};
  std::size_t m_rejected{0};
  std::uint64_t m_work{0};
};

}  // namespace pickline::widgets
