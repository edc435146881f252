#pragma once
//! \file The 2D top-down workspace view: robot base, workspace annulus, conveyors I and II, pick
//! window, camera area, effector E with the circles R2 and R3, workpiece D and its path, the
//! critical points and intervals by part, and the predicted pick point of every method (the
//! selected one solid, the others ghosted). E and D can be dragged; the view emits the new
//! positions and the app layer answers with a new scene. Zoom (wheel), pan (drag the background),
//! fit (double-click), legend, scale bar in mm, tooltips. Painted as a stack of layers
//! (widgets/src/workspace/) through a WorkspaceViewport.

#include "pickline/widgets/CellFrame.h"
#include "pickline/widgets/WorkspaceScene.h"
#include "pickline/widgets/WorkspaceViewport.h"

#include <QList>
#include <QPair>
#include <QRectF>
#include <QWidget>

#include <memory>
#include <optional>

namespace pickline::widgets {

class WorkspaceView : public QWidget {
  Q_OBJECT
 public:
  explicit WorkspaceView(QWidget* parent = nullptr);
  ~WorkspaceView() override;

  void setScene(const WorkspaceScene& scene);
  [[nodiscard]] const WorkspaceScene& scene() const;
  //! The live arm drawn over the scene (cell frame); kept by setScene(). Repaints only when it changed.
  void setLivePose(const LiveRobotPose& pose);
  [[nodiscard]] const LiveRobotPose& livePose() const;

  //! World [mm] <-> widget pixel mapping of the current zoom and pan.
  [[nodiscard]] QPointF mapFromWorld(pick::Point2 p) const;
  [[nodiscard]] pick::Point2 mapToWorld(QPointF pixel) const;
  //! Pixels per mm.
  [[nodiscard]] double scale() const;
  //! The current world <-> pixel mapping.
  [[nodiscard]] const WorkspaceViewport& viewport() const;
  //! Fits the cell into the view.
  void fitToCell();
  //! Zooms by `factor` (> 1 zooms in) about a pixel.
  void zoomAt(QPointF pixel, double factor);

  //! The prediction of the selected method, or nullptr if there is none.
  [[nodiscard]] const pick::PredictionResult* selectedPrediction() const;
  //! The labels of the last paint with the rectangles they were drawn in [px] (after the
  //! collision-free layout).
  [[nodiscard]] QList<QPair<QString, QRectF>> labelRects() const;
  //! How often the static layers (all but the live pose) were painted into the view's cache; a
  //! frame with only a new live pose does not repaint them.
  [[nodiscard]] quint64 staticPaintCount() const;

  //! Text of the tooltip at a pixel (empty if nothing is there).
  [[nodiscard]] QString toolTipAt(QPointF pixel) const;

  //! A playback instant drawn over the scene (the arm from its joints and the scene's robot, the
  //! workpieces, the caption); nullopt hides it. Kept across setScene().
  void setPlaybackFrame(const std::optional<CellFrame>& frame);
  [[nodiscard]] const std::optional<CellFrame>& playbackFrame() const;

  QSize sizeHint() const override { return {900, 640}; }
  QSize minimumSizeHint() const override { return {320, 240}; }

 signals:
  //! The user dragged E or D (emitted continuously while dragging) [mm].
  void effectorMoved(pickline::pick::Point2 position);
  void workpieceMoved(pickline::pick::Point2 position);
  //! A drag of E or D ended.
  void dragFinished();
  //! The mouse is over this world point [mm] (for a coordinate readout).
  void cursorMoved(pickline::pick::Point2 position);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  bool event(QEvent* event) override;

 private:
  struct Private;
  std::unique_ptr<Private> d;
};

}  // namespace pickline::widgets
