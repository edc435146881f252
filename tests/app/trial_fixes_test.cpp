// Issue 13, section 1 (found in the hands-on trial) and section 2 (what engineers expect), one
// test per item a test can hold, on the real window (offscreen platform): the window fits a small
// screen; Save refuses an invalid field; E, D, L, v_s, v_e are document state (undo, save/open,
// New); stale and infeasible states are marked; finer sliders; presets show their values and
// stay selected; the toolbar does not move; Help has a guide and the shortcuts; the joint check.
#include "HeadlessModes.h"
#include "HelpDialogs.h"
#include "MainWindow.h"
#include "ParameterCommand.h"
#include "WorkbenchDocument.h"
#include "WorkbenchModel.h"
#include "pickline/cell/cell_json.hpp"
#include "pickline/kinematics/scara.hpp"
#include "pickline/pick/prediction.hpp"
#include "pickline/widgets/JointPlotWidget.h"
#include "pickline/widgets/ParametersPanel.h"
#include "pickline/widgets/PredictionTable.h"
#include "pickline/widgets/ProfilePlotWidget.h"
#include "pickline/widgets/SegmentTable.h"
#include "pickline/widgets/WorkspaceView.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QMenuBar>
#include <QScreen>
#include <QSlider>
#include <QTemporaryDir>
#include <QToolBar>
#include <QToolButton>
#include <QUndoStack>
#include <QtTest>

#include <cmath>
#include <memory>

using pickline::gui::MainWindow;
using pickline::widgets::ParameterField;
using Q = pickline::widgets::ProfilePlotWidget::Quantity;

namespace {

std::unique_ptr<MainWindow> makeWindow() {
  MainWindow::Options o;
  o.useSettings = false;
  return std::make_unique<MainWindow>(o);
}

QByteArray readAll(const QString& file) {
  QFile f(file);
  return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

}  // namespace

class TrialFixesTest : public QObject {
  Q_OBJECT
 private slots:
  // --- 1280x720: the window fits, frame included ---------------------------------------------
  void fittedSizeLeavesRoomForTheFrame() {
    // 1280x720 with a 40 px task bar: 1280x680 available; a 4x34 px frame.
    const QSize s = MainWindow::fittedSize(QSize(1500, 950), QRect(0, 0, 1280, 680), QSize(4, 34));
    QCOMPARE(s, QSize(1276, 646));
    // A large screen keeps the preferred size.
    QCOMPARE(MainWindow::fittedSize(QSize(1500, 950), QRect(0, 0, 1920, 1040), QSize(4, 34)), QSize(1500, 950));
  }

  void theWindowLiesOnItsScreen() {
    auto w = makeWindow();
    // The window can be as small as a 1280x720 screen less a task bar and the frame.
    const QSize room = MainWindow::fittedSize(QSize(1500, 950), QRect(0, 0, 1280, 680), QSize(4, 34));
    const QSize minimum = w->minimumSizeHint().expandedTo(w->minimumSize());
    QVERIFY2(minimum.width() <= room.width() && minimum.height() <= room.height(),
             qPrintable(QStringLiteral("minimum %1x%2").arg(minimum.width()).arg(minimum.height())));
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    QApplication::processEvents();
    // On this (offscreen, 800x800) screen it is as small as it can be, and on the screen.
    const QRect avail = w->screen()->availableGeometry();
    if (minimum.width() > avail.width() || minimum.height() > avail.height()) QSKIP("screen smaller than 1280x720");
    QVERIFY2(avail.contains(w->frameGeometry()),
             qPrintable(QStringLiteral("frame %1,%2 %3x%4 on %5x%6")
                            .arg(w->frameGeometry().x())
                            .arg(w->frameGeometry().y())
                            .arg(w->frameGeometry().width())
                            .arg(w->frameGeometry().height())
                            .arg(avail.width())
                            .arg(avail.height())));
  }

