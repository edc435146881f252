// The tracking pick in the workbench (issue 12, section 2): the pick mode in the parameters panel
// is document state (undo/redo, /strategy/pick_mode saved and read, New resets it); with tracking
// on the plots, the workspace view and the prediction table show pick::plan_tracking_pick of the
// same inputs, which this test builds itself from the cell (docs/tracking-pick.md, section 7 and
// docs/gui.md, "Tracking pick"); bad input names the field; an infeasible pick shows the core's reason.
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QUndoStack>
#include <QtTest>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <tuple>
#include <utility>

#include "CellPlayback.h"
#include "MainWindow.h"
#include "WorkbenchModel.h"
#include "main_window_support.h"
#include "scara_closed_form.hpp"
#include "pickline/cell/frames.hpp"
#include "pickline/cell/pick_problem.hpp"
#include "pickline/pick/prediction.hpp"
#include "pickline/pick/tracking_prediction.hpp"
#include "pickline/widgets/ParametersPanel.h"
#include "pickline/widgets/PredictionTable.h"
#include "pickline/widgets/ProfilePlotWidget.h"
#include "pickline/widgets/WorkspaceView.h"

using pickline::gui::MainWindow;
using pickline::pick::PickMode;
using pickline::widgets::ParameterField;
using Q = pickline::widgets::ProfilePlotWidget::Quantity;
namespace cell = pickline::cell;
namespace pick = pickline::pick;

namespace {

// The user picks a mode in the panel's combo box (activated is what a click emits).
void choosePickMode(MainWindow& w, PickMode mode) {
  auto* box = w.parametersPanel()->pickModeBox();
  const int index = box->findData(static_cast<int>(mode));
  QVERIFY(index >= 0);
  box->setCurrentIndex(index);
  emit box->activated(index);
  QVERIFY(w.model()->waitForPlan());
}

// The tracking pick written out from the documented mapping (docs/tracking-pick.md, section 7;
// docs/gui.md): E at the first place point's height, D on the belt, lift = L_up, the grip dwell,
// leave back above E, the robot in the belt frame with E's joints, T_s clamped to the core's range.
pick::TrackingPickInput expectedInput(const cell::Cell& c, pick::Point2 e, pick::Point2 d) {
  const double ez = c.output.place_points.front().z;
  const cell::EffectorState effector{{e.x, e.y, ez}, std::nullopt};
  pick::TrackingPickInput in;
  in.problem = cell::prediction_input(c, effector, cell::WorkpieceState{{d.x, d.y, c.conveyor.surface_z}});
  in.effector_z = ez;
  in.lift_height = c.heights.up_height;
  in.grip_time = c.strategy.grip_time;
  const cell::BeltFrame frame = cell::belt_frame(c.conveyor);
  in.leave_target = frame.to_belt_xy(cell::CellPoint{e.x, e.y, ez});
  in.hold_norm = true;
  auto robot = c.robot;
  robot.base = frame.base_to_belt(c.robot.base);
  in.robot = robot;
  in.start_joints = cell::effector_joints(c, effector);
  in.sample_period = std::clamp(c.strategy.sample_period, 1e-4, 0.1);
  return in;
}

pick::TrackingPickPlan expectedPlan(const MainWindow& w) {
  const auto& p = w.model()->parameters();
  return pick::plan_tracking_pick(expectedInput(w.model()->cell(), p.effector, p.workpiece));
}

QString fixed4(double v) { return QString::number(v, 'f', 4); }

}  // namespace

