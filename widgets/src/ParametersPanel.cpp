#include "pickline/widgets/ParametersPanel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QScrollArea>
#include <QSignalBlocker>
#include <QSlider>
#include <QVBoxLayout>

#include <array>
#include <cmath>

namespace pickline::widgets {

namespace {

struct RowSpec {
  ParameterField field;
  const char* symbol;     // shown as the label (rich text)
  const char* label;      // plain name in messages, as the core's field table names it
  const char* tooltip;    // long name
  const char* unit;       // spin-box suffix
  double spinMin;         // the spin box lets the user go past the core's range: the core says why
  double spinMax;
  double sliderMin;       // slider span (log or linear)
  double sliderMax;
  int decimals;
  double step;
  bool logSlider;
  int group;              // 0 level move, 1 door path, 2 vertical limits
};

// Spin-box ranges are deliberately wider than the core accepts (F = 0, v_s > F, negative values,
// ...): the core's validate() is the one authority and its message is shown under the form. A
// minimum of 0 would turn a typed "-50" into -0 and hide the value given.
constexpr std::array<RowSpec, kParameterFieldCount> kRows{{
    {ParameterField::MaxVelocity, "F", "F (level max velocity)", "Command (cruise) velocity of the level move", " mm/s", -1e5, 1e5, 10, 3000, 1, 10, true, 0},
    {ParameterField::MaxAcceleration, "a<sub>max</sub>", "a_max (level max acceleration)", "Acceleration limit of the level move", " mm/s²", -1e8, 1e8, 50, 50000, 0, 100, true, 0},
    {ParameterField::MaxJerk, "J<sub>max</sub>", "J_max (level max jerk)", "Jerk limit of the level move", " mm/s³", -1e10, 1e10, 500, 2e6, 0, 1000, true, 0},
    {ParameterField::StartVelocity, "v<sub>s</sub>", "v_s (start velocity)", "Start velocity of the level move (0 to F)", " mm/s", -1e5, 1e5, 0, 3000, 1, 10, false, 0},
    {ParameterField::EndVelocity, "v<sub>e</sub>", "v_e (end velocity)", "End velocity of the level move (0 to F)", " mm/s", -1e5, 1e5, 0, 3000, 1, 10, false, 0},
    {ParameterField::Distance, "L", "L (level move distance)", "Distance of the level move", " mm", -1e6, 1e6, 0, 2000, 1, 10, false, 0},
    {ParameterField::ConveyorSpeed, "v<sub>c</sub>", "v_c (conveyor speed)", "Conveyor (belt) speed along its direction of travel", " mm/s", -1e5, 1e5, 0, 1000, 1, 10, false, 1},
    {ParameterField::LiftUp, "L<sub>up</sub>", "L_up (up height)", "Height of the lift after the grip (place move)", " mm", -1e4, 1e4, 0, 300, 1, 5, false, 1},
    {ParameterField::LiftDown, "L<sub>down</sub>", "L_down (down height)", "Height of the descent onto the workpiece (pick move)", " mm", -1e4, 1e4, 0, 300, 1, 5, false, 1},
    {ParameterField::ArcRadius, "r", "r (corner arc radius)", "Corner arc radius of the door path (0: sharp corners)", " mm", -1e4, 1e4, 0, 100, 1, 1, false, 1},
    {ParameterField::SamplePeriod, "T<sub>s</sub>", "T_s (sample period)", "Sampling period of the plots, the CSV export and the joint checks", " s", -10, 10, 0.0001, 0.05, 4, 0.0005, true, 1},
    {ParameterField::VerticalMaxVelocity, "F<sub>z</sub>", "F_z (vertical max velocity)", "Velocity limit of the up/down moves", " mm/s", -1e5, 1e5, 10, 3000, 1, 10, true, 2},
    {ParameterField::VerticalMaxAcceleration, "a<sub>z,max</sub>", "a_z,max (vertical max acceleration)", "Acceleration limit of the up/down moves", " mm/s²", -1e8, 1e8, 50, 50000, 0, 100, true, 2},
    {ParameterField::VerticalMaxJerk, "J<sub>z,max</sub>", "J_z,max (vertical max jerk)", "Jerk limit of the up/down moves", " mm/s³", -1e10, 1e10, 500, 2e6, 0, 1000, true, 2},
}};

// The message under the form: the field as the panel labels it, with the core's rule (range and
// unit) and the value given. Errors without a rule (free text) show the core's message.
QString panelMessage(const Validation& v, int row) {
  if (row < 0 || v.rule.empty()) return QString::fromStdString(v.message);
  QString text = QStringLiteral("%1 must be %2").arg(QString::fromUtf8(kRows[row].label), QString::fromStdString(v.rule));
  if (!v.value.empty()) text += QStringLiteral(", got %1").arg(QString::fromStdString(v.value));
  if (!v.field.empty() && v.field.front() == '/') text += QStringLiteral(" (cell file: %1)").arg(QString::fromStdString(v.field));
  return text;
}

constexpr int kSliderSteps = 1000;

int sliderPosition(const RowSpec& r, double v) {
  double u = 0.0;
  if (r.logSlider) {
    const double lo = std::log(r.sliderMin), hi = std::log(r.sliderMax);
    u = v > 0.0 ? (std::log(v) - lo) / (hi - lo) : 0.0;
  } else {
    u = (v - r.sliderMin) / (r.sliderMax - r.sliderMin);
  }
  if (!std::isfinite(u)) u = 0.0;
  return static_cast<int>(std::lround(std::clamp(u, 0.0, 1.0) * kSliderSteps));
}

double sliderValue(const RowSpec& r, int pos) {
  const double u = static_cast<double>(pos) / kSliderSteps;
  double v = r.logSlider ? std::exp(std::log(r.sliderMin) + u * (std::log(r.sliderMax) - std::log(r.sliderMin)))
                         : r.sliderMin + u * (r.sliderMax - r.sliderMin);
  // Round to what the spin box shows, so that the value the user sees is the value planned.
  const double scale = std::pow(10.0, r.decimals);
  return std::round(v * scale) / scale;
}

}  // namespace

struct ParametersPanel::Private {
  ParametersPanel* q{nullptr};
  ParameterSet current;
  std::vector<ParameterPreset> presets;
  std::array<QDoubleSpinBox*, kParameterFieldCount> spins{};
  std::array<QSlider*, kParameterFieldCount> sliders{};
  std::array<QLabel*, kParameterFieldCount> labels{};
  QComboBox* presetCombo{nullptr};
  QCheckBox* separateVertical{nullptr};
  QLabel* message{nullptr};
  QVBoxLayout* outer{nullptr};
  std::array<QGridLayout*, kParameterFieldCount> grids{};
  std::array<int, kParameterFieldCount> gridRows{};
  QLayout* messageHome{nullptr};  // where the message label is now

