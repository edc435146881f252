// CameraView and CalibrationDialog (offscreen): a rendered belt frame with the detector's results
// and tracker ids; every overlay item sits on its detection (mapping checked by hand), labels carry
// kind, id and the belt position, the calibration grid lines lie on constant belt x / y, a file
// opens, and the dialog calibrates a rendered checkerboard and reports a bad image by name.
#include <QtTest>

#include <QDir>
#include <QTemporaryDir>

#include <cmath>

#include "pickline/camera/camera_model.hpp"
#include "pickline/camera/tracker.hpp"
#include "pickline/camera/workpiece_geometry.hpp"
#include "pickline/vision/detector.hpp"
#include "pickline/vision/image_io.hpp"
#include "pickline/vision/renderer.hpp"
#include "pickline/widgets/CalibrationDialog.h"
#include "pickline/widgets/CameraView.h"
#include "rendered_board.hpp"

using pickline::widgets::CalibrationDialog;
using pickline::widgets::CameraView;
namespace pc = pickline::camera;
namespace pv = pickline::vision;
using K = pickline::sim::WorkpieceKind;

class CameraViewTest : public QObject {
  Q_OBJECT
 private slots:
  void overlaysMatchTheDetections() {
    pv::RenderConfig rc;
    rc.format = pc::PixelFormat::Rgb8;
    const pv::BeltRenderer renderer(rc);
    const std::vector<pc::ScenePiece> pieces{{0, K::RedSquare, {330, 40}, 0.3},
                                             {1, K::BlueTriangle, {420, -50}, 1.0},
                                             {2, K::PcbCable, {450, 50}, -0.4}};
    const auto frame = renderer.render(pieces, 10.0, 100.0, 0.005, 1);
    const auto cal = pc::ideal_calibration(rc.camera, {9, 7, 20}, {300, 60, 0});
    const auto result = pv::Detector({}, cal).detect(frame.view());
    QVERIFY(result.ok());
    QCOMPARE(result.detections.size(), std::size_t{3});
    std::vector<std::optional<std::uint64_t>> ids{7, std::nullopt, 9};

    CameraView view;
    view.resize(900, 700);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    view.setFrame(frame);
    view.setCalibration(cal);
    view.setDetections(result.detections, ids);
    view.setStatistics(29.97, 4.25);

    // The frame is fitted: scale = min(900 / 1280, 700 / 1024) = 0.68359375, letterboxed vertically.
    const double s = std::min(900.0 / 1280.0, 700.0 / 1024.0);
    const QPointF origin((900 - s * 1280) / 2, (700 - s * 1024) / 2);
    const auto items = view.overlayItems();
    QCOMPARE(items.size(), 3);
    for (int i = 0; i < 3; ++i) {
      const auto& det = result.detections[static_cast<std::size_t>(i)];
      const auto& item = items[i];
      const QPointF expect(origin.x() + (det.centroid_px.u + 0.5) * s, origin.y() + (det.centroid_px.v + 0.5) * s);
      QVERIFY2(std::hypot(item.anchor.x() - expect.x(), item.anchor.y() - expect.y()) < 1e-9, qPrintable(QString::number(i)));
      QCOMPARE(item.kind, QString::fromLatin1(pc::kind_name(det.kind).data()));
      QCOMPARE(item.contour.size(), static_cast<qsizetype>(det.contour.size()));
      QVERIFY(item.contour.boundingRect().contains(item.anchor));
      QVERIFY(item.label.contains(QStringLiteral("%1, %2 mm").arg(det.position.x, 0, 'f', 1).arg(det.position.y, 0, 'f', 1)));
      if (ids[static_cast<std::size_t>(i)]) {
        QCOMPARE(item.trackId, std::optional<quint64>(*ids[static_cast<std::size_t>(i)]));
        QVERIFY(item.label.contains(QStringLiteral("#%1").arg(*ids[static_cast<std::size_t>(i)])));
      } else {
        QVERIFY(!item.trackId);
      }
    }
    // Kinds are the rendered ones, left to right.
    QCOMPARE(items[0].kind, QStringLiteral("red_square"));
    QCOMPARE(items[1].kind, QStringLiteral("blue_triangle"));
    QCOMPARE(items[2].kind, QStringLiteral("pcb_cable"));
    QVERIFY(view.statisticsText().contains(QStringLiteral("30.0 fps")));
    QVERIFY(view.statisticsText().contains(QStringLiteral("4.3 ms")) || view.statisticsText().contains(QStringLiteral("4.2 ms")));
    QVERIFY(view.statisticsText().contains(QStringLiteral("calibrated")));

    // Grid: every point of a "constant x" line maps back to that belt x (and y for the others),
    // through the widget mapping and the camera model (not the view's own calibration code).
    const auto grid = view.gridLines();
    QVERIFY(grid.size() > 30);  // 256 x 205 mm at 10 mm: 26 + 21 lines
    int xs = 0;
    for (const auto& line : grid) {
      for (const QPointF& w : line.points) {
        const pc::PixelPoint px{(w.x() - origin.x()) / s - 0.5, (w.y() - origin.y()) / s - 0.5};
        const auto b = rc.camera.to_belt(px);
        QVERIFY(std::abs((line.constantX ? b.x : b.y) - line.value) < 1e-6);
        QVERIFY(std::abs(std::remainder(line.value, 10.0)) < 1e-9);
      }
      xs += line.constantX ? 1 : 0;
    }
    QVERIFY(xs >= 25 && xs <= 27);

    // It draws something: the rendered widget shows the red square's colour near its anchor.
    const QImage shot = view.grab().toImage();
    const QColor at = shot.pixelColor(items[0].anchor.toPoint() + QPoint(3, 3));
    QVERIFY2(at.red() > 2 * at.blue(), qPrintable(at.name()));
    if (qEnvironmentVariableIsSet("PICKLINE_SCREENSHOT_DIR"))
      shot.convertToFormat(QImage::Format_Indexed8, Qt::DiffuseDither)
          .save(QDir(qEnvironmentVariable("PICKLINE_SCREENSHOT_DIR")).filePath(QStringLiteral("camera-view.png")));
  }

