#include "PlaybackModes.h"

#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QGuiApplication>
#include <QImage>
#include <QMouseEvent>
#include <algorithm>
#include <string_view>
#include <cstdio>
#include <ctime>
#include <vector>

#include "CellPage.h"
#include "HeadlessModes.h"
#include "MainWindow.h"
#include "SimulationPage.h"
#include "WorkbenchModel.h"
#include "pickline/widgets/CellView3D.h"
#include "pickline/widgets/PlaybackClock.h"
#include "pickline/widgets/SimulationCharts.h"
#include "pickline/widgets/WorkspaceView.h"

namespace pickline::gui {

namespace {

void settle(int ms) {
  QElapsedTimer t;
  t.start();
  while (t.elapsed() < ms) QApplication::processEvents(QEventLoop::AllEvents, 20);
}

// CPU time of the whole process [ms] (Mesa's llvmpipe rasterizes on its own threads): unlike
// wall time it does not count the other programs sharing the machine's cores.
double processCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) / 1e6;
}

// CPU time of the calling thread (the GUI thread: VTK, Mesa's vertex work and binning) [ms].
double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) / 1e6;
}

double pct(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

// Saves the window as dir/name.png; `view` is checked for blankness (nullptr: not checked).
int shoot(MainWindow& window, const QString& dir, const QString& name, QWidget* view, bool gl) {
  settle(150);
  QImage img;
  if (gl) {
    auto* v = static_cast<widgets::CellView3D*>(view);
    v->update();
    settle(300);
    img = v->grabFramebuffer();
  } else if (view) {
    img = view->grab().toImage();
  }
  const QString file = QDir(dir).filePath(name + QStringLiteral(".png"));
  if (!grabWindow(window).save(file)) {
    std::fprintf(stderr, "error: cannot write %s\n", qPrintable(file));
    return 1;
  }
  if (view) {
    const QString reason = blankReason(img);
    if (!reason.isEmpty()) {
      std::fprintf(stderr, "error: view '%s' renders blank (%s); saved %s anyway\n", qPrintable(name),
                   qPrintable(reason), qPrintable(file));
      return 1;
    }
  }
  std::printf("%s\n", qPrintable(file));
  return 0;
}

// A run on the simulation page; false when it did not finish.
bool runOnPage(SimulationPage* page, int count, double rate, int timeoutMs) {
  page->setCount(count);
  page->setArrivalRate(rate);
  page->setSeed(7);
  if (!page->run()) return false;
  return page->runner()->waitForDone(timeoutMs) && page->runner()->replay() != nullptr;
}

}  // namespace

int saveSimulationScreenshots(MainWindow& window, const QString& dir) {
  int failures = 0;
  auto* sim = window.simulationPage();
  auto* cell = window.cellPage();
  window.setDoorPathMode(false);

  // The line simulation: a run of 300 workpieces at 40/min, its counters, charts and log.
  window.showView(MainWindow::View::Simulation);
  sim->showSweep(false);
  if (!runOnPage(sim, 300, 40.0, 120000)) {
    std::fprintf(stderr, "error: the line simulation did not finish within 120 s\n");
    ++failures;
  }
  failures += shoot(window, dir, QStringLiteral("simulation"), sim, false);

  // The sweep: picks/min over F x v_c, 5 x 4 points of 80 workpieces.
  sim->showSweep(true);
  sim->setCount(80);
  sim->setSweepAxes({SweepParameter::MaxVelocity, 250.0, 650.0, 5}, {SweepParameter::ConveyorSpeed, 60.0, 150.0, 4});
  if (!sim->runSweep() || !sim->runner()->waitForDone(180000)) {
    std::fprintf(stderr, "error: the sweep did not finish within 180 s\n");
    ++failures;
  }
  failures += shoot(window, dir, QStringLiteral("simulation-sweep"), sim->heatMap(), false);
  sim->showSweep(false);
  sim->setCount(300);

  // The 3D cell: the pick cycle at 55 % of its door path, then the run mid-way.
  window.showView(MainWindow::View::Cell3D);
  cell->setSource(CellPage::Source::PickCycle);
  auto* clock = cell->clock();
  clock->seek(clock->start() + 0.55 * (clock->end() - clock->start()));
  const bool gl = cell->view() != nullptr;
  if (gl)
    failures += shoot(window, dir, QStringLiteral("cell-3d-pick-cycle"), cell->view(), true);
  else
    std::printf("(cell-3d-*: not available on the '%s' platform; run under xvfb-run on xcb for them)\n",
                qPrintable(QGuiApplication::platformName()));
  if (sim->runner()->replay()) {
    cell->setRun(sim->runner()->replay());
    clock->seek(std::min(clock->end(), 200.0));
    if (gl) failures += shoot(window, dir, QStringLiteral("cell-3d-run"), cell->view(), true);
    // The same instant in the 2D workspace.
    window.showView(MainWindow::View::Workspace);
    failures += shoot(window, dir, QStringLiteral("workspace-playback"), window.workspaceView(), false);
    clock->seek(clock->start());
  }
  cell->setSource(CellPage::Source::PickCycle);
  clock->seek(clock->start());
  return failures;
}

