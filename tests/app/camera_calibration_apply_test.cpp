// The Camera tab's "Apply to cell" (issue 11, sections 3 and 6): a calibration loaded from a file or
// made in the calibration dialog goes into the document's cell as one undo step, File > Save writes
// it to /camera/calibration, the file reopens with it, New clears it, and a calibration for another
// image size is refused naming the field and both sizes. Expectations come from outside the GUI:
// a hand-built homography written with the core's calibration writer and read back from the saved
// cell with the core's cell reader; and, for the dialog, the renderer's camera model (the ground
// truth of the rendered checkerboard).
#include <QtTest>

#include <QAction>
#include <QDialogButtonBox>
#include <QPushButton>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTimer>
#include <QUndoStack>

#include <cmath>
#include <memory>

#include "CameraPanel.h"
#include "MainWindow.h"
#include "main_window_support.h"
#include "WorkbenchModel.h"
#include "pickline/camera/calibration_json.hpp"
#include "pickline/cell/cell_json.hpp"
#include "pickline/vision/image_io.hpp"
#include "pickline/vision/renderer.hpp"
#include "pickline/widgets/CalibrationDialog.h"
#include "rendered_board.hpp"

using pickline::gui::CameraPanel;
using pickline::gui::MainWindow;
using State = pickline::gui::CameraPanel::CalibrationState;
namespace pc = pickline::camera;
namespace pv = pickline::vision;

namespace {

// A hand-built calibration (not from the GUI): a homography with a perspective row, written out
// here so that the saved cell can be compared with these literals.
constexpr std::array<double, 9> kHomography{0.2015, 0.0013, -131.25, -0.0021, 0.1987, -99.875,
                                            1.5e-6, -2.25e-6, 1.0};

pc::Calibration handBuilt(int width, int height) {
  pc::Calibration c;
  c.image_width = width;
  c.image_height = height;
  c.pattern = {9, 6, 25.0};
  c.homography = kHomography;
  c.board_pose = {350.0, -20.0, 0.125};
  c.rms_px = 0.125;
  c.rms_mm = 0.025;
  c.views = 1;
  return c;
}

std::unique_ptr<MainWindow> makeWindow() { return pickline::testing::makeMainWindow(); }

QAction* actionNamed(MainWindow& w, const QString& text) {
  for (auto* a : w.findChildren<QAction*>())
    if (a->text() == text) return a;
  return nullptr;
}

}  // namespace

class CameraCalibrationApplyTest : public QObject {
  Q_OBJECT
 private:
  QTemporaryDir m_dir;
  QString writeCalibration(const pc::Calibration& c, const QString& name) {
    const QString path = m_dir.filePath(name);
    const auto v = pc::save_calibration_file(c, path.toStdString());
    if (!v.ok()) qWarning("%s", v.message.c_str());
    return path;
  }

 private slots:
  void initTestCase() { QVERIFY(m_dir.isValid()); }

