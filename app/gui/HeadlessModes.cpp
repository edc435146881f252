#include "HeadlessModes.h"

#include "CameraPanel.h"
#include "MainWindow.h"
#include "PlaybackModes.h"
#include "WorkbenchModel.h"
#include "pickline/widgets/CameraView.h"
#include "pickline/widgets/CellView3D.h"
#include "pickline/widgets/DoorPathView3D.h"
#include "pickline/widgets/ParametersPanel.h"
#include "pickline/widgets/ProfilePlotWidget.h"

#include <cmath>

#include <QApplication>
#include <QDeadlineTimer>
#include <QDir>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QGraphicsView>
#include <QGuiApplication>
#include <QHash>
#include <QPainter>
#include <QTabWidget>
#include <QTimer>
#include <QUndoStack>

#include <algorithm>
#include <limits>
#include <cstdio>
#include <ctime>

namespace pickline::gui {

QImage grabWindow(QWidget& window) {
  QImage img = window.grab().toImage();
  QPainter painter(&img);
  const auto paintIn = [&](QWidget* view, const QImage& frame) {
    if (!view->isVisible() || frame.isNull()) return;
    painter.drawImage(QRect(view->mapTo(&window, QPoint(0, 0)), view->size()), frame);
  };
  for (auto* v : window.findChildren<widgets::CellView3D*>()) paintIn(v, v->grabFramebuffer());
  for (auto* v : window.findChildren<widgets::DoorPathView3D*>()) paintIn(v, v->grabFramebuffer());
  return img;
}

QString blankReason(const QImage& source, int minColors, double minFraction) {
  if (source.isNull() || source.width() < 8 || source.height() < 8) return QStringLiteral("the image is empty");
  const QImage img = source.convertToFormat(QImage::Format_RGB32);
  QHash<QRgb, qint64> counts;
  for (int y = 0; y < img.height(); ++y) {
    const auto* line = reinterpret_cast<const QRgb*>(img.constScanLine(y));
    for (int x = 0; x < img.width(); ++x) ++counts[line[x]];
  }
  qint64 most = 0;
  for (auto it = counts.cbegin(); it != counts.cend(); ++it) most = std::max(most, it.value());
  const qint64 total = static_cast<qint64>(img.width()) * img.height();
  const double other = static_cast<double>(total - most) / static_cast<double>(total);
  if (counts.size() < minColors)
    return QStringLiteral("only %1 distinct colours").arg(counts.size());
  if (other < minFraction)
    return QStringLiteral("%1% of the pixels differ from the background").arg(other * 100.0, 0, 'f', 2);
  return {};
}

namespace {

// CPU time of the calling thread [ms]: unlike wall time it does not count the other builds and
// tests sharing this machine's two cores.
double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) / 1e6;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

void settle(int ms) {
  QElapsedTimer t;
  t.start();
  while (t.elapsed() < ms) QApplication::processEvents(QEventLoop::AllEvents, 20);
}

bool waitForComparison(MainWindow& w, int timeoutMs) {
  if (!w.comparisonRunning()) return true;
  QEventLoop loop;
  QObject::connect(&w, &MainWindow::comparisonFinished, &loop, &QEventLoop::quit);
  QTimer::singleShot(timeoutMs, &loop, &QEventLoop::quit);
  loop.exec();
  return !w.comparisonRunning();
}

}  // namespace

