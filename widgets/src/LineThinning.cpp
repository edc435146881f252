// Line thinning: a column pass (pins and, for dense data, the M4 reduction) followed by
// Ramer-Douglas-Peucker between the pins, in pixel space. RDP alone would already keep the line
// within the tolerance; the pins make peaks, valleys and steps exact (a spike in a live series,
// v_peak, the corners of the jerk steps), and the M4 reduction bounds the cost for millions of
// samples (RDP's cost grows with the points it scans, M4's is one pass).
#include "pickline/widgets/LineThinning.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace pickline::widgets {

namespace {

constexpr std::int64_t kColumnLimit = std::int64_t{1} << 62;
constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

std::int64_t columnOf(double x, double x0, double pixelsPerUnit) noexcept {
  const double c = std::floor((x - x0) * pixelsPerUnit);
  if (!(c > -static_cast<double>(kColumnLimit))) return -kColumnLimit;  // also NaN
  if (c > static_cast<double>(kColumnLimit)) return kColumnLimit;
  return static_cast<std::int64_t>(c);
}

// Not below / above both neighbours and strictly above / below one of them.
bool isLocalMax(std::span<const QPointF> p, std::size_t k) {
  const double y = p[k].y(), a = p[k - 1].y(), b = p[k + 1].y();
  return y >= a && y >= b && (y > a || y > b);
}
bool isLocalMin(std::span<const QPointF> p, std::size_t k) {
  const double y = p[k].y(), a = p[k - 1].y(), b = p[k + 1].y();
  return y <= a && y <= b && (y < a || y < b);
}

}  // namespace

std::int64_t PixelScale::column(double x) const noexcept { return columnOf(x, x0, sx); }

