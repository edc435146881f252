#include "CalibrationCommand.h"

#include "WorkbenchModel.h"

namespace pickline::gui {

CalibrationCommand::CalibrationCommand(WorkbenchModel* model, std::optional<camera::Calibration> before,
                                       std::optional<camera::Calibration> after, const QString& text)
    : m_model(model), m_before(std::move(before)), m_after(std::move(after)) {
  setText(text);
}

// The cell's camera model does not change with any other edit (it is fixed: camera_model_for), so
// a calibration the cell accepted once is accepted again on undo/redo.
void CalibrationCommand::undo() { (void)m_model->setCameraCalibration(m_before); }
void CalibrationCommand::redo() { (void)m_model->setCameraCalibration(m_after); }

}  // namespace pickline::gui
