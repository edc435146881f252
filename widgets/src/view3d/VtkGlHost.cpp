#include "view3d/VtkGlHost.h"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLExtraFunctions>
#include <QOpenGLWindow>
#include <QPointer>
#include <QVBoxLayout>
#include <QWheelEvent>
#include <QWidget>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkOpenGLFramebufferObject.h>
#include <vtkObjectFactory.h>
#include <vtkOpenGLRenderer.h>
#include <vtkOpenGLState.h>
#include <vtkPropCollection.h>
#include <vtkRenderer.h>
#include <vtkType.h>

#include <algorithm>

#include <functional>
#include <vector>

namespace pickline::widgets::view3d {

namespace {

// VTK 9.1's renderer draws translucent geometry through order-independent transparency whenever
// depth peeling is off: float accumulation and revealage targets of the window's size, a depth
// copy and a full-window composite, every frame (about 10 ms of Mesa's software rasterizer for
// the 3D cell at 1134 x 646). The cell's translucent parts (camera field of view, pick area, the
// live arm) are single layers over opaque geometry, so plain alpha blending in draw order looks
// the same; only overlapping translucent parts may blend in a different order.
class BlendingRenderer : public vtkOpenGLRenderer {
 public:
  static BlendingRenderer* New();
  vtkTypeMacro(BlendingRenderer, vtkOpenGLRenderer);

  void DeviceRenderTranslucentPolygonalGeometry(vtkFrameBufferObjectBase*) override {
    auto* state = static_cast<vtkOpenGLRenderWindow*>(this->RenderWindow)->GetState();
    state->vtkglEnable(GL_BLEND);
    state->vtkglBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    this->LastRenderingUsedDepthPeeling = 0;
    this->UpdateTranslucentPolygonalGeometry();  // vtkActor turns depth writes off for these
  }

  // The layer drawn over this one shares the camera: its props count for the clipping range
  // (interactor styles reset it on the renderer under the mouse, this one).
  vtkRenderer* companion{nullptr};
  using vtkOpenGLRenderer::ResetCameraClippingRange;
  void ResetCameraClippingRange() override {
    double b[6];
    this->ComputeVisiblePropBounds(b);
    if (companion) {
      double c[6];
      companion->ComputeVisiblePropBounds(c);
      if (c[0] <= c[1]) {
        if (!(b[0] <= b[1])) std::copy(c, c + 6, b);
        for (int i = 0; i < 3; ++i) {
          b[2 * i] = std::min(b[2 * i], c[2 * i]);
          b[2 * i + 1] = std::max(b[2 * i + 1], c[2 * i + 1]);
        }
      }
    }
    if (!(b[0] <= b[1])) {  // nothing visible
      vtkRenderer::ResetCameraClippingRange();
      return;
    }
    vtkRenderer::ResetCameraClippingRange(b);
  }

 protected:
  BlendingRenderer() = default;
  ~BlendingRenderer() override = default;
};
vtkStandardNewMacro(BlendingRenderer)


// The native GL window inside the view: GL hooks to the host, input events re-sent to the view.
class GlWindow : public QOpenGLWindow {
 public:
  explicit GlWindow(QWidget* view) : QOpenGLWindow(NoPartialUpdate), m_view(view) {}
  std::function<void()> initialized, resized, painted;

 protected:
  void initializeGL() override { initialized(); }
  void resizeGL(int, int) override { resized(); }
  void paintGL() override { painted(); }
  bool event(QEvent* e) override {
    switch (e->type()) {
      case QEvent::MouseMove:
        // A widget without mouse tracking sees moves only while a button is down; so does the view.
        if (static_cast<QMouseEvent*>(e)->buttons() == Qt::NoButton && !m_view->hasMouseTracking()) return true;
        [[fallthrough]];
      case QEvent::MouseButtonPress:
      case QEvent::MouseButtonRelease:
      case QEvent::MouseButtonDblClick:
      case QEvent::Wheel:
      case QEvent::KeyPress:
      case QEvent::KeyRelease:
        // The window fills the view at (0, 0): window and widget coordinates are the same.
        QCoreApplication::sendEvent(m_view, e);
        return true;
      default:
        return QOpenGLWindow::event(e);
    }
  }

