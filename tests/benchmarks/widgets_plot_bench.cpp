// Profile plot costs on the GUI thread: line thinning of a planned series (the 3 s / 1 ms redraw
// case and a 2-million-sample plan), the old RDP-only thinning as a baseline, appending to the
// live rolling series (8 ms feedback, 10 s window), and ProfilePlotWidget::setData + painting for
// a plan of N samples (what arrives from the planning thread). Offscreen Qt platform.
#include <benchmark/benchmark.h>

#include <QApplication>
#include <QImage>
#include <QPainter>
#include <algorithm>
#include <cmath>
#include <vector>

#include "pickline/motion/scurve.hpp"
#include "pickline/widgets/LineThinning.h"
#include "pickline/widgets/ProfilePlotData.h"
#include "pickline/widgets/ProfilePlotWidget.h"

namespace {

using pickline::widgets::PixelScale;

pickline::motion::ScurveProfile profileOf(double seconds) {
  pickline::motion::ScurveInput in;
  in.limits = {450.0, 1000.0, 15000.0};
  in.distance = pickline::motion::rest_to_rest_distance(seconds, in.limits);
  return pickline::motion::plan_scurve(in).profile;
}

std::vector<QPointF> velocity(const pickline::motion::ScurveProfile& p, double period) {
  std::vector<QPointF> pts;
  for (const auto& s : p.sample(period)) pts.emplace_back(s.t, s.v);
  return pts;
}

PixelScale scaleFor(const std::vector<QPointF>& pts) {
  const double span = pts.back().x() - pts.front().x();
  return {pts.front().x(), 1030.0 / span, -30.0, 110.0 / 520.0};
}

// The thinning before this change: Ramer-Douglas-Peucker over every visible sample.
std::vector<std::size_t> rdpOnly(const std::vector<QPointF>& pts, const PixelScale& sc, double tol) {
  const std::size_t n = pts.size();
  std::vector<char> keep(n, 0);
  keep.front() = keep.back() = 1;
  std::vector<std::pair<std::size_t, std::size_t>> stack{{0, n - 1}};
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    if (b - a < 2) continue;
    const double ax = pts[a].x() * sc.sx, ay = pts[a].y() * sc.sy;
    const double dx = pts[b].x() * sc.sx - ax, dy = pts[b].y() * sc.sy - ay, len2 = dx * dx + dy * dy;
    double worst = -1;
    std::size_t at = a;
    for (std::size_t k = a + 1; k < b; ++k) {
      const double px = pts[k].x() * sc.sx - ax, py = pts[k].y() * sc.sy - ay;
      const double u = len2 > 0 ? std::clamp((px * dx + py * dy) / len2, 0.0, 1.0) : 0.0;
      const double ex = px - u * dx, ey = py - u * dy, d2 = ex * ex + ey * ey;
      if (d2 > worst) {
        worst = d2;
        at = k;
      }
    }
    if (worst > tol * tol) {
      keep[at] = 1;
      stack.emplace_back(a, at);
      stack.emplace_back(at, b);
    }
  }
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < n; ++k)
    if (keep[k]) out.push_back(k);
  return out;
}

void BM_Thin(benchmark::State& state) {
  const auto pts = velocity(profileOf(3.0), 3.0 / static_cast<double>(state.range(0) - 1));
  const auto sc = scaleFor(pts);
  std::size_t kept = 0;
  for (auto _ : state) kept = pickline::widgets::thinPolylineIndices(pts, sc).size();
  state.counters["samples"] = static_cast<double>(pts.size());
  state.counters["kept"] = static_cast<double>(kept);
}
BENCHMARK(BM_Thin)->Arg(3001)->Arg(2000000)->Unit(benchmark::kMicrosecond);

void BM_ThinRdpOnlyBaseline(benchmark::State& state) {
  const auto pts = velocity(profileOf(3.0), 3.0 / static_cast<double>(state.range(0) - 1));
  const auto sc = scaleFor(pts);
  std::size_t kept = 0;
  for (auto _ : state) kept = rdpOnly(pts, sc, 0.25).size();
  state.counters["kept"] = static_cast<double>(kept);
}
BENCHMARK(BM_ThinRdpOnlyBaseline)->Arg(3001)->Arg(2000000)->Unit(benchmark::kMicrosecond);

// One 8 ms feedback packet into a full 10 s window drawn over 1,000 px, and the points to draw.
void BM_RollingAppend(benchmark::State& state) {
  pickline::widgets::RollingSeries live;
  live.setWindow(10.0);
  live.setScale(0.0, 100.0);
  double t = 0.0;
  for (int k = 0; k < 1250; ++k, t += 0.008) live.append(std::array<QPointF, 1>{QPointF(t, std::sin(t))});
  qsizetype drawn = 0;
  for (auto _ : state) {
    live.append(std::array<QPointF, 1>{QPointF(t, std::sin(t))});
    t += 0.008;
    drawn = live.points().size();
  }
  state.counters["held"] = static_cast<double>(live.size());
  state.counters["drawn"] = static_cast<double>(drawn);
}
BENCHMARK(BM_RollingAppend)->Unit(benchmark::kMicrosecond);

// setData of a plan with N samples per plot and painting the four plots into an image: the
// widget's own cost (two prepared plans alternate, copied into the widget's storage).
void BM_ProfilePlotSetDataAndPaint(benchmark::State& state) {
  const auto profile = profileOf(state.range(0) >= 1000000 ? 20.0 : 3.0);
  const double period = profile.duration / static_cast<double>(state.range(0) - 1);
  const auto samples = profile.sample(period);
  auto other = samples;
  for (auto& x : other) x.v *= 0.999;
  const std::array<pickline::widgets::ProfilePlotData, 2> plans{
      pickline::widgets::scurvePlotData(profile, samples), pickline::widgets::scurvePlotData(profile, other)};
  pickline::widgets::ProfilePlotWidget w;
  w.resize(1160, 760);
  w.show();
  QApplication::processEvents();
  QImage canvas(w.size(), QImage::Format_ARGB32_Premultiplied);
  std::size_t i = 0;
  for (auto _ : state) {
    w.setData(plans[++i % 2]);
    canvas.fill(Qt::white);
    QPainter painter(&canvas);
    w.render(&painter);
  }
  state.counters["samples"] = static_cast<double>(samples.size());
}
BENCHMARK(BM_ProfilePlotSetDataAndPaint)->Arg(3001)->Arg(200000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ProfilePlotSetDataAndPaint)->Arg(2000000)->Iterations(6)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
