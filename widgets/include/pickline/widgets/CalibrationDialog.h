#pragma once
//! \file The calibration dialog: checkerboard images (the first is the reference view lying on the
//! belt), the pattern (inner corners, square size), the board's pose on the belt; runs the
//! calibration (pickline_vision), shows the reprojection RMS or the error naming the image, previews
//! the reference view with the found corners, and saves the calibration file.

#include "pickline/camera/calibration.hpp"

#include <QDialog>
#include <QStringList>

#include <memory>
#include <optional>

namespace pickline::widgets {

class CameraView;

class CalibrationDialog : public QDialog {
  Q_OBJECT
 public:
  explicit CalibrationDialog(QWidget* parent = nullptr);
  ~CalibrationDialog() override;

  void setImages(const QStringList& paths);
  [[nodiscard]] QStringList images() const;
  //! Inner corners and square size [mm].
  void setPattern(int cols, int rows, double squareMm);
  //! The reference board's pose on the belt: origin [mm] and x direction [deg].
  void setBoardPose(double xMm, double yMm, double angleDeg);

  //! Runs the calibration with the current inputs; false with errorText() set on failure.
  bool runCalibration();
  [[nodiscard]] const std::optional<camera::Calibration>& calibration() const;
  [[nodiscard]] QString resultText() const;
  [[nodiscard]] QString errorText() const;
  //! Writes the calibration file; false with errorText() set on failure.
  bool saveCalibration(const QString& path);
  [[nodiscard]] CameraView* preview() const;

 signals:
  //! The user accepted the dialog with a valid calibration.
  void calibrationAccepted(const pickline::camera::Calibration& calibration);

 private:
  struct Private;
  std::unique_ptr<Private> d;
};

}  // namespace pickline::widgets
