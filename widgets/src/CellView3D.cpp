// The 3D cell view. What is where:
//   view3d/VtkGlHost        VTK in a native GL window filling this widget (context, blit, input)
//   view3d/CellScenery      belts, camera, pick area, place points, floor grid, axes
//   view3d/ArmAssembly      the SCARA arm as a kinematic chain of actors (planned and live)
//   view3d/WorkpieceGlyphs  the workpieces, one instanced glyph mapper per kind
// This file holds the door-move tube, the captions, the camera presets and the frame updates.
#include "pickline/widgets/CellView3D.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QWheelEvent>
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyLine.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkTubeFilter.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>

#include "pickline/widgets/DoorPathView3D.h"
#include "view3d/ArmAssembly.h"
#include "view3d/CellScenery.h"
#include "view3d/VtkGlHost.h"
#include "view3d/WorkpieceGlyphs.h"

namespace pickline::widgets {

struct CellView3D::Private {
  CellView3D* q{nullptr};
  view3d::VtkGlHost host;
  cell::Cell cell;
  CellFrame frame;
  LiveRobotPose live;
  QString liveLine;
  std::unique_ptr<view3d::CellScenery> scenery;
  std::unique_ptr<view3d::ArmAssembly> arm;
  std::unique_ptr<view3d::ArmAssembly> liveArm;
  std::unique_ptr<view3d::WorkpieceGlyphs> glyphs;
  vtkNew<vtkPolyData> tubeLine;
  vtkNew<vtkTubeFilter> tube;
  vtkNew<vtkActor> tubeActor;
  vtkNew<vtkTextActor> caption;
  vtkNew<vtkTextActor> help;
  vtkNew<vtkTextActor> liveLabel;
  std::shared_ptr<const path::DoorPath> drawnPath;
  double drawnPathOffset{0.0};
  int pathPoints{0};
  CameraPreset preset{CameraPreset::Iso};
  bool cameraSet{false};
  int frames{0};
  double lastMs{0.0};

  explicit Private(CellView3D* view) : q(view), host(view) {}

  vtkRenderer* renderer() const { return host.renderer(); }
  // What changes from frame to frame (arms, workpieces, move tube, caption, live line) and the
  // translucent parts drawn over it; renderer() holds the fixed scenery, whose picture the host
  // reuses while it and the camera are unchanged.
  vtkRenderer* dynamic() const { return host.dynamicRenderer(); }

  void buildTube() {
    tube->SetInputData(tubeLine);
    tube->SetRadius(5.0);
    tube->SetNumberOfSides(10);
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputConnection(tube->GetOutputPort());
    mapper->SetScalarModeToUsePointData();
    mapper->SetColorModeToDirectScalars();
    tubeActor->SetMapper(mapper);
    tubeActor->GetProperty()->SetOpacity(0.85);
    tubeActor->SetVisibility(0);
    dynamic()->AddActor(tubeActor);
  }

  // The door move as a tube coloured by piece: up orange, level blue, down green.
  void updateTube() {
    const auto& mv = frame.move;
    const std::shared_ptr<const path::DoorPath> p = mv ? mv->path : nullptr;
    const double off = mv ? mv->zOffset : 0.0;
    if (p == drawnPath && off == drawnPathOffset) return;
    drawnPath = p;
    drawnPathOffset = off;
    if (!p || !(p->times.t_total > 0.0)) {
      tubeActor->SetVisibility(0);
      pathPoints = 0;
      return;
    }
    const auto samples = p->sample(std::max(p->times.t_total / 300.0, 1e-4));
    vtkNew<vtkPoints> pts;
    vtkNew<vtkUnsignedCharArray> colours;
    colours->SetNumberOfComponents(3);
    colours->SetName("segment");
    for (const auto& s : samples) {
      pts->InsertNextPoint(s.x, s.y, s.z + off);
      unsigned char rgb[3] = {58, 110, 165};
      if (s.segment == path::DoorSegment::Up) {
        rgb[0] = 231, rgb[1] = 111, rgb[2] = 81;
      } else if (s.segment == path::DoorSegment::Down) {
        rgb[0] = 42, rgb[1] = 157, rgb[2] = 143;
      }
      colours->InsertNextTypedTuple(rgb);
    }
    pathPoints = static_cast<int>(samples.size());
    vtkNew<vtkPolyLine> line;
    line->GetPointIds()->SetNumberOfIds(pathPoints);
    for (int i = 0; i < pathPoints; ++i) line->GetPointIds()->SetId(i, i);
    vtkNew<vtkCellArray> cells;
    cells->InsertNextCell(line);
    tubeLine->SetPoints(pts);
    tubeLine->SetLines(cells);
    tubeLine->GetPointData()->SetScalars(colours);
    tubeLine->Modified();
    tubeActor->SetVisibility(pathPoints >= 2 ? 1 : 0);
  }