  // The message goes right under the offending field, or under the form if it names none.
  void placeMessage(int field) {
    if (messageHome) messageHome->removeWidget(message);
    if (field >= 0) {
      grids[field]->addWidget(message, gridRows[field] + 1, 0, 1, 3);
      messageHome = grids[field];
    } else {
      outer->insertWidget(outer->count() - 1, message);
      messageHome = outer;
    }
  }
  int invalid{-1};

  void edit(ParameterField field, double value) {
    ParameterSet after = current;
    setFieldValue(after, field, value);
    if (after == current) return;
    const ParameterSet before = current;
    current = after;
    if (!current.separateVerticalLimits) showValues();  // the disabled vertical rows mirror F, a_max, J_max
    const auto& row = kRows[static_cast<int>(field)];
    QString symbol = QString::fromLatin1(row.symbol);
    symbol.remove(QStringLiteral("<sub>")).remove(QStringLiteral("</sub>"));
    emit q->parametersEdited(before, after,
                             QStringLiteral("Set %1 = %2%3").arg(symbol).arg(value, 0, 'g', 6).arg(QString::fromUtf8(row.unit)),
                             static_cast<int>(field));
  }

  [[nodiscard]] static bool isVertical(ParameterField f) {
    return f == ParameterField::VerticalMaxVelocity || f == ParameterField::VerticalMaxAcceleration ||
           f == ParameterField::VerticalMaxJerk;
  }