 private:
  QWidget* m_view;
};

}  // namespace

struct VtkGlHost::Private {
  QWidget* view{nullptr};
  QPointer<QWidget> container;
  GlWindow* gl{nullptr};  // owned by the container
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<BlendingRenderer> renderer;
  vtkNew<BlendingRenderer> dynamic;
  vtkNew<vtkOpenGLFramebufferObject> cache;  // renderer's picture: colour and depth
  bool caching{false};
  bool cacheValid{false};
  vtkMTimeType cacheStamp{0};
  vtkMTimeType rendererStamp{0};  // the renderer's MTime after render() toggled its Draw flag
  int cacheSize[2]{0, 0};
  int staticRenders{0};
  vtkNew<vtkGenericRenderWindowInteractor> interactor;
  vtkNew<vtkInteractorStyleTrackballCamera> style;
  QMetaObject::Connection contextGone;
  std::vector<unsigned long> observers;
  std::function<void(int, int)> resized;
  std::function<void(double)> framed;
  bool initialized{false};
  bool finish{false};
  int width{0}, height{0};  // of VTK's render window [device px]

  QOpenGLContext* context() const { return gl ? gl->context() : nullptr; }

  void onWindowEvent(unsigned long id, void* callData) {
    switch (id) {
      case vtkCommand::WindowMakeCurrentEvent:
        if (context()) context()->makeCurrent(gl);
        break;
      case vtkCommand::WindowIsCurrentEvent:
        *static_cast<bool*>(callData) = context() && QOpenGLContext::currentContext() == context();
        break;
      default:
        break;
    }
  }

  void forward(QMouseEvent* e, unsigned long event) {
    const double dpr = view->devicePixelRatioF();
    interactor->SetEventInformationFlipY(static_cast<int>(e->position().x() * dpr),
                                         static_cast<int>(e->position().y() * dpr),
                                         (e->modifiers() & Qt::ControlModifier) ? 1 : 0,
                                         (e->modifiers() & Qt::ShiftModifier) ? 1 : 0);
    interactor->InvokeEvent(event, e);
    if (gl) gl->update();
  }

  void initializeGL() {
    contextGone = QObject::connect(gl->context(), &QOpenGLContext::aboutToBeDestroyed, gl, [this] {
      if (!initialized) return;
      gl->context()->makeCurrent(gl);
      releaseCache();
      window->Finalize();
      window->SetReadyForRendering(false);
      initialized = false;
    });
    window->SetOwnContext(0);
    // No multisampled render buffer (VTK 9.1 defaults to 8 samples: 8x the fill work, which Mesa's
    // software rasterizer under Xvfb pays in full).
    window->SetMultiSamples(0);
    window->SetForceMaximumHardwareLineWidth(1);
    window->SetReadyForRendering(true);
    window->SetFrameBlitModeToNoBlit();
    window->OpenGLInitContext();
    initialized = true;
  }

  void resize(int w, int h) {
    if (w == width && h == height) return;
    width = w;
    height = h;
    interactor->UpdateSize(w, h);
    window->SetSize(w, h);
    if (resized) resized(w, h);
  }

  void resizeToWindow() {
    const double dpr = gl->devicePixelRatio();
    resize(static_cast<int>(gl->width() * dpr), static_cast<int>(gl->height() * dpr));
  }