  void appliedCalibrationIsSavedUndoneAndReopened() {
    auto w = makeWindow();
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    w->showView(MainWindow::View::Camera);
    auto* panel = w->cameraPanel();
    auto* undo = w->undoStack();
    QCOMPARE(panel->calibrationState(), State::None);
    QVERIFY(!panel->applyButton()->isEnabled());

    // Loaded from a file: shown, not the cell's yet, the document untouched.
    QString error;
    QVERIFY2(panel->loadCalibration(writeCalibration(handBuilt(1280, 1024), QStringLiteral("hand.json")), &error),
             qPrintable(error));
    QCOMPARE(panel->calibrationState(), State::NotApplied);
    QVERIFY2(panel->calibrationStateText().contains(QStringLiteral("NOT applied")), qPrintable(panel->calibrationStateText()));
    QVERIFY(panel->applyButton()->isEnabled());
    QVERIFY(!w->model()->cell().camera.calibration.has_value());
    QVERIFY(undo->isClean());

    // Apply to cell: one undo step, the document is modified, the tab says it is the cell's.
    QTest::mouseClick(panel->applyButton(), Qt::LeftButton);
    QCOMPARE(undo->count(), 1);
    QVERIFY(!undo->isClean());
    QVERIFY(w->isWindowModified());
    QVERIFY(undo->undoText().contains(QStringLiteral("calibration")));
    QVERIFY(w->model()->cell().camera.calibration.has_value());
    QCOMPARE(panel->calibrationState(), State::Cell);
    QVERIFY2(panel->calibrationStateText().contains(QStringLiteral("the cell's")), qPrintable(panel->calibrationStateText()));
    QVERIFY(!panel->applyButton()->isEnabled());

    // File > Save: the core's cell reader finds the hand-built homography at /camera/calibration.
    const QString saved = m_dir.filePath(QStringLiteral("calibrated-cell.json"));
    QVERIFY2(w->saveFile(saved, true), qPrintable(w->lastError()));
    QVERIFY(undo->isClean());
    {
      const auto back = pickline::cell::load_cell_file(saved.toStdString());
      QVERIFY2(back.ok(), back.error.message.c_str());
      QVERIFY(back.cell.camera.calibration.has_value());
      const auto& c = *back.cell.camera.calibration;
      for (std::size_t i = 0; i < 9; ++i)
        QVERIFY2(c.homography[i] == kHomography[i],
                 qPrintable(QStringLiteral("h%1: %2 vs %3").arg(i).arg(c.homography[i], 0, 'g', 17).arg(kHomography[i], 0, 'g', 17)));
      QCOMPARE(c.image_width, 1280);
      QCOMPARE(c.image_height, 1024);
      QCOMPARE(c.pattern.cols, 9);
      QCOMPARE(c.pattern.rows, 6);
      QCOMPARE(c.pattern.square, 25.0);
      QCOMPARE(c.board_pose.x, 350.0);
      QCOMPARE(c.board_pose.y, -20.0);
      QCOMPARE(c.board_pose.angle, 0.125);
      QCOMPARE(c.rms_px, 0.125);
    }
    // The rest of the document is what it was: the core's default cell apart from the calibration.
    {
      auto back = pickline::cell::load_cell_file(saved.toStdString());
      back.cell.camera.calibration.reset();
      QVERIFY(back.cell == pickline::cell::default_cell());
    }

    // Undo takes it out of the cell (the tab keeps showing it, as not applied); saved again, the
    // file holds no calibration. Redo puts it back.
    undo->undo();
    QVERIFY(!w->model()->cell().camera.calibration.has_value());
    QVERIFY(!undo->isClean());
    QCOMPARE(panel->calibrationState(), State::NotApplied);
    QVERIFY(panel->applyButton()->isEnabled());
    const QString undone = m_dir.filePath(QStringLiteral("undone-cell.json"));
    QVERIFY2(w->saveFile(undone, true), qPrintable(w->lastError()));
    {
      const auto back = pickline::cell::load_cell_file(undone.toStdString());
      QVERIFY2(back.ok(), back.error.message.c_str());
      QVERIFY(!back.cell.camera.calibration.has_value());
      QFile f(undone);
      QVERIFY(f.open(QIODevice::ReadOnly));
      QVERIFY(!f.readAll().contains("\"calibration\""));
    }
    undo->redo();
    QVERIFY(w->model()->cell().camera.calibration.has_value());
    QCOMPARE(w->model()->cell().camera.calibration->homography, kHomography);
    QCOMPARE(panel->calibrationState(), State::Cell);

    // Reopened in another window: the cell's calibration, shown as the cell's.
    auto w2 = makeWindow();
    QVERIFY2(w2->openFile(saved, true), qPrintable(w2->lastError()));
    QVERIFY(w2->model()->cell().camera.calibration.has_value());
    QCOMPARE(w2->model()->cell().camera.calibration->homography, kHomography);
    QCOMPARE(w2->cameraPanel()->calibrationState(), State::Cell);
    QVERIFY(w2->cameraPanel()->calibration().has_value());
    QCOMPARE(w2->cameraPanel()->calibration()->homography, kHomography);
    QVERIFY(w2->undoStack()->isClean());

    // File > New: the built-in cell has no calibration, and the old cell's is no longer shown.
    QAction* newAction = actionNamed(*w2, QStringLiteral("&New"));
    QVERIFY(newAction != nullptr);
    newAction->trigger();
    QVERIFY(!w2->model()->cell().camera.calibration.has_value());
    QVERIFY(!w2->cameraPanel()->calibration().has_value());
    QCOMPARE(w2->cameraPanel()->calibrationState(), State::None);
    const QString fresh = m_dir.filePath(QStringLiteral("new-cell.json"));
    QVERIFY2(w2->saveFile(fresh, true), qPrintable(w2->lastError()));
    QVERIFY(!pickline::cell::load_cell_file(fresh.toStdString()).cell.camera.calibration.has_value());
  }