std::vector<std::size_t> thinPolylineIndices(std::span<const QPointF> points, const PixelScale& scale,
                                             double tolerancePx) {
  const std::size_t n = points.size();
  std::vector<std::size_t> out;
  if (n <= 2) {
    for (std::size_t k = 0; k < n; ++k) out.push_back(k);
    return out;
  }
  const double columns = static_cast<double>(scale.column(points.back().x())) -
                         static_cast<double>(scale.column(points.front().x())) + 1.0;
  const bool dense = static_cast<double>(n) > kDenseSamplesPerColumn * columns;

  // Column pass: the candidates for RDP (every point; or, when the data is dense, each column's
  // first, lowest, highest and last point) in order, and which of them are pinned (the first and
  // last point, each column's highest local maximum and lowest local minimum). Memory is
  // O(candidates): at most 6 per column when dense.
  std::vector<std::size_t> cand;
  std::vector<char> pin;
  cand.reserve(dense ? static_cast<std::size_t>(std::min(6.0 * columns + 2.0, static_cast<double>(n))) : n);
  pin.reserve(cand.capacity());
  std::size_t a = 0;
  while (a < n) {
    const std::int64_t col = scale.column(points[a].x());
    std::size_t b = a, lo = a, hi = a, bestMax = kNone, bestMin = kNone;
    for (std::size_t k = a; k < n; ++k) {
      if (k > a && scale.column(points[k].x()) != col) break;
      b = k;
      const double y = points[k].y();
      if (y < points[lo].y()) lo = k;
      if (y > points[hi].y()) hi = k;
      if (k > 0 && k + 1 < n) {
        if (isLocalMax(points, k) && (bestMax == kNone || y > points[bestMax].y())) bestMax = k;
        if (isLocalMin(points, k) && (bestMin == kNone || y < points[bestMin].y())) bestMin = k;
      }
    }
    const auto pinned = [&](std::size_t k) { return k == 0 || k == n - 1 || k == bestMax || k == bestMin; };
    if (dense) {
      std::array<std::size_t, 6> ks{a, lo, hi, b, bestMax, bestMin};
      std::sort(ks.begin(), ks.end());
      for (std::size_t i = 0; i < ks.size(); ++i) {
        if (ks[i] == kNone || (i > 0 && ks[i] == ks[i - 1])) continue;
        cand.push_back(ks[i]);
        pin.push_back(pinned(ks[i]) ? 1 : 0);
      }
    } else {
      for (std::size_t k = a; k <= b; ++k) {
        cand.push_back(k);
        pin.push_back(pinned(k) ? 1 : 0);
      }
    }
    a = b + 1;
  }

  // Ramer-Douglas-Peucker between consecutive pins: drops the candidates within the tolerance of
  // the polyline through the kept ones.
  const std::size_t m = cand.size();
  std::vector<char> keep(pin);
  std::vector<std::pair<std::size_t, std::size_t>> stack;
  std::size_t lastPin = 0;
  for (std::size_t i = 1; i < m; ++i) {
    if (!pin[i]) continue;
    if (i - lastPin >= 2) stack.emplace_back(lastPin, i);
    lastPin = i;
  }
  const double tol2 = tolerancePx * tolerancePx;
  const auto px = [&](std::size_t i) {
    const QPointF& p = points[cand[i]];
    return std::pair<double, double>((p.x() - scale.x0) * scale.sx, (p.y() - scale.y0) * scale.sy);
  };
  while (!stack.empty()) {
    const auto [ia, ib] = stack.back();
    stack.pop_back();
    if (ib - ia < 2) continue;
    const auto [ax, ay] = px(ia);
    const auto [bx, by] = px(ib);
    const double dx = bx - ax, dy = by - ay;
    const double len2 = dx * dx + dy * dy;
    double worst = -1.0;
    std::size_t at = kNone;
    for (std::size_t k = ia + 1; k < ib; ++k) {
      const auto [x, y] = px(k);
      const double qx = x - ax, qy = y - ay;
      double d2;
      if (len2 <= 0.0) {
        d2 = qx * qx + qy * qy;
      } else {
        const double u = std::clamp((qx * dx + qy * dy) / len2, 0.0, 1.0);
        const double ex = qx - u * dx, ey = qy - u * dy;
        d2 = ex * ex + ey * ey;
      }
      if (d2 > worst) {
        worst = d2;
        at = k;
      }
    }
    if (worst > tol2 && at != kNone) {
      keep[at] = 1;
      stack.emplace_back(ia, at);
      stack.emplace_back(at, ib);
    }
  }
  for (std::size_t i = 0; i < m; ++i)
    if (keep[i]) out.push_back(cand[i]);
  return out;
}

QList<QPointF> thinPolyline(std::span<const QPointF> points, const PixelScale& scale, double tolerancePx) {
  const auto idx = thinPolylineIndices(points, scale, tolerancePx);
  QList<QPointF> out;
  out.reserve(static_cast<qsizetype>(idx.size()));
  for (std::size_t k : idx) out.append(points[k]);
  return out;
}

std::vector<std::size_t> columnExtremaIndices(std::span<const QPointF> points, double x0,
                                              double pixelsPerUnit) {
  std::vector<std::size_t> out;
  const std::size_t n = points.size();
  std::size_t a = 0;
  while (a < n) {
    const std::int64_t col = columnOf(points[a].x(), x0, pixelsPerUnit);
    std::size_t b = a, lo = a, hi = a;
    while (b + 1 < n && columnOf(points[b + 1].x(), x0, pixelsPerUnit) == col) {
      ++b;
      if (points[b].y() < points[lo].y()) lo = b;
      if (points[b].y() > points[hi].y()) hi = b;
    }
    std::array<std::size_t, 4> k{a, lo, hi, b};
    std::sort(k.begin(), k.end());
    for (std::size_t i = 0; i < k.size(); ++i)
      if (i == 0 || k[i] != k[i - 1]) out.push_back(k[i]);
    a = b + 1;
  }
  return out;
}

// ---- RollingSeries ---------------------------------------------------------------------------

void RollingSeries::setWindow(double width) {
  if (!(width > 0.0) || !std::isfinite(width)) return;
  m_window = width;
  trim();
}

void RollingSeries::setMaxSamples(std::size_t count) {
  m_maxSamples = std::max<std::size_t>(2, count);
  trim();
}

