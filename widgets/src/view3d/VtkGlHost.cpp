#include "view3d/VtkGlHost.h"

#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLExtraFunctions>
#include <QOpenGLWidget>
#include <QWheelEvent>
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

}  // namespace

struct VtkGlHost::Private {
  QOpenGLWidget* q{nullptr};
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<BlendingRenderer> renderer;
  vtkNew<vtkGenericRenderWindowInteractor> interactor;
  vtkNew<vtkInteractorStyleTrackballCamera> style;
  QSurface* surface{nullptr};
  QMetaObject::Connection contextGone;
  std::vector<unsigned long> observers;
  bool initialized{false};

  void onWindowEvent(unsigned long id, void* callData) {
    switch (id) {
      case vtkCommand::WindowMakeCurrentEvent:
        // The stored surface, not QOpenGLWidget::makeCurrent(): that rebinds Qt's FBO behind VTK.
        if (q->context() && surface) q->context()->makeCurrent(surface);
        break;
      case vtkCommand::WindowIsCurrentEvent:
        *static_cast<bool*>(callData) = q->context() && QOpenGLContext::currentContext() == q->context();
        break;
      default:
        break;
    }
  }

  void forward(QMouseEvent* e, unsigned long event) {
    const double dpr = q->devicePixelRatioF();
    interactor->SetEventInformationFlipY(static_cast<int>(e->position().x() * dpr),
                                         static_cast<int>(e->position().y() * dpr),
                                         (e->modifiers() & Qt::ControlModifier) ? 1 : 0,
                                         (e->modifiers() & Qt::ShiftModifier) ? 1 : 0);
    interactor->InvokeEvent(event, e);
    q->update();
  }
};

VtkGlHost::VtkGlHost(QOpenGLWidget* widget) : d(std::make_unique<Private>()) {
  d->q = widget;
  d->window->AddRenderer(d->renderer);
  d->window->SetInteractor(d->interactor);
  d->interactor->SetRenderWindow(d->window);
  d->interactor->SetInteractorStyle(d->style);
  d->interactor->EnableRenderOff();  // rendering happens in paintGL only
  // paintGL copies VTK's render framebuffer into the widget's itself (see there): no copy to a
  // display framebuffer in Frame(), and an opaque background, so that alpha is 1 everywhere.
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

VtkGlHost::~VtkGlHost() { shutdown(); }

vtkRenderer* VtkGlHost::renderer() const { return d->renderer; }
vtkGenericOpenGLRenderWindow* VtkGlHost::window() const { return d->window; }
vtkGenericRenderWindowInteractor* VtkGlHost::interactor() const { return d->interactor; }

void VtkGlHost::shutdown() {
  // Disconnect first: the context may go away after the VTK members (notes, pitfall 3).
  QObject::disconnect(d->contextGone);
  if (d->initialized && d->q->context()) {
    d->q->makeCurrent();
    d->window->Finalize();
    d->q->doneCurrent();
    d->initialized = false;
  }
  for (auto id : d->observers) d->window->RemoveObserver(id);
  d->observers.clear();
}

void VtkGlHost::initializeGL() {
  d->surface = d->q->context()->surface();  // kept: context()->surface() is null after doneCurrent()
  d->contextGone = QObject::connect(d->q->context(), &QOpenGLContext::aboutToBeDestroyed, d->q, [this] {
    if (!d->initialized) return;
    d->q->makeCurrent();
    d->window->Finalize();
    d->window->SetReadyForRendering(false);
    d->initialized = false;
  });
  d->window->SetOwnContext(0);
  // No multisampled render buffer (VTK 9.1 defaults to 8 samples: 8x the fill work, which Mesa's
  // software rasterizer under Xvfb pays in full).
  d->window->SetMultiSamples(0);
  d->window->SetForceMaximumHardwareLineWidth(1);
  d->window->SetReadyForRendering(true);
  d->window->SetFrameBlitModeToNoBlit();
  d->window->OpenGLInitContext();
  d->initialized = true;
}

void VtkGlHost::resizeGL(int w, int h) {
  const double dpr = d->q->devicePixelRatioF();
  const int pw = static_cast<int>(w * dpr), ph = static_cast<int>(h * dpr);
  d->interactor->UpdateSize(pw, ph);
  d->window->SetSize(pw, ph);
}

bool VtkGlHost::paintGL(bool finish) {
  if (!d->initialized) return false;
  auto* state = d->window->GetState();
  state->Reset();
  state->Push();
  state->vtkglDepthFunc(GL_LEQUAL);
  d->window->Render();
  state->Pop();

  // One copy of VTK's render framebuffer into the widget's FBO (same size, nearest: no filtering).
  // Before, Frame() copied colour and depth into VTK's display framebuffer, that was blitted with
  // a linear filter and a masked clear set alpha to 1: three full-window passes instead of one.
  QOpenGLExtraFunctions* f = d->q->context()->extraFunctions();
  auto* source = d->window->GetRenderFramebuffer();
  const int* size = source->GetLastSize();
  f->glBindFramebuffer(GL_READ_FRAMEBUFFER, source->GetFBOIndex());
  f->glReadBuffer(GL_COLOR_ATTACHMENT0);
  f->glBindFramebuffer(GL_DRAW_FRAMEBUFFER, d->q->defaultFramebufferObject());
  const GLenum buffers[1] = {GL_COLOR_ATTACHMENT0};
  f->glDrawBuffers(1, buffers);
  f->glDisable(GL_SCISSOR_TEST);
  f->glBlitFramebuffer(0, 0, size[0], size[1], 0, 0, size[0], size[1], GL_COLOR_BUFFER_BIT, GL_NEAREST);
  f->glBindFramebuffer(GL_FRAMEBUFFER, d->q->defaultFramebufferObject());
  if (finish) f->glFinish();
  return true;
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
  const double dpr = d->q->devicePixelRatioF();
  d->interactor->SetEventInformationFlipY(static_cast<int>(e->position().x() * dpr),
                                          static_cast<int>(e->position().y() * dpr));
  d->interactor->InvokeEvent(
      e->angleDelta().y() > 0 ? vtkCommand::MouseWheelForwardEvent : vtkCommand::MouseWheelBackwardEvent, e);
  d->q->update();
}

}  // namespace pickline::widgets::view3d