class TrackingPickGuiTest : public QObject {
  Q_OBJECT
 private slots:
  void trackingShowsTheCoresTrackingPlan() {
    auto w = pickline::testing::makeMainWindow();
    QCOMPARE(w->model()->parameters().pickMode, PickMode::Static);
    QVERIFY(!w->predictionTable()->isTrackingMode());
    choosePickMode(*w, PickMode::Tracking);
    QCOMPARE(w->model()->parameters().pickMode, PickMode::Tracking);
    QCOMPARE(w->model()->cell().strategy.pick_mode, PickMode::Tracking);

    const auto expected = expectedPlan(*w);
    QVERIFY2(expected.planned(), pick::to_string(expected.status).data());
    const auto& shown = w->model()->plan().tracking;
    QVERIFY(shown.planned());
    QVERIFY(std::abs(shown.meet_time - expected.meet_time) < 1e-12);
    QVERIFY(std::abs(shown.duration - expected.duration) < 1e-12);

    // The plots switched to the pick cycle and show the tracking pick's axes.
    QVERIFY(w->doorPathMode());
    auto* plots = w->profilePlot();
    QVERIFY(plots->isTrackingMode());
    const double vc = w->model()->cell().conveyor.speed;
    const auto vx = plots->samplePoints(Q::Velocity);
    QVERIFY(vx.size() > 100);
    QVERIFY(std::abs(vx.back().x() - expected.duration) < 1e-12);
    int inFollow = 0;
    for (const auto& p : vx) {
      const double t = p.x();
      QVERIFY2(std::abs(p.y() - expected.at(t).vx) < 1e-9, qPrintable(QString("t = %1").arg(t)));
      if (t >= expected.meet_time && t <= expected.leave_start) {
        ++inFollow;
        QVERIFY2(std::abs(p.y() - vc) < 1e-6, qPrintable(QString("follow t = %1: v_x = %2").arg(t).arg(p.y())));
      }
    }
    QVERIFY(inFollow > 10);
    QVERIFY(std::abs(vx.back().y()) < 1e-9);  // the leave ends at rest
    // The drawn (thinned) z velocity and y position are the core's at their times.
    const auto vz = plots->axisSeriesPoints(Q::Velocity, 2);
    QVERIFY(vz.size() > 10);
    for (const auto& p : vz) QVERIFY(std::abs(p.y() - expected.at(p.x()).vz) < 1e-9);
    const auto y = plots->axisSeriesPoints(Q::Position, 1);
    QVERIFY(y.size() >= 2);
    for (const auto& p : y) QVERIFY(std::abs(p.y() - expected.at(p.x()).y) < 1e-9);
    // The phase boundaries are the plan's instants.
    const auto marks = plots->boundaryTimes();
    for (double t : {expected.meet_time, expected.grip_start, expected.leave_start, expected.duration})
      QVERIFY2(std::any_of(marks.begin(), marks.end(), [t](double m) { return std::abs(m - t) < 1e-12; }),
               qPrintable(QString("no boundary at %1").arg(t)));
    QVERIFY(plots->summaryText().contains(QStringLiteral("Tracking pick")));
    // The segment table has nothing to list: its tab is disabled, the joints tab shows the pick's check.
    auto* details = w->findChild<QTabWidget*>(QStringLiteral("profileDetails"));
    QVERIFY(details && !details->isTabEnabled(0) && details->currentIndex() == 1);
    QVERIFY(details->tabText(1).contains(QStringLiteral("tracking pick")));

    // The workspace draws M, the follow and the leave point in the cell frame.
    const auto& scene = w->workspaceView()->scene();
    QVERIFY(scene.tracking.has_value());
    QVERIFY(scene.tracking->planned);
    const cell::BeltFrame frame = cell::belt_frame(w->model()->cell().conveyor);
    const auto m = frame.to_cell(expected.meeting, 0.0);
    QVERIFY(std::abs(scene.tracking->meeting.x - m.x) < 1e-9 && std::abs(scene.tracking->meeting.y - m.y) < 1e-9);
    const auto leave = expected.at(expected.leave_start);
    // Along the belt by v_c x the follow's duration from M.
    QVERIFY(std::abs(leave.x - expected.meeting.x - vc * (expected.leave_start - expected.meet_time)) < 1e-6);
    QVERIFY(std::abs(scene.tracking->leave.x - frame.x_to_cell(leave.x)) < 1e-9);

    // The table: tracking figures and the static pick for comparison.
    auto* table = w->predictionTable();
    QVERIFY(table->isTrackingMode());
    QCOMPARE(table->item(0, 0)->text(), QStringLiteral("tracking"));
    QCOMPARE(table->item(0, 1)->text(), fixed4(expected.grip_start));
    QCOMPARE(table->item(0, 2)->text(), fixed4(expected.meet_time));
    QCOMPARE(table->item(0, 3)->text(), fixed4(expected.leave_start - expected.meet_time));
    // Cycle: the plan (back above E) + the vertical descent to E's height.
    const auto& c = w->model()->cell();
    pickline::motion::ScurveInput down;
    down.distance = expected.lift_z - c.output.place_points.front().z;
    down.limits = cell::vertical_limits(c);
    const double cycle = expected.duration + (down.distance > 0 ? pickline::motion::plan_scurve(down).profile.duration : 0.0);
    QCOMPARE(table->item(0, 4)->text(), fixed4(cycle));
    const auto staticPick = cell::in_cell_frame(c, pick::predict(expectedInput(c, w->model()->parameters().effector,
                                                                               w->model()->parameters().workpiece)
                                                                     .problem,
                                                                 w->model()->method()));
    QVERIFY(staticPick.reachable);
    QCOMPARE(table->item(1, 1)->text(), fixed4(staticPick.pick_time));
    QVERIFY(table->item(1, 0)->text().startsWith(QStringLiteral("static")));
  }

