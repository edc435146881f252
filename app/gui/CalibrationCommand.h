#pragma once
//! \file Undo/redo of the cell's camera calibration (/camera/calibration): "Apply calibration to
//! the cell" is one document edit like a parameter edit (it marks the document modified, File >
//! Save writes it, Undo takes it back). Never merges.

#include "pickline/camera/calibration.hpp"

#include <QUndoCommand>

#include <optional>

namespace pickline::gui {

class WorkbenchModel;

class CalibrationCommand : public QUndoCommand {
 public:
  //! `before` and `after` are the cell's calibration before and after the edit; both must have
  //! been accepted by the model's cell (the window checks `after` before it pushes the command).
  CalibrationCommand(WorkbenchModel* model, std::optional<camera::Calibration> before,
                     std::optional<camera::Calibration> after, const QString& text);

  void undo() override;
  void redo() override;

 private:
  WorkbenchModel* m_model;
  std::optional<camera::Calibration> m_before;
  std::optional<camera::Calibration> m_after;
};

}  // namespace pickline::gui
