// Line thinning (pickline/widgets/LineThinning.h) against expectations computed here by brute
// force or in closed form: the first and last point and each pixel column's extreme turning
// points are kept; every dropped point lies within the tolerance of the drawn line (or, in dense
// columns, within the line's vertical extent); M4 keeps each column's first, lowest, highest and
// last point; the incremental rolling series draws what a batch M4 of its window draws and
// appending costs what was appended. Seeded random cases read PICKLINE_SEED / PICKLINE_CASES.
#include <QtTest>
#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "pickline/widgets/LineThinning.h"
#include "property_env.hpp"

using pickline::widgets::columnExtremaIndices;
using pickline::widgets::PixelScale;
using pickline::widgets::RollingSeries;
using pickline::widgets::thinPolylineIndices;

namespace {

std::int64_t columnOf(double x, double x0, double ppu) {
  return static_cast<std::int64_t>(std::floor((x - x0) * ppu));
}

// A random walk with occasional spikes and plateaus, x strictly increasing with jitter.
std::vector<QPointF> randomSeries(std::mt19937_64& rng, std::size_t n) {
  std::normal_distribution<double> step(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<QPointF> pts;
  double x = 0.0, y = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    x += 0.5 + u(rng);
    const double r = u(rng);
    if (r < 0.02)
      y += 40.0 * step(rng);  // spike / step
    else if (r < 0.2) {       /* plateau: y unchanged */
    } else
      y += step(rng);
    pts.emplace_back(x, y);
  }
  return pts;
}

// Brute force: is k a turning point (not below / above both neighbours, strictly on one side)?
bool turningMax(const std::vector<QPointF>& p, std::size_t k) {
  if (k == 0 || k + 1 >= p.size()) return false;
  const double y = p[k].y(), a = p[k - 1].y(), b = p[k + 1].y();
  return y >= a && y >= b && (y > a || y > b);
}
bool turningMin(const std::vector<QPointF>& p, std::size_t k) {
  if (k == 0 || k + 1 >= p.size()) return false;
  const double y = p[k].y(), a = p[k - 1].y(), b = p[k + 1].y();
  return y <= a && y <= b && (y < a || y < b);
}

double segmentDistancePx(QPointF p, QPointF a, QPointF b) {
  const double dx = b.x() - a.x(), dy = b.y() - a.y();
  const double len2 = dx * dx + dy * dy;
  double u = len2 > 0 ? ((p.x() - a.x()) * dx + (p.y() - a.y()) * dy) / len2 : 0.0;
  u = std::clamp(u, 0.0, 1.0);
  return std::hypot(p.x() - (a.x() + u * dx), p.y() - (a.y() + u * dy));
}

QPointF toPx(const PixelScale& s, QPointF p) { return {(p.x() - s.x0) * s.sx, (p.y() - s.y0) * s.sy}; }

// Vertical extent [px] of the polyline through `kept` over x in [xa, xb] (px).
std::pair<double, double> polylineExtent(const std::vector<QPointF>& keptPx, double xa, double xb) {
  double lo = 1e300, hi = -1e300;
  // The first segment that can reach xa: the last vertex at or left of xa (x is non-decreasing).
  auto it = std::upper_bound(keptPx.begin(), keptPx.end(), xa,
                             [](double x, const QPointF& p) { return x < p.x(); });
  std::size_t first = it == keptPx.begin() ? 0 : static_cast<std::size_t>(it - keptPx.begin()) - 1;
  while (first > 0 && keptPx[first - 1].x() >= xa) --first;
  for (std::size_t i = first; i + 1 < keptPx.size(); ++i) {
    QPointF a = keptPx[i], b = keptPx[i + 1];
    if (a.x() > xb) break;
    if (b.x() < xa) continue;
    const auto yAt = [&](double x) {
      return b.x() > a.x() ? a.y() + (b.y() - a.y()) * (x - a.x()) / (b.x() - a.x()) : a.y();
    };
    const double x0 = std::max(a.x(), xa), x1 = std::min(b.x(), xb);
    for (double y : {b.x() > a.x() ? yAt(x0) : std::min(a.y(), b.y()),
                     b.x() > a.x() ? yAt(x1) : std::max(a.y(), b.y())}) {
      lo = std::min(lo, y);
      hi = std::max(hi, y);
    }
  }
  return {lo, hi};
}

void verifyThinning(const std::vector<QPointF>& pts, const PixelScale& scale, double tol, const char* what) {
  const auto idx = thinPolylineIndices(pts, scale, tol);
  // Ascending, unique, first and last.
  QVERIFY2(!idx.empty() && idx.front() == 0 && idx.back() == pts.size() - 1, what);
  for (std::size_t i = 1; i < idx.size(); ++i) QVERIFY2(idx[i] > idx[i - 1], what);
  const std::set<std::size_t> kept(idx.begin(), idx.end());

  // Per pixel column, brute force: the highest turning maximum and the lowest turning minimum.
  std::map<std::int64_t, std::size_t> bestMax, bestMin;
  std::map<std::int64_t, std::size_t> count;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const auto c = columnOf(pts[k].x(), scale.x0, scale.sx);
    ++count[c];
    if (turningMax(pts, k) && (!bestMax.count(c) || pts[k].y() > pts[bestMax[c]].y())) bestMax[c] = k;
    if (turningMin(pts, k) && (!bestMin.count(c) || pts[k].y() < pts[bestMin[c]].y())) bestMin[c] = k;
  }
  for (const auto& [c, k] : bestMax)
    QVERIFY2(kept.count(k), qPrintable(QString("%1: peak %2 of column %3 dropped").arg(what).arg(k).arg(c)));
  for (const auto& [c, k] : bestMin)
    QVERIFY2(kept.count(k),
             qPrintable(QString("%1: valley %2 of column %3 dropped").arg(what).arg(k).arg(c)));

