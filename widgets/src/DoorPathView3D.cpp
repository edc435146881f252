#include "pickline/widgets/DoorPathView3D.h"

#include <QGuiApplication>
#include <QSurfaceFormat>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCubeSource.h>
#include <vtkCylinderSource.h>
#include <vtkDiskSource.h>
#include <vtkLineSource.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyLine.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>
#include <vtkTubeFilter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkPointData.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "view3d/VtkGlHost.h"

namespace pickline::widgets {

namespace {

vtkSmartPointer<vtkActor> actorFor(vtkAlgorithmOutput* port, double r, double g, double b, double opacity = 1.0) {
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(port);
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(r, g, b);
  actor->GetProperty()->SetOpacity(opacity);
  return actor;
}

vtkSmartPointer<vtkActor> box(double x0, double x1, double y0, double y1, double z0, double z1, double r, double g,
                              double b, double opacity = 1.0) {
  vtkNew<vtkCubeSource> cube;
  cube->SetBounds(x0, x1, y0, y1, z0, z1);
  return actorFor(cube->GetOutputPort(), r, g, b, opacity);
}

vtkSmartPointer<vtkActor> sphere(double x, double y, double z, double radius, double r, double g, double b) {
  vtkNew<vtkSphereSource> s;
  s->SetCenter(x, y, z);
  s->SetRadius(radius);
  s->SetThetaResolution(24);
  s->SetPhiResolution(16);
  return actorFor(s->GetOutputPort(), r, g, b);
}

}  // namespace

struct DoorPathView3D::Private {
  DoorPathView3D* q{nullptr};
  view3d::VtkGlHost host;
  vtkRenderer* renderer{nullptr};
  vtkNew<vtkTextActor> caption;
  bool cameraSet{false};
  int frames{0};
  int pathPoints{0};

  explicit Private(DoorPathView3D* view) : q(view), host(view), renderer(host.renderer()) {}