  void workspaceLabelsOfTheTrackingPickDoNotOverlapAt1280x720() {
    auto w = pickline::testing::makeMainWindow(QSize(1280, 720));
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    choosePickMode(*w, PickMode::Tracking);
    w->showView(MainWindow::View::Workspace);
    auto* view = w->workspaceView();
    view->fitToCell();
    view->repaint();
    const auto labels = view->labelRects();
    const auto expected = expectedPlan(*w);
    const QString meet = QStringLiteral("M  meet T_m = %1 s").arg(expected.meet_time, 0, 'f', 3);
    const QString leave = QStringLiteral("leave %1 s").arg(expected.leave_start, 0, 'f', 3);
    int found = 0;
    for (const auto& [text, rect] : labels) found += text == meet || text == leave;
    QCOMPARE(found, 2);
    for (qsizetype i = 0; i < labels.size(); ++i)
      for (qsizetype j = i + 1; j < labels.size(); ++j) {
        const QRectF a = labels[i].second.adjusted(0.5, 0.5, -0.5, -0.5);
        const QRectF b = labels[j].second.adjusted(0.5, 0.5, -0.5, -0.5);
        QVERIFY2(!a.intersects(b), qPrintable(QStringLiteral("'%1' overlaps '%2'").arg(labels[i].first, labels[j].first)));
      }
  }

  void aCellTurnedByPiDrawsTheSamePickTurned() {
    // The default cell turned by pi about the cell origin: a -x belt. The belt-frame plan is the
    // same; the cell-frame drawing is the +x one turned (x, y -> -x, -y).
    auto w = pickline::testing::makeMainWindow();
    choosePickMode(*w, PickMode::Tracking);
    const auto plus = w->model()->plan().tracking;
    const auto plusScene = *w->workspaceView()->scene().tracking;
    QVERIFY(plus.planned());
    cell::Cell c = w->model()->cell();
    c.robot.base.x = -c.robot.base.x;
    c.robot.base.y = -c.robot.base.y;
    c.robot.base.yaw = c.robot.base.yaw > 0.0 ? c.robot.base.yaw - std::numbers::pi : c.robot.base.yaw + std::numbers::pi;
    c.conveyor.direction = cell::BeltDirection::NegativeX;
    c.conveyor.center_y = -c.conveyor.center_y;
    c.conveyor.entry_x = -c.conveyor.entry_x;
    std::tie(c.camera.fov_x_min, c.camera.fov_x_max) = std::pair{-c.camera.fov_x_max, -c.camera.fov_x_min};
    std::tie(c.pick_window.x_min, c.pick_window.x_max) = std::pair{-c.pick_window.x_max, -c.pick_window.x_min};
    c.output.center_y = -c.output.center_y;
    for (auto& p : c.output.place_points) p = {-p.x, -p.y, p.z};
    QVERIFY2(c.validate().ok(), c.validate().message.c_str());
    QVERIFY(w->model()->setCell(c));
    QVERIFY(w->model()->waitForPlan());
    QCOMPARE(w->model()->parameters().pickMode, PickMode::Tracking);
    const auto& minus = w->model()->plan().tracking;
    QVERIFY(minus.planned());
    QVERIFY2(std::abs(minus.meet_time - plus.meet_time) < 1e-9,
             qPrintable(QString("%1 vs %2").arg(minus.meet_time).arg(plus.meet_time)));
    QVERIFY(std::abs(minus.duration - plus.duration) < 1e-9);
    const auto& t = *w->workspaceView()->scene().tracking;
    QVERIFY(std::abs(t.meeting.x + plusScene.meeting.x) < 1e-6 && std::abs(t.meeting.y + plusScene.meeting.y) < 1e-6);
    QVERIFY(std::abs(t.leave.x + plusScene.leave.x) < 1e-6 && std::abs(t.leave.y + plusScene.leave.y) < 1e-6);
    // The belt runs towards -x in the cell: the follow goes from M towards smaller x.
    QVERIFY(t.leave.x < t.meeting.x);
    // The plots are in the belt frame: v_x = v_c over the follow, as for the +x belt.
    const double vc = c.conveyor.speed;
    for (const auto& p : w->profilePlot()->samplePoints(Q::Velocity))
      if (p.x() >= minus.meet_time && p.x() <= minus.leave_start) QVERIFY(std::abs(p.y() - vc) < 1e-6);
  }