  void anotherCalibrationReplacesTheCellsAndUndoRestoresIt() {
    auto w = makeWindow();
    auto* panel = w->cameraPanel();
    auto first = handBuilt(1280, 1024);
    auto second = handBuilt(1280, 1024);
    second.homography[2] = -140.5;
    QVERIFY(panel->loadCalibration(writeCalibration(first, QStringLiteral("first.json"))));
    panel->applyButton()->click();
    QVERIFY(panel->loadCalibration(writeCalibration(second, QStringLiteral("second.json"))));
    QCOMPARE(panel->calibrationState(), State::NotApplied);
    QVERIFY2(panel->calibrationStateText().contains(QStringLiteral("the cell holds another one")),
             qPrintable(panel->calibrationStateText()));
    panel->applyButton()->click();
    QCOMPARE(w->undoStack()->count(), 2);
    QCOMPARE(w->model()->cell().camera.calibration->homography[2], -140.5);
    w->undoStack()->undo();
    QCOMPARE(w->model()->cell().camera.calibration->homography[2], -131.25);
    // The cell's calibration is what the tab shows again.
    QCOMPARE(panel->calibration()->homography[2], -131.25);
    QCOMPARE(panel->calibrationState(), State::Cell);
  }

  void aCalibrationForAnotherImageSizeIsRefused() {
    auto w = makeWindow();
    auto* panel = w->cameraPanel();
    QString error;
    // The panel shows it (images of its size would be measured in mm) ...
    QVERIFY2(panel->loadCalibration(writeCalibration(handBuilt(1600, 1200), QStringLiteral("big.json")), &error),
             qPrintable(error));
    QCOMPARE(panel->calibrationState(), State::NotApplied);
    // ... but the cell's camera takes 1280 x 1024 px frames: Apply is refused, the document unchanged.
    panel->applyButton()->click();
    QCOMPARE(w->undoStack()->count(), 0);
    QVERIFY(w->undoStack()->isClean());
    QVERIFY(!w->model()->cell().camera.calibration.has_value());
    const QString shown = panel->calibrationStateText();
    for (const char* part : {"/camera/calibration/image_width", "1600 x 1200 px", "1280 x 1024 px", "got 1600"})
      QVERIFY2(shown.contains(QLatin1String(part)), qPrintable(shown));
    QVERIFY2(w->statusBar()->currentMessage().contains(QStringLiteral("/camera/calibration/image_width")),
             qPrintable(w->statusBar()->currentMessage()));
    QCOMPARE(panel->calibrationState(), State::NotApplied);
    if (qEnvironmentVariableIsSet("PICKLINE_SCREENSHOT_DIR")) {
      w->showView(MainWindow::View::Camera);
      w->grab().save(QDir(qEnvironmentVariable("PICKLINE_SCREENSHOT_DIR")).filePath(QStringLiteral("camera-calibration-refused.png")));
    }
    // The same through the window's API, with only the height wrong.
    QVERIFY(!w->applyCalibrationToCell(handBuilt(1280, 960), &error));
    QVERIFY2(error.contains(QStringLiteral("/camera/calibration/image_height")), qPrintable(error));
    QVERIFY2(error.contains(QStringLiteral("1280 x 960 px")) && error.contains(QStringLiteral("1280 x 1024 px")),
             qPrintable(error));
    QCOMPARE(w->undoStack()->count(), 0);
  }

