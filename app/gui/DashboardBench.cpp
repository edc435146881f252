#include "DashboardBench.h"

#include <QDir>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QTimer>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "ConnectionPanel.h"
#include "DashboardPage.h"
#include "LiveConnections.h"
#include "MainWindow.h"

namespace pickline::gui {

namespace {

void pumpFor(int ms) {
  QEventLoop loop;
  QTimer::singleShot(ms, &loop, &QEventLoop::quit);
  loop.exec();
}

double nearestRank(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::max<std::size_t>(rank, 1) - 1];
}

}  // namespace

int runDashboardBench(MainWindow& window, const QString& spec, double seconds, double timeScale, const QString& shotDir) {
  auto* panel = window.findChild<ConnectionPanel*>();
  DashboardPage* page = window.dashboardPage();
  if (!panel || !page) return 1;
  LiveSettings s = panel->editedSettings();
  const QString error = s.applySpec(spec);
  if (!error.isEmpty()) {
    std::fprintf(stderr, "error: --connect: %s\n", qPrintable(error));
    return 2;
  }
  if (!(timeScale >= 0.01 && timeScale <= 1000.0)) {
    std::fprintf(stderr, "error: --time-scale: must be in [0.01, 1000], got %g\n", timeScale);
    return 2;
  }
  panel->setSettings(s);
  window.show();
  window.showView(MainWindow::View::Dashboard);
  page->setTimeScale(timeScale);
  if (!page->startLive()) return 1;
  QElapsedTimer wait;
  wait.start();
  while (!(page->counters().hasStatus() && page->counters().status().line == cellrun::LineState::Running) &&
         wait.elapsed() < 30000)
    pumpFor(20);
  if (!(page->counters().hasStatus() && page->counters().status().line == cellrun::LineState::Running)) {
    std::fprintf(stderr, "error: the line did not start running within 30 s\n");
    page->stopRun();
    return 1;
  }
  const std::size_t first = page->redrawTimesMs().size();
  const int ms = static_cast<int>(seconds * 1e3);
  pumpFor(ms / 2);
  if (!shotDir.isEmpty()) {
    QDir().mkpath(shotDir);
    window.grab().save(QDir(shotDir).filePath(QStringLiteral("dashboard-1.png")));
  }
  pumpFor(ms - ms / 2);
  if (!shotDir.isEmpty()) window.grab().save(QDir(shotDir).filePath(QStringLiteral("dashboard-2.png")));
  const std::vector<double> all = page->redrawTimesMs();
  const std::vector<double> times(all.begin() + static_cast<std::ptrdiff_t>(first), all.end());
  const std::vector<double> allCpu = page->redrawCpuMs();
  const std::vector<double> cpu(allCpu.begin() + static_cast<std::ptrdiff_t>(first), allCpu.end());
  const auto& c = page->counters();
  std::printf(
      "{\"bench\":\"dashboard_redraw\",\"seconds\":%g,\"time_scale\":%g,\"redraws\":%zu,\"p50_ms\":%.3f,"
      "\"p95_ms\":%.3f,\"max_ms\":%.3f,\"cpu_p50_ms\":%.3f,\"cpu_p95_ms\":%.3f,\"cpu_max_ms\":%.3f,"
      "\"events\":%llu,\"picked\":%zu,\"missed\":%zu}\n",
      seconds, timeScale, times.size(), nearestRank(times, 0.5), nearestRank(times, 0.95),
      times.empty() ? 0.0 : *std::max_element(times.begin(), times.end()), nearestRank(cpu, 0.5),
      nearestRank(cpu, 0.95), cpu.empty() ? 0.0 : *std::max_element(cpu.begin(), cpu.end()),
      static_cast<unsigned long long>(c.events()), c.shift().picked, c.shift().missed);
  std::fflush(stdout);
  page->stopRun();
  wait.restart();
  while (page->isRunning() && wait.elapsed() < 10000) pumpFor(20);
  return times.empty() ? 1 : 0;
}

}  // namespace pickline::gui
