#include "LiveCpuBench.h"

#include <unistd.h>

#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QFile>
#include <QTimer>
#include <array>
#include <cstdio>

#include "ConnectionPanel.h"
#include "LiveOverlay.h"
#include "MainWindow.h"

namespace pickline::gui {

double processCpuSeconds() {
  QFile f(QStringLiteral("/proc/self/stat"));
  if (!f.open(QIODevice::ReadOnly)) return 0.0;
  const QByteArray text = f.readAll();
  // Fields after the command name (which may hold spaces) in parentheses: state is field 3,
  // utime field 14, stime field 15 (proc(5)).
  const qsizetype close = text.lastIndexOf(')');
  const QList<QByteArray> fields = text.mid(close + 2).split(' ');
  if (fields.size() < 13) return 0.0;
  const double ticks = static_cast<double>(::sysconf(_SC_CLK_TCK));
  return (fields[11].toDouble() + fields[12].toDouble()) / ticks;
}

namespace {

void pumpFor(int ms) {
  QEventLoop loop;
  QTimer::singleShot(ms, &loop, &QEventLoop::quit);
  loop.exec();
}

}  // namespace

int runLiveCpuBench(MainWindow& window, const QString& spec, double seconds, const QString& shotDir) {
  auto* panel = window.findChild<ConnectionPanel*>();
  auto* overlay = window.findChild<LiveOverlay*>();
  if (!panel || !overlay) return 1;
  LiveSettings s = panel->connections()->settings();
  const QString error = s.applySpec(spec);
  if (!error.isEmpty()) {
    std::fprintf(stderr, "error: %s\n", qPrintable(error));
    return 2;
  }
  panel->setSettings(s);
  window.show();
  LiveConnections* live = panel->connections();
  live->connectAll();
  QElapsedTimer wait;
  wait.start();
  while (!(live->robot() && live->robot()->isConnected() && live->robot()->hasFeedback()) && wait.elapsed() < 10000)
    pumpFor(20);
  if (!live->robot() || !live->robot()->isConnected()) {
    std::fprintf(stderr, "error: the robot did not connect (%s)\n", qPrintable(panel->stateText(LiveSource::Robot)));
    return 1;
  }
  comms::DobotSession* robot = live->robot();
  robot->enableRobot();
  // Back and forth between two cell points (user frame 1 = the cell frame in the simulator).
  const link::CartesianPose a{150.0, 200.0, 0.0, 0.0}, b{-150.0, 250.0, 0.0, 0.0};
  link::MotionOptions cellFrame;
  cellFrame.user = 1;
  bool toA = true;
  const auto next = [&] {
    robot->queueMove(link::DobotCommand::Jump, toA ? a : b, cellFrame);
    toA = !toA;
    robot->sync();
  };
  QObject ctx;
  QObject::connect(robot, &comms::DobotSession::syncCompleted, &ctx, [&](quint64) { next(); });
  next();
  pumpFor(1000);  // settle: first move under way

  const auto shoot = [&](const char* name) {
    if (shotDir.isEmpty()) return;
    QDir().mkpath(shotDir);
    if (!window.grab().save(QDir(shotDir).filePath(QString::fromLatin1(name))))
      std::fprintf(stderr, "error: cannot write %s\n", name);
  };
  const auto measure = [&](MainWindow::View view) {
    window.showView(view);
    pumpFor(300);
    const quint64 packets0 = overlay->samplesSeen(), frames0 = overlay->framesDrawn();
    const double cpu0 = processCpuSeconds();
    QElapsedTimer t;
    t.start();
    pumpFor(static_cast<int>(seconds * 1000.0));
    const double wall = static_cast<double>(t.elapsed()) * 1e-3;
    const double cpu = processCpuSeconds() - cpu0;
    return std::array<double, 4>{100.0 * cpu / wall, wall, static_cast<double>(overlay->samplesSeen() - packets0),
                                 static_cast<double>(overlay->framesDrawn() - frames0)};
  };
  const auto ws = measure(MainWindow::View::Workspace);
  shoot("live-workspace.png");
  window.setDoorPathMode(true);
  const auto pr = measure(MainWindow::View::Profiles);
  shoot("live-profiles.png");
  const quint64 moves = overlay->movesSeen();
  const auto st = live->status(LiveSource::Robot);
  std::printf(
      "{\"workspace\":{\"cpu_percent\":%.2f,\"seconds\":%.2f,\"packets\":%.0f,\"frames\":%.0f},"
      "\"profiles\":{\"cpu_percent\":%.2f,\"seconds\":%.2f,\"packets\":%.0f,\"frames\":%.0f},"
      "\"moves\":%llu,\"rtt_last_ms\":%.3f,\"rtt_p95_ms\":%.3f,\"platform\":\"%s\"}\n",
      ws[0], ws[1], ws[2], ws[3], pr[0], pr[1], pr[2], pr[3], static_cast<unsigned long long>(moves), st.rttLastMs,
      st.rttP95Ms, qPrintable(QGuiApplication::platformName()));
  std::fflush(stdout);
  live->disconnectAll();
  return moves > 0 ? 0 : 1;
}

}  // namespace pickline::gui