  void tickLabelsAreNeverElidedAt1280x720() {
    auto w = makeWindow();
    w->resize(1280, 690);
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    QTest::qWait(100);
    // A large jerk limit gives the widest labels ("-200k").
    w->parametersPanel()->spinBox(ParameterField::MaxJerk)->setValue(200000.0);
    QTest::qWait(100);
    for (auto q : {Q::Jerk, Q::Acceleration, Q::Velocity, Q::Position}) {
      const QStringList labels = w->profilePlot()->yTickLabels(q);
      QVERIFY2(labels.size() >= 2, qPrintable(QStringLiteral("plot %1: %2 labels").arg(int(q)).arg(labels.size())));
      for (const auto& l : labels) {
        QVERIFY2(!l.contains(QStringLiteral("…")) && !l.contains(QStringLiteral("...")), qPrintable(l));
        QVERIFY2(l.size() <= 7, qPrintable(l));  // the fixed column holds "-888.8k"
      }
    }
  }

  // --- Save refuses while a field is invalid -------------------------------------------------
  void saveRefusesAnInvalidFieldAndNamesIt() {
    QTemporaryDir dir;
    auto w = makeWindow();
    w->parametersPanel()->spinBox(ParameterField::MaxVelocity)->setValue(-50.0);
    QVERIFY(!w->model()->validation().ok());
    const QString file = dir.filePath("cell.json");
    QVERIFY(!w->saveFile(file, true));
    QVERIFY(!QFileInfo::exists(file));
    QVERIFY2(w->lastError().contains(QStringLiteral("Not saved")), qPrintable(w->lastError()));
    // It names the value the panel holds (the message is the core's for that field).
    const QString given = QString::number(w->model()->requestedParameters().level.limits.max_velocity);
    QVERIFY2(w->lastError().contains(QStringLiteral("got ") + given), qPrintable(w->lastError()));
    QVERIFY(!w->undoStack()->isClean());
    // Corrected, it saves the value the panel shows.
    w->parametersPanel()->spinBox(ParameterField::MaxVelocity)->setValue(610.0);
    QVERIFY(w->saveFile(file, true));
    const auto loaded = pickline::cell::parse_cell_json(readAll(file).toStdString());
    // The file has the workbench member: the plain core parser refuses it, the document parser not.
    const auto doc = pickline::gui::parseDocument(readAll(file));
    QVERIFY2(doc.ok(), doc.cell.error.message.c_str());
    QCOMPARE(doc.cell.cell.motion.max_velocity, 610.0);
    Q_UNUSED(loaded);
  }

  // --- E, D, v_s, v_e, L are document state --------------------------------------------------
  void draggingEIsOneUndoStep() {
    auto w = makeWindow();
    auto* view = w->workspaceView();
    const auto e0 = w->model()->effector();
    for (int i = 1; i <= 5; ++i) emit view->effectorMoved({e0.x + 10.0 * i, e0.y - 4.0 * i});
    QCOMPARE(w->undoStack()->count(), 1);
    QCOMPARE(w->model()->effector().x, e0.x + 50.0);
    QCOMPARE(w->model()->plan().effector.x, e0.x + 50.0);
    // The panel's fields show E.
    QCOMPARE(w->parametersPanel()->spinBox(ParameterField::EffectorX)->value(), e0.x + 50.0);
    QCOMPARE(w->parametersPanel()->spinBox(ParameterField::EffectorY)->value(), e0.y - 20.0);
    w->undoStack()->undo();
    QCOMPARE(w->model()->effector(), e0);
    QCOMPARE(w->model()->plan().effector, e0);
  }

  void typingDCoordinatesMovesD() {
    auto w = makeWindow();
    const auto d0 = w->model()->workpiece();
    w->parametersPanel()->spinBox(ParameterField::WorkpieceX)->setValue(d0.x + 30.0);
    QCOMPARE(w->model()->workpiece().x, d0.x + 30.0);
    QCOMPARE(w->workspaceView()->scene().input.workpiece.x, d0.x + 30.0);
    QCOMPARE(w->undoStack()->count(), 1);
  }