int runScreenshots(MainWindow& window, const QString& dir, QSize size) {
  if (!QDir().mkpath(dir)) {
    std::fprintf(stderr, "error: cannot create %s\n", qPrintable(dir));
    return 1;
  }
  window.resize(size);
  window.show();
  window.fitToScreen();
  window.model()->waitForPlan();
  settle(200);
  struct Shot {
    MainWindow::View view;
    bool door;
    QString name;
    int detail{0};       // tab under the profile plots: 0 segments, 1 joints
    bool tools{false};   // cursors A/B on, a pinned profile A under a changed B
  };
  auto* details = window.findChild<QTabWidget*>(QStringLiteral("profileDetails"));
  const std::vector<Shot> shots{{MainWindow::View::Profiles, false, QStringLiteral("profiles")},
                                {MainWindow::View::Profiles, false, QStringLiteral("profiles-tools"), 0, true},
                                {MainWindow::View::Profiles, true, QStringLiteral("profiles-door-path"), 1},
                                {MainWindow::View::Workspace, false, QStringLiteral("workspace")},
                                {MainWindow::View::Comparison, false, QStringLiteral("comparison")},
                                {MainWindow::View::Camera, false, QStringLiteral("camera")},
                                {MainWindow::View::Dashboard, false, QStringLiteral("dashboard")},
                                {MainWindow::View::Door3D, false, QStringLiteral("door-path-3d")}};
  int failures = 0;
  for (const auto& shot : shots) {
    if (!window.hasView(shot.view)) {
      std::printf("(%s: not available on the '%s' platform; run under xvfb-run on xcb for it)\n", qPrintable(shot.name),
                  qPrintable(QGuiApplication::platformName()));
      continue;
    }
    if (shot.view == MainWindow::View::Camera) {
      auto* camera = window.cameraPanel();
      // A live source: wait for a few frames (tracks need three sightings before they have ids).
      if (camera->isRunning()) {
        QElapsedTimer t;
        t.start();
        while (camera->framesShown() < 10 && camera->isRunning() && t.elapsed() < 15000) settle(20);
      }
      if (camera->view()->frame().empty()) {
        std::printf("(camera: no frame; pass --camera SPEC or --camera-image FILE for it)\n");
        continue;
      }
    }
    window.setDoorPathMode(shot.door);
    window.showView(shot.view);
    if (details) details->setCurrentIndex(shot.detail);
    const int undoIndex = window.undoStack()->index();
    if (shot.tools) {
      // A/B: pin the profile, raise a_max by half (one undo step, undone after the shot).
      auto* plots = window.profilePlot();
      plots->pinCurrent();
      auto* spin = window.parametersPanel()->spinBox(widgets::ParameterField::MaxAcceleration);
      spin->setValue(spin->value() * 1.5);
      window.model()->waitForPlan();
      settle(100);
      const auto r = plots->timeRange();
      plots->setCursorsEnabled(true);
      plots->setCursorTimes(r.x() + 0.15 * (r.y() - r.x()), r.x() + 0.55 * (r.y() - r.x()));
    }
    if (shot.view == MainWindow::View::Comparison) {
      window.runComparison();
      if (!waitForComparison(window, 120000)) {
        std::fprintf(stderr, "error: the comparison study did not finish within 120 s\n");
        ++failures;
      }
    }
    settle(150);
    if (shot.view == MainWindow::View::Profiles && !shot.tools) {
      // Show the crosshair readout, as when hovering, at 40 % of the profile.
      const auto r = window.profilePlot()->timeRange();
      window.profilePlot()->setCrosshairTime(r.x() + 0.4 * (r.y() - r.x()));
      settle(50);
    }
    QWidget* view = window.viewWidget(shot.view);
    auto* cell3d = qobject_cast<widgets::CellView3D*>(view);
    auto* door3d = qobject_cast<widgets::DoorPathView3D*>(view);
    if (cell3d || door3d) {
      view->update();
      settle(300);
    }
    const QImage viewImage = cell3d   ? cell3d->grabFramebuffer()
                             : door3d ? door3d->grabFramebuffer()
                                      : view->grab().toImage();
    const QString reason = blankReason(viewImage);
    const QString file = QDir(dir).filePath(shot.name + QStringLiteral(".png"));
    if (!grabWindow(window).save(file)) {
      std::fprintf(stderr, "error: cannot write %s\n", qPrintable(file));
      ++failures;
      continue;
    }
    if (!reason.isEmpty()) {
      std::fprintf(stderr, "error: view '%s' renders blank (%s); saved %s anyway\n", qPrintable(shot.name),
                   qPrintable(reason), qPrintable(file));
      ++failures;
      continue;
    }
    std::printf("%s\n", qPrintable(file));
    if (shot.tools) {
      window.profilePlot()->setCursorsEnabled(false);
      window.profilePlot()->clearPinned();
      while (window.undoStack()->index() > undoIndex) window.undoStack()->undo();
    }
  }
  if (details) details->setCurrentIndex(0);
  failures += saveSimulationScreenshots(window, dir);  // gui3d: simulation, sweep, 3D cell, playback
  window.setDoorPathMode(false);
  window.profilePlot()->setCrosshairTime(std::numeric_limits<double>::quiet_NaN());
  return failures == 0 ? 0 : 1;
}

