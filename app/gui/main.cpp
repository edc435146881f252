// pickline: the workbench GUI. Also the headless modes `--screenshot DIR [--cell FILE]` and
// `--bench-redraw N` / `--bench-live N` used for documentation, checks and the redraw benchmarks.

#include "HeadlessModes.h"
#include "LiveCpuBench.h"
#include "MainWindow.h"
#include "pickline/widgets/DoorPathView3D.h"

#include <QApplication>
#include <QCommandLineParser>
#include <QFileInfo>

#include <cstdio>

int main(int argc, char** argv) {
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
  QCommandLineOption cellFile(QStringLiteral("cell"), QStringLiteral("Open the cell FILE (JSON)."), QStringLiteral("FILE"));
  QCommandLineOption bench(QStringLiteral("bench-redraw"),
                           QStringLiteral("Time N parameter changes -> redrawn plots (3 s profile at 1 ms) and exit."),
                           QStringLiteral("N"));
  QCommandLineOption benchLive(QStringLiteral("bench-live"),
                               QStringLiteral("Time N live samples (8 ms feedback) -> redrawn plots and exit."),
                               QStringLiteral("N"));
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
  parser.addOption(connectSpec);
  parser.addOption(liveCpu);
  parser.addOption(screenshot);
  parser.addOption(benchLive);
  parser.addOption(cellFile);
  parser.addOption(bench);
  parser.addPositionalArgument(QStringLiteral("file"), QStringLiteral("Cell file to open."), QStringLiteral("[file]"));
  parser.process(app);

  const bool headless =
      parser.isSet(screenshot) || parser.isSet(bench) || parser.isSet(benchLive) || parser.isSet(liveCpu);
  pickline::gui::MainWindow::Options options;
  options.useSettings = !headless;  // headless runs are reproducible: no restored layout or last file
  pickline::gui::MainWindow window(options);

  QString file = parser.value(cellFile);
  if (file.isEmpty() && !parser.positionalArguments().isEmpty()) file = parser.positionalArguments().first();
  if (!file.isEmpty() && !window.openFile(file, headless)) {
    std::fprintf(stderr, "error: cannot open cell %s: %s\n", qPrintable(file), qPrintable(window.lastError()));
    if (headless) return 2;
  }

  if (parser.isSet(liveCpu)) {
    bool ok = false;
    const double seconds = parser.value(liveCpu).toDouble(&ok);
    return pickline::gui::runLiveCpuBench(window, parser.value(connectSpec), ok && seconds > 0 ? seconds : 30.0,
                                           parser.value(liveShots));
  }
  if (parser.isSet(screenshot)) return pickline::gui::runScreenshots(window, parser.value(screenshot));
  if (parser.isSet(bench)) {
    bool ok = false;
    int n = parser.value(bench).toInt(&ok);
    if (!ok || n <= 0) n = 200;
    pickline::gui::runRedrawBenchmark(window, n);
    return 0;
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
