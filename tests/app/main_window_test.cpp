// The workbench end to end: panel -> undo stack -> model -> plots and workspace; invalid input;
// dragging D; undo/redo; save/open; export; the blank-view check of --screenshot.
#include "HeadlessModes.h"
#include "ParameterCommand.h"
#include "MainWindow.h"
#include "main_window_support.h"
#include "WorkbenchModel.h"
#include "cell_pick_scan.hpp"
#include "pickline/cell/cell_json.hpp"
#include "pickline/motion/scurve.hpp"
#include "pickline/pick/prediction.hpp"
#include "pickline/widgets/ComparisonView.h"
#include "pickline/widgets/ParametersPanel.h"
#include "pickline/widgets/ProfilePlotWidget.h"
#include "pickline/widgets/WorkspaceView.h"

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QSlider>
#include <QSettings>
#include <QUndoStack>
#include <QtTest>

#include <cmath>
#include <memory>

using pickline::gui::MainWindow;
using pickline::widgets::ParameterField;
using Q = pickline::widgets::ProfilePlotWidget::Quantity;

namespace {

std::unique_ptr<MainWindow> makeWindow() { return pickline::testing::makeMainWindow(); }

// The plotted velocity equals the core's profile for `input` at every 50th sample time.
void verifyVelocitySeries(MainWindow& w, const pickline::motion::ScurveInput& input) {
  const auto plan = pickline::motion::plan_scurve(input);
  QVERIFY(plan.ok());
  const auto samples = plan.profile.sample(input.distance > 0 ? w.model()->parameters().samplePeriod : 0.001);
  QCOMPARE(w.profilePlot()->samplePoints(Q::Velocity).size(), static_cast<qsizetype>(samples.size()));
  const auto pts = w.profilePlot()->seriesPoints(Q::Velocity);
  QVERIFY(pts.size() >= 2);
  QVERIFY(std::abs(pts.back().x() - plan.profile.duration) < 1e-12);
  for (qsizetype k = 0; k < pts.size(); ++k) {
    const auto at = plan.profile.at(pts[k].x());
    QVERIFY2(std::abs(pts[k].y() - at.v) < 1e-9, qPrintable(QString("t=%1 plotted %2 core %3").arg(pts[k].x()).arg(pts[k].y()).arg(at.v)));
  }
}

}  // namespace

class MainWindowTest : public QObject {
  Q_OBJECT
 private slots:
  void settingParametersUpdatesTheSeries() {
    auto w = makeWindow();
    auto* panel = w->parametersPanel();
    panel->spinBox(ParameterField::MaxVelocity)->setValue(600.0);
    panel->spinBox(ParameterField::Distance)->setValue(450.0);
    panel->spinBox(ParameterField::StartVelocity)->setValue(30.0);
    auto input = w->model()->parameters().level;
    QCOMPARE(input.limits.max_velocity, 600.0);
    QCOMPARE(input.distance, 450.0);
    QCOMPARE(input.start_velocity, 30.0);
    verifyVelocitySeries(*w, input);
    // The cell follows the panel.
    QCOMPARE(w->model()->cell().motion.max_velocity, 600.0);
  }