  void showValues() {
    {
      QSignalBlocker b(separateVertical);
      separateVertical->setChecked(current.separateVerticalLimits);
    }
    for (const auto& row : kRows) {
      const int i = static_cast<int>(row.field);
      // Shared vertical limits show (disabled) the level values they follow.
      ParameterField shown = row.field;
      if (isVertical(row.field) && !current.separateVerticalLimits) {
        shown = row.field == ParameterField::VerticalMaxVelocity       ? ParameterField::MaxVelocity
                : row.field == ParameterField::VerticalMaxAcceleration ? ParameterField::MaxAcceleration
                                                                       : ParameterField::MaxJerk;
      }
      spins[i]->setEnabled(!isVertical(row.field) || current.separateVerticalLimits);
      sliders[i]->setEnabled(spins[i]->isEnabled());
      const double v = fieldValue(current, shown);
      QSignalBlocker b1(spins[i]);
      QSignalBlocker b2(sliders[i]);
      spins[i]->setValue(v);
      sliders[i]->setValue(sliderPosition(row, v));
    }
  }
};

ParametersPanel::ParametersPanel(QWidget* parent) : QWidget(parent), d(std::make_unique<Private>()) {
  d->q = this;
  auto* outer = new QVBoxLayout(this);
  d->outer = outer;
  outer->setContentsMargins(6, 6, 6, 6);

  d->presetCombo = new QComboBox(this);
  d->presetCombo->setObjectName(QStringLiteral("presetCombo"));
  d->presetCombo->setToolTip(tr("Parameter sets of the paper's Table 1 (a)-(e) and Table 2"));
  d->presetCombo->addItem(tr("Presets…"));
  outer->addWidget(d->presetCombo);
  connect(d->presetCombo, qOverload<int>(&QComboBox::activated), this, [this](int index) {
    if (index > 0) applyPreset(index - 1);
    QSignalBlocker b(d->presetCombo);
    d->presetCombo->setCurrentIndex(0);
  });

  const std::array<QString, 3> titles{tr("Level move (S-curve)"), tr("Door path and conveyor"),
                                      tr("Vertical limits (up/down)")};
  std::array<QGridLayout*, 3> grids{};
  for (int g = 0; g < 3; ++g) {
    auto* box = new QGroupBox(titles[g], this);
    grids[g] = new QGridLayout(box);
    grids[g]->setContentsMargins(6, 6, 6, 6);
    grids[g]->setHorizontalSpacing(6);
    grids[g]->setVerticalSpacing(2);
    grids[g]->setColumnStretch(2, 1);
    outer->addWidget(box);
  }

  std::array<int, 3> rowIndex{};
  d->separateVertical = new QCheckBox(tr("Separate from the level limits"), this);
  d->separateVertical->setObjectName(QStringLiteral("separateVertical"));
  d->separateVertical->setToolTip(tr("Unchecked: the up and down moves use F, a_max and J_max of the level move"));
  grids[2]->addWidget(d->separateVertical, 2 * rowIndex[2]++, 0, 1, 3);
  connect(d->separateVertical, &QCheckBox::toggled, this, [this](bool on) {
    ParameterSet after = d->current;
    after.separateVerticalLimits = on;
    if (on && !d->current.separateVerticalLimits) after.verticalLimits = d->current.level.limits;
    const ParameterSet before = d->current;
    d->current = after;
    d->showValues();
    emit parametersEdited(before, after, on ? tr("Separate vertical limits") : tr("Vertical limits = level limits"), -1);
  });

  for (const auto& row : kRows) {
    const int i = static_cast<int>(row.field);
    auto* grid = grids[row.group];
    const int r = 2 * rowIndex[row.group]++;  // the row below is for this field's message

    auto* label = new QLabel(QString::fromLatin1(row.symbol), this);
    label->setTextFormat(Qt::RichText);
    label->setToolTip(tr(row.tooltip));
    label->setMinimumWidth(44);

    auto* spin = new QDoubleSpinBox(this);
    spin->setObjectName(QStringLiteral("spin_%1").arg(i));
    spin->setRange(row.spinMin, row.spinMax);
    spin->setDecimals(row.decimals);
    spin->setSingleStep(row.step);
    spin->setSuffix(QString::fromUtf8(row.unit));
    spin->setKeyboardTracking(false);
    spin->setToolTip(tr(row.tooltip));
    spin->setAlignment(Qt::AlignRight);
    // One width for every spin box, so that the three groups line up.
    spin->setFixedWidth(spin->fontMetrics().horizontalAdvance(QStringLiteral("0000000.0000 mm/s³")) + 24);

    auto* slider = new QSlider(Qt::Horizontal, this);
    slider->setObjectName(QStringLiteral("slider_%1").arg(i));
    slider->setRange(0, kSliderSteps);
    slider->setToolTip(tr("%1 (%2 to %3%4%5)")
                           .arg(tr(row.tooltip))
                           .arg(row.sliderMin)
                           .arg(row.sliderMax)
                           .arg(QString::fromUtf8(row.unit))
                           .arg(row.logSlider ? tr(", logarithmic") : QString()));
    slider->setMinimumWidth(90);

    grid->addWidget(label, r, 0);
    grid->addWidget(spin, r, 1);
    grid->addWidget(slider, r, 2);
    d->grids[i] = grid;
    d->gridRows[i] = r;
    d->spins[i] = spin;
    d->sliders[i] = slider;
    d->labels[i] = label;

    const ParameterField field = row.field;
    connect(spin, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this, field, i](double v) {
      {
        QSignalBlocker b(d->sliders[i]);
        d->sliders[i]->setValue(sliderPosition(kRows[i], v));
      }
      d->edit(field, v);
    });
    connect(slider, &QSlider::valueChanged, this, [this, i](int pos) {
      // Moving the slider sets the spin box, whose valueChanged does the edit.
      d->spins[i]->setValue(sliderValue(kRows[i], pos));
    });
  }

