// pickline: the workbench GUI. Also the headless modes `--screenshot DIR [--cell FILE]` and
// `--bench-redraw N` / `--bench-live N` used for documentation, checks and the redraw benchmarks.

#include "CameraPanel.h"
#include "HeadlessModes.h"
#include "LiveCpuBench.h"
#include "DashboardBench.h"
#include "MainWindow.h"
#include "PlaybackModes.h"
#include "pickline/widgets/DoorPathView3D.h"

#include <QApplication>
#include <QCommandLineParser>
#include <QFileInfo>

#include <cstdio>
#include <malloc.h>

int main(int argc, char** argv) {
  // Keep freed heap memory instead of giving it back to the kernel at once (glibc trims the top of
  // the heap when more than 128 KB are free). Each frame of the 3D view allocates and frees a few
  // MB (Mesa's software rasterizer, VTK); with the default every frame grew the heap again and
  // paid a page fault per 4 KB page: ~6 ms of the GUI thread's ~16 ms per frame of --bench-3d
  // (docs/cell3d-and-simulation.md, frame time). The memory stays reusable by the process.
  mallopt(M_TRIM_THRESHOLD, 256 * 1024 * 1024);
  // The OpenGL surface format is set once, before the QApplication exists (3D view).
  pickline::widgets::DoorPathView3D::setDefaultSurfaceFormat();
  QApplication app(argc, argv);
  QApplication::setOrganizationName(QStringLiteral("Pickline"));
  QApplication::setApplicationName(QStringLiteral("pickline"));
  QApplication::setApplicationVersion(QStringLiteral(PICKLINE_VERSION));

  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral("Pickline workbench: S-curves, door paths and pick prediction"));
  parser.addHelpOption();
  parser.addVersionOption();
  QCommandLineOption screenshot(QStringLiteral("screenshot"),
                                QStringLiteral("Save one PNG per main view into DIR and exit (non-zero if a view is blank)."),
                                QStringLiteral("DIR"));
  QCommandLineOption shotSize(QStringLiteral("size"),
                              QStringLiteral("Window size of --screenshot, WxH (default 1280x720)."),
                              QStringLiteral("WxH"), QStringLiteral("1280x720"));
  QCommandLineOption cellFile(QStringLiteral("cell"), QStringLiteral("Open the cell FILE (JSON)."), QStringLiteral("FILE"));
  QCommandLineOption bench(QStringLiteral("bench-redraw"),
                           QStringLiteral("Time N parameter changes -> redrawn plots (3 s profile at 1 ms) and exit."),
                           QStringLiteral("N"));
  QCommandLineOption benchLive(QStringLiteral("bench-live"),
                               QStringLiteral("Time N live samples (8 ms feedback) -> redrawn plots and exit."),
                               QStringLiteral("N"));
  QCommandLineOption cameraSource(QStringLiteral("camera"),
                                  QStringLiteral("Start the Camera tab on SPEC (gige:127.0.0.1, file:VIDEO, dir:FOLDER, usb:N)."),
                                  QStringLiteral("SPEC"));
  QCommandLineOption cameraImage(QStringLiteral("camera-image"), QStringLiteral("Show the image FILE in the Camera tab."),
                                 QStringLiteral("FILE"));
  QCommandLineOption cameraCalibration(QStringLiteral("camera-calibration"),
                                       QStringLiteral("Load the camera calibration FILE (pickline-cli calibrate --out)."),
                                       QStringLiteral("FILE"));
  parser.addOption(cameraSource);
  parser.addOption(cameraImage);
  parser.addOption(cameraCalibration);
  QCommandLineOption bench3d(QStringLiteral("bench-3d"),
                             QStringLiteral("Time N frames of the 3D cell playing a run (~200 workpieces) and exit."),
                             QStringLiteral("N"));
  parser.addOption(bench3d);
  QCommandLineOption connectSpec(QStringLiteral("connect"),
                                 QStringLiteral("Live settings for --live-cpu: key=value,... (host, dashboard, motion, "
                                                "feedback, encoder, detections, heartbeat_ms, ...)."),
                                 QStringLiteral("SPEC"));
  QCommandLineOption liveCpu(QStringLiteral("live-cpu"),
                             QStringLiteral("Connect (see --connect), run moves, print the CPU % of S seconds per view, exit."),
                             QStringLiteral("S"));
  QCommandLineOption liveShots(QStringLiteral("live-shots"),
                               QStringLiteral("With --live-cpu: save the connected window per view into DIR."),
                               QStringLiteral("DIR"));
  parser.addOption(liveShots);
  QCommandLineOption benchDashboard(QStringLiteral("bench-dashboard"),
                                    QStringLiteral("Run the Dashboard's closed loop against --connect for S seconds, "
                                                   "print the redraw time p50/p95/max (JSON), exit."),
                                    QStringLiteral("S"));
  QCommandLineOption dashboardScale(QStringLiteral("time-scale"),
                                    QStringLiteral("With --bench-dashboard: the controller's time scale (the simulator's)."),
                                    QStringLiteral("K"), QStringLiteral("1"));
  QCommandLineOption dashboardShots(QStringLiteral("dashboard-shots"),
                                    QStringLiteral("With --bench-dashboard: save the window twice into DIR."),
                                    QStringLiteral("DIR"));
  parser.addOption(benchDashboard);
  parser.addOption(dashboardScale);
  parser.addOption(dashboardShots);
  parser.addOption(connectSpec);
  parser.addOption(liveCpu);
  parser.addOption(screenshot);
  parser.addOption(benchLive);
  parser.addOption(cellFile);
  parser.addOption(shotSize);
  parser.addOption(bench);
  parser.addPositionalArgument(QStringLiteral("file"), QStringLiteral("Cell file to open."), QStringLiteral("[file]"));
  parser.process(app);

  const bool headless = parser.isSet(screenshot) || parser.isSet(bench) || parser.isSet(benchLive) ||
                        parser.isSet(bench3d) || parser.isSet(liveCpu) ||
                        parser.isSet(benchDashboard);
  pickline::gui::MainWindow::Options options;
  options.useSettings = !headless;  // headless runs are reproducible: no restored layout or last file
  pickline::gui::MainWindow window(options);

  QString file = parser.value(cellFile);
  if (file.isEmpty() && !parser.positionalArguments().isEmpty()) file = parser.positionalArguments().first();
  if (!file.isEmpty() && !window.openFile(file, headless)) {
    std::fprintf(stderr, "error: cannot open cell %s: %s\n", qPrintable(file), qPrintable(window.lastError()));
    if (headless) return 2;
  }

  // The camera: calibration first (the detections use it), then an image or a live source.
  auto* camera = window.cameraPanel();
  QString cameraError;
  if (parser.isSet(cameraCalibration) && !camera->loadCalibration(parser.value(cameraCalibration), &cameraError)) {
    std::fprintf(stderr, "error: --camera-calibration: %s\n", qPrintable(cameraError));
    if (headless) return 2;
  }
  if (parser.isSet(cameraImage) && !camera->openImage(parser.value(cameraImage), &cameraError)) {
    std::fprintf(stderr, "error: --camera-image: %s\n", qPrintable(cameraError));
    if (headless) return 2;
  }
  if (parser.isSet(cameraSource) && !camera->startSource(parser.value(cameraSource), &cameraError)) {
    std::fprintf(stderr, "error: --camera: %s\n", qPrintable(cameraError));
    if (headless) return 2;
  }
  if (parser.isSet(cameraSource) || parser.isSet(cameraImage)) window.showView(pickline::gui::MainWindow::View::Camera);

  if (parser.isSet(liveCpu)) {
    bool ok = false;
    const double seconds = parser.value(liveCpu).toDouble(&ok);
    return pickline::gui::runLiveCpuBench(window, parser.value(connectSpec), ok && seconds > 0 ? seconds : 30.0,
                                           parser.value(liveShots));
  }
  if (parser.isSet(benchDashboard)) {
    bool ok = false, okK = false;
    const double seconds = parser.value(benchDashboard).toDouble(&ok);
    const double k = parser.value(dashboardScale).toDouble(&okK);
    if (!ok || !(seconds > 0.0 && seconds <= 3600.0)) {
      std::fprintf(stderr, "error: --bench-dashboard: seconds must be in (0, 3600], got '%s'\n",
                   qPrintable(parser.value(benchDashboard)));
      return 2;
    }
    if (parser.isSet(shotSize)) {  // the window size of the pictures (e.g. 1280x720)
      const QStringList wh = parser.value(shotSize).split(QLatin1Char('x'));
      const int w = wh.size() == 2 ? wh[0].toInt() : 0, h = wh.size() == 2 ? wh[1].toInt() : 0;
      if (w < 320 || h < 240 || w > 8000 || h > 8000) {
        std::fprintf(stderr, "error: --size must be WxH with W in [320, 8000] and H in [240, 8000] px, got '%s'\n",
                     qPrintable(parser.value(shotSize)));
        return 2;
      }
      window.resize(w, h);
    }
    return pickline::gui::runDashboardBench(window, parser.value(connectSpec), seconds, okK ? k : -1.0,
                                            parser.value(dashboardShots));
  }
  if (parser.isSet(screenshot)) {
    const QStringList wh = parser.value(shotSize).split(QLatin1Char('x'));
    bool okW = false, okH = false;
    const int w = wh.size() == 2 ? wh[0].toInt(&okW) : 0, h = wh.size() == 2 ? wh[1].toInt(&okH) : 0;
    if (!okW || !okH || w < 320 || h < 240 || w > 8000 || h > 8000) {
      std::fprintf(stderr, "error: --size must be WxH with W in [320, 8000] and H in [240, 8000] px, got '%s'\n",
                   qPrintable(parser.value(shotSize)));
      return 2;
    }
    return pickline::gui::runScreenshots(window, parser.value(screenshot), QSize(w, h));
  }
  if (parser.isSet(bench)) {
    bool ok = false;
    int n = parser.value(bench).toInt(&ok);
    if (!ok || n <= 0) n = 200;
    pickline::gui::runRedrawBenchmark(window, n);
    return 0;
  }
  if (parser.isSet(bench3d)) {
    bool ok = false;
    int n = parser.value(bench3d).toInt(&ok);
    if (!ok || n <= 0) n = 600;
    return pickline::gui::runCellBenchmark(window, n).frames > 0 ? 0 : 1;
  }
  if (parser.isSet(benchLive)) {
    bool ok = false;
    int n = parser.value(benchLive).toInt(&ok);
    if (!ok || n <= 0) n = 1000;
    pickline::gui::runLiveBenchmark(window, n);
    return 0;
  }
  window.show();
  return QApplication::exec();
}