  std::vector<QPointF> keptPx;
  for (std::size_t k : idx) keptPx.push_back(toPx(scale, pts[k]));
  const double columns = static_cast<double>(count.rbegin()->first - count.begin()->first + 1);
  const bool dense = static_cast<double>(pts.size()) > pickline::widgets::kDenseSamplesPerColumn * columns;
  std::size_t seg = 0;
  std::map<std::int64_t, std::pair<double, double>> extents;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    if (kept.count(k)) continue;
    const QPointF p = toPx(scale, pts[k]);
    if (!dense) {
      // Dropped between two kept points: within the tolerance of that segment.
      while (seg + 1 < idx.size() && idx[seg + 1] < k) ++seg;
      const double d = segmentDistancePx(p, keptPx[seg], keptPx[seg + 1]);
      QVERIFY2(d <= tol + 1e-9,
               qPrintable(QString("%1: sample %2 is %3 px off the line").arg(what).arg(k).arg(d)));
    } else {
      // Within the drawn line's vertical extent over its column (widened by the tolerance).
      const double colLeft = std::floor(p.x());
      const auto col = static_cast<std::int64_t>(colLeft);
      if (!extents.count(col)) extents[col] = polylineExtent(keptPx, colLeft - tol, colLeft + 1.0 + tol);
      const auto [lo, hi] = extents[col];
      QVERIFY2(p.y() >= lo - tol - 1e-9 && p.y() <= hi + tol + 1e-9,
               qPrintable(QString("%1: sample %2 at %3 px outside [%4, %5]")
                              .arg(what)
                              .arg(k)
                              .arg(p.y())
                              .arg(lo)
                              .arg(hi)));
    }
  }
}

}  // namespace

class LineThinningTest : public QObject {
  Q_OBJECT
 private slots:
  void aStraightLineIsItsTwoEnds() {
    std::vector<QPointF> pts;
    for (int k = 0; k < 10000; ++k) pts.emplace_back(k * 0.001, 3.0 * k * 0.001 + 1.0);
    const PixelScale scale{0.0, 1000.0 / 10.0, 0.0, 50.0};  // 10 s over 1000 px: 10 samples per column
    QCOMPARE(thinPolylineIndices(pts, scale), (std::vector<std::size_t>{0, 9999}));
    const PixelScale sparse{0.0, 1e5, 0.0, 1e3};  // 100 px per sample
    QCOMPARE(thinPolylineIndices(pts, sparse), (std::vector<std::size_t>{0, 9999}));
  }

