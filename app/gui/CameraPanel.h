#pragma once
//! \file The Camera tab of the main window: a CameraView fed from a frame source (a GigE Vision
//! camera such as pickline-camera-sim, a video, an image folder, a USB camera) or an image file,
//! with detection, tracking and the calibration. Acquisition and detection run on a worker thread
//! (CameraWorker); the view only draws. Calibration: load a calibration file or run the
//! calibration dialog.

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
  void setCalibration(const std::optional<camera::Calibration>& calibration);
  [[nodiscard]] const std::optional<camera::Calibration>& calibration() const;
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
  void linkStateChanged(const QString& state);

 private:
  struct Private;
  std::unique_ptr<Private> d;
};

}  // namespace pickline::gui