// Sleeps in the event loop until the view has rendered a frame after `before`. Not a loop of
// processEvents(): that returns at once when no event is pending and spun the GUI thread while
// the frame was waiting for its turn, which the CPU time per frame then counted.
void waitForFrame(widgets::CellView3D& view, int before) {
  while (view.frameCount() == before) QApplication::processEvents(QEventLoop::AllEvents | QEventLoop::WaitForMoreEvents);
}

FrameBenchStats runCellBenchmark(MainWindow& window, int frames) {
  FrameBenchStats st;
  auto* sim = window.simulationPage();
  auto* page = window.cellPage();
  window.resize(1500, 950);
  window.show();
  window.model()->waitForPlan();
  page->ensureView();  // the 3D view is created when the page is first shown
  if (!page->view()) {
    std::printf("--bench-3d needs an OpenGL platform (xvfb-run, QT_QPA_PLATFORM=xcb)\n");
    return st;
  }
  // 1500 workpieces at 620/min: from about 25 s on, ~200 pieces lie on the drawn belt (the robot
  // picks ~12/min, the rest is carried on to the belt's end).
  if (!runOnPage(sim, 1500, 620.0, 300000)) {
    std::fprintf(stderr, "error: the run did not finish\n");
    return st;
  }
  page->setRun(sim->runner()->replay());
  window.showView(MainWindow::View::Cell3D);
  auto* view = page->view();
  view->setFrameTiming(true);
  settle(300);
  const auto* source = page->playbackSource();
  std::vector<double> total, build, render, pieces, cpu, guiCpu;
  const double t0 = 40.0;
  const int sceneryBefore = view->sceneryRenderCount();
  for (int i = 0; i < frames; ++i) {
    const double t = t0 + i / 60.0;
    QElapsedTimer timer;
    timer.start();
    const double cpu0 = processCpuMs();
    const double gui0 = threadCpuMs();
    const auto frame = source->frameAt(t);
    const double b = static_cast<double>(timer.nsecsElapsed()) / 1e6;
    const int before = view->frameCount();
    view->setFrame(frame);
    view->update();
    waitForFrame(*view, before);
    total.push_back(static_cast<double>(timer.nsecsElapsed()) / 1e6);
    cpu.push_back(processCpuMs() - cpu0);
    guiCpu.push_back(threadCpuMs() - gui0);
    build.push_back(b);
    render.push_back(view->lastFrameMs());
    const auto c = view->drawnWorkpieces();
    double n = 0;
    for (int k : c) n += k;
    pieces.push_back(n);
  }
  st.frames = frames;
  const int sceneryDrawn = view->sceneryRenderCount() - sceneryBefore;
  st.piecesMin = *std::min_element(pieces.begin(), pieces.end());
  double sum = 0;
  for (double n : pieces) sum += n;
  st.piecesMean = sum / static_cast<double>(pieces.size());
  st.p50 = pct(total, 0.5);
  st.p95 = pct(total, 0.95);
  st.p99 = pct(total, 0.99);
  st.max = pct(total, 1.0);
  st.cpuP50 = pct(cpu, 0.5);
  st.cpuP95 = pct(cpu, 0.95);
  st.guiCpuP50 = pct(guiCpu, 0.5);
  st.guiCpuP95 = pct(guiCpu, 0.95);
  st.buildP50 = pct(build, 0.5);
  st.buildP95 = pct(build, 0.95);
  st.renderP50 = pct(render, 0.5);
  st.renderP95 = pct(render, 0.95);
  // Where the time goes: the same frames again without the cube axes, then also without the
  // grid, then also without workpieces (CPU time of the process per frame, p50).
  const auto part = [&](const char* what) {
    std::vector<double> c;
    for (int i = 0; i < std::max(10, frames / 4); ++i) {
      auto frame = source->frameAt(t0 + i / 60.0);
      if (std::string_view(what) == "no workpieces") frame.workpieces.clear();
      const double c0 = processCpuMs();
      const int before = view->frameCount();
      view->setFrame(frame);
      view->update();
      waitForFrame(*view, before);
      c.push_back(processCpuMs() - c0);
    }
    std::printf("  %-28s CPU p50 %.2f ms\n", what, pct(c, 0.5));
  };
  std::printf("breakdown (CPU per frame):\n");
  part("everything");
  view->setAxesVisible(false);
  part("without the cube axes");
  view->setGridVisible(false);
  part("  and without the grid");
  part("no workpieces");
  view->setAxesVisible(true);
  view->setGridVisible(true);
  // Orbiting while it plays: a left-button drag of 3 px per frame turns the camera, so the fixed
  // scenery is drawn in every frame (not reused).
  {
    std::vector<double> c;
    const QPointF centre(view->width() / 2.0, view->height() / 2.0);
    const auto send = [&](QEvent::Type type, QPointF p, Qt::MouseButton button, Qt::MouseButtons buttons) {
      QMouseEvent e(type, p, view->mapToGlobal(p), button, buttons, Qt::NoModifier);
      QCoreApplication::sendEvent(view, &e);
    };
    send(QEvent::MouseButtonPress, centre, Qt::LeftButton, Qt::LeftButton);
    const int scenery0 = view->sceneryRenderCount();
    const int n = std::max(10, frames / 4);
    for (int i = 0; i < n; ++i) {
      const auto frame = source->frameAt(t0 + i / 60.0);
      const double c0 = processCpuMs();
      const int before = view->frameCount();
      view->setFrame(frame);
      send(QEvent::MouseMove, centre + QPointF(3.0 * (i + 1), 0.0), Qt::NoButton, Qt::LeftButton);
      view->update();
      waitForFrame(*view, before);
      c.push_back(processCpuMs() - c0);
    }
    send(QEvent::MouseButtonRelease, centre + QPointF(3.0 * n, 0.0), Qt::LeftButton, Qt::NoButton);
    std::printf("  %-28s CPU p50 %.2f ms (scenery drawn in %d of %d frames)\n", "orbiting (drag) while playing",
                pct(c, 0.5), view->sceneryRenderCount() - scenery0, n);
    view->setCameraPreset(widgets::CellView3D::CameraPreset::Iso);
  }
  // PICKLINE_BENCH_3D_SHOT=FILE: the view as benchmarked (the first frame, all parts shown) as PNG.
  if (const QString shot = qEnvironmentVariable("PICKLINE_BENCH_3D_SHOT"); !shot.isEmpty()) {
    view->setFrame(source->frameAt(t0));
    view->update();
    settle(300);
    if (!view->grabFramebuffer().save(shot)) std::fprintf(stderr, "error: cannot write %s\n", qPrintable(shot));
  }
  std::printf("3D cell playback, %d frames at %dx%d px, %.0f-%.0f workpieces drawn (min-mean)\n", st.frames,
              view->width(), view->height(), st.piecesMin, st.piecesMean);
  std::printf("frame [ms]: p50 %.2f  p95 %.2f  p99 %.2f  max %.2f   (budget 16 ms)\n", st.p50, st.p95, st.p99, st.max);
  std::printf("  CPU time of the process per frame (all threads, incl. Mesa's rasterizer): p50 %.2f  p95 %.2f\n",
              st.cpuP50, st.cpuP95);
  std::printf("    of it the GUI thread (VTK, GL calls, Mesa's vertex work): p50 %.2f  p95 %.2f\n", st.guiCpuP50,
              st.guiCpuP95);
  std::printf("  fixed scenery drawn in %d of the %d frames (reused in the others)\n", sceneryDrawn, st.frames);
  std::printf("  build frame from the replay: p50 %.3f  p95 %.3f;  render + blit + glFinish: p50 %.2f  p95 %.2f\n",
              st.buildP50, st.buildP95, st.renderP50, st.renderP95);
  return st;
}

}  // namespace pickline::gui