  void build(const WorkspaceScene& scene, const path::DoorPath& path, bool isPick) {
    renderer->RemoveAllViewProps();
    const auto& c = scene.cell;
    const auto& a = scene.input.area;
    const double zBelt = c.conveyor.surface_z;
    const auto span = cell::belt_span(c.conveyor);
    // Conveyor I from its entry past the camera and the pick area (either direction of travel);
    // xEnd is its downstream end.
    const bool forward = c.conveyor.direction == cell::BeltDirection::PositiveX;
    const double xa = forward ? std::min(c.conveyor.entry_x, c.camera.fov_x_min - 100.0)
                              : std::min(a.x_min, a.base.x - a.r_max) - 200.0;
    const double xb = forward ? std::max(a.x_max, a.base.x + a.r_max) + 200.0
                              : std::max(c.conveyor.entry_x, c.camera.fov_x_max + 100.0);
    const double xEnd = forward ? xb : xa;
    renderer->AddActor(box(xa, xb, span.y_min, span.y_max, zBelt - 20.0, zBelt, 0.72, 0.72, 0.68));
    double px0 = 1e300, px1 = -1e300;
    for (const auto& p : c.output.place_points) {
      px0 = std::min(px0, p.x);
      px1 = std::max(px1, p.x);
      renderer->AddActor(box(p.x - 15, p.x + 15, p.y - 15, p.y + 15, p.z, p.z + 4, 0.35, 0.35, 0.35));
    }
    if (px0 <= px1) {
      const double zOut = c.output.place_points.front().z;
      renderer->AddActor(box(px0 - 300, px1 + 300, c.output.center_y - c.output.belt_width / 2,
                             c.output.center_y + c.output.belt_width / 2, zOut - 20.0, zOut, 0.82, 0.82, 0.78));
    }
    // Camera field of view as a translucent box above the belt.
    renderer->AddActor(box(c.camera.fov_x_min, c.camera.fov_x_max, span.y_min, span.y_max, zBelt, zBelt + 150.0, 0.12,
                           0.47, 0.71, 0.15));
    // Workspace annulus at belt height, the pick window limits as lines.
    {
      vtkNew<vtkDiskSource> disk;
      disk->SetInnerRadius(a.r_min);
      disk->SetOuterRadius(a.r_max);
      disk->SetCircumferentialResolution(128);
      auto ring = actorFor(disk->GetOutputPort(), 0.55, 0.75, 0.42, 0.3);
      ring->SetPosition(a.base.x, a.base.y, zBelt + 0.5);
      renderer->AddActor(ring);
      for (double x : {a.x_min, a.x_max}) {
        vtkNew<vtkLineSource> line;
        line->SetPoint1(x, a.base.y - a.r_max, zBelt + 1.0);
        line->SetPoint2(x, a.base.y + a.r_max, zBelt + 1.0);
        auto act = actorFor(line->GetOutputPort(), 0.82, 0.5, 0.12);
        act->GetProperty()->SetLineWidth(2.0);
        renderer->AddActor(act);
      }
    }
    // Robot base column.
    {
      vtkNew<vtkCylinderSource> cyl;
      cyl->SetRadius(60.0);
      cyl->SetHeight(c.robot.base.z);
      cyl->SetResolution(48);
      vtkNew<vtkTransform> t;
      t->Translate(c.robot.base.x, c.robot.base.y, c.robot.base.z / 2.0);
      t->RotateX(90.0);  // VTK's cylinder stands along y
      vtkNew<vtkTransformPolyDataFilter> f;
      f->SetTransform(t);
      f->SetInputConnection(cyl->GetOutputPort());
      renderer->AddActor(actorFor(f->GetOutputPort(), 0.35, 0.38, 0.45));
    }
    // Workpiece D and its path on the belt.
    const auto& d = scene.input.workpiece;
    renderer->AddActor(box(d.x - 15, d.x + 15, d.y - 15, d.y + 15, zBelt, zBelt + 20, 0.95, 0.76, 0.31));
    {
      vtkNew<vtkLineSource> line;
      line->SetPoint1(d.x, d.y, zBelt + 1.0);
      line->SetPoint2(xEnd, d.y, zBelt + 1.0);
      auto act = actorFor(line->GetOutputPort(), 0.3, 0.3, 0.3);
      act->GetProperty()->SetLineStipplePattern(0xf0f0);
      renderer->AddActor(act);
    }
    // The door path as a tube coloured by piece: up orange, level blue, down green.
    {
      const auto samples = path.sample(std::max(path.times.t_total / 400.0, 1e-4));
      vtkNew<vtkPoints> pts;
      vtkNew<vtkUnsignedCharArray> colors;
      colors->SetNumberOfComponents(3);
      colors->SetName("segment");
      for (const auto& s : samples) {
        pts->InsertNextPoint(s.x, s.y, s.z + zBelt);
        unsigned char rgb[3] = {58, 110, 165};
        if (s.segment == path::DoorSegment::Up) {
          rgb[0] = 231, rgb[1] = 111, rgb[2] = 81;
        } else if (s.segment == path::DoorSegment::Down) {
          rgb[0] = 42, rgb[1] = 157, rgb[2] = 143;
        }
        colors->InsertNextTypedTuple(rgb);
      }
      pathPoints = static_cast<int>(samples.size());
      if (pathPoints >= 2) {
        vtkNew<vtkPolyLine> polyLine;
        polyLine->GetPointIds()->SetNumberOfIds(pathPoints);
        for (int i = 0; i < pathPoints; ++i) polyLine->GetPointIds()->SetId(i, i);
        vtkNew<vtkCellArray> cells;
        cells->InsertNextCell(polyLine);
        vtkNew<vtkPolyData> poly;
        poly->SetPoints(pts);
        poly->SetLines(cells);
        poly->GetPointData()->SetScalars(colors);
        vtkNew<vtkTubeFilter> tube;
        tube->SetInputData(poly);
        tube->SetRadius(4.0);
        tube->SetNumberOfSides(12);
        vtkNew<vtkPolyDataMapper> mapper;
        mapper->SetInputConnection(tube->GetOutputPort());
        mapper->SetScalarModeToUsePointData();
        mapper->SetColorModeToDirectScalars();
        vtkNew<vtkActor> actor;
        actor->SetMapper(mapper);
        renderer->AddActor(actor);
      }
      renderer->AddActor(sphere(path.p1.x, path.p1.y, path.p1.z + zBelt, 10.0, 0.11, 0.21, 0.34));
      renderer->AddActor(sphere(path.p4.x, path.p4.y, path.p4.z + zBelt, 9.0, 0.84, 0.15, 0.16));
    }
    caption->SetInput(isPick ? QStringLiteral("Pick cycle: T_total = %1 s (up %2, level %3, down %4 s); drag to rotate, wheel to zoom")
                                   .arg(path.times.t_total, 0, 'f', 3)
                                   .arg(path.times.t_up, 0, 'f', 3)
                                   .arg(path.times.t_level, 0, 'f', 3)
                                   .arg(path.times.t_down, 0, 'f', 3)
                                   .toStdString()
                                   .c_str()
                             : QStringLiteral("Door path over L from E (no pick for the selected method): T_total = %1 s")
                                   .arg(path.times.t_total, 0, 'f', 3)
                                   .toStdString()
                                   .c_str());
    renderer->AddViewProp(caption);
    // The camera frames the pick: E, the pick point, D and the window, not the whole cell.
    focus = {std::min({path.p1.x, path.p4.x, d.x, a.x_min}), std::max({path.p1.x, path.p4.x, d.x, a.x_max}),
             std::min({path.p1.y, path.p4.y, d.y}) - 50.0, std::max({path.p1.y, path.p4.y, d.y, span.y_max}) + 50.0,
             zBelt - 20.0, zBelt + std::max(path.p2.z, path.p3.z) + 40.0};
    if (!cameraSet) {
      setCamera();
      cameraSet = true;
    }
  }