  void aTriangleWaveIsItsCorners() {
    // Period 40 samples: peaks at 10 + 40 m, valleys at 30 + 40 m, straight in between.
    std::vector<QPointF> pts;
    const int n = 401;
    for (int k = 0; k < n; ++k) {
      const int ph = (k + 30) % 40;  // 0 at a valley
      pts.emplace_back(k * 0.01, ph < 20 ? ph * 1.0 : (40 - ph) * 1.0);
    }
    std::vector<std::size_t> expected{0};
    for (int k = 1; k < n - 1; ++k)
      if ((k - 10) % 20 == 0) expected.push_back(static_cast<std::size_t>(k));
    expected.push_back(n - 1);
    const PixelScale scale{0.0, 200.0, 0.0, 10.0};  // 2 px per sample
    QCOMPARE(thinPolylineIndices(pts, scale), expected);
  }

  void stepsKeepBothCorners() {
    // A jerk-like step series drawn with an extra point at each step (same x): both corners stay.
    std::vector<QPointF> pts{{0, 5}, {1, 5}, {2, 5}, {2, -5}, {3, -5}, {4, -5}, {4, 0}, {5, 0}};
    const auto idx = thinPolylineIndices(pts, PixelScale{0.0, 100.0, -5.0, 10.0});
    QCOMPARE(idx, (std::vector<std::size_t>{0, 2, 3, 5, 6, 7}));
  }

  void randomSeriesKeepTheirExtremaAndStayWithinTolerance() {
    std::mt19937_64 rng(pickline::testing::property_seed());
    const std::size_t cases = pickline::testing::property_cases(200);
    std::uniform_int_distribution<int> size(3, 3000);
    std::uniform_real_distribution<double> ppu(0.05, 20.0), tol(0.1, 2.0);
    for (std::size_t c = 0; c < cases; ++c) {
      const auto pts = randomSeries(rng, static_cast<std::size_t>(size(rng)));
      const PixelScale scale{pts.front().x() - 3.0, ppu(rng), -50.0, ppu(rng)};
      verifyThinning(pts, scale, tol(rng), qPrintable(QString("case %1").arg(c)));
      if (QTest::currentTestFailed()) return;
    }
  }

  void denseSeriesAreBoundedByTheirColumns() {
    std::mt19937_64 rng(pickline::testing::property_seed() + 1);
    const auto pts = randomSeries(rng, 200000);  // ~200 samples per column below
    const double span = pts.back().x() - pts.front().x();
    const PixelScale scale{pts.front().x(), 1000.0 / span, -50.0, 2.0};
    const auto idx = thinPolylineIndices(pts, scale);
    // At most the M4 points (4 per column) plus two pins per column, over 1001 columns.
    QVERIFY2(idx.size() <= 6 * 1001 + 2, qPrintable(QString::number(idx.size())));
    verifyThinning(pts, scale, 0.25, "dense");
  }

  void columnExtremaAreFirstLowestHighestLast() {
    std::mt19937_64 rng(pickline::testing::property_seed() + 2);
    const std::size_t cases = pickline::testing::property_cases(100);
    std::uniform_real_distribution<double> ppu(0.05, 5.0);
    for (std::size_t c = 0; c < cases; ++c) {
      const auto pts = randomSeries(rng, 2000);
      const double x0 = pts.front().x() - 1.0, s = ppu(rng);
      // Brute force: per column the four indices.
      std::map<std::int64_t, std::vector<std::size_t>> cols;
      for (std::size_t k = 0; k < pts.size(); ++k) cols[columnOf(pts[k].x(), x0, s)].push_back(k);
      std::vector<std::size_t> expected;
      for (const auto& [col, ks] : cols) {
        std::size_t lo = ks.front(), hi = ks.front();
        for (std::size_t k : ks) {
          if (pts[k].y() < pts[lo].y()) lo = k;
          if (pts[k].y() > pts[hi].y()) hi = k;
        }
        std::set<std::size_t> four{ks.front(), lo, hi, ks.back()};
        expected.insert(expected.end(), four.begin(), four.end());
      }
      QCOMPARE(columnExtremaIndices(pts, x0, s), expected);
    }
  }

