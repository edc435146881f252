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

#include <algorithm>
#include <array>
#include <utility>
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
  int group;              // 0 level move, 1 door path, 2 vertical limits, 3 E and D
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
    {ParameterField::EffectorX, "E<sub>x</sub>", "E x (effector)", "x of the effector E (cell frame; drag E in the workspace too)", " mm", -1e5, 1e5, -2000, 2000, 1, 5, false, 3},
    {ParameterField::EffectorY, "E<sub>y</sub>", "E y (effector)", "y of the effector E (cell frame)", " mm", -1e5, 1e5, -2000, 2000, 1, 5, false, 3},
    {ParameterField::WorkpieceX, "D<sub>x</sub>", "D x (workpiece)", "x of the workpiece D (cell frame; drag D in the workspace too)", " mm", -1e5, 1e5, -2000, 2000, 1, 5, false, 3},
    {ParameterField::WorkpieceY, "D<sub>y</sub>", "D y (workpiece)", "y of the workpiece D (cell frame; on conveyor I)", " mm", -1e5, 1e5, -2000, 2000, 1, 5, false, 3},
}};

constexpr int kGroupCount = 4;

// A logarithmic slider spans this factor below and above the value it was centred on (when the
// value was set or the slider released): a drag over the whole slider changes the value by a
// factor of 2.25 (about 1.4 for 40 px), instead of crossing three or four decades.
constexpr double kLogSliderSpan = 1.5;

[[nodiscard]] bool isPosition(ParameterField f) {
  return f == ParameterField::EffectorX || f == ParameterField::EffectorY || f == ParameterField::WorkpieceX ||
         f == ParameterField::WorkpieceY;
}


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

// Bounds of a row's slider: linear rows their fixed span, logarithmic rows [c / 1.5, 1.5 c] about the
// centre c (kept inside [sliderMin, sliderMax]).
std::pair<double, double> sliderSpan(const RowSpec& r, double centre) {
  if (!r.logSlider) return {r.sliderMin, r.sliderMax};
  const double c = std::isfinite(centre) && centre > 0.0 ? std::clamp(centre, r.sliderMin, r.sliderMax)
                                                          : std::sqrt(r.sliderMin * r.sliderMax);
  return {std::max(r.sliderMin, c / kLogSliderSpan), std::min(r.sliderMax, c * kLogSliderSpan)};
}

int sliderPosition(const RowSpec& r, double centre, double v) {
  const auto [smin, smax] = sliderSpan(r, centre);
  double u = 0.0;
  if (r.logSlider) {
    const double lo = std::log(smin), hi = std::log(smax);
    u = v > 0.0 ? (std::log(v) - lo) / (hi - lo) : 0.0;
  } else {
    u = (v - smin) / (smax - smin);
  }
  if (!std::isfinite(u)) u = 0.0;
  return static_cast<int>(std::lround(std::clamp(u, 0.0, 1.0) * kSliderSteps));
}