  void theProfileCsvHasEveryAxisOfTheTrackingPick() {
    QTemporaryDir dir;
    auto w = pickline::testing::makeMainWindow();
    choosePickMode(*w, PickMode::Tracking);
    const auto expected = expectedPlan(*w);
    const QString file = dir.filePath("tracking.csv");
    QVERIFY(w->exportProfileCsv(file));
    QFile f(file);
    QVERIFY(f.open(QIODevice::ReadOnly | QIODevice::Text));
    const QStringList lines = QString::fromUtf8(f.readAll()).split(QLatin1Char('\n'), Qt::SkipEmptyParts);
    QCOMPARE(lines.front(), QStringLiteral("t_s,x_mm,y_mm,z_mm,vx_mm_s,vy_mm_s,vz_mm_s,ax_mm_s2,ay_mm_s2,az_mm_s2,"
                                           "jx_mm_s3,jy_mm_s3,jz_mm_s3,x_cell_mm,y_cell_mm,phase"));
    // 0, T_s, ... and the exact end.
    const double ts = w->model()->parameters().samplePeriod;
    QCOMPARE(lines.size() - 1, static_cast<qsizetype>(std::floor(expected.duration / ts)) + 2);
    int grips = 0;
    for (qsizetype k = 1; k < lines.size(); ++k) {
      const QStringList v = lines[k].split(QLatin1Char(','));
      QCOMPARE(v.size(), 16);
      const double t = v[0].toDouble();
      const auto s = expected.at(t);
      QVERIFY(std::abs(v[1].toDouble() - s.x) < 1e-6 * std::max(1.0, std::abs(s.x)));
      QVERIFY(std::abs(v[4].toDouble() - s.vx) < 1e-6 * std::max(1.0, std::abs(s.vx)));
      QVERIFY(std::abs(v[3].toDouble() - s.z) < 1e-6 * std::max(1.0, std::abs(s.z)));
      if (v[15] == QStringLiteral("grip")) {
        ++grips;
        QVERIFY(t >= expected.grip_start - 1e-12 && t < expected.grip_end + 1e-12);
        QVERIFY(std::abs(v[4].toDouble() - w->model()->cell().conveyor.speed) < 1e-6);
      }
    }
    QVERIFY(grips > 0);
  }

