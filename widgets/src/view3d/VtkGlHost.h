#pragma once
// Internal to pickline_widgets: VTK rendered by a Qt 6 QOpenGLWindow that fills a QWidget through
// QWidget::createWindowContainer (Debian's VTK Qt module is Qt 5: never link it). The one host of
// both 3D views (CellView3D, DoorPathView3D).
//
// Why a window and not a QOpenGLWidget: one QOpenGLWidget anywhere in a top-level window makes
// Qt 6 compose that whole window through OpenGL for every frame (the widget's FBO drawn as a
// texture next to the uploaded backing store, then a swap of the whole window), which costs
// ~26 ms per frame of Mesa's software rasterizer under Xvfb for a 1500 x 950 window. A native GL
// window swaps only its own area and the rest of the window stays raster-only.
//
// The host owns a vtkGenericOpenGLRenderWindow without a context of its own, two renderers (layer
// 0 and layer 1 over it, one camera; with static caching the picture of layer 0 is reused between
// frames) and an interactor. VTK renders into its render framebuffer; each frame is blitted (nearest, same size)
// into the GL window's back buffer, which Qt swaps. Input events of the GL window (mouse, wheel,
// keys, double-click) are re-sent to the view widget, so its event handlers (and QTest events
// sent to it) work as for a plain widget. The pitfalls of shared/notes/qt6-vtk.md are handled:
// MakeCurrent on the GL window, IsCurrent by comparing contexts, finalize before the context goes,
// an opaque background (alpha 1).
#include <QImage>
#include <functional>
#include <memory>

class QMouseEvent;
class QWheelEvent;
class QWidget;
class vtkGenericOpenGLRenderWindow;
class vtkGenericRenderWindowInteractor;
class vtkRenderer;

namespace pickline::widgets::view3d {

class VtkGlHost {
 public:
  //! Puts the GL window into `view` (a zero-margin layout); `view` must have no layout yet.
  explicit VtkGlHost(QWidget* view);
  ~VtkGlHost();
  VtkGlHost(const VtkGlHost&) = delete;
  VtkGlHost& operator=(const VtkGlHost&) = delete;

  //! The renderer of the scene (layer 0). With static caching on, only what stays the same from
  //! frame to frame belongs in it (its picture is reused while it and the camera are unchanged).
  [[nodiscard]] vtkRenderer* renderer() const;
  //! The renderer drawn over it every frame (layer 1, same camera and lights, keeps the colour and
  //! depth of layer 0): moving parts and translucent parts that must blend over them.
  [[nodiscard]] vtkRenderer* dynamicRenderer() const;
  [[nodiscard]] vtkGenericOpenGLRenderWindow* window() const;
  [[nodiscard]] vtkGenericRenderWindowInteractor* interactor() const;

  //! Called after the render window's size changed [device px].
  void setResizeHandler(std::function<void(int w, int h)> handler);
  //! Called after each frame rendered (on screen or for a grab), with its time [ms].
  void setFrameHandler(std::function<void(double ms)> handler);
  //! With caching, the picture of renderer() (colour and depth) is kept after it was drawn and
  //! copied back for the next frames instead of drawing it again, as long as its props (their redraw
  //! time), its settings, the camera and the size are unchanged; dynamicRenderer() draws every
  //! frame. Off by default (then both renderers draw every frame).
  void setStaticCaching(bool on);
  //! Frames in which renderer() was drawn (not restored from its cached picture).
  [[nodiscard]] int staticRenders() const;
  //! With `finish`, every frame waits for the GPU (glFinish) before its time is taken.
  void setFinishFrames(bool finish);

  //! Call from the view's destructor (before its members go): releases VTK's GL resources.
  void shutdown();
  //! Schedules a frame of the GL window (nothing while it is hidden).
  void update();
  //! True once the GL window has its context and VTK is initialised.
  [[nodiscard]] bool isInitialized() const;
  //! Renders a frame and returns it read back from VTK's render framebuffer (RGB32, device px);
  //! a null image before the GL window was first exposed.
  [[nodiscard]] QImage grabFramebuffer();

  void mousePress(QMouseEvent* e);
  void mouseRelease(QMouseEvent* e);
  void mouseMove(QMouseEvent* e);
  void wheel(QWheelEvent* e);

 private:
  struct Private;
  std::unique_ptr<Private> d;
};

}  // namespace pickline::widgets::view3d
