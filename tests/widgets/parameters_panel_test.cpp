// ParametersPanel: edits are emitted with before/after, sliders drive the spin boxes, the core's
// validation is shown naming the field as the panel labels it (with the core's range, unit and the
// value given) and marks the field it names; core field names map to rows by an exact table.
#include "pickline/cell/cell.hpp"
#include "pickline/motion/scurve.hpp"
#include "pickline/widgets/ParametersPanel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QLabel>
#include <QDoubleSpinBox>
#include <QSlider>
#include <QtTest>

using pickline::widgets::ParameterField;
using pickline::widgets::ParameterPreset;
using pickline::widgets::ParameterSet;
using pickline::widgets::ParametersPanel;

Q_DECLARE_METATYPE(pickline::widgets::ParameterSet)

class ParametersPanelTest : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { qRegisterMetaType<ParameterSet>(); }

  void spinBoxEditEmitsBeforeAndAfter() {
    ParametersPanel panel;
    ParameterSet start;
    start.level.distance = 250.0;
    panel.setParameters(start);
    QSignalSpy spy(&panel, &ParametersPanel::parametersEdited);
    panel.spinBox(ParameterField::MaxVelocity)->setValue(600.0);
    QCOMPARE(spy.count(), 1);
    const auto before = spy.at(0).at(0).value<ParameterSet>();
    const auto after = spy.at(0).at(1).value<ParameterSet>();
    QCOMPARE(before, start);
    QCOMPARE(after.level.limits.max_velocity, 600.0);
    QCOMPARE(after.level.distance, 250.0);
    QCOMPARE(spy.at(0).at(3).toInt(), static_cast<int>(ParameterField::MaxVelocity));
    QCOMPARE(panel.parameters(), after);
  }

  void setParametersDoesNotEmit() {
    ParametersPanel panel;
    QSignalSpy spy(&panel, &ParametersPanel::parametersEdited);
    ParameterSet p;
    p.conveyorSpeed = 123.0;
    panel.setParameters(p);
    QCOMPARE(spy.count(), 0);
    QCOMPARE(panel.spinBox(ParameterField::ConveyorSpeed)->value(), 123.0);
  }

  void sliderDrivesTheSpinBox() {
    ParametersPanel panel;
    QSignalSpy spy(&panel, &ParametersPanel::parametersEdited);
    auto* slider = panel.slider(ParameterField::Distance);
    slider->setValue(slider->maximum());
    QCOMPARE(spy.count(), 1);
    QCOMPARE(panel.parameters().level.distance, 2000.0);  // the slider span of L ends at 2000 mm
    QCOMPARE(panel.spinBox(ParameterField::Distance)->value(), 2000.0);
  }

  void coreMessageIsShownInlineAndMarksTheField() {
    ParametersPanel panel;
    pickline::motion::ScurveInput in;
    in.distance = 100.0;
    in.limits.max_velocity = 0.0;
    const auto v = in.validate();
    QVERIFY(!v.ok());
    panel.setValidation(v);
    // The panel's label for F, the core's range with its unit, the value given.
    QCOMPARE(panel.validationMessage(),
             QStringLiteral("F (level max velocity) must be a finite number in [1e-06, 1e+07] mm/s, got 0"));
    QCOMPARE(panel.invalidField(), static_cast<int>(ParameterField::MaxVelocity));
    // A cell error names the cell file's pointer too.
    pickline::cell::Cell cell;
    cell.conveyor.speed = 1e-320;
    panel.setValidation(cell.validate());
    QCOMPARE(panel.validationMessage(),
             QStringLiteral("v_c (conveyor speed) must be a finite number in [0.001, 5000] mm/s, got 1e-320 "
                            "(cell file: /conveyor/speed)"));
    QCOMPARE(panel.invalidField(), static_cast<int>(ParameterField::ConveyorSpeed));
    // A free-text error is shown as the core wrote it.
    const auto freeText = pickline::Validation::invalid("/pick_window", "/pick_window: the pick area is empty");
    panel.setValidation(freeText);
    QCOMPARE(panel.validationMessage(), QString::fromStdString(freeText.message));
    QCOMPARE(panel.invalidField(), -1);
    panel.setValidation(pickline::Validation::valid());
    QVERIFY(panel.validationMessage().isEmpty());
    QCOMPARE(panel.invalidField(), -1);
  }

  void messageSitsUnderTheOffendingField() {
    ParametersPanel panel;
    panel.resize(420, 900);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    pickline::motion::ScurveInput in;
    in.distance = 100.0;
    in.start_velocity = 900.0;  // > F
    panel.setValidation(in.validate());
    QApplication::processEvents();
    auto* label = panel.findChild<QLabel*>("validationMessage");
    QVERIFY(label && label->isVisible());
    const auto yOf = [&](QWidget* w) { return w->mapTo(&panel, QPoint(0, 0)).y(); };
    QVERIFY(yOf(label) > yOf(panel.spinBox(ParameterField::StartVelocity)));
    QVERIFY(yOf(label) < yOf(panel.spinBox(ParameterField::EndVelocity)));
    // A message naming no panel field goes under the form.
    panel.setValidation(pickline::Validation::invalid("/robot/joint_max_velocity/2", "/robot/joint_max_velocity/2 must be positive"));
    QApplication::processEvents();
    QCOMPARE(panel.invalidField(), -1);
    QVERIFY(yOf(label) > yOf(panel.spinBox(ParameterField::VerticalMaxJerk)));
  }

  void coreFieldNamesMapToRowsByTable() {
    ParameterField f{};
    const std::pair<const char*, ParameterField> rows[] = {
        {"/motion/max_velocity", ParameterField::MaxVelocity},
        {"/motion/max_jerk", ParameterField::MaxJerk},
        {"/heights/up_height", ParameterField::LiftUp},
        {"/heights/down_height", ParameterField::LiftDown},
        {"/heights/arc_radius", ParameterField::ArcRadius},
        {"/heights/vertical_limits/max_jerk", ParameterField::VerticalMaxJerk},
        {"/conveyor/speed", ParameterField::ConveyorSpeed},
        {"/strategy/sample_period", ParameterField::SamplePeriod},
        {"start_velocity", ParameterField::StartVelocity},
        {"distance", ParameterField::Distance},
        {"max_acceleration", ParameterField::MaxAcceleration},
        {"effector.x", ParameterField::EffectorX},  // E is a panel field (issue 13, section 1.3)
    };
    for (const auto& [name, field] : rows) {
      QVERIFY2(pickline::widgets::fieldFromCoreName(name, &f), name);
      QCOMPARE(f, field);
    }
    // Exact names only: a joint's velocity limit is not F, and no substring matches.
    for (const char* other : {"/robot/joint_max_velocity/2", "/robot/joint_max_acceleration/0", "effector.z",
                              "/heights/lift_height", "vertical.max_jerk", "max_velocity (F)", "/conveyor/speed/x",
                              "/output/speed", ""})
      QVERIFY2(!pickline::widgets::fieldFromCoreName(other, &f), other);
  }

  void jointLimitErrorMarksNoPanelField() {
    // The regression of issue 8: an error on /robot/joint_max_velocity/2 used to highlight F.
    ParametersPanel panel;
    pickline::cell::Cell cell;
    cell.robot.joint_max_velocity[2] = -1.0;
    const auto v = cell.validate();
    QCOMPARE(QString::fromStdString(v.field), QStringLiteral("/robot/joint_max_velocity/2"));
    panel.setValidation(v);
    QCOMPARE(panel.invalidField(), -1);
    QCOMPARE(panel.validationMessage(), QString::fromStdString(v.message));
    QVERIFY(panel.validationMessage().contains(QStringLiteral("q3 max velocity (Z)")));
  }

  void typedNegativeValueReachesTheCore() {
    // A spin box with minimum 0 turns a typed "-50" into -0; the panel's boxes go below 0 so that
    // the core sees (and names) the value typed.
    ParametersPanel panel;
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    auto* spin = panel.spinBox(ParameterField::MaxVelocity);
    spin->setFocus();
    spin->selectAll();
    QTest::keyClicks(spin, QStringLiteral("-50"));
    QTest::keyClick(spin, Qt::Key_Return);
    QCOMPARE(panel.parameters().level.limits.max_velocity, -50.0);
  }

  void verticalLimitsFollowTheLevelUntilSeparated() {
    ParametersPanel panel;
    QVERIFY(!panel.spinBox(ParameterField::VerticalMaxJerk)->isEnabled());
    panel.spinBox(ParameterField::MaxJerk)->setValue(20000.0);
    QCOMPARE(panel.spinBox(ParameterField::VerticalMaxJerk)->value(), 20000.0);
    auto* box = panel.findChild<QCheckBox*>("separateVertical");
    QVERIFY(box);
    box->setChecked(true);
    QVERIFY(panel.parameters().separateVerticalLimits);
    QCOMPARE(panel.parameters().verticalLimits.max_jerk, 20000.0);
    QVERIFY(panel.spinBox(ParameterField::VerticalMaxJerk)->isEnabled());
  }

  void presetsReplaceTheValues() {
    ParametersPanel panel;
    ParameterPreset preset;
    preset.name = "T1(b)";
    preset.values.level.limits = {600.0, 2000.0, 30000.0};
    panel.setPresets({preset});
    QCOMPARE(panel.presetBox()->count(), 2);
    QSignalSpy spy(&panel, &ParametersPanel::parametersEdited);
    panel.applyPreset(0);
    QCOMPARE(spy.count(), 1);
    QCOMPARE(spy.at(0).at(3).toInt(), -1);
    QCOMPARE(panel.spinBox(ParameterField::MaxAcceleration)->value(), 2000.0);
  }
};

QTEST_MAIN(ParametersPanelTest)
#include "parameters_panel_test.moc"
