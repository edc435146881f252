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
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkOpenGLFramebufferObject.h>
#include <vtkObjectFactory.h>
#include <vtkOpenGLRenderer.h>
#include <vtkOpenGLState.h>
#include <vtkRenderer.h>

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

  // VTK renders into its render framebuffer (the context is current).
  void render() {
    resizeToWindow();
    auto* state = window->GetState();
    state->Reset();
    state->Push();
    state->vtkglDepthFunc(GL_LEQUAL);
    window->Render();
    state->Pop();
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
  d->window->AddRenderer(d->renderer);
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