  std::array<double, 6> focus{-400, 400, -400, 400, 0, 100};

  void setCamera() {
    auto* cam = renderer->GetActiveCamera();
    const double cx = 0.5 * (focus[0] + focus[1]), cy = 0.5 * (focus[2] + focus[3]), cz = 0.5 * (focus[4] + focus[5]);
    cam->SetFocalPoint(cx, cy, cz);
    cam->SetViewUp(0, 0, 1);
    cam->SetPosition(cx + 200.0, cy - 1000.0, cz + 700.0);
    renderer->ResetCamera(focus.data());
    cam->Zoom(1.1);
    renderer->ResetCameraClippingRange();
  }

};

DoorPathView3D::DoorPathView3D(QWidget* parent) : QWidget(parent), d(std::make_unique<Private>(this)) {
  d->host.setFrameHandler([this](double) {
    ++d->frames;
    emit frameRendered();
  });
  d->renderer->SetBackground(0.97, 0.97, 0.96);
  d->renderer->SetBackground2(0.86, 0.89, 0.93);
  d->renderer->GradientBackgroundOn();
  d->renderer->UseDepthPeelingOff();
  d->caption->GetTextProperty()->SetFontSize(14);
  d->caption->GetTextProperty()->SetColor(0.15, 0.15, 0.15);
  d->caption->SetPosition(10, 10);
  setMinimumSize(320, 240);
  setFocusPolicy(Qt::StrongFocus);
}

DoorPathView3D::~DoorPathView3D() { d->host.shutdown(); }

void DoorPathView3D::setDefaultSurfaceFormat() {
  QSurfaceFormat fmt = QSurfaceFormat::defaultFormat();
  fmt.setRenderableType(QSurfaceFormat::OpenGL);
  fmt.setVersion(3, 2);
  fmt.setProfile(QSurfaceFormat::CoreProfile);
  fmt.setDepthBufferSize(24);
  fmt.setStencilBufferSize(0);
  fmt.setSamples(0);
  fmt.setAlphaBufferSize(0);
  QSurfaceFormat::setDefaultFormat(fmt);
  QCoreApplication::setAttribute(Qt::AA_ShareOpenGLContexts);
}

bool DoorPathView3D::platformSupported() {
  const QString p = QGuiApplication::platformName();
  return p != QLatin1String("offscreen") && p != QLatin1String("minimal") && p != QLatin1String("vnc");
}

void DoorPathView3D::setScene(const WorkspaceScene& scene, const path::DoorPath& path, bool isPickCycle) {
  d->build(scene, path, isPickCycle);
  d->host.update();
}

int DoorPathView3D::pathPointCount() const { return d->pathPoints; }

std::array<double, 6> DoorPathView3D::sceneBounds() const {
  std::array<double, 6> b{};
  d->renderer->ComputeVisiblePropBounds(b.data());
  return b;
}

int DoorPathView3D::frameCount() const { return d->frames; }

void DoorPathView3D::resetCamera() {
  d->setCamera();
  d->host.update();
}

QImage DoorPathView3D::grabFramebuffer() { return d->host.grabFramebuffer(); }
void DoorPathView3D::paintEvent(QPaintEvent*) { d->host.update(); }

void DoorPathView3D::mousePressEvent(QMouseEvent* e) { d->host.mousePress(e); }
void DoorPathView3D::mouseReleaseEvent(QMouseEvent* e) { d->host.mouseRelease(e); }
void DoorPathView3D::mouseMoveEvent(QMouseEvent* e) { d->host.mouseMove(e); }
void DoorPathView3D::mouseDoubleClickEvent(QMouseEvent*) { resetCamera(); }
void DoorPathView3D::wheelEvent(QWheelEvent* e) { d->host.wheel(e); }

}  // namespace pickline::widgets
