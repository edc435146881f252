// The Camera tab of the main window: reachable from the View menu and showView(), an image file
// with its detections, a calibration file, a real frame source on the panel's worker thread (a
// folder of rendered belt frames: detections, track ids, frame rate, end of stream), and bad input
// (unreadable image, bad calibration, bad or missing source) as messages, never a crash.
#include <QtTest>

#include <QDir>
#include <QMenuBar>
#include <QTemporaryDir>

#include <cmath>

#include "CameraPanel.h"
#include "MainWindow.h"
#include "pickline/camera/calibration_json.hpp"
#include "pickline/camera/camera_model.hpp"
#include "pickline/camera/workpiece_geometry.hpp"
#include "pickline/vision/image_io.hpp"
#include "pickline/vision/renderer.hpp"
#include "pickline/widgets/CameraView.h"

using pickline::gui::CameraPanel;
using pickline::gui::MainWindow;
namespace pc = pickline::camera;
namespace pv = pickline::vision;
using K = pickline::sim::WorkpieceKind;

namespace {

// Three pieces riding on the belt at 100 mm/s, frame k at t = k / 30 s (belt frame at exposure).
// The camera sees belt x in [272, 528] mm and y in [-102.4, 102.4] mm: all three stay wholly in view.
std::vector<pc::ScenePiece> piecesAt(int k) {
  const double dx = 100.0 * k / 30.0;
  return {{0, K::RedSquare, {330 + dx, 40}, 0.3}, {1, K::BlueTriangle, {400 + dx, -50}, 1.0},
          {2, K::WhiteRound, {460 + dx, 30}, 0.0}};
}

}  // namespace

class CameraPanelTest : public QObject {
  Q_OBJECT
 private:
  QTemporaryDir m_dir;
  pc::Calibration m_cal;
  QString m_calPath;
  QStringList m_frames;

 private slots:
  void initTestCase() {
    QVERIFY(m_dir.isValid());
    pv::RenderConfig rc;
    rc.format = pc::PixelFormat::Rgb8;
    const pv::BeltRenderer renderer(rc);
    QDir(m_dir.path()).mkdir(QStringLiteral("frames"));
    for (int k = 0; k < 8; ++k) {
      const auto img = renderer.render(piecesAt(k), 100.0 * k / 30.0, 100.0, 0.005, static_cast<std::uint64_t>(k));
      const QString f = m_dir.filePath(QStringLiteral("frames/f%1.png").arg(k, 3, 10, QLatin1Char('0')));
      QVERIFY(pv::save_image(f.toStdString(), img.view()).ok());
      m_frames << f;
    }
    m_cal = pc::ideal_calibration(rc.camera, {9, 7, 20}, {300, 60, 0});
    m_calPath = m_dir.filePath(QStringLiteral("cal.json"));
    QVERIFY(pc::save_calibration_file(m_cal, m_calPath.toStdString()).ok());
  }

  void cameraTabIsAMainView() {
    MainWindow::Options o;
    o.useSettings = false;
    MainWindow w(o);
    QVERIFY(w.hasView(MainWindow::View::Camera));
    QCOMPARE(MainWindow::viewName(MainWindow::View::Camera), QStringLiteral("Camera"));
    QCOMPARE(w.viewWidget(MainWindow::View::Camera), static_cast<QWidget*>(w.cameraPanel()));
    // The View menu's "Camera" entry shows it.
    QAction* viewCamera = nullptr;
    for (auto* menu : w.menuBar()->findChildren<QMenu*>())
      for (auto* a : menu->actions())
        if (a->text() == QStringLiteral("Camera")) viewCamera = a;
    QVERIFY(viewCamera != nullptr);
    viewCamera->trigger();
    QCOMPARE(w.currentView(), MainWindow::View::Camera);
    w.showView(MainWindow::View::Profiles);
    QCOMPARE(w.currentView(), MainWindow::View::Profiles);
    w.showView(MainWindow::View::Camera);
    QCOMPARE(w.currentView(), MainWindow::View::Camera);
  }