  void updatePieces() {
    // Pieces on the belt outside its drawn length are not shown (upstream of the entry, or
    // carried off after a miss).
    const auto belt = scenery->beltX();
    std::vector<FrameWorkpiece> shown;
    shown.reserve(frame.workpieces.size());
    for (const auto& w : frame.workpieces) {
      const bool onBelt = w.status != sim::WorkpieceStatus::Held && w.status != sim::WorkpieceStatus::Placed;
      if (onBelt && (w.position.x < belt[0] || w.position.x > belt[1])) continue;
      shown.push_back(w);
    }
    glyphs->setWorkpieces(shown);
  }

  void updateArm() {
    if (frame.joints) {
      arm->setJoints(*frame.joints);
      arm->setDimmed(false);
    } else {
      arm->setDimmed(true);
    }
    caption->SetInput(frame.caption.c_str());
  }

  // The live arm and its line (the text is re-rendered only when it changes: state, condition).
  void updateLive() {
    liveArm->setVisible(live.valid);
    liveArm->setStale(live.stale);
    if (live.valid) {
      const auto& j = live.joints;
      liveArm->setJoints(kinematics::JointVector{j[0], j[1], j[2], j[3]});
    }
    QString line;
    if (live.valid && live.stale)
      line = QObject::tr("live robot: no feedback (last pose, greyed)");
    else if (live.valid)
      line = QObject::tr("live robot: %1").arg(QString::fromStdString(live.condition));
    if (line != liveLine) {
      liveLine = line;
      liveLabel->SetInput(line.toStdString().c_str());
      liveLabel->GetTextProperty()->SetColor(live.stale ? 0.45 : 0.75, live.stale ? 0.45 : 0.33, live.stale ? 0.47 : 0.05);
      liveLabel->SetVisibility(line.isEmpty() ? 0 : 1);
    }
  }

