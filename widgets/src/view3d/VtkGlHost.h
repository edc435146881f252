#pragma once
// Internal to pickline_widgets: VTK rendered into a Qt 6 QOpenGLWidget (Debian's VTK Qt module is
// Qt 5: never link it). The host owns a vtkGenericOpenGLRenderWindow without a context of its
// own, one renderer and an interactor, and implements the widget's GL hooks and mouse forwarding
// with the pitfalls of shared/notes/qt6-vtk.md handled: the stored surface for MakeCurrent,
// IsCurrent by comparing contexts, finalize before the context goes, alpha forced to 1.
#include <memory>

class QMouseEvent;
class QOpenGLWidget;
class QWheelEvent;
class vtkGenericOpenGLRenderWindow;
class vtkGenericRenderWindowInteractor;
class vtkRenderer;

namespace pickline::widgets::view3d {

class VtkGlHost {
 public:
  explicit VtkGlHost(QOpenGLWidget* widget);
  ~VtkGlHost();
  VtkGlHost(const VtkGlHost&) = delete;
  VtkGlHost& operator=(const VtkGlHost&) = delete;

  [[nodiscard]] vtkRenderer* renderer() const;
  [[nodiscard]] vtkGenericOpenGLRenderWindow* window() const;
  [[nodiscard]] vtkGenericRenderWindowInteractor* interactor() const;

  //! Call from the widget's destructor (before its members go): releases VTK's GL resources.
  void shutdown();
  void initializeGL();
  void resizeGL(int w, int h);
  //! Renders and blits into the widget's framebuffer; false when GL is not initialised yet.
  //! With `finish`, waits for the GPU (glFinish), so that a timer around it measures the frame.
  bool paintGL(bool finish = false);

  void mousePress(QMouseEvent* e);
  void mouseRelease(QMouseEvent* e);
  void mouseMove(QMouseEvent* e);
  void wheel(QWheelEvent* e);

 private:
  struct Private;
  std::unique_ptr<Private> d;
};

}  // namespace pickline::widgets::view3d