  void saveOpenKeepsTheWorkbenchStateAndNewResetsIt() {
    QTemporaryDir dir;
    auto w = makeWindow();
    auto* panel = w->parametersPanel();
    const auto defaults = w->model()->parameters();
    panel->spinBox(ParameterField::Distance)->setValue(420.0);
    panel->spinBox(ParameterField::StartVelocity)->setValue(35.0);
    panel->spinBox(ParameterField::EndVelocity)->setValue(12.0);
    emit w->workspaceView()->effectorMoved({defaults.effector.x + 25.0, defaults.effector.y + 15.0});
    emit w->workspaceView()->workpieceMoved({defaults.workpiece.x + 40.0, defaults.workpiece.y - 5.0});
    const auto edited = w->model()->parameters();
    QVERIFY(w->model()->validation().ok());
    const QString file = dir.filePath("state.json");
    QVERIFY(w->saveFile(file, true));

    auto w2 = makeWindow();
    QVERIFY2(w2->openFile(file, true), qPrintable(w2->lastError()));
    const auto& p = w2->model()->parameters();
    QCOMPARE(p.level.distance, 420.0);
    QCOMPARE(p.level.start_velocity, 35.0);
    QCOMPARE(p.level.end_velocity, 12.0);
    QCOMPARE(p.effector, edited.effector);
    QCOMPARE(p.workpiece, edited.workpiece);
    QCOMPARE(w2->parametersPanel()->spinBox(ParameterField::Distance)->value(), 420.0);

    // New: the built-in cell with the default level move and positions.
    w2->model()->setCell(pickline::cell::default_cell());
    const auto& n = w2->model()->parameters();
    QCOMPARE(n.level.distance, defaults.level.distance);
    QCOMPARE(n.level.start_velocity, defaults.level.start_velocity);
    QCOMPARE(n.effector, defaults.effector);
    QCOMPARE(n.workpiece, defaults.workpiece);
  }

  void aMalformedWorkbenchMemberIsRefusedByItsPointer() {
    const QByteArray cellText = QByteArray::fromStdString(pickline::cell::to_json_text(pickline::cell::default_cell()));
    pickline::gui::WorkbenchState s;
    QByteArray text = pickline::gui::documentText(pickline::cell::default_cell(), s);
    QVERIFY(text.startsWith(cellText.left(cellText.size() - 3)));  // the core's text up to its last "}"
    text.replace("\"distance\": 300", "\"distance\": \"far\"");
    const auto doc = pickline::gui::parseDocument(text);
    QVERIFY(!doc.ok());
    QCOMPARE(QString::fromStdString(doc.error.field), QStringLiteral("/workbench/level_move/distance"));
    QVERIFY(QString::fromStdString(doc.error.message).contains(QStringLiteral("L (level move distance)")));
    // A plain cell file still opens (defaults for the workbench state).
    const auto plain = pickline::gui::parseDocument(cellText);
    QVERIFY(plain.ok());
    QVERIFY(!plain.state.has_value());
  }

  // --- Feasibility feedback ------------------------------------------------------------------
  void dOffTheBeltIsMarkedInTheViewsAndTheTable() {
    auto w = makeWindow();
    const auto span = pickline::cell::belt_span(w->model()->cell().conveyor);
    const auto d0 = w->model()->workpiece();
    emit w->workspaceView()->workpieceMoved({d0.x, span.y_max + 120.0});
    const auto& plan = w->model()->plan();
    QVERIFY(!plan.problems.empty());
    QVERIFY(QString::fromStdString(plan.problems.front()).contains(QStringLiteral("off conveyor I")));
    QVERIFY(!w->workspaceView()->scene().problems.empty());
    QVERIFY(!w->predictionTable()->problemTexts().isEmpty());
    QVERIFY(w->predictionTable()->problemTexts().front().contains(QStringLiteral("off conveyor I")));
    // Back on the belt: no problem about D.
    emit w->workspaceView()->workpieceMoved(d0);
    for (const auto& p : w->model()->plan().problems)
      QVERIFY(!QString::fromStdString(p).contains(QStringLiteral("off conveyor I")));
  }

