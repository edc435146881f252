#pragma once
//! \file Optional 3D view of the cell and the door path of one pick cycle, rendered by VTK into a
//! native OpenGL window filling this widget (the host of CellView3D, view3d/VtkGlHost: Debian's
//! VTK Qt module is built for Qt 5, so VTK renders through a vtkGenericOpenGLRenderWindow; see
//! shared notes qt6-vtk.md). Needs a real OpenGL platform (xcb); the `offscreen` Qt platform
//! cannot host it. QWidget::grab() does not contain the 3D picture: use grabFramebuffer().

#include "pickline/path/door_path.hpp"
#include "pickline/widgets/WorkspaceScene.h"

#include <QImage>
#include <QWidget>

#include <array>
#include <memory>

namespace pickline::widgets {

class DoorPathView3D : public QWidget {
  Q_OBJECT
 public:
  explicit DoorPathView3D(QWidget* parent = nullptr);
  ~DoorPathView3D() override;

  //! Call before the QApplication exists: OpenGL 3.2 core with depth, shared contexts.
  static void setDefaultSurfaceFormat();
  //! True when the Qt platform can host OpenGL widgets (not `offscreen` / `minimal`).
  [[nodiscard]] static bool platformSupported();

  //! The cell and prediction to show, and the door path (the pick cycle when `isPickCycle`).
  void setScene(const WorkspaceScene& scene, const path::DoorPath& path, bool isPickCycle);

  //! Points of the drawn door-path polyline and the bounds of everything drawn [mm].
  [[nodiscard]] int pathPointCount() const;
  [[nodiscard]] std::array<double, 6> sceneBounds() const;
  //! Frames rendered so far.
  [[nodiscard]] int frameCount() const;
  //! Back to the default viewpoint.
  void resetCamera();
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

 private:
  struct Private;
  std::unique_ptr<Private> d;
};

}  // namespace pickline::widgets