  void invalidInputShowsTheCoreMessageAndKeepsTheLastPlan() {
    auto w = makeWindow();
    auto* panel = w->parametersPanel();
    panel->spinBox(ParameterField::Distance)->setValue(400.0);
    const auto validInput = w->model()->parameters().level;
    const auto before = w->profilePlot()->seriesPoints(Q::Velocity);

    panel->spinBox(ParameterField::StartVelocity)->setValue(900.0);  // > F = 450 mm/s
    auto bad = validInput;
    bad.start_velocity = 900.0;
    const auto expected = pickline::motion::plan_scurve(bad).error;
    QVERIFY(!expected.ok());
    // The panel names v_s as it labels it, with the core's range and the value given.
    QCOMPARE(panel->validationMessage(),
             QStringLiteral("v_s (start velocity) must be %1, got 900").arg(QString::fromStdString(expected.rule)));
    QVERIFY(panel->validationMessage().contains(QStringLiteral("[0, 450] mm/s")));
    QCOMPARE(panel->invalidField(), static_cast<int>(ParameterField::StartVelocity));
    QCOMPARE(w->profilePlot()->seriesPoints(Q::Velocity), before);
    QCOMPARE(w->model()->parameters().level, validInput);
    QCOMPARE(w->model()->requestedParameters().level.start_velocity, 900.0);

    // A cell-level error (v_c above its range) is reported with the cell's JSON path.
    panel->spinBox(ParameterField::StartVelocity)->setValue(10.0);
    QVERIFY(panel->validationMessage().isEmpty());
    panel->spinBox(ParameterField::ConveyorSpeed)->setValue(0.0);
    QVERIFY(!panel->validationMessage().isEmpty());
    QCOMPARE(panel->invalidField(), static_cast<int>(ParameterField::ConveyorSpeed));
    QCOMPARE(w->model()->cell().conveyor.speed, 100.0);
  }

  void tooManyPlotSamplesIsRejectedNotPlotted() {
    // A slow, long move at a fine T_s would be millions of points per plot: the GUI asks for a
    // coarser T_s (the core itself accepts up to 50 million samples for files).
    auto w = makeWindow();
    auto* panel = w->parametersPanel();
    panel->spinBox(ParameterField::MaxVelocity)->setValue(10.0);
    panel->spinBox(ParameterField::SamplePeriod)->setValue(0.0001);
    panel->spinBox(ParameterField::ConveyorSpeed)->setValue(5.0);
    panel->spinBox(ParameterField::Distance)->setValue(10000.0);  // ~1,000 s at 10 mm/s: 1e7 samples
    // The core accepts this many samples; only the GUI's plot limit rejects them.
    const auto level = w->model()->requestedParameters().level;
    const auto plan = pickline::motion::plan_scurve(level);
    QVERIFY(plan.ok());
    QVERIFY(pickline::motion::validate_sampling(plan.profile.duration, 0.0001).ok());
    QVERIFY(panel->validationMessage().contains(QStringLiteral("T_s (sample period) must be at least")));
    QCOMPARE(panel->invalidField(), static_cast<int>(ParameterField::SamplePeriod));
    QVERIFY(w->profilePlot()->samplePoints(Q::Velocity).size() < 3000000);
    QVERIFY(w->model()->parameters().level.distance < 10000.0);
  }

  void aLargeReplanKeepsTheLastPlotUntilItArrives() {
    // ~20 s at 0.1 ms is beyond the inline budget: planned on the planning thread.
    auto w = makeWindow();
    auto* panel = w->parametersPanel();
    panel->spinBox(ParameterField::SamplePeriod)->setValue(0.0001);
    panel->spinBox(ParameterField::MaxVelocity)->setValue(150.0);
    QVERIFY(!w->model()->isPlanning());
    const auto before = w->profilePlot()->seriesPoints(Q::Velocity);
    const auto samplesBefore = w->profilePlot()->samplePoints(Q::Velocity).size();
    panel->spinBox(ParameterField::Distance)->setValue(3000.0);
    QVERIFY(w->model()->isPlanning());
    // Until the result arrives, the panel has the new value and the plots the last plan.
    QCOMPARE(w->model()->parameters().level.distance, 3000.0);
    QCOMPARE(w->profilePlot()->seriesPoints(Q::Velocity), before);
    QCOMPARE(w->profilePlot()->samplePoints(Q::Velocity).size(), samplesBefore);
    QVERIFY(w->model()->waitForPlan(120000));
    verifyVelocitySeries(*w, w->model()->parameters().level);
    QVERIFY(w->profilePlot()->samplePoints(Q::Velocity).size() > 200000);
  }