RedrawStats runRedrawBenchmark(MainWindow& window, int iterations) {
  RedrawStats stats;
  window.resize(1500, 950);
  window.show();
  window.showView(MainWindow::View::Profiles);
  window.setDoorPathMode(false);
  settle(200);

  auto* panel = window.parametersPanel();
  auto* plots = window.profilePlot();
  // A 3 s rest-to-rest level move sampled at 1 ms: L is the distance the limits cover in 3 s.
  widgets::ParameterSet p = window.model()->requestedParameters();
  p.samplePeriod = 0.001;
  p.level.start_velocity = 0.0;
  p.level.end_velocity = 0.0;
  p.level.distance = motion::rest_to_rest_distance(3.0, p.level.limits);
  panel->spinBox(widgets::ParameterField::SamplePeriod)->setValue(p.samplePeriod);
  panel->spinBox(widgets::ParameterField::StartVelocity)->setValue(0.0);
  panel->spinBox(widgets::ParameterField::EndVelocity)->setValue(0.0);
  panel->spinBox(widgets::ParameterField::Distance)->setValue(std::round(p.level.distance * 10.0) / 10.0);
  settle(100);
  stats.samples = window.model()->plan().levelSamples->size();
  stats.profileSeconds = window.model()->levelPlan().profile.duration;

  // Each iteration is what one slider step does: the spin box changes, the panel emits, the edit
  // goes through the undo stack to the model, which plans; the plots get the data and repaint.
  auto* jerk = panel->spinBox(widgets::ParameterField::MaxJerk);
  const double j0 = jerk->value();
  std::vector<double> total, plan, update, cpu;
  QImage canvas(plots->size() * plots->devicePixelRatioF(), QImage::Format_ARGB32_Premultiplied);
  canvas.setDevicePixelRatio(plots->devicePixelRatioF());
  total.reserve(static_cast<std::size_t>(iterations));
  for (int i = 0; i < iterations; ++i) {
    QElapsedTimer t;
    t.start();
    const double cpu0 = threadCpuMs();
    jerk->setValue(j0 * (1.0 + 0.002 * ((i % 20) + 1)));
    const double planMs = window.model()->lastPlanMicroseconds() / 1000.0;
    const double updateMs = static_cast<double>(t.nsecsElapsed()) / 1e6;
    // Paint the whole plot widget (four charts, labels, overlays) into a widget-sized image: what
    // the backing store does on screen, but synchronous on every platform.
    {
      canvas.fill(Qt::white);
      QPainter painter(&canvas);
      plots->render(&painter);
    }
    total.push_back(static_cast<double>(t.nsecsElapsed()) / 1e6);
    cpu.push_back(threadCpuMs() - cpu0);
    plan.push_back(planMs);
    update.push_back(updateMs);
    QApplication::processEvents();
  }
  jerk->setValue(j0);
  std::sort(total.begin(), total.end());
  std::sort(plan.begin(), plan.end());
  std::sort(update.begin(), update.end());
  stats.iterations = iterations;
  if (!total.empty()) {
    stats.median = total[total.size() / 2];
    stats.p95 = total[std::min(total.size() - 1, static_cast<std::size_t>(0.95 * static_cast<double>(total.size())))];
    stats.max = total.back();
    double sum = 0;
    for (double v : total) sum += v;
    stats.mean = sum / static_cast<double>(total.size());
    stats.planMedian = plan[plan.size() / 2];
    stats.updateMedian = update[update.size() / 2];
    stats.cpuMedian = percentile(cpu, 0.5);
    stats.cpuP95 = percentile(cpu, 0.95);
  }
  std::printf("redraw benchmark: %d parameter changes, %.3f s profile, %zu samples per plot (x4 plots)\n",
              stats.iterations, stats.profileSeconds, stats.samples);
  std::printf("  change -> redrawn plots [ms]: median %.2f  p95 %.2f  max %.2f  mean %.2f  (target <= 16)\n",
              stats.median, stats.p95, stats.max, stats.mean);
  std::printf("  GUI-thread CPU time per change [ms]: median %.2f  p95 %.2f\n", stats.cpuMedian, stats.cpuP95);
  std::printf("  of which: model (plan, sample, predictions) median %.3f ms; up to new series (panel, undo,\n"
              "  model, plot data) median %.2f ms; the rest is painting the four plots\n",
              stats.planMedian, stats.updateMedian);
  return stats;
}

