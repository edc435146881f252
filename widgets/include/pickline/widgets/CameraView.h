#pragma once
//! \file The camera view: a live frame (or an image file) with the vision overlays: each detection's
//! contour, kind, track id and position (mm in the belt frame with a calibration, else pixels), the
//! calibration grid (lines of constant belt x and y), frame rate and processing time. It takes core
//! structs (camera::Image, camera::Detection, camera::Calibration) and draws; it never detects.
//! The app layer feeds it from pickline_acquisition and pickline_vision.

#include "pickline/camera/calibration.hpp"
#include "pickline/camera/detection.hpp"
#include "pickline/camera/image.hpp"

#include <QPolygonF>
#include <QString>
#include <QVector>
#include <QWidget>

#include <memory>
#include <optional>
#include <vector>

namespace pickline::widgets {

class CameraView : public QWidget {
  Q_OBJECT
 public:
  //! One detection as drawn (widget coordinates), for tests and tooltips.
  struct OverlayItem {
    QString kind;                    //!< "red_square", ..., "unknown"
    std::optional<quint64> trackId;  //!< the tracker's id, if any
    bool partial{false};             //!< cut by the frame edge
    QPointF anchor;                  //!< the centroid [widget px]
    QPolygonF contour;               //!< the outline [widget px]
    QString label;                   //!< the text next to it
  };

  explicit CameraView(QWidget* parent = nullptr);
  ~CameraView() override;

  //! Shows a frame (Mono8 or RGB8; other formats show a message). Keeps the detections until the
  //! next setDetections() (the caller sends both per frame).
  void setFrame(const camera::Image& frame);
  //! Loads and shows an image file; false with `error` set when it cannot be read.
  bool openImage(const QString& path, QString* error = nullptr);
  [[nodiscard]] const camera::Image& frame() const;

  //! The detections of the frame shown; trackIds (optional) parallel to them.
  void setDetections(const std::vector<camera::Detection>& detections,
                     const std::vector<std::optional<std::uint64_t>>& trackIds = {});
  [[nodiscard]] const std::vector<camera::Detection>& detections() const;
  //! Calibration for the grid and the mm readout (nullopt: pixels only).
  void setCalibration(const std::optional<camera::Calibration>& calibration);
  [[nodiscard]] const std::optional<camera::Calibration>& calibration() const;
  //! Frame rate [1/s] and processing time per frame [ms] shown in the corner.
  void setStatistics(double frameRate, double processingMs);
  //! Grid spacing on the belt [mm] (default 10).
  void setGridSpacing(double mm);
  //! Which overlays are drawn.
  void setOverlaysVisible(bool contours, bool labels, bool grid);

  //! What is drawn, in widget coordinates.
  [[nodiscard]] QVector<OverlayItem> overlayItems() const;
  //! The grid lines drawn (widget coordinates), with the belt coordinate each one holds constant.
  struct GridLine {
    bool constantX{true};  //!< true: belt x = value; false: belt y = value
    double value{0.0};     //!< [mm]
    QPolygonF points;      //!< [widget px]
  };
  [[nodiscard]] QVector<GridLine> gridLines() const;
  //! The corner text ("30.0 fps  4.8 ms  3 workpieces").
  [[nodiscard]] QString statisticsText() const;

  //! Image pixel <-> widget coordinates (the frame is fitted into the widget, aspect kept).
  [[nodiscard]] QPointF mapFromImage(camera::PixelPoint p) const;
  [[nodiscard]] camera::PixelPoint mapToImage(QPointF widget) const;

  QSize sizeHint() const override { return {800, 640}; }
  QSize minimumSizeHint() const override { return {320, 256}; }

 signals:
  void frameChanged();
  void detectionsChanged();
  void calibrationChanged();
  //! The mouse is over this image pixel (and belt point when calibrated).
  void pixelHovered(pickline::camera::PixelPoint pixel, std::optional<pickline::camera::BeltPoint> belt);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;

 private:
  struct Private;
  std::unique_ptr<Private> d;
};

}  // namespace pickline::widgets