double sliderValue(const RowSpec& r, double centre, int pos) {
  const auto [smin, smax] = sliderSpan(r, centre);
  const double u = static_cast<double>(pos) / kSliderSteps;
  double v = r.logSlider ? std::exp(std::log(smin) + u * (std::log(smax) - std::log(smin))) : smin + u * (smax - smin);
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
  std::array<double, kParameterFieldCount> sliderCentre{};  // logarithmic rows: the span's centre
  QComboBox* presetCombo{nullptr};
  QCheckBox* separateVertical{nullptr};
  QComboBox* pickMode{nullptr};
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
    {
      QSignalBlocker b(pickMode);
      pickMode->setCurrentIndex(pickMode->findData(static_cast<int>(current.pickMode)));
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
      if (!sliders[i]->isSliderDown()) sliderCentre[i] = v;  // a drag keeps its span
      sliders[i]->setValue(sliderPosition(row, sliderCentre[i], v));
      updateSliderTip(i);
    }
    showActivePreset();
  }

  void updateSliderTip(int i) {
    const auto& row = kRows[i];
    const auto [lo, hi] = sliderSpan(row, sliderCentre[i]);
    sliders[i]->setToolTip(row.logSlider ? QObject::tr("%1: drag between %2 and %3%4 (a third below to half above the "
                                                       "value; type any value in the box)")
                                               .arg(QObject::tr(row.tooltip))
                                               .arg(lo, 0, 'g', 4)
                                               .arg(hi, 0, 'g', 4)
                                               .arg(QString::fromUtf8(row.unit))
                                         : QObject::tr("%1 (%2 to %3%4)")
                                               .arg(QObject::tr(row.tooltip))
                                               .arg(lo)
                                               .arg(hi)
                                               .arg(QString::fromUtf8(row.unit)));
  }

  // The preset whose values are shown is selected in the combo box; "custom values" otherwise.
  void showActivePreset() {
    int active = 0;
    for (std::size_t k = 0; k < presets.size(); ++k)
      if (presets[k].values == current) {
        active = static_cast<int>(k) + 1;
        break;
      }
    QSignalBlocker b(presetCombo);
    presetCombo->setItemText(0, presets.empty() ? QObject::tr("Presets…") : QObject::tr("Preset: custom values"));
    presetCombo->setCurrentIndex(active);
  }
};