  void rollingSeriesDrawsTheBatchDecimationOfItsWindow() {
    std::mt19937_64 rng(pickline::testing::property_seed() + 3);
    std::uniform_int_distribution<int> chunk(1, 40);
    const auto all = randomSeries(rng, 6000);
    RollingSeries live;
    live.setWindow(500.0);  // x units; the series spans ~6000
    const double x0 = 0.0, ppu = 0.7;
    live.setScale(x0, ppu);
    std::size_t next = 0;
    int checks = 0;
    while (next < all.size()) {
      const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(chunk(rng)), all.size() - next);
      QCOMPARE(live.append(std::span<const QPointF>(all.data() + next, k)), k);
      next += k;
      // The window, brute force: every input point with x >= last x - 500.
      std::vector<QPointF> window;
      for (std::size_t i = 0; i < next; ++i)
        if (all[i].x() >= all[next - 1].x() - 500.0) window.push_back(all[i]);
      QCOMPARE(live.size(), window.size());
      QVERIFY(std::equal(window.begin(), window.end(), live.samples().begin()));
      // What is drawn: the batch M4 of the window.
      QList<QPointF> expected;
      for (std::size_t i : columnExtremaIndices(window, x0, ppu)) expected.append(window[i]);
      QCOMPARE(live.points(), expected);
      ++checks;
    }
    QVERIFY(checks > 100);
  }

  void rollingSeriesMemoryIsBoundedByTheWindow() {
    RollingSeries live;
    live.setWindow(10.0);       // s
    live.setScale(0.0, 100.0);  // 1,000 px per 10 s: 1.25 samples per column at 8 ms
    const double period = 0.008;
    std::size_t maxHeld = 0;
    for (int k = 0; k < 100 * 125; ++k) {  // 100 s of an 8 ms feedback
      live.append(std::array<QPointF, 1>{QPointF(k * period, std::sin(k * period))});
      maxHeld = std::max(maxHeld, live.size());
    }
    QVERIFY2(maxHeld <= static_cast<std::size_t>(10.0 / period) + 1, qPrintable(QString::number(maxHeld)));
    QVERIFY(live.samples().front().x() >= live.samples().back().x() - 10.0);
    QVERIFY(live.columnCount() <= 1001);
    // A hard cap on top of the window.
    live.setMaxSamples(100);
    QCOMPARE(live.size(), std::size_t{100});
    live.append(std::array<QPointF, 1>{QPointF(1000.0, 0.0)});
    QVERIFY(live.size() <= 100);
  }

  void appendingDoesNotReThinTheWindow() {
    RollingSeries live;
    live.setWindow(10.0);
    live.setScale(0.0, 40.0);  // 3.2 samples per column at 8 ms
    const double period = 0.008;
    int k = 0;
    for (; k < 2000; ++k) live.append(std::array<QPointF, 1>{QPointF(k * period, std::cos(k * 0.01))});
    QVERIFY(live.size() > 1000);  // the window is full
    const auto before = live.decimationWork();
    for (int i = 0; i < 10; ++i, ++k)
      live.append(std::array<QPointF, 1>{QPointF(k * period, std::cos(k * 0.01))});
    // Each new point once, plus at most one partly cut column recomputed per append (<= 4 points).
    QVERIFY2(live.decimationWork() - before <= 10 + 10 * 4,
             qPrintable(QString("%1 for 10 appends to a window of %2")
                            .arg(live.decimationWork() - before)
                            .arg(live.size())));
    // A new view re-decimates the window once.
    const auto beforeScale = live.decimationWork();
    live.setScale(0.0, 80.0);
    QCOMPARE(live.decimationWork() - beforeScale, static_cast<std::uint64_t>(live.size()));
  }

  void rollingSeriesRejectsOutOfOrderAndNonFinitePoints() {
    RollingSeries live;
    const std::array<QPointF, 5> pts{QPointF(1, 1), QPointF(2, 2), QPointF(1.5, 0), QPointF(3, std::nan("")),
                                     QPointF(std::numeric_limits<double>::infinity(), 1)};
    QCOMPARE(live.append(pts), std::size_t{2});
    QCOMPARE(live.rejected(), std::size_t{3});
    QCOMPARE(live.size(), std::size_t{2});
    QCOMPARE(live.lowest(), 1.0);
    QCOMPARE(live.highest(), 2.0);
    live.clear();
    QCOMPARE(live.size(), std::size_t{0});
    QCOMPARE(live.points().size(), qsizetype{0});
    QCOMPARE(live.append(std::array<QPointF, 1>{QPointF(0.5, -3)}),
             std::size_t{1});  // a new move starts at t = 0.5
    QCOMPARE(live.lowest(), -3.0);
  }
};

QTEST_APPLESS_MAIN(LineThinningTest)
#include "line_thinning_test.moc"