  void aLevelMoveThroughTheBaseColumnIsNamed() {
    auto w = makeWindow();
    const auto& c = w->model()->cell();
    // E on the far side of the base, D's pick point on the near side: the straight level move
    // crosses the base axis itself.
    const auto base = w->model()->plan().input.area.base;
    const auto pick = w->model()->selectedPrediction();
    QVERIFY(pick.reachable);
    const pickline::pick::Point2 opposite{2.0 * base.x - pick.pick_point.x, 2.0 * base.y - pick.pick_point.y};
    emit w->workspaceView()->effectorMoved(opposite);
    const auto& plan = w->model()->plan();
    const auto& sel = plan.selectedPrediction();
    if (!sel.reachable) QSKIP("no pick for E opposite the base (the core refuses the move already)");
    // Independent: the distance of the base from the segment E-F.
    const double ex = plan.input.effector.x - base.x, ey = plan.input.effector.y - base.y;
    const double fx = sel.pick_point.x - base.x, fy = sel.pick_point.y - base.y;
    const double cross = std::abs(ex * fy - ey * fx) / std::hypot(fx - ex, fy - ey);
    const bool between = (ex * (ex - fx) + ey * (ey - fy)) > 0 && (fx * (fx - ex) + fy * (fy - ey)) > 0;
    const double dist = between ? cross : std::min(std::hypot(ex, ey), std::hypot(fx, fy));
    bool named = false;
    for (const auto& p : plan.problems) named |= QString::fromStdString(p).contains(QStringLiteral("inner circle"));
    QCOMPARE(named, dist < plan.input.area.r_min);
    Q_UNUSED(c);
  }

  void theJointCheckOfTheDoorPathIsShown() {
    auto w = makeWindow();
    const auto& plan = w->model()->plan();
    QVERIFY(plan.joints);
    const auto& jt = *plan.joints;
    QVERIFY(jt.samples.size() > 10);
    // Independent: forward kinematics of every 25th joint sample is the door path's point.
    const auto& robot = plan.cell.robot;
    for (std::size_t i = 0; i < jt.samples.size(); i += 25) {
      const auto& s = jt.samples[i];
      const auto at = plan.doorPath.at(s.t);
      const auto pose = pickline::kinematics::forward(robot, s.position);
      QVERIFY2(std::abs(pose.x - at.x) < 1e-6 && std::abs(pose.y - at.y) < 1e-6,
               qPrintable(QStringLiteral("t=%1: fk (%2, %3) path (%4, %5)").arg(s.t).arg(pose.x).arg(pose.y).arg(at.x).arg(at.y)));
    }
    // The joint plot shows the same samples, as % of the limits.
    const auto pts = w->jointPlot()->seriesPoints(pickline::widgets::JointPlotWidget::Quantity::Velocity, 0);
    QCOMPARE(pts.size(), static_cast<qsizetype>(jt.samples.size()));
    const double lim = robot.joint_max_velocity[0];
    QVERIFY(std::abs(pts[5].y() - 100.0 * jt.samples[5].velocity[0] / lim) < 1e-9);
    const QString summary = w->jointPlot()->summaryText();
    QVERIFY2(jt.report.violation ? summary.contains(QStringLiteral("exceeded")) || summary.contains(QStringLiteral("unreachable"))
                                 : summary.contains(QStringLiteral("within every joint limit")),
             qPrintable(summary));
  }

