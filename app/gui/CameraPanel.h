#pragma once
//! \file The Camera tab of the main window: a CameraView fed from a frame source (a GigE Vision
//! camera such as pickline-camera-sim, a video, an image folder, a USB camera) or an image file,
//! with detection, tracking and the calibration. Acquisition and detection run on a worker thread
//! (CameraWorker); the view only draws. Calibration: load a calibration file or run the
//! calibration dialog; "Apply to cell" asks the window to put the shown calibration into the
//! document's cell (/camera/calibration). The panel tells the shown calibration apart from the
//! cell's: "the cell's" or "not applied to the cell".

#include "pickline/camera/calibration.hpp"
#include "pickline/camera/detection.hpp"
#include "pickline/camera/image.hpp"

#include <QString>
#include <QWidget>

#include <memory>
#include <optional>
#include <vector>

class QLineEdit;
class QLabel;
class QPushButton;

namespace pickline::widgets {
class CameraView;
}

namespace pickline::gui {

//! One processed frame, from the worker to the GUI thread.
struct CameraFrameResult {
  camera::Image image;                                  //!< the frame
  std::vector<camera::Detection> detections;            //!< its detections
  std::vector<std::optional<std::uint64_t>> trackIds;   //!< per detection: the track (nullopt: not tracked)
  std::uint64_t frameId{0};                             //!< the camera's frame id
  double processingMs{0.0};                             //!< detection + tracking [ms]
  double frameRate{0.0};                                //!< from the camera timestamps [1/s]
  QString error;                                        //!< a frame that could not be used (format, size)
};

class CameraPanel : public QWidget {
  Q_OBJECT
 public:
  explicit CameraPanel(QWidget* parent = nullptr);
  ~CameraPanel() override;

  [[nodiscard]] widgets::CameraView* view() const;

  //! Shows an image file with its detections (with the calibration when it has the image's size);
  //! false with `error` set when the file cannot be read or detection fails.
  bool openImage(const QString& path, QString* error = nullptr);
  //! Loads a calibration file (`pickline-cli calibrate --out`); false with `error` on failure.
  bool loadCalibration(const QString& path, QString* error = nullptr);
  //! The calibration shown and used for detection (not the cell's until applied).
  void setCalibration(const std::optional<camera::Calibration>& calibration);
  [[nodiscard]] const std::optional<camera::Calibration>& calibration() const;

  //! The document cell's calibration (/camera/calibration), from the window. A calibration is
  //! shown when the cell gets one; when the cell loses it, an edit (`edited`: Undo of "Apply")
  //! keeps the shown one, now marked as not applied, and a new document (File New, Open) stops
  //! showing the old cell's calibration (one loaded or made here and never applied stays).
  void setCellCalibration(const std::optional<camera::Calibration>& calibration, bool edited);
  [[nodiscard]] const std::optional<camera::Calibration>& cellCalibration() const;
  //! How the shown calibration relates to the cell's.
  enum class CalibrationState {
    None,        //!< no calibration shown (positions in px)
    Cell,        //!< the shown calibration is the cell's
    NotApplied,  //!< a calibration is shown that the cell does not hold
  };
  [[nodiscard]] CalibrationState calibrationState() const;
  //! The line that says it ("Calibration: the cell's (1280 x 1024 px, RMS 0.050 px)").
  [[nodiscard]] QString calibrationStateText() const;
  //! The "Apply to cell" button (enabled in state NotApplied).
  [[nodiscard]] QPushButton* applyButton() const;
  //! Shows why the window refused to apply the calibration (until the state changes).
  void showApplyError(const QString& message);
  //! Belt speed of the tracker's encoder model when no encoder link is connected [mm/s].
  void setBeltSpeed(double mmPerS);

  //! Opens the source ("gige:127.0.0.1", "file:belt.avi", "dir:frames", "usb:0") on the worker
  //! thread; false with `error` when the spec is invalid or the source cannot be opened.
  bool startSource(const QString& spec, QString* error = nullptr);
  void stopSource();
  [[nodiscard]] bool isRunning() const;
  //! Frames shown since startSource().
  [[nodiscard]] quint64 framesShown() const;
  //! "streaming", "lost", ... of the running source (or "disconnected").
  [[nodiscard]] QString linkState() const;
  //! The last message shown under the view (errors included).
  [[nodiscard]] QString statusText() const;

 signals:
  void frameShown();
  //! The user asked to put the shown calibration into the document's cell ("Apply to cell").
  void applyToCellRequested(const pickline::camera::Calibration& calibration);
  void linkStateChanged(const QString& state);

 private:
  struct Private;
  std::unique_ptr<Private> d;
};

}  // namespace pickline::gui