  // Latest change of anything the static layer's picture depends on (its props, a prop's mapper
  // and input, the camera; the renderer's own settings are compared in render()).
  vtkMTimeType staticStamp() const {
    vtkMTimeType t = std::max(renderer->GetViewProps()->GetMTime(), renderer->GetActiveCamera()->GetMTime());
    vtkCollectionSimpleIterator it;
    auto* props = renderer->GetViewProps();
    props->InitTraversal(it);
    while (vtkProp* p = props->GetNextProp(it)) t = std::max(t, p->GetRedrawMTime());
    return t;
  }

  // Copies colour and depth between VTK's render framebuffer and the cache (same size, nearest).
  void copyCache(bool toCache) {
    auto* state = window->GetState();
    auto* fbo = window->GetRenderFramebuffer();
    state->PushFramebufferBindings();
    (toCache ? fbo : cache.GetPointer())->Bind(GL_READ_FRAMEBUFFER);
    (toCache ? cache.GetPointer() : fbo)->Bind(GL_DRAW_FRAMEBUFFER);
    {
      vtkOpenGLState::ScopedglEnableDisable scissor(state, GL_SCISSOR_TEST);
      state->vtkglDisable(GL_SCISSOR_TEST);
      state->vtkglBlitFramebuffer(0, 0, cacheSize[0], cacheSize[1], 0, 0, cacheSize[0], cacheSize[1],
                                  GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT, GL_NEAREST);
    }
    state->PopFramebufferBindings();
  }

  // VTK renders into its render framebuffer (the context is current).
  void render() {
    resizeToWindow();
    auto* state = window->GetState();
    state->Reset();
    state->Push();
    state->vtkglDepthFunc(GL_LEQUAL);
    if (!caching) {
      renderer->DrawOn();
      dynamic->DrawOn();
      window->Render();
      ++staticRenders;
    } else {
      const vtkMTimeType stamp = staticStamp();
      const int* size = window->GetRenderFramebuffer() ? window->GetRenderFramebuffer()->GetLastSize() : nullptr;
      const bool sameSize = size && cacheValid && size[0] == width && size[1] == height &&
                            cacheSize[0] == width && cacheSize[1] == height;
      // Background and other settings of the renderer (its MTime; Draw is toggled below, which
      // counts as a change: compared with the value after the last toggle).
      const bool settingsChanged = renderer->GetMTime() != rendererStamp;
      if (!cacheValid || !sameSize || settingsChanged || stamp != cacheStamp) {
        // Draw the static layer alone, keep its picture, then draw the dynamic layer over it.
        renderer->DrawOn();
        dynamic->DrawOff();
        window->Render();
        ++staticRenders;
        const int* drawn = window->GetRenderFramebuffer()->GetLastSize();
        if (!cache->GetFBOIndex()) {
          cache->SetContext(window);
          state->PushFramebufferBindings();
          cache->PopulateFramebuffer(drawn[0], drawn[1], true, 1, VTK_UNSIGNED_CHAR, true, 32, 0,
                                     window->GetStencilCapable() != 0);
          state->PopFramebufferBindings();
        } else if (cacheSize[0] != drawn[0] || cacheSize[1] != drawn[1]) {
          cache->Resize(drawn[0], drawn[1]);
        }
        cacheSize[0] = drawn[0];
        cacheSize[1] = drawn[1];
        copyCache(true);
        cacheValid = true;
        cacheStamp = staticStamp();  // after drawing: props may settle while they render
      } else {
        copyCache(false);
      }
      renderer->DrawOff();
      dynamic->DrawOn();
      window->Render();
      renderer->DrawOn();
      rendererStamp = renderer->GetMTime();
    }
    state->Pop();
  }

  void releaseCache() {
    if (cache->GetFBOIndex()) cache->ReleaseGraphicsResources(window);
    cacheValid = false;
  }