  void applyPreset() {
    const auto b = scenery->bounds();
    auto* cam = renderer()->GetActiveCamera();
    const double cx = 0.5 * (b[0] + b[1]), cy = 0.5 * (b[2] + b[3]), cz = 0.5 * (b[4] + b[5]);
    const double size = std::max({b[1] - b[0], b[3] - b[2], b[5] - b[4], 100.0});
    cam->SetFocalPoint(cx, cy, cz);
    switch (preset) {
      case CameraPreset::Top:
        cam->SetPosition(cx, cy, cz + 3.0 * size);
        cam->SetViewUp(0.0, 1.0, 0.0);
        break;
      case CameraPreset::Front:
        cam->SetPosition(cx, cy - 3.0 * size, cz + 0.35 * size);
        cam->SetViewUp(0.0, 0.0, 1.0);
        break;
      case CameraPreset::Iso:
        cam->SetPosition(cx + 0.9 * size, cy - 1.7 * size, cz + 1.3 * size);
        cam->SetViewUp(0.0, 0.0, 1.0);
        break;
    }
    std::array<double, 6> bb = b;
    renderer()->ResetCamera(bb.data());
    cam->Zoom(preset == CameraPreset::Top ? 1.3 : 1.6);
    renderer()->ResetCameraClippingRange();
    cameraSet = true;
  }
};

CellView3D::CellView3D(QWidget* parent) : QWidget(parent), d(std::make_unique<Private>(this)) {
  d->host.setResizeHandler([this](int w, int h) {
    d->help->SetPosition(10, h - 10);
    d->liveLabel->SetPosition(w - 10, h - 10);
  });
  d->host.setFrameHandler([this](double ms) {
    d->lastMs = ms;
    ++d->frames;
    emit frameRendered();
  });
  auto* r = d->renderer();
  auto* dyn = d->dynamic();
  d->host.setStaticCaching(true);
  r->SetBackground(0.97, 0.97, 0.96);
  r->SetBackground2(0.84, 0.88, 0.93);
  r->GradientBackgroundOn();
  // Translucent parts (camera field of view, pick area, live arm) without depth peeling: peeling
  // costs extra full-window passes, which Mesa's software rasterizer (Xvfb) pays per frame.
  r->UseDepthPeelingOff();
  d->scenery = std::make_unique<view3d::CellScenery>(r, dyn);
  d->arm = std::make_unique<view3d::ArmAssembly>(dyn, false);
  d->liveArm = std::make_unique<view3d::ArmAssembly>(dyn, true);
  d->glyphs = std::make_unique<view3d::WorkpieceGlyphs>(dyn);
  d->buildTube();
  for (auto* t : {d->caption.GetPointer(), d->help.GetPointer(), d->liveLabel.GetPointer()}) {
    t->GetTextProperty()->SetFontSize(14);
    t->GetTextProperty()->SetColor(0.12, 0.12, 0.15);
    (t == d->help.GetPointer() ? r : dyn)->AddViewProp(t);
  }
  d->caption->SetPosition(10, 10);
  d->help->SetInput("drag: orbit   Shift+drag / middle: pan   wheel / right drag: zoom   T / F / I: top, front, iso");
  d->help->GetTextProperty()->SetFontSize(12);
  d->help->GetTextProperty()->SetColor(0.35, 0.35, 0.4);
  d->help->GetTextProperty()->SetVerticalJustificationToTop();
  d->liveLabel->GetTextProperty()->SetJustificationToRight();
  d->liveLabel->GetTextProperty()->SetVerticalJustificationToTop();
  d->liveLabel->GetTextProperty()->SetBold(true);
  d->liveLabel->SetVisibility(0);
  setCell(cell::Cell{});
  setMinimumSize(320, 240);
  setFocusPolicy(Qt::StrongFocus);
}

CellView3D::~CellView3D() { d->host.shutdown(); }

bool CellView3D::platformSupported() { return DoorPathView3D::platformSupported(); }

void CellView3D::setCell(const cell::Cell& c) {
  d->cell = c;
  d->arm->setRobot(c.robot, c.conveyor.surface_z - view3d::CellScenery::kFloorDepth);
  d->scenery->setCell(c, d->arm->topZ());
  // The column stands on the scenery's floor (below the lowest belt or place point).
  d->arm->setRobot(c.robot, d->scenery->floorZ());
  d->liveArm->setRobot(c.robot, d->scenery->floorZ());
  d->updateArm();
  d->updateLive();
  d->updatePieces();
  if (!d->cameraSet) d->applyPreset();
  d->host.update();
}

const cell::Cell& CellView3D::cell() const { return d->cell; }

void CellView3D::setFrame(const CellFrame& frame) {
  d->frame = frame;
  d->updateArm();
  d->updatePieces();
  d->updateTube();
  d->host.update();
}

const CellFrame& CellView3D::frame() const { return d->frame; }

void CellView3D::setLivePose(const LiveRobotPose& pose) {
  if (pose == d->live) return;
  d->live = pose;
  d->updateLive();
  d->host.update();
}

const LiveRobotPose& CellView3D::livePose() const { return d->live; }

std::optional<kinematics::JointVector> CellView3D::liveJoints() const {
  if (!d->liveArm->isVisible()) return std::nullopt;
  return d->liveArm->joints();
}

QString CellView3D::liveText() const { return d->liveLine; }

void CellView3D::setCameraPreset(CameraPreset preset) {
  d->preset = preset;
  d->applyPreset();
  d->host.update();
}

CellView3D::CameraPreset CellView3D::cameraPreset() const { return d->preset; }

void CellView3D::setGridVisible(bool visible) {
  d->scenery->setGridVisible(visible);
  d->host.update();
}

void CellView3D::setAxesVisible(bool visible) {
  d->scenery->setAxesVisible(visible);
  d->host.update();
}

path::Point3 CellView3D::drawnToolTip() const { return d->arm->toolTip(); }
path::Point3 CellView3D::drawnLiveToolTip() const { return d->liveArm->toolTip(); }
std::array<path::Point3, 3> CellView3D::drawnJointAxes() const { return d->arm->jointAxes(); }
std::array<int, sim::kWorkpieceKindCount> CellView3D::drawnWorkpieces() const { return d->glyphs->counts(); }
int CellView3D::pathPointCount() const { return d->pathPoints; }

std::array<double, 6> CellView3D::cameraPose() const {
  double p[3], f[3];
  d->renderer()->GetActiveCamera()->GetPosition(p);
  d->renderer()->GetActiveCamera()->GetFocalPoint(f);
  return {p[0], p[1], p[2], f[0], f[1], f[2]};
}

QPointF CellView3D::projectToWidget(const path::Point3& p) const {
  auto* r = d->renderer();
  // The renderer's size follows the last resizeGL (the device-pixel size of the widget).
  r->SetWorldPoint(p.x, p.y, p.z, 1.0);
  r->WorldToDisplay();
  double disp[3];
  r->GetDisplayPoint(disp);
  const double dpr = devicePixelRatioF();
  const double h = static_cast<double>(r->GetSize()[1]);
  return {disp[0] / dpr, (h - disp[1]) / dpr};
}

int CellView3D::frameCount() const { return d->frames; }
int CellView3D::sceneryRenderCount() const { return d->host.staticRenders(); }
double CellView3D::lastFrameMs() const { return d->lastMs; }
void CellView3D::setFrameTiming(bool finish) { d->host.setFinishFrames(finish); }
QImage CellView3D::grabFramebuffer() { return d->host.grabFramebuffer(); }
void CellView3D::paintEvent(QPaintEvent*) { d->host.update(); }

void CellView3D::mousePressEvent(QMouseEvent* e) { d->host.mousePress(e); }
void CellView3D::mouseReleaseEvent(QMouseEvent* e) { d->host.mouseRelease(e); }
void CellView3D::mouseMoveEvent(QMouseEvent* e) { d->host.mouseMove(e); }
void CellView3D::wheelEvent(QWheelEvent* e) { d->host.wheel(e); }
void CellView3D::mouseDoubleClickEvent(QMouseEvent*) { setCameraPreset(CameraPreset::Iso); }

void CellView3D::keyPressEvent(QKeyEvent* e) {
  switch (e->key()) {
    case Qt::Key_T:
      setCameraPreset(CameraPreset::Top);
      break;
    case Qt::Key_F:
      setCameraPreset(CameraPreset::Front);
      break;
    case Qt::Key_I:
      setCameraPreset(CameraPreset::Iso);
      break;
    default:
      QWidget::keyPressEvent(e);
  }
}

}  // namespace pickline::widgets