  void draggingDMovesThePredictedPickPoint() {
    auto w = makeWindow();
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    w->showView(MainWindow::View::Workspace);
    QApplication::processEvents();
    auto* view = w->workspaceView();
    view->fitToCell();
    const auto d0 = w->model()->workpiece();
    const auto pick0 = w->model()->selectedPrediction();
    QVERIFY(pick0.reachable);

    const QPoint start = view->mapFromWorld(d0).toPoint();
    const QPoint end = start + QPoint(40, 0);  // downstream
    QTest::mousePress(view, Qt::LeftButton, Qt::NoModifier, start);
    QTest::mouseMove(view, start + QPoint(20, 0));
    QTest::mouseMove(view, end);
    QTest::mouseRelease(view, Qt::LeftButton, Qt::NoModifier, end);

    const auto d1 = w->model()->workpiece();
    QVERIFY(d1.x > d0.x + 10.0);
    const auto& pick1 = w->model()->selectedPrediction();
    QVERIFY(pick1.reachable);
    QVERIFY(pick1.pick_point.x != pick0.pick_point.x || pick1.pick_time != pick0.pick_time);
    // It is the pick an independent scan in the cell frame finds for the new D (E at the first
    // place point, at its height), and the view shows it.
    const auto& cell = w->model()->cell();
    const auto& e = w->model()->effector();
    const auto expected = pickline::testing::scan_pick_in_cell(cell, e.x, e.y, cell.output.place_points.front().z,
                                                              d1.x, d1.y);
    QVERIFY(expected.has_value());
    QVERIFY2(std::abs(pick1.pick_point.x - expected->x) < 1e-6,
             qPrintable(QStringLiteral("%1 vs %2").arg(pick1.pick_point.x, 0, 'g', 17).arg(expected->x, 0, 'g', 17)));
    QCOMPARE(pick1.pick_point.y, expected->y);
    QVERIFY(std::abs(pick1.pick_time - expected->t) < 1e-8);
    QVERIFY(view->selectedPrediction());
    QCOMPARE(view->selectedPrediction()->pick_point.x, pick1.pick_point.x);
  }

  void undoRedoRoundTrips() {
    auto w = makeWindow();
    auto* panel = w->parametersPanel();
    const auto original = w->model()->parameters();
    const auto originalSeries = w->profilePlot()->seriesPoints(Q::Velocity);
    panel->spinBox(ParameterField::MaxAcceleration)->setValue(2500.0);
    QTest::qWait(static_cast<int>(pickline::gui::ParameterCommandMergeWindowMs()) + 50);
    panel->spinBox(ParameterField::LiftUp)->setValue(120.0);
    const auto edited = w->model()->parameters();
    QCOMPARE(w->undoStack()->count(), 2);

    w->undoStack()->undo();
    QCOMPARE(w->model()->parameters().upHeight, original.upHeight);
    QCOMPARE(w->model()->parameters().level.limits.max_acceleration, 2500.0);
    w->undoStack()->undo();
    QCOMPARE(w->model()->parameters(), original);
    QCOMPARE(panel->parameters(), original);
    QCOMPARE(panel->spinBox(ParameterField::MaxAcceleration)->value(), original.level.limits.max_acceleration);
    QCOMPARE(w->profilePlot()->seriesPoints(Q::Velocity), originalSeries);
    w->undoStack()->redo();
    w->undoStack()->redo();
    QCOMPARE(w->model()->parameters(), edited);
    QCOMPARE(panel->parameters(), edited);
    verifyVelocitySeries(*w, edited.level);
  }

  void sliderDragIsOneUndoStep() {
    auto w = makeWindow();
    auto* slider = w->parametersPanel()->slider(ParameterField::MaxVelocity);
    const double f0 = w->model()->parameters().level.limits.max_velocity;
    for (int i = 1; i <= 10; ++i) slider->setValue(slider->value() + 5);
    QCOMPARE(w->undoStack()->count(), 1);
    QVERIFY(w->model()->parameters().level.limits.max_velocity > f0);
    w->undoStack()->undo();
    QCOMPARE(w->model()->parameters().level.limits.max_velocity, f0);
  }