  void paintGL() {
    if (!initialized) return;
    QElapsedTimer timer;
    timer.start();
    render();
    // One copy of VTK's render framebuffer into the window's back buffer (same size, nearest: no
    // filtering; the background is opaque, so alpha is 1 everywhere). Qt swaps after paintGL.
    QOpenGLExtraFunctions* f = gl->context()->extraFunctions();
    auto* source = window->GetRenderFramebuffer();
    const int* size = source->GetLastSize();
    f->glBindFramebuffer(GL_READ_FRAMEBUFFER, source->GetFBOIndex());
    f->glReadBuffer(GL_COLOR_ATTACHMENT0);
    const GLuint target = gl->defaultFramebufferObject();
    f->glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target);
    const GLenum buffers[1] = {target == 0 ? static_cast<GLenum>(GL_BACK_LEFT) : static_cast<GLenum>(GL_COLOR_ATTACHMENT0)};
    f->glDrawBuffers(1, buffers);
    f->glDisable(GL_SCISSOR_TEST);
    f->glBlitFramebuffer(0, 0, size[0], size[1], 0, 0, size[0], size[1], GL_COLOR_BUFFER_BIT, GL_NEAREST);
    f->glBindFramebuffer(GL_FRAMEBUFFER, target);
    if (finish) f->glFinish();
    if (framed) framed(static_cast<double>(timer.nsecsElapsed()) / 1e6);
  }
};


VtkGlHost::VtkGlHost(QWidget* view) : d(std::make_unique<Private>()) {
  d->view = view;
  d->gl = new GlWindow(view);
  d->gl->initialized = [p = d.get()] { p->initializeGL(); };
  d->gl->resized = [p = d.get()] { p->resizeToWindow(); };
  d->gl->painted = [p = d.get()] { p->paintGL(); };
  d->container = QWidget::createWindowContainer(d->gl, view);
  d->container->setFocusPolicy(Qt::NoFocus);  // keys reach the view (the GL window re-sends its own)
  d->container->setMinimumSize(1, 1);
  auto* layout = new QVBoxLayout(view);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(d->container);
  d->window->SetNumberOfLayers(2);
  d->window->AddRenderer(d->renderer);
  d->window->AddRenderer(d->dynamic);
  d->dynamic->SetLayer(1);
  d->dynamic->SetActiveCamera(d->renderer->GetActiveCamera());
  d->dynamic->PreserveColorBufferOn();
  d->dynamic->PreserveDepthBufferOn();
  d->dynamic->InteractiveOff();  // the mouse moves the shared camera through layer 0
  d->dynamic->UseDepthPeelingOff();
  d->renderer->companion = d->dynamic;
  d->window->SetInteractor(d->interactor);
  d->interactor->SetRenderWindow(d->window);
  d->interactor->SetInteractorStyle(d->style);
  d->interactor->EnableRenderOff();  // rendering happens in paintGL only
  // paintGL copies VTK's render framebuffer into the window itself: no copy to a display
  // framebuffer in Frame(), and an opaque background, so that alpha is 1 everywhere.
  d->window->SetSwapBuffers(0);
  d->renderer->SetBackgroundAlpha(1.0);
  for (unsigned long ev : {vtkCommand::WindowMakeCurrentEvent, vtkCommand::WindowIsCurrentEvent}) {
    vtkNew<vtkCallbackCommand> cb;
    cb->SetClientData(d.get());
    cb->SetCallback([](vtkObject*, unsigned long id, void* client, void* call) {
      static_cast<Private*>(client)->onWindowEvent(id, call);
    });
    d->observers.push_back(d->window->AddObserver(ev, cb));
  }
}

VtkGlHost::~VtkGlHost() {
  shutdown();
  delete d->container;  // and the GL window with its context (its callbacks reach d)
}

vtkRenderer* VtkGlHost::renderer() const { return d->renderer; }
vtkRenderer* VtkGlHost::dynamicRenderer() const { return d->dynamic; }

void VtkGlHost::setStaticCaching(bool on) {
  d->caching = on;
  d->cacheValid = false;
}

int VtkGlHost::staticRenders() const { return d->staticRenders; }
vtkGenericOpenGLRenderWindow* VtkGlHost::window() const { return d->window; }
vtkGenericRenderWindowInteractor* VtkGlHost::interactor() const { return d->interactor; }

