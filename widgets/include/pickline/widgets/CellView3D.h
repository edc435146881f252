#pragma once
//! \file The 3D cell: the SCARA arm drawn from the cell's kinematics (base column, link 1, link 2,
//! quill, tool) and posed by its joints, conveyors I and II with the workpieces of the five kinds
//! (instanced glyphs, one per kind), the place points, the pick area on the belt, the camera's
//! field of view, the door move being executed as a tube, a floor grid and axes in mm; the live
//! robot as a translucent second arm (greyed while its link is lost). Camera presets (top, front,
//! iso); drag to orbit, Shift+drag or the middle button to pan, wheel or right drag to zoom,
//! double-click for the iso preset. VTK renders into a native OpenGL window (QOpenGLWindow) that
//! fills this widget (QWidget::createWindowContainer; docs/cell3d-and-simulation.md, frame time):
//! it needs an OpenGL platform (xcb); the `offscreen` platform cannot host it. QWidget::grab() of
//! this widget or its window does not contain the 3D picture: use grabFramebuffer().

#include <QImage>
#include <QWidget>
#include <QPointF>
#include <array>
#include <memory>
#include <optional>

#include "pickline/cell/cell.hpp"
#include "pickline/widgets/CellFrame.h"
#include "pickline/widgets/LiveRobotPose.h"

namespace pickline::widgets {

class CellView3D : public QWidget {
  Q_OBJECT
 public:
  enum class CameraPreset { Top, Front, Iso };
  Q_ENUM(CameraPreset)

  explicit CellView3D(QWidget* parent = nullptr);
  ~CellView3D() override;

  //! True when the Qt platform can host OpenGL widgets (DoorPathView3D::platformSupported()).
  [[nodiscard]] static bool platformSupported();

  //! The cell to draw (rebuilds the fixed scenery and the arms; keeps the camera unless it was
  //! never set).
  void setCell(const cell::Cell& cell);
  [[nodiscard]] const cell::Cell& cell() const;
  //! One instant: the arm's joints, the workpieces, the door move being executed.
  void setFrame(const CellFrame& frame);
  [[nodiscard]] const CellFrame& frame() const;
  //! The live robot (from the controller's feedback, as WorkspaceView::setLivePose): a translucent
  //! orange arm posed by `pose.joints`, grey and fainter while `pose.stale`, hidden unless
  //! `pose.valid`; a line top right names its state. An equal pose does not repaint.
  void setLivePose(const LiveRobotPose& pose);
  [[nodiscard]] const LiveRobotPose& livePose() const;
  //! The live arm's joints as drawn; nullopt while it is hidden.
  [[nodiscard]] std::optional<kinematics::JointVector> liveJoints() const;
  //! The line naming the live robot's state ("" while hidden).
  [[nodiscard]] QString liveText() const;

  void setCameraPreset(CameraPreset preset);
  [[nodiscard]] CameraPreset cameraPreset() const;
  void setGridVisible(bool visible);
  void setAxesVisible(bool visible);

  //! The drawn tool tip of the arm (of the live arm) [mm]: the tool part's transform applied to
  //! its tip (for tests: it must equal the forward kinematics of the joints).
  [[nodiscard]] path::Point3 drawnToolTip() const;
  [[nodiscard]] path::Point3 drawnLiveToolTip() const;
  //! The drawn joint axes at link height: base axis, elbow, wrist [mm].
  [[nodiscard]] std::array<path::Point3, 3> drawnJointAxes() const;
  //! Workpieces drawn per kind (sim::WorkpieceKind order).
  [[nodiscard]] std::array<int, sim::kWorkpieceKindCount> drawnWorkpieces() const;
  //! Points of the drawn door-move tube's centre line (0 when no move is drawn).
  [[nodiscard]] int pathPointCount() const;
  //! Camera position and focal point [mm].
  [[nodiscard]] std::array<double, 6> cameraPose() const;
  //! Where a cell point [mm] appears in the widget with the present camera [widget px, y down].
  [[nodiscard]] QPointF projectToWidget(const path::Point3& p) const;

  //! Frames rendered so far, and the time of the last one [ms] (render + blit; with
  //! setFrameTiming(true) also glFinish, so that it is the whole frame's GPU time).
  [[nodiscard]] int frameCount() const;
  //! Frames in which the fixed scenery (belts, grid, axes, background) was drawn; in the other
  //! frames its picture was reused (it is drawn again when it, the camera or the size changed).
  [[nodiscard]] int sceneryRenderCount() const;
  [[nodiscard]] double lastFrameMs() const;
  void setFrameTiming(bool finish);
  //! Renders a frame and returns it (device px, opaque); null before the view was first shown.
  [[nodiscard]] QImage grabFramebuffer();

 signals:
  void frameRendered();

 protected:
  void paintEvent(QPaintEvent* event) override;  // QWidget::update() schedules a 3D frame
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;

 private:
  struct Private;
  std::unique_ptr<Private> d;
};

}  // namespace pickline::widgets