  void saveThenOpenReproducesTheCell() {
    QTemporaryDir dir;
    auto w = makeWindow();
    auto* panel = w->parametersPanel();
    panel->spinBox(ParameterField::MaxJerk)->setValue(22000.0);
    panel->spinBox(ParameterField::ArcRadius)->setValue(12.5);
    panel->spinBox(ParameterField::ConveyorSpeed)->setValue(140.0);
    w->parametersPanel()->findChild<QCheckBox*>("separateVertical")->setChecked(true);
    panel->spinBox(ParameterField::VerticalMaxVelocity)->setValue(300.0);
    const auto saved = w->model()->cell();
    QVERIFY(saved.heights.vertical_limits.has_value());
    const QString file = dir.filePath("cell.json");
    QVERIFY(w->saveFile(file, true));
    QVERIFY(w->undoStack()->isClean());

    auto w2 = makeWindow();
    QVERIFY(w2->model()->cell() != saved);
    QVERIFY2(w2->openFile(file, true), qPrintable(w2->lastError()));
    QVERIFY(w2->model()->cell() == saved);
    QCOMPARE(w2->parametersPanel()->parameters().arcRadius, 12.5);
    QCOMPARE(w2->parametersPanel()->parameters().verticalLimits.max_velocity, 300.0);
    // Saving again gives the same bytes.
    const QString again = dir.filePath("again.json");
    QVERIFY(w2->saveFile(again, true));
    QFile a(file), b(again);
    QVERIFY(a.open(QIODevice::ReadOnly) && b.open(QIODevice::ReadOnly));
    QCOMPARE(a.readAll(), b.readAll());
    QVERIFY(w2->recentFiles().contains(QFileInfo(again).absoluteFilePath()));
  }

  void openRejectsABadFileAndKeepsTheCell() {
    QTemporaryDir dir;
    QFile f(dir.filePath("bad.json"));
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("{\"format\": \"pickline-cell\", \"version\": 1}");
    f.close();
    auto w = makeWindow();
    const auto before = w->model()->cell();
    QVERIFY(!w->openFile(f.fileName(), true));
    QVERIFY(!w->lastError().isEmpty());
    QVERIFY(w->model()->cell() == before);
  }

  void doorPathModeShowsThePickCycle() {
    auto w = makeWindow();
    w->setDoorPathMode(true);
    QVERIFY(w->profilePlot()->isDoorPathMode());
    const auto& pick = w->model()->selectedPrediction();
    QVERIFY(pick.reachable);
    const auto& path = w->model()->doorPath();
    QVERIFY(std::abs(path.times.t_total - pick.t_total) < 1e-9);
    const auto pts = w->profilePlot()->seriesPoints(Q::Position);
    QVERIFY(std::abs(pts.back().x() - pick.t_total) < 1e-9);
    QVERIFY(std::abs(pts.back().y() - path.length) < 1e-6);
  }

  void exportsWriteFiles() {
    QTemporaryDir dir;
    auto w = makeWindow();
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    for (auto view : {MainWindow::View::Profiles, MainWindow::View::Workspace}) {
      w->showView(view);
      const QString png = dir.filePath(MainWindow::viewName(view) + ".png");
      const QString svg = dir.filePath(MainWindow::viewName(view) + ".svg");
      QVERIFY(w->exportCurrentView(png));
      QVERIFY(w->exportCurrentView(svg));
      QVERIFY(!QImage(png).isNull());
      QVERIFY(QFileInfo(svg).size() > 1000);
    }
    const QString csv = dir.filePath("profile.csv");
    QVERIFY(w->exportProfileCsv(csv));
    QFile f(csv);
    QVERIFY(f.open(QIODevice::ReadOnly | QIODevice::Text));
    const QStringList lines = QString::fromUtf8(f.readAll()).split('\n', Qt::SkipEmptyParts);
    QCOMPARE(lines.first(), QString("t_s,j_mm_s3,a_mm_s2,v_mm_s,s_mm"));
    QCOMPARE(lines.size() - 1, static_cast<qsizetype>(w->model()->plan().levelSamples->size()));
    const QStringList last = lines.last().split(',');
    QVERIFY(std::abs(last[4].toDouble() - w->model()->parameters().level.distance) < 1e-6);
  }