void RollingSeries::setScale(double x0, double pixelsPerUnit) {
  if (!std::isfinite(x0) || !std::isfinite(pixelsPerUnit) || !(pixelsPerUnit > 0.0)) return;
  if (x0 == m_x0 && pixelsPerUnit == m_pixelsPerUnit) return;
  m_x0 = x0;
  m_pixelsPerUnit = pixelsPerUnit;
  redecimate();
}

std::int64_t RollingSeries::columnOf(double x) const noexcept {
  return pickline::widgets::columnOf(x, m_x0, m_pixelsPerUnit);
}

std::size_t RollingSeries::append(std::span<const QPointF> points) {
  std::size_t accepted = 0;
  for (const QPointF& p : points) {
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) ||
        (!m_samples.empty() && p.x() < m_samples.back().x())) {
      ++m_rejected;
      continue;
    }
    if (m_samples.empty() && m_columns.empty()) {
      m_lowest = m_highest = p.y();
    } else {
      m_lowest = std::min(m_lowest, p.y());
      m_highest = std::max(m_highest, p.y());
    }
    const std::uint64_t seq = m_frontSeq + m_samples.size();
    m_samples.push_back(p);
    feed(seq, p);
    ++accepted;
    if (m_samples.size() > m_maxSamples) trim();
  }
  if (accepted > 0) trim();
  return accepted;
}

void RollingSeries::clear() {
  m_frontSeq += m_samples.size();
  m_samples.clear();
  m_columns.clear();
  m_lowest = m_highest = 0.0;
}

void RollingSeries::feed(std::uint64_t seq, const QPointF& p) {
  ++m_work;
  const std::int64_t col = columnOf(p.x());
  if (m_columns.empty() || m_columns.back().index != col) {
    m_columns.push_back({col, seq, seq, seq, seq, p.y(), p.y()});
    return;
  }
  Column& c = m_columns.back();
  c.last = seq;
  if (p.y() < c.lowY) {
    c.low = seq;
    c.lowY = p.y();
  }
  if (p.y() > c.highY) {
    c.high = seq;
    c.highY = p.y();
  }
}

void RollingSeries::trim() {
  if (m_samples.empty()) return;
  const double cutoff = m_samples.back().x() - m_window;
  bool cut = false;
  while (!m_samples.empty() && (m_samples.front().x() < cutoff || m_samples.size() > m_maxSamples)) {
    m_samples.pop_front();
    ++m_frontSeq;
    cut = true;
  }
  if (!cut) return;
  while (!m_columns.empty() && m_columns.front().last < m_frontSeq) m_columns.pop_front();
  if (m_columns.empty() || m_columns.front().first >= m_frontSeq) return;
  // The window cut through the oldest column: recompute it from the samples it still holds.
  Column& c = m_columns.front();
  c.first = c.low = c.high = m_frontSeq;
  c.lowY = c.highY = sampleAt(m_frontSeq).y();
  ++m_work;
  for (std::uint64_t seq = m_frontSeq + 1; seq <= c.last; ++seq) {
    ++m_work;
    const double y = sampleAt(seq).y();
    if (y < c.lowY) {
      c.low = seq;
      c.lowY = y;
    }
    if (y > c.highY) {
      c.high = seq;
      c.highY = y;
    }
  }
}

void RollingSeries::redecimate() {
  m_columns.clear();
  for (std::size_t i = 0; i < m_samples.size(); ++i) feed(m_frontSeq + i, m_samples[i]);
}

QList<QPointF> RollingSeries::points() const {
  QList<QPointF> out;
  out.reserve(static_cast<qsizetype>(m_columns.size() * 2));
  for (const Column& c : m_columns) {
    std::array<std::uint64_t, 4> k{c.first, c.low, c.high, c.last};
    std::sort(k.begin(), k.end());
    for (std::size_t i = 0; i < k.size(); ++i)
      if (i == 0 || k[i] != k[i - 1]) out.append(sampleAt(k[i]));
  }
  return out;
}

}  // namespace pickline::widgets
