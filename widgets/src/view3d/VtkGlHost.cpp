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
#include <vtkOpenGLState.h>
#include <vtkRenderer.h>

#include <vector>

namespace pickline::widgets::view3d {

struct VtkGlHost::Private {
  QOpenGLWidget* q{nullptr};
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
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

  // Blit VTK's display framebuffer into the widget's FBO, then force alpha to 1 (VTK leaves 0).
  QOpenGLExtraFunctions* f = d->q->context()->extraFunctions();
  f->glBindFramebuffer(GL_DRAW_FRAMEBUFFER, d->q->defaultFramebufferObject());
  const GLenum buffers[1] = {GL_COLOR_ATTACHMENT0};
  f->glDrawBuffers(1, buffers);
  const double dpr = d->q->devicePixelRatioF();
  const int w = static_cast<int>(d->q->width() * dpr), h = static_cast<int>(d->q->height() * dpr);
  int* size = d->window->GetRenderFramebuffer()->GetLastSize();
  d->window->BlitDisplayFramebuffer(0, 0, 0, size[0], size[1], 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_LINEAR);
  f->glBindFramebuffer(GL_FRAMEBUFFER, d->q->defaultFramebufferObject());
  f->glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
  f->glClearColor(0.f, 0.f, 0.f, 1.f);
  f->glClear(GL_COLOR_BUFFER_BIT);
  f->glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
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
