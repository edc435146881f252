#pragma once
//! \file The parameters panel: spin boxes with units and sliders for every ParameterSet field,
//! the pick mode, presets, and the core's validation message shown inline.

#include "pickline/common/validation.hpp"
#include "pickline/widgets/ParameterSet.h"

#include <QWidget>

#include <memory>
#include <vector>

class QDoubleSpinBox;
class QSlider;
class QComboBox;

namespace pickline::widgets {

class ParametersPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ParametersPanel(QWidget* parent = nullptr);
  ~ParametersPanel() override;

  //! Shows `set` without emitting parametersEdited.
  void setParameters(const ParameterSet& set);
  [[nodiscard]] ParameterSet parameters() const;

  //! Replaces the preset list (the first entry of the combo box is "Presets...").
  void setPresets(const std::vector<ParameterPreset>& presets);
  [[nodiscard]] const std::vector<ParameterPreset>& presets() const;
  //! Applies preset `index` as if the user chose it (emits parametersEdited).
  void applyPreset(int index);
  //! The preset whose values are shown (selected in the combo box), or -1 for custom values.
  [[nodiscard]] int activePreset() const;

  //! Shows the core's message inline and marks the offending field; ok() clears it.
  void setValidation(const Validation& validation);
  [[nodiscard]] QString validationMessage() const;
  //! The field marked invalid, or -1 when none is (or the message names no panel field).
  [[nodiscard]] int invalidField() const;

  //! The editors of one field (for tests and keyboard focus).
  [[nodiscard]] QDoubleSpinBox* spinBox(ParameterField field) const;
  [[nodiscard]] QSlider* slider(ParameterField field) const;
  [[nodiscard]] QComboBox* presetBox() const;
  //! The pick mode (static / tracking; item data = int(pick::PickMode)). Choosing an entry emits
  //! parametersEdited with mergeKey -1 ("Pick mode = tracking").
  [[nodiscard]] QComboBox* pickModeBox() const;

 signals:
  //! The user changed the parameters. mergeKey is the ParameterField edited (so that a slider
  //! drag becomes one undo step) or -1 for a preset; description is for the undo history.
  void parametersEdited(const pickline::widgets::ParameterSet& before,
                        const pickline::widgets::ParameterSet& after, const QString& description,
                        int mergeKey);

 private:
  struct Private;
  std::unique_ptr<Private> d;
};

}  // namespace pickline::widgets