  // --- Stale marking -------------------------------------------------------------------------
  void anInvalidInputMarksEveryViewStale() {
    auto w = makeWindow();
    auto* spin = w->parametersPanel()->spinBox(ParameterField::ConveyorSpeed);
    const double vc = spin->value();
    spin->setValue(-50.0);
    QVERIFY(!w->profilePlot()->staleReason().isEmpty());
    QVERIFY(!w->workspaceView()->scene().stale.empty());
    QVERIFY(!w->predictionTable()->isEnabled());
    // The workspace still shows the last valid v_c, and says it is stale.
    QCOMPARE(w->workspaceView()->scene().input.conveyor_velocity, vc);
    spin->setValue(vc + 10.0);
    QVERIFY(w->profilePlot()->staleReason().isEmpty());
    QVERIFY(w->workspaceView()->scene().stale.empty());
    QVERIFY(w->predictionTable()->isEnabled());
  }

  // --- Sliders -------------------------------------------------------------------------------
  void aShortSliderDragChangesTheLimitLittle() {
    auto w = makeWindow();
    w->resize(1280, 690);
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    auto* panel = w->parametersPanel();
    panel->spinBox(ParameterField::MaxAcceleration)->setValue(1000.0);
    auto* slider = panel->slider(ParameterField::MaxAcceleration);
    QVERIFY(slider->width() > 40);
    // A 40 px drag: 40 px of the slider's groove in steps.
    const int steps = static_cast<int>(std::lround(40.0 / slider->width() * (slider->maximum() - slider->minimum())));
    slider->setSliderDown(true);
    slider->setValue(slider->value() + steps);
    slider->setSliderDown(false);
    const double a = w->model()->requestedParameters().level.limits.max_acceleration;
    QVERIFY2(a > 1000.0 && a < 1600.0, qPrintable(QString::number(a)));  // was 18,620 before
  }

  void yAxesFitTheCurveNotTheLimits() {
    auto w = makeWindow();
    w->resize(1280, 690);
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    auto* panel = w->parametersPanel();
    panel->spinBox(ParameterField::MaxAcceleration)->setValue(20000.0);  // a short move never reaches it
    panel->spinBox(ParameterField::Distance)->setValue(20.0);
    QTest::qWait(50);
    auto* plots = w->profilePlot();
    QVERIFY(!plots->fitToLimits());
    const QString note = plots->limitNote(Q::Acceleration);
    QVERIFY2(note.contains(QStringLiteral("off scale")), qPrintable(note));
    plots->setFitToLimits(true);
    QVERIFY(plots->limitNote(Q::Acceleration).isEmpty());
  }

  // --- Presets -------------------------------------------------------------------------------
  void presetsShowTheirValuesAndStaySelected() {
    auto w = makeWindow();
    auto* panel = w->parametersPanel();
    if (panel->presets().empty()) QSKIP("no comparison layout");
    auto* combo = panel->presetBox();
    const auto& first = panel->presets().front();
    const QString tip = combo->itemData(1, Qt::ToolTipRole).toString();
    QVERIFY2(tip.contains(QString::number(first.values.level.limits.max_velocity, 'g', 6)), qPrintable(tip));
    QVERIFY(combo->itemText(1).contains(QString::number(first.values.level.limits.max_jerk, 'g', 6)));
    panel->applyPreset(0);
    QCOMPARE(panel->activePreset(), 0);
    QCOMPARE(combo->currentIndex(), 1);
    panel->spinBox(ParameterField::MaxVelocity)->setValue(first.values.level.limits.max_velocity + 1.0);
    QCOMPARE(panel->activePreset(), -1);
    QVERIFY(combo->currentText().contains(QStringLiteral("custom")));
  }

  // --- Cosmetic: the toolbar does not move as the undo text changes ---------------------------
  void toolbarButtonsStayPut() {
    auto w = makeWindow();
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    auto* tb = w->findChild<QToolBar*>(QStringLiteral("mainToolBar"));
    QVERIFY(tb);
    const auto positions = [tb] {
      QList<int> xs;
      for (auto* b : tb->findChildren<QToolButton*>())
        if (b->isVisible()) xs << b->geometry().x();
      std::sort(xs.begin(), xs.end());
      return xs;
    };
    const auto before = positions();
    w->parametersPanel()->spinBox(ParameterField::MaxAcceleration)->setValue(2345.0);
    QApplication::processEvents();
    QCOMPARE(positions(), before);
  }