  void thePlaybackPlaysTheTrackingPick() {
    auto w = pickline::testing::makeMainWindow();
    choosePickMode(*w, PickMode::Tracking);
    const auto expected = expectedPlan(*w);
    const auto plan = w->model()->sharedPlan();
    pickline::gui::PickCyclePlayback pb(plan);
    QVERIFY(std::abs(pb.endTime() - expected.duration) < 1e-12);
    QVERIFY(pb.elbow().has_value());
    const auto& c = plan->cell;
    const cell::BeltFrame frame = cell::belt_frame(c.conveyor);
    for (int k = 0; k <= 100; ++k) {
      const double t = expected.duration * k / 100.0;
      const auto f = pb.frameAt(t);
      QVERIFY2(f.joints.has_value(), f.caption.c_str());
      // The arm's tool point (the test's own forward kinematics) is the plan's, in the cell frame.
      const auto tool = pickline::testing::handForward(c.robot, *f.joints);
      const auto s = expected.at(t);
      const auto want = frame.to_cell(pick::Point2{s.x, s.y}, s.z);
      QVERIFY2(std::hypot(tool.x - want.x, tool.y - want.y) < 1e-6 && std::abs(tool.z - want.z) < 1e-6,
               qPrintable(QString("t = %1").arg(t)));
      QCOMPARE(*pb.plotTime(t), t);
      QVERIFY(!f.move.has_value());
      const auto& d = f.workpieces.front();
      if (t < expected.grip_start) {
        QCOMPARE(d.status, pickline::sim::WorkpieceStatus::BeingPicked);
        QVERIFY(std::abs(d.position.x - (w->model()->parameters().workpiece.x + c.conveyor.speed * t)) < 1e-9);
      } else {
        QCOMPARE(d.status, pickline::sim::WorkpieceStatus::Held);
      }
    }
    // At the grip's start the tool is on the workpiece that rode the belt there.
    const auto g = pb.frameAt(expected.grip_start);
    const double dx = w->model()->parameters().workpiece.x + c.conveyor.speed * expected.grip_start;
    QVERIFY(std::abs(g.workpieces.front().position.x - dx) < 1e-6);
  }

  void pickModeIsUndoable() {
    auto w = pickline::testing::makeMainWindow();
    const int before = w->undoStack()->count();
    choosePickMode(*w, PickMode::Tracking);
    QCOMPARE(w->undoStack()->count(), before + 1);
    QVERIFY(w->model()->plan().isTracking());
    w->undoStack()->undo();
    QVERIFY(w->model()->waitForPlan());
    QCOMPARE(w->model()->parameters().pickMode, PickMode::Static);
    QCOMPARE(w->model()->cell().strategy.pick_mode, PickMode::Static);
    QVERIFY(!w->model()->plan().isTracking());
    QVERIFY(!w->predictionTable()->isTrackingMode());
    QVERIFY(!w->profilePlot()->isTrackingMode());
    QVERIFY(!w->workspaceView()->scene().tracking.has_value());
    QVERIFY(w->findChild<QTabWidget*>(QStringLiteral("profileDetails"))->isTabEnabled(0));
    QCOMPARE(w->parametersPanel()->pickModeBox()->currentData().toInt(), static_cast<int>(PickMode::Static));
    w->undoStack()->redo();
    QVERIFY(w->model()->waitForPlan());
    QCOMPARE(w->model()->parameters().pickMode, PickMode::Tracking);
    QCOMPARE(w->parametersPanel()->pickModeBox()->currentData().toInt(), static_cast<int>(PickMode::Tracking));
    QVERIFY(w->predictionTable()->isTrackingMode());
    QVERIFY(std::abs(w->model()->plan().tracking.meet_time - expectedPlan(*w).meet_time) < 1e-12);
  }

  void pickModeIsSavedReadAndResetByNew() {
    QTemporaryDir dir;
    auto w = pickline::testing::makeMainWindow();
    choosePickMode(*w, PickMode::Tracking);
    const QString file = dir.filePath("tracking.json");
    QVERIFY(w->saveFile(file, true));
    QFile f(file);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const auto json = QJsonDocument::fromJson(f.readAll()).object();
    QCOMPARE(json.value("strategy").toObject().value("pick_mode").toString(), QStringLiteral("tracking"));

    auto w2 = pickline::testing::makeMainWindow();
    QCOMPARE(w2->model()->parameters().pickMode, PickMode::Static);
    QVERIFY2(w2->openFile(file, true), qPrintable(w2->lastError()));
    QVERIFY(w2->model()->waitForPlan());
    QCOMPARE(w2->model()->parameters().pickMode, PickMode::Tracking);
    QCOMPARE(w2->parametersPanel()->pickModeBox()->currentData().toInt(), static_cast<int>(PickMode::Tracking));
    QVERIFY(w2->model()->plan().isTracking());
    QVERIFY(w2->predictionTable()->isTrackingMode());
    QVERIFY(w2->undoStack()->isClean());

    // File > New: the built-in cell, static.
    QAction* newAction = nullptr;
    for (auto* a : w2->findChildren<QAction*>())
      if (a->text() == QStringLiteral("&New")) newAction = a;
    QVERIFY(newAction);
    newAction->trigger();
    QVERIFY(w2->model()->waitForPlan());
    QCOMPARE(w2->model()->parameters().pickMode, PickMode::Static);
    QCOMPARE(w2->model()->cell().strategy.pick_mode, PickMode::Static);
    QVERIFY(!w2->predictionTable()->isTrackingMode());
    QCOMPARE(w2->parametersPanel()->pickModeBox()->currentData().toInt(), static_cast<int>(PickMode::Static));
  }