void VtkGlHost::setResizeHandler(std::function<void(int, int)> handler) { d->resized = std::move(handler); }
void VtkGlHost::setFrameHandler(std::function<void(double)> handler) { d->framed = std::move(handler); }
void VtkGlHost::setFinishFrames(bool finish) { d->finish = finish; }

void VtkGlHost::shutdown() {
  // Disconnect first: the context may go away after the VTK members (notes, pitfall 3).
  QObject::disconnect(d->contextGone);
  if (d->initialized && d->context()) {
    d->context()->makeCurrent(d->gl);
    d->releaseCache();
    d->window->Finalize();
    d->context()->doneCurrent();
    d->initialized = false;
  }
  for (auto id : d->observers) d->window->RemoveObserver(id);
  d->observers.clear();
}

void VtkGlHost::update() {
  if (d->gl) d->gl->update();
}

bool VtkGlHost::isInitialized() const { return d->initialized; }

QImage VtkGlHost::grabFramebuffer() {
  if (!d->initialized || !d->context() || !d->context()->makeCurrent(d->gl)) return {};
  QElapsedTimer timer;
  timer.start();
  d->render();
  QOpenGLExtraFunctions* f = d->context()->extraFunctions();
  auto* source = d->window->GetRenderFramebuffer();
  const int* size = source->GetLastSize();
  QImage img(size[0], size[1], QImage::Format_RGBA8888);
  f->glBindFramebuffer(GL_READ_FRAMEBUFFER, source->GetFBOIndex());
  f->glReadBuffer(GL_COLOR_ATTACHMENT0);
  f->glPixelStorei(GL_PACK_ALIGNMENT, 4);
  f->glReadPixels(0, 0, size[0], size[1], GL_RGBA, GL_UNSIGNED_BYTE, img.bits());
  f->glBindFramebuffer(GL_FRAMEBUFFER, d->gl->defaultFramebufferObject());
  if (d->framed) d->framed(static_cast<double>(timer.nsecsElapsed()) / 1e6);
  img = img.mirrored(false, true).convertToFormat(QImage::Format_RGB32);
  img.setDevicePixelRatio(d->gl->devicePixelRatio());
  return img;
}

void VtkGlHost::mousePress(QMouseEvent* e) {
  switch (e->button()) {
    case Qt::LeftButton:
      d->forward(e, vtkCommand::LeftButtonPressEvent);
      break;
    case Qt::MiddleButton:
      d->forward(e, vtkCommand::MiddleButtonPressEvent);
      break;
    case Qt::RightButton:
      d->forward(e, vtkCommand::RightButtonPressEvent);
      break;
    default:
      break;
  }
}

void VtkGlHost::mouseRelease(QMouseEvent* e) {
  switch (e->button()) {
    case Qt::LeftButton:
      d->forward(e, vtkCommand::LeftButtonReleaseEvent);
      break;
    case Qt::MiddleButton:
      d->forward(e, vtkCommand::MiddleButtonReleaseEvent);
      break;
    case Qt::RightButton:
      d->forward(e, vtkCommand::RightButtonReleaseEvent);
      break;
    default:
      break;
  }
}

void VtkGlHost::mouseMove(QMouseEvent* e) { d->forward(e, vtkCommand::MouseMoveEvent); }

void VtkGlHost::wheel(QWheelEvent* e) {
  const double dpr = d->view->devicePixelRatioF();
  d->interactor->SetEventInformationFlipY(static_cast<int>(e->position().x() * dpr),
                                          static_cast<int>(e->position().y() * dpr));
  d->interactor->InvokeEvent(
      e->angleDelta().y() > 0 ? vtkCommand::MouseWheelForwardEvent : vtkCommand::MouseWheelBackwardEvent, e);
  d->gl->update();
}

}  // namespace pickline::widgets::view3d