  // --- Help ----------------------------------------------------------------------------------
  void helpHasAGuideAndEveryShortcut() {
    auto w = makeWindow();
    QStringList helpItems;
    QList<QKeySequence> shortcuts;
    const std::function<void(QMenu*)> walk = [&](QMenu* m) {
      for (auto* a : m->actions()) {
        if (a->menu()) walk(a->menu());
        if (!a->shortcut().isEmpty()) shortcuts << a->shortcut();
      }
    };
    for (auto* a : w->menuBar()->actions()) {
      if (!a->menu()) continue;
      if (a->text().contains(QStringLiteral("Help"))) for (auto* h : a->menu()->actions()) helpItems << h->text();
      walk(a->menu());
    }
    QVERIFY(helpItems.join(',').contains(QStringLiteral("User guide")));
    QVERIFY(helpItems.join(',').contains(QStringLiteral("Keyboard shortcuts")));
    const QString guide = pickline::gui::userGuideHtml();
    for (const char* must : {"Part I", "Part II", "Part III", "interval", "critical points", "Wait", "beta"})
      QVERIFY2(guide.contains(QString::fromLatin1(must)), must);
    // Every shortcut of the menus is in the shortcut list (portable text, first key).
    const QString keys = pickline::gui::shortcutsHtml();
    for (const auto& k : shortcuts) {
      QString text = k.toString(QKeySequence::PortableText);
      if (text.startsWith(QStringLiteral("Ctrl+")) && text.size() == 6 && text[5].isDigit()) text = QStringLiteral("Ctrl+1");
      QVERIFY2(keys.contains(text), qPrintable(text));
    }
  }

  // --- Section 2: the segment table ------------------------------------------------------------
  void segmentTableShowsTheSevenSegments() {
    auto w = makeWindow();
    auto* panel = w->parametersPanel();
    panel->spinBox(ParameterField::StartVelocity)->setValue(0.0);
    panel->spinBox(ParameterField::EndVelocity)->setValue(0.0);
    panel->spinBox(ParameterField::Distance)->setValue(1500.0);
    const auto& in = w->model()->parameters().level;
    const double a = in.limits.max_acceleration, J = in.limits.max_jerk;
    const auto& rows = w->segmentTable()->rows();
    QCOMPARE(rows.size(), std::size_t{7});
    if (w->model()->levelPlan().profile.part != pickline::motion::Part::III) QSKIP("not a part III move");
    // Hand derivation of segment 1 (jerk J from rest): t1 = a/J, v = a^2/(2J), s = J t1^3 / 6.
    const double t1 = a / J;
    QVERIFY(std::abs(rows[0].duration - t1) < 1e-9);
    QVERIFY(std::abs(rows[0].end.a - a) < 1e-6 * a);
    QVERIFY(std::abs(rows[0].end.v - a * a / (2.0 * J)) < 1e-6 * in.limits.max_velocity);
    QVERIFY(std::abs(rows[0].end.s - J * t1 * t1 * t1 / 6.0) < 1e-6);
    QCOMPARE(rows[0].start.j, J);
    // Cruise: v = F, a = 0; the last segment ends at rest at L.
    QVERIFY(std::abs(rows[3].start.v - in.limits.max_velocity) < 1e-6);
    QVERIFY(std::abs(rows[6].end.s - 1500.0) < 1e-6);
    QVERIFY(std::abs(rows[6].end.v) < 1e-6);
    const QString csv = w->segmentTable()->toCsv();
    QCOMPARE(csv.count(QLatin1Char('\n')), 8);
  }
};

QTEST_MAIN(TrialFixesTest)
#include "trial_fixes_test.moc"
