// ParametersPanel: edits are emitted with before/after, sliders drive the spin boxes, the core's
// validation message is shown as is and marks the field it names.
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
    QCOMPARE(panel.validationMessage(), QString::fromStdString(v.message));
    QCOMPARE(panel.invalidField(), static_cast<int>(ParameterField::MaxVelocity));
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
    panel.setValidation(pickline::Validation::invalid("effector.x", "effector.x must be finite"));
    QApplication::processEvents();
    QCOMPARE(panel.invalidField(), -1);
    QVERIFY(yOf(label) > yOf(panel.spinBox(ParameterField::VerticalMaxJerk)));
  }

  void cellAndDoorFieldNamesMapToRows() {
    ParameterField f{};
    QVERIFY(pickline::widgets::fieldFromCoreName("/heights/lift_height", &f));
    QCOMPARE(f, ParameterField::LiftUp);
    QVERIFY(pickline::widgets::fieldFromCoreName("/heights/lower_height", &f));
    QCOMPARE(f, ParameterField::LiftDown);
    QVERIFY(pickline::widgets::fieldFromCoreName("vertical.max_jerk", &f));
    QCOMPARE(f, ParameterField::VerticalMaxJerk);
    QVERIFY(pickline::widgets::fieldFromCoreName("conveyor_velocity", &f));
    QCOMPARE(f, ParameterField::ConveyorSpeed);
    QVERIFY(pickline::widgets::fieldFromCoreName("start_velocity (v_s)", &f));
    QCOMPARE(f, ParameterField::StartVelocity);
    QVERIFY(!pickline::widgets::fieldFromCoreName("effector.x", &f));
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