ParametersPanel::ParametersPanel(QWidget* parent) : QWidget(parent), d(std::make_unique<Private>()) {
  d->q = this;
  auto* outer = new QVBoxLayout(this);
  d->outer = outer;
  outer->setContentsMargins(6, 6, 6, 6);

  d->presetCombo = new QComboBox(this);
  d->presetCombo->setObjectName(QStringLiteral("presetCombo"));
  d->presetCombo->setToolTip(tr("Parameter sets of the paper's Table 1 (a)-(e) and Table 2 (hover an entry for "
                                "its values); the set shown is selected"));
  d->presetCombo->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  d->presetCombo->setMinimumContentsLength(24);
  d->presetCombo->addItem(tr("Presets…"));
  outer->addWidget(d->presetCombo);
  connect(d->presetCombo, qOverload<int>(&QComboBox::activated), this, [this](int index) {
    if (index > 0) applyPreset(index - 1);
    d->showActivePreset();
  });

  const std::array<QString, kGroupCount> titles{tr("Level move (S-curve)"), tr("Door path and conveyor"),
                                                tr("Vertical limits (up/down)"),
                                                tr("Effector E and workpiece D (cell frame)")};
  std::array<QGridLayout*, kGroupCount> grids{};
  for (int g = 0; g < kGroupCount; ++g) {
    auto* box = new QGroupBox(titles[g], this);
    grids[g] = new QGridLayout(box);
    grids[g]->setContentsMargins(6, 6, 6, 6);
    grids[g]->setHorizontalSpacing(6);
    grids[g]->setVerticalSpacing(2);
    grids[g]->setColumnStretch(2, 1);
    outer->addWidget(box);
  }

  std::array<int, kGroupCount> rowIndex{};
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

  // The pick mode heads the door-path group: it decides what the door path ends in.
  {
    auto* label = new QLabel(tr("Pick"), this);
    label->setToolTip(tr("How the robot picks (the cell's /strategy/pick_mode)"));
    d->pickMode = new QComboBox(this);
    d->pickMode->setObjectName(QStringLiteral("pickModeBox"));
    d->pickMode->addItem(tr("static (door path, the paper's)"), static_cast<int>(pick::PickMode::Static));
    d->pickMode->addItem(tr("tracking (meet, follow, leave)"), static_cast<int>(pick::PickMode::Tracking));
    d->pickMode->setToolTip(
        tr("static: the door path ends at rest over the predicted pick point (the paper's pick); tracking: the tool "
           "meets the workpiece at its velocity, follows it for the descent, the grip and the lift, then leaves "
           "(x, y at the level limits / √2 per axis)"));
    const int r = 2 * rowIndex[1]++;
    grids[1]->addWidget(label, r, 0);
    grids[1]->addWidget(d->pickMode, r, 1, 1, 2);
    connect(d->pickMode, qOverload<int>(&QComboBox::activated), this, [this](int index) {
      const auto mode = static_cast<pick::PickMode>(d->pickMode->itemData(index).toInt());
      if (mode == d->current.pickMode) return;
      const ParameterSet before = d->current;
      d->current.pickMode = mode;
      d->showActivePreset();
      emit parametersEdited(before, d->current,
                            tr("Pick mode = %1").arg(QString::fromLatin1(pick::to_string(mode).data(),
                                                                         static_cast<qsizetype>(pick::to_string(mode).size()))),
                            -1);
    });
  }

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
    slider->setMinimumWidth(90);
    slider->setVisible(!isPosition(row.field));  // E and D: typed here, dragged in the workspace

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
        if (!d->sliders[i]->isSliderDown()) d->sliderCentre[i] = v;
        d->sliders[i]->setValue(sliderPosition(kRows[i], d->sliderCentre[i], v));
        d->updateSliderTip(i);
      }
      d->edit(field, v);
    });
    connect(slider, &QSlider::valueChanged, this, [this, i](int pos) {
      // Moving the slider sets the spin box, whose valueChanged does the edit.
      d->spins[i]->setValue(sliderValue(kRows[i], d->sliderCentre[i], pos));
    });
    connect(slider, &QSlider::sliderReleased, this, [this, i] {
      // The next drag is about the value reached.
      d->sliderCentre[i] = d->spins[i]->value();
      QSignalBlocker b(d->sliders[i]);
      d->sliders[i]->setValue(sliderPosition(kRows[i], d->sliderCentre[i], d->spins[i]->value()));
      d->updateSliderTip(i);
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
  for (const auto& p : presets) {
    const auto& v = p.values;
    const auto& z = v.effectiveVerticalLimits();
    // The values in the list itself (short) and all of them in the tooltip.
    d->presetCombo->addItem(tr("%1 — F %2, a %3, J %4, v_c %5")
                                .arg(QString::fromStdString(p.name))
                                .arg(v.level.limits.max_velocity, 0, 'g', 6)
                                .arg(v.level.limits.max_acceleration, 0, 'g', 6)
                                .arg(v.level.limits.max_jerk, 0, 'g', 6)
                                .arg(v.conveyorSpeed, 0, 'g', 6));
    d->presetCombo->setItemData(
        d->presetCombo->count() - 1,
        tr("<b>%1</b><br>F = %2 mm/s, a_max = %3 mm/s², J_max = %4 mm/s³<br>up/down: F_z = %5 mm/s, a_z,max = %6 "
           "mm/s², J_z,max = %7 mm/s³<br>v_c = %8 mm/s, L_up = %9 mm, L_down = %10 mm, r = %11 mm")
            .arg(QString::fromStdString(p.name).toHtmlEscaped())
            .arg(v.level.limits.max_velocity, 0, 'g', 6)
            .arg(v.level.limits.max_acceleration, 0, 'g', 6)
            .arg(v.level.limits.max_jerk, 0, 'g', 6)
            .arg(z.max_velocity, 0, 'g', 6)
            .arg(z.max_acceleration, 0, 'g', 6)
            .arg(z.max_jerk, 0, 'g', 6)
            .arg(v.conveyorSpeed, 0, 'g', 6)
            .arg(v.upHeight, 0, 'g', 6)
            .arg(v.downHeight, 0, 'g', 6)
            .arg(v.arcRadius, 0, 'g', 6),
        Qt::ToolTipRole);
  }
  d->presetCombo->setEnabled(!presets.empty());
  d->showActivePreset();
}

int ParametersPanel::activePreset() const {
  return d->presetCombo->currentIndex() - 1;
}

const std::vector<ParameterPreset>& ParametersPanel::presets() const { return d->presets; }

void ParametersPanel::applyPreset(int index) {
  if (index < 0 || index >= static_cast<int>(d->presets.size())) return;
  const ParameterSet before = d->current;
  d->current = d->presets[index].values;
  d->showValues();  // selects the preset in the combo box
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
QComboBox* ParametersPanel::pickModeBox() const { return d->pickMode; }

}  // namespace pickline::widgets