  void dialogCalibrationOfARenderedBoardGoesIntoTheCell() {
    // A checkerboard rendered by the belt renderer (its camera model is the ground truth).
    pv::RenderConfig rc;
    const pv::BeltRenderer renderer(rc);
    const QString boardPath = m_dir.filePath(QStringLiteral("board.png"));
    QVERIFY(pickline::testing::save_rendered_board(renderer, boardPath.toStdString()));

    auto w = makeWindow();
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    w->showView(MainWindow::View::Camera);
    auto* panel = w->cameraPanel();
    QPushButton* calibrate = nullptr;
    for (auto* b : panel->findChildren<QPushButton*>())
      if (b->text() == QString::fromUtf8("Calibrate…")) calibrate = b;
    QVERIFY(calibrate != nullptr);
    // The dialog is modal: drive it once it is open, then press its OK button.
    bool ran = false;
    QString dialogError;
    QTimer::singleShot(0, panel, [&] {
      auto* dialog = panel->findChild<pickline::widgets::CalibrationDialog*>();
      if (!dialog) {
        dialogError = QStringLiteral("no dialog");
        return;
      }
      dialog->setImages({boardPath});
      dialog->setPattern(9, 7, 20.0);
      dialog->setBoardPose(320, 60, 0);
      ran = dialog->runCalibration();
      if (!ran) dialogError = dialog->errorText();
      auto* box = dialog->findChild<QDialogButtonBox*>();
      if (ran && box && box->button(QDialogButtonBox::Ok)->isEnabled())
        box->button(QDialogButtonBox::Ok)->click();
      else
        dialog->reject();
    });
    calibrate->click();  // returns when the dialog closes
    QVERIFY2(ran, qPrintable(dialogError));
    QCOMPARE(panel->calibrationState(), State::NotApplied);
    QVERIFY(panel->statusText().contains(QStringLiteral("not applied to the cell")));
    QVERIFY(w->applyCalibrationToCell(*panel->calibration()));
    QCOMPARE(panel->calibrationState(), State::Cell);

    const QString saved = m_dir.filePath(QStringLiteral("dialog-cell.json"));
    QVERIFY2(w->saveFile(saved, true), qPrintable(w->lastError()));
    const auto back = pickline::cell::load_cell_file(saved.toStdString());
    QVERIFY2(back.ok(), back.error.message.c_str());
    QVERIFY(back.cell.camera.calibration.has_value());
    QCOMPARE(back.cell.camera.calibration->image_width, rc.camera.width);
    QCOMPARE(back.cell.camera.calibration->image_height, rc.camera.height);
    // The saved calibration maps pixels to the belt like the renderer's camera model, to 0.05 mm.
    const pc::PixelMapping m(*back.cell.camera.calibration);
    for (const pc::PixelPoint p : {pc::PixelPoint{100, 100}, {640, 512}, {1200, 900}}) {
      const auto b = m.to_belt(p);
      const auto e = rc.camera.to_belt(p);
      QVERIFY(b.has_value());
      QVERIFY2(std::hypot(b->x - e.x, b->y - e.y) < 0.05,
               qPrintable(QStringLiteral("(%1, %2): %3, %4 vs %5, %6").arg(p.u).arg(p.v).arg(b->x).arg(b->y).arg(e.x).arg(e.y)));
    }
    if (qEnvironmentVariableIsSet("PICKLINE_SCREENSHOT_DIR")) {
      // The board with the applied calibration's grid; the board and the calibration file for
      // `pickline --camera-image board.png --camera-calibration cal.json --screenshot DIR`.
      const QDir out(qEnvironmentVariable("PICKLINE_SCREENSHOT_DIR"));
      QVERIFY(panel->openImage(boardPath));
      w->grab().save(out.filePath(QStringLiteral("camera-calibration-applied.png")));
      QFile::remove(out.filePath(QStringLiteral("board.png")));
      QVERIFY(QFile::copy(boardPath, out.filePath(QStringLiteral("board.png"))));
      QVERIFY(pc::save_calibration_file(*panel->calibration(), out.filePath(QStringLiteral("cal.json")).toStdString()).ok());
    }
  }
};

QTEST_MAIN(CameraCalibrationApplyTest)
#include "camera_calibration_apply_test.moc"