  void aBeltTooFastForTrackingNamesTheField() {
    auto w = pickline::testing::makeMainWindow();
    choosePickMode(*w, PickMode::Tracking);
    const double meet = w->model()->plan().tracking.meet_time;
    auto* panel = w->parametersPanel();
    // Above the x axis' F = level F / sqrt(2) of the tracking pick, below F (the static pick's bound).
    const double f = w->model()->parameters().level.limits.max_velocity;
    const double vc = std::round(0.8 * f);
    panel->spinBox(ParameterField::ConveyorSpeed)->setValue(vc);
    const auto& v = w->model()->validation();
    QVERIFY(!v.ok());
    QCOMPARE(QString::fromStdString(v.field), QStringLiteral("problem.conveyor_velocity"));
    QCOMPARE(panel->invalidField(), static_cast<int>(ParameterField::ConveyorSpeed));
    const QString msg = panel->validationMessage();
    QVERIFY2(msg.contains(QStringLiteral("v_c must be below the x axis' F = %1 mm/s").arg(f / std::sqrt(2.0), 0, 'g', 6)) ||
                 msg.contains(QStringLiteral("v_c must be below the x axis' F")),
             qPrintable(msg));
    QVERIFY2(msg.contains(QString::number(vc, 'g', 6)), qPrintable(msg));
    // The last valid plan stays.
    QCOMPARE(w->model()->plan().tracking.meet_time, meet);
    // The static pick takes that belt speed: switching back makes the input valid.
    choosePickMode(*w, PickMode::Static);
    QVERIFY2(w->model()->validation().ok(), w->model()->validation().message.c_str());
    QCOMPARE(w->model()->parameters().conveyorSpeed, vc);
  }

  void anInfeasibleTrackingPickShowsTheCoresReason() {
    auto w = pickline::testing::makeMainWindow();
    choosePickMode(*w, PickMode::Tracking);
    // D downstream of the pick window: the follow has no room left.
    const auto& c = w->model()->cell();
    emit w->workspaceView()->workpieceMoved({c.pick_window.x_max + 50.0, c.conveyor.center_y});
    QVERIFY(w->model()->waitForPlan());
    const auto expected = expectedPlan(*w);
    QVERIFY(!expected.planned());
    QCOMPARE(w->model()->plan().tracking.status, expected.status);
    const QString reason = QString::fromLatin1(pick::to_string(expected.status).data());
    auto* table = w->predictionTable();
    QVERIFY(table->isTrackingMode());
    QCOMPARE(table->item(0, 1)->text(), reason);
    QVERIFY(table->problemTexts().contains(QStringLiteral("tracking pick: ") + reason));
    QCOMPARE(w->workspaceView()->scene().tracking->planned, false);
    QCOMPARE(QString::fromStdString(w->workspaceView()->scene().tracking->reason), reason);
    QVERIFY(!w->profilePlot()->isTrackingMode());  // nothing to plot: the summary says why
    QVERIFY2(w->profilePlot()->summaryText().contains(QStringLiteral("No tracking pick: ") + reason),
             qPrintable(w->profilePlot()->summaryText()));
  }
};

QTEST_MAIN(TrackingPickGuiTest)
#include "tracking_pick_gui_test.moc"