  void withoutCalibrationLabelsArePixelsAndThereIsNoGrid() {
    const auto frame = pv::BeltRenderer(pv::RenderConfig{}).render({{0, K::GreenRound, {400, 0}, 0}}, 0, 100, 0.005, 0);
    const auto result = pv::Detector().detect(frame.view());
    QCOMPARE(result.detections.size(), std::size_t{1});
    CameraView view;
    view.resize(640, 512);
    view.setFrame(frame);
    view.setDetections(result.detections);
    QVERIFY(view.gridLines().isEmpty());
    const auto items = view.overlayItems();
    QCOMPARE(items.size(), 1);
    QVERIFY(items[0].label.endsWith(QStringLiteral(" px")));
    // Round trip of the mapping at this size (scale 0.5, no letterbox).
    const auto p = view.mapToImage(view.mapFromImage({123.25, 456.5}));
    QVERIFY(std::abs(p.u - 123.25) < 1e-9 && std::abs(p.v - 456.5) < 1e-9);
    QCOMPARE(view.mapFromImage({-0.5, -0.5}), QPointF(0, 0));
    // A frame that cannot be shown, and an unreadable file: a message, no crash.
    view.setFrame(pc::Image::zeros(8, 8, pc::PixelFormat::Mono16));
    QString error;
    QVERIFY(!view.openImage(QStringLiteral("/nonexistent/frame.png"), &error));
    QVERIFY(error.contains(QStringLiteral("frame.png")));
  }

  void calibrationDialogCalibratesARenderedBoard() {
    QTemporaryDir dir;
    pv::RenderConfig rc;
    const pv::BeltRenderer renderer(rc);
    const QString boardPath = dir.filePath(QStringLiteral("board.png"));
    const QString blankPath = dir.filePath(QStringLiteral("belt.png"));
    QVERIFY(pickline::testing::save_rendered_board(renderer, boardPath.toStdString()));
    QVERIFY(pv::save_image(blankPath.toStdString(), renderer.render({}, 0, 0, 0.005, 0).view()).ok());

    CalibrationDialog dialog;
    dialog.setImages({boardPath});
    dialog.setPattern(9, 7, 20.0);
    dialog.setBoardPose(320, 60, 0);
    QVERIFY2(dialog.runCalibration(), qPrintable(dialog.errorText()));
    const auto& c = dialog.calibration();
    QVERIFY(c.has_value());
    QVERIFY(c->rms_px < 0.1);
    QVERIFY(dialog.resultText().contains(QStringLiteral("RMS")));
    // The result maps like the camera model (ground truth of the rendering) to 0.05 mm.
    const pc::PixelMapping m(*c);
    for (const pc::PixelPoint p : {pc::PixelPoint{100, 100}, {640, 512}, {1200, 900}}) {
      const auto b = m.to_belt(p);
      const auto e = rc.camera.to_belt(p);
      QVERIFY(b && std::hypot(b->x - e.x, b->y - e.y) < 0.05);
    }
    QVERIFY(dialog.saveCalibration(dir.filePath(QStringLiteral("cal.json"))));
    QSignalSpy accepted(&dialog, &CalibrationDialog::calibrationAccepted);
    QVERIFY(QMetaObject::invokeMethod(&dialog, "accept"));  // plain accept: no signal without the OK button
    QCOMPARE(accepted.count(), 0);

    dialog.setImages({blankPath});
    QVERIFY(!dialog.runCalibration());
    QVERIFY2(dialog.errorText().contains(QStringLiteral("belt.png")), qPrintable(dialog.errorText()));
    QVERIFY(dialog.errorText().contains(QStringLiteral("not found")));
    QVERIFY(!dialog.calibration().has_value());
  }
};

QTEST_MAIN(CameraViewTest)
#include "camera_view_test.moc"