  void blankCheckTellsEmptyFromDrawn() {
    QImage white(200, 100, QImage::Format_RGB32);
    white.fill(Qt::white);
    QVERIFY(!pickline::gui::blankReason(white).isEmpty());
    auto w = makeWindow();
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    QApplication::processEvents();
    QVERIFY(pickline::gui::blankReason(w->viewWidget(MainWindow::View::Profiles)->grab().toImage()).isEmpty());
  }

  void comparisonRunsOffTheGuiThread() {
    auto w = makeWindow();
    QVERIFY(w->hasComparisonLayout());
    QSignalSpy done(w.get(), &MainWindow::comparisonFinished);
    QElapsedTimer t;
    t.start();
    w->runComparison();
    QVERIFY(w->comparisonRunning());  // returned at once; the study runs on a worker thread
    QVERIFY(t.elapsed() < 1000);
    QVERIFY(done.wait(120000));
    QVERIFY(!w->comparisonRunning());
    QVERIFY(w->comparisonView()->hasReport());
    const std::size_t perSet = w->comparisonLayout().place_points.size() * w->comparisonLayout().workpieces.size();
    QCOMPARE(w->comparisonView()->report().cases.size(), w->comparisonLayout().sets.size() * perSet * 3);
  }

  void resourcesAreCompiledIn() {
    auto w = makeWindow();
    QVERIFY(QFile::exists(":/pickline/comparison_layout.json"));
    QVERIFY(QFile::exists(":/pickline/icons/pickline.svg"));
    QVERIFY(!w->windowIcon().isNull());
  }

  void presetsComeFromTheLayout() {
    auto w = makeWindow();
    const auto& presets = w->parametersPanel()->presets();
    QCOMPARE(presets.size(), w->comparisonLayout().sets.size());
    // Choosing one sets its limits and keeps the level move.
    const double L = w->model()->parameters().level.distance;
    w->parametersPanel()->applyPreset(1);
    const auto& set = w->comparisonLayout().sets[1];
    QCOMPARE(w->model()->parameters().level.limits, set.limits.level);
    QCOMPARE(w->model()->parameters().conveyorSpeed, set.conveyor_velocity);
    QCOMPARE(w->model()->parameters().level.distance, L);
    w->undoStack()->undo();
    QCOMPARE(w->model()->cell().motion, pickline::cell::default_cell().motion);
  }

  void settingsRememberTheLastFileAndTheLayout() {
    QTemporaryDir dir;
    QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, dir.filePath("settings"));
    QCoreApplication::setOrganizationName("PicklineTest");
    QCoreApplication::setApplicationName("main_window_test");
    const QString file = dir.filePath("c.json");
    {
      MainWindow w;  // with settings
      w.parametersPanel()->spinBox(ParameterField::MaxVelocity)->setValue(500.0);
      QVERIFY(w.saveFile(file, true));
      w.setDoorPathMode(true);
      w.showView(MainWindow::View::Workspace);
      w.close();
    }
    MainWindow again;
    QCOMPARE(again.currentFile(), QFileInfo(file).absoluteFilePath());
    QCOMPARE(again.model()->cell().motion.max_velocity, 500.0);
    QVERIFY(again.doorPathMode());
    QCOMPARE(again.currentView(), MainWindow::View::Workspace);
    QVERIFY(again.recentFiles().contains(QFileInfo(file).absoluteFilePath()));
  }

  void aboutNamesTheLibraries() {
    const QString v = MainWindow::libraryVersions();
    for (const char* lib : {"Qt 6.", "VTK 9.", "OpenCV 4.", "Eigen 3."}) QVERIFY2(v.contains(lib), qPrintable(v));
  }
};

QTEST_MAIN(MainWindowTest)
#include "main_window_test.moc"