  d->message = new QLabel(this);
  d->message->setObjectName(QStringLiteral("validationMessage"));
  d->message->setWordWrap(true);
  d->message->setTextInteractionFlags(Qt::TextSelectableByMouse);
  d->message->setStyleSheet(QStringLiteral(
      "QLabel { color: #a40000; background: #fde8e8; border: 1px solid #e0a0a0; border-radius: 3px; padding: 4px; }"));
  d->message->hide();
  outer->addStretch(1);
  d->placeMessage(-1);

  d->showValues();
}

ParametersPanel::~ParametersPanel() = default;

void ParametersPanel::setParameters(const ParameterSet& set) {
  d->current = set;
  d->showValues();
}

ParameterSet ParametersPanel::parameters() const { return d->current; }

void ParametersPanel::setPresets(const std::vector<ParameterPreset>& presets) {
  d->presets = presets;
  QSignalBlocker b(d->presetCombo);
  d->presetCombo->clear();
  d->presetCombo->addItem(tr("Presets…"));
  for (const auto& p : presets) d->presetCombo->addItem(QString::fromStdString(p.name));
  d->presetCombo->setEnabled(!presets.empty());
}

const std::vector<ParameterPreset>& ParametersPanel::presets() const { return d->presets; }

void ParametersPanel::applyPreset(int index) {
  if (index < 0 || index >= static_cast<int>(d->presets.size())) return;
  const ParameterSet before = d->current;
  d->current = d->presets[index].values;
  d->showValues();
  if (before != d->current)
    emit parametersEdited(before, d->current,
                          tr("Preset %1").arg(QString::fromStdString(d->presets[index].name)), -1);
}

void ParametersPanel::setValidation(const Validation& validation) {
  if (d->invalid >= 0) {
    d->spins[d->invalid]->setStyleSheet(QString());
    d->spins[d->invalid]->setToolTip(tr(kRows[d->invalid].tooltip));
    d->labels[d->invalid]->setStyleSheet(QString());
    d->invalid = -1;
  }
  if (validation.ok()) {
    d->message->clear();
    d->message->hide();
    return;
  }
  ParameterField field{};
  const bool onPanel = fieldFromCoreName(validation.field, &field);
  d->message->setText(panelMessage(validation, onPanel ? static_cast<int>(field) : -1));
  if (onPanel) {
    if (Private::isVertical(field) && !d->current.separateVerticalLimits)
      field = field == ParameterField::VerticalMaxVelocity       ? ParameterField::MaxVelocity
              : field == ParameterField::VerticalMaxAcceleration ? ParameterField::MaxAcceleration
                                                                 : ParameterField::MaxJerk;
    d->invalid = static_cast<int>(field);
    d->spins[d->invalid]->setStyleSheet(QStringLiteral("QDoubleSpinBox { background: #fde8e8; color: #a40000; }"));
    d->labels[d->invalid]->setStyleSheet(QStringLiteral("color: #a40000; font-weight: bold;"));
    d->spins[d->invalid]->setToolTip(d->message->text());
  }
  d->placeMessage(d->invalid);
  d->message->show();
}

QString ParametersPanel::validationMessage() const { return d->message->isHidden() ? QString() : d->message->text(); }

int ParametersPanel::invalidField() const { return d->invalid; }

QDoubleSpinBox* ParametersPanel::spinBox(ParameterField field) const { return d->spins[static_cast<int>(field)]; }
QSlider* ParametersPanel::slider(ParameterField field) const { return d->sliders[static_cast<int>(field)]; }
QComboBox* ParametersPanel::presetBox() const { return d->presetCombo; }

}  // namespace pickline::widgets