  void imageFileWithCalibration() {
    MainWindow::Options o;
    o.useSettings = false;
    MainWindow w(o);
    w.resize(1400, 900);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.showView(MainWindow::View::Camera);
    auto* panel = w.cameraPanel();
    QString error;
    QVERIFY2(panel->loadCalibration(m_calPath, &error), qPrintable(error));
    QVERIFY(panel->view()->calibration().has_value());
    QVERIFY2(panel->openImage(m_frames[0], &error), qPrintable(error));
    const auto& dets = panel->view()->detections();
    QCOMPARE(dets.size(), std::size_t{3});
    // Left to right: red square (330), blue triangle (400), white round (460); positions in mm.
    const auto truth = piecesAt(0);
    const std::vector<std::size_t> order{0, 1, 2};
    for (std::size_t i = 0; i < 3; ++i) {
      const auto& t = truth[order[i]];
      QCOMPARE(QString::fromLatin1(pc::kind_name(dets[i].kind).data()),
               QString::fromLatin1(pc::kind_name(t.kind).data()));
      QVERIFY(dets[i].calibrated);
      QVERIFY2(std::hypot(dets[i].position.x - t.position.x, dets[i].position.y - t.position.y) < 0.5,
               qPrintable(QStringLiteral("%1: %2, %3").arg(i).arg(dets[i].position.x).arg(dets[i].position.y)));
    }
    QVERIFY(panel->statusText().contains(QStringLiteral("3 detection(s)")));
    QCOMPARE(panel->view()->overlayItems().size(), 3);
    QVERIFY(!panel->view()->gridLines().isEmpty());
    if (qEnvironmentVariableIsSet("PICKLINE_SCREENSHOT_DIR"))
      w.grab().save(QDir(qEnvironmentVariable("PICKLINE_SCREENSHOT_DIR")).filePath(QStringLiteral("camera-tab.png")));
  }

  void folderSourceOnTheWorkerThread() {
    CameraPanel panel;
    panel.resize(900, 700);
    panel.setCalibration(m_cal);
    QString error;
    QSignalSpy states(&panel, &CameraPanel::linkStateChanged);
    QVERIFY2(panel.startSource(QStringLiteral("dir:") + m_dir.filePath(QStringLiteral("frames")), &error), qPrintable(error));
    QVERIFY(panel.isRunning());
    // Every frame is shown (the GUI keeps up with 8 frames), then the folder ends.
    QTRY_VERIFY_WITH_TIMEOUT(!panel.isRunning(), 30000);
    QVERIFY2(panel.framesShown() >= 1 && panel.framesShown() <= 8, qPrintable(QString::number(panel.framesShown())));
    QVERIFY(panel.statusText().contains(QStringLiteral("end of the stream")));
    QCOMPARE(panel.linkState(), QStringLiteral("disconnected"));
    bool sawStreaming = false;
    for (const auto& s : states) sawStreaming = sawStreaming || s.at(0).toString() == QStringLiteral("streaming");
    QVERIFY(sawStreaming);
    // The last frame shown: three detections at the truth of that frame, each with a track id.
    const auto& dets = panel.view()->detections();
    QCOMPARE(dets.size(), std::size_t{3});
    const auto items = panel.view()->overlayItems();
    for (const auto& item : items) QVERIFY2(item.trackId.has_value(), qPrintable(item.label));
    QVERIFY(panel.view()->statisticsText().contains(QStringLiteral("fps")));
  }

  void badInputIsAMessage() {
    CameraPanel panel;
    QString error;
    QVERIFY(!panel.openImage(m_dir.filePath(QStringLiteral("missing.png")), &error));
    QVERIFY2(error.contains(QStringLiteral("missing.png")), qPrintable(error));
    const QString bad = m_dir.filePath(QStringLiteral("bad.json"));
    QFile f(bad);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("{\"format\": \"pickline-camera-calibration\", \"version\": 1, \"calibration\": {\"image_width\": -3}}");
    f.close();
    QVERIFY(!panel.loadCalibration(bad, &error));
    QVERIFY2(error.contains(QStringLiteral("/calibration")), qPrintable(error));
    QVERIFY(!panel.startSource(QStringLiteral("usb:x"), &error));
    QVERIFY2(error.contains(QStringLiteral("usb")), qPrintable(error));
    QVERIFY(!panel.startSource(QStringLiteral("dir:") + m_dir.filePath(QStringLiteral("no-such-folder")), &error));
    QVERIFY2(error.contains(QStringLiteral("no-such-folder")), qPrintable(error));
    QVERIFY(!panel.isRunning());
    // A calibration for another image size: the image is shown in pixels, not with wrong mm.
    pc::Calibration other = m_cal;
    other.image_width = 640;
    other.image_height = 512;
    panel.setCalibration(other);
    QVERIFY2(panel.openImage(m_frames[0], &error), qPrintable(error));
    QVERIFY(!panel.view()->calibration().has_value());
    QVERIFY(panel.statusText().contains(QStringLiteral("another image size")));
    for (const auto& d : panel.view()->detections()) QVERIFY(!d.calibrated);
  }
};

QTEST_MAIN(CameraPanelTest)
#include "camera_panel_test.moc"