RedrawStats runLiveBenchmark(MainWindow& window, int packets) {
  RedrawStats stats;
  window.resize(1500, 950);
  window.show();
  window.showView(MainWindow::View::Profiles);
  window.setDoorPathMode(false);
  settle(200);
  auto* panel = window.parametersPanel();
  auto* plots = window.profilePlot();
  const auto limits = window.model()->requestedParameters().level.limits;
  panel->spinBox(widgets::ParameterField::SamplePeriod)->setValue(0.001);
  panel->spinBox(widgets::ParameterField::StartVelocity)->setValue(0.0);
  panel->spinBox(widgets::ParameterField::EndVelocity)->setValue(0.0);
  panel->spinBox(widgets::ParameterField::Distance)
      ->setValue(std::round(motion::rest_to_rest_distance(3.0, limits) * 10.0) / 10.0);
  window.model()->waitForPlan();
  settle(100);
  const auto& profile = window.model()->levelPlan().profile;
  stats.samples = window.model()->plan().levelSamples->size();
  stats.profileSeconds = profile.duration;
  plots->setLiveWindow(10.0);
  plots->clearLiveSeries();
  // A live packet changes the velocity plot only: that chart is what Qt repaints.
  const auto views = plots->findChildren<QGraphicsView*>();
  QWidget* velocityView = views.size() == 4 ? static_cast<QWidget*>(views[2]) : static_cast<QWidget*>(plots);

  QImage canvas(velocityView->size() * velocityView->devicePixelRatioF(), QImage::Format_ARGB32_Premultiplied);
  canvas.setDevicePixelRatio(velocityView->devicePixelRatioF());
  std::vector<double> total, cpu;
  total.reserve(static_cast<std::size_t>(packets));
  constexpr double kPeriod = 0.008;  // the controller's feedback period [s]
  const int perMove = static_cast<int>(std::floor(profile.duration / kPeriod)) + 1;
  std::size_t maxHeld = 0;
  for (int i = 0; i < packets; ++i) {
    const int k = i % perMove;
    if (k == 0) plots->clearLiveSeries(widgets::ProfilePlotWidget::Quantity::Velocity);  // the next move
    const double t = k * kPeriod;
    const double v = profile.at(t).v + 2.0 * std::sin(40.0 * t);  // executed: the plan with a ripple
    QElapsedTimer timer;
    timer.start();
    const double cpu0 = threadCpuMs();
    plots->appendLiveSample(widgets::ProfilePlotWidget::Quantity::Velocity, t, v);
    {
      canvas.fill(Qt::white);
      QPainter painter(&canvas);
      velocityView->render(&painter);
    }
    total.push_back(static_cast<double>(timer.nsecsElapsed()) / 1e6);
    cpu.push_back(threadCpuMs() - cpu0);
    maxHeld = std::max(maxHeld, plots->liveSeries(widgets::ProfilePlotWidget::Quantity::Velocity).size());
    QApplication::processEvents();
  }
  plots->clearLiveSeries();
  stats.iterations = packets;
  stats.median = percentile(total, 0.5);
  stats.p95 = percentile(total, 0.95);
  stats.max = percentile(total, 1.0);
  double sum = 0;
  for (double x : total) sum += x;
  stats.mean = total.empty() ? 0.0 : sum / static_cast<double>(total.size());
  stats.cpuMedian = percentile(cpu, 0.5);
  stats.cpuP95 = percentile(cpu, 0.95);
  std::printf("live benchmark: %d packets of an 8 ms feedback over a %.3f s planned profile (%zu samples), "
              "up to %zu live samples held\n",
              packets, stats.profileSeconds, stats.samples, maxHeld);
  std::printf("  packet -> painted velocity plot [ms]: median %.2f  p95 %.2f  max %.2f  mean %.2f  (target <= 16)\n",
              stats.median, stats.p95, stats.max, stats.mean);
  std::printf("  GUI-thread CPU time per packet [ms]: median %.2f  p95 %.2f (a repaint per packet: at 125 packets/s "
              "that is %.0f %% of one core; the screen repaints at most 60 times a second)\n",
              stats.cpuMedian, stats.cpuP95, stats.cpuMedian * 125.0 / 10.0);
  return stats;
}

}  // namespace pickline::gui
