#include "view3d/ArmAssembly.h"

#include <vtkActor.h>
#include <vtkCubeSource.h>
#include <vtkCylinderSource.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace pickline::widgets::view3d {

namespace {

constexpr double kToolLength = 40.0;  // TCP -> quill flange [mm]
constexpr double kDeg = 180.0 / std::numbers::pi;

// Which transform of the chain a part hangs on.
enum class Frame { Base, Link1, Link2, Quill, Tool };

struct Colour {
  double r, g, b;
};

vtkSmartPointer<vtkPolyData> boxData(double x0, double x1, double y0, double y1, double z0, double z1) {
  vtkNew<vtkCubeSource> cube;
  cube->SetBounds(x0, x1, y0, y1, z0, z1);
  cube->Update();
  return cube->GetOutput();
}

// Vertical cylinder with its axis at (cx, cy), from z0 to z1.
vtkSmartPointer<vtkPolyData> cylinderData(double cx, double cy, double radius, double z0, double z1, int sides = 40) {
  vtkNew<vtkCylinderSource> cyl;
  cyl->SetRadius(radius);
  cyl->SetHeight(std::max(z1 - z0, 1e-3));
  cyl->SetResolution(sides);
  vtkNew<vtkTransform> t;
  t->Translate(cx, cy, 0.5 * (z0 + z1));
  t->RotateX(90.0);  // VTK's cylinder stands along y
  vtkNew<vtkTransformPolyDataFilter> f;
  f->SetTransform(t);
  f->SetInputConnection(cyl->GetOutputPort());
  f->Update();
  return f->GetOutput();
}

}  // namespace

struct ArmAssembly::Private {
  vtkRenderer* renderer{nullptr};
  bool ghost{false};
  bool visible{true};
  bool dimmed{false};
  bool stale{false};
  kinematics::ScaraParameters robot;
  kinematics::JointVector q{kinematics::JointVector::Zero()};
  double zLink1{0.0}, zLink2{0.0}, zTop{0.0};
  struct Part {
    vtkSmartPointer<vtkActor> actor;
    Frame frame;
    Colour colour;
  };
  std::vector<Part> parts;
  vtkNew<vtkTransform> tBase, t1, t2, tQuill, tTool;

  vtkTransform* transformOf(Frame f) {
    switch (f) {
      case Frame::Base:
        return tBase;
      case Frame::Link1:
        return t1;
      case Frame::Link2:
        return t2;
      case Frame::Quill:
        return tQuill;
      case Frame::Tool:
        return tTool;
    }
    return tBase;
  }

  void add(vtkPolyData* data, Frame frame, Colour c) {
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(data);
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->SetUserTransform(transformOf(frame));
    actor->GetProperty()->SetSpecular(ghost ? 0.0 : 0.25);
    actor->GetProperty()->SetSpecularPower(20.0);
    renderer->AddActor(actor);
    parts.push_back({actor, frame, c});
  }

  void clear() {
    for (auto& p : parts) renderer->RemoveActor(p.actor);
    parts.clear();
  }

  void applyStyle() {
    for (auto& p : parts) {
      auto* prop = p.actor->GetProperty();
      if (ghost && stale) {
        prop->SetColor(0.55, 0.55, 0.57);  // the 2D view's stale grey
        prop->SetOpacity(0.3);
      } else if (ghost) {
        prop->SetColor(1.0, 0.55, 0.12);
        prop->SetOpacity(0.42);
      } else {
        const double k = dimmed ? 0.6 : 1.0;
        prop->SetColor(p.colour.r * k + (1 - k) * 0.8, p.colour.g * k + (1 - k) * 0.8, p.colour.b * k + (1 - k) * 0.8);
        prop->SetOpacity(dimmed ? 0.55 : 1.0);
      }
      p.actor->SetVisibility(visible ? 1 : 0);
    }
  }

  // The chain of the file comment, evaluated for the present joints.
  void pose() {
    const auto& b = robot.base;
    const double a1 = robot.link_lengths[0], a2 = robot.link_lengths[1];
    tBase->Identity();
    tBase->Translate(b.x, b.y, 0.0);
    tBase->RotateZ(b.yaw * kDeg);
    t1->Identity();
    t1->Concatenate(tBase->GetMatrix());
    t1->RotateZ(q[0] * kDeg);
    t2->Identity();
    t2->Concatenate(t1->GetMatrix());
    t2->Translate(a1, 0.0, 0.0);
    t2->RotateZ(q[1] * kDeg);
    tQuill->Identity();
    tQuill->Concatenate(t2->GetMatrix());
    tQuill->Translate(a2, 0.0, b.z + q[2]);
    tTool->Identity();
    tTool->Concatenate(tQuill->GetMatrix());
    tTool->RotateZ(q[3] * kDeg);
    for (auto& p : parts) p.actor->Modified();
  }
};

ArmAssembly::ArmAssembly(vtkRenderer* renderer, bool ghost) : d(std::make_unique<Private>()) {
  d->renderer = renderer;
  d->ghost = ghost;
}

ArmAssembly::~ArmAssembly() { d->clear(); }

void ArmAssembly::setRobot(const kinematics::ScaraParameters& robot, double floorZ) {
  d->clear();
  d->robot = robot;
  const double a1 = robot.link_lengths[0], a2 = robot.link_lengths[1];
  const auto& lim = robot.joint_limits[kinematics::kZJoint];
  const double stroke = std::max(lim.max - lim.min, 10.0);
  // Link heights: link 1 just above the quill flange at the top of the stroke, link 2 on it.
  d->zLink1 = robot.base.z + lim.max + kToolLength + 10.0;
  const double t1 = 50.0, t2 = 45.0;
  d->zLink2 = d->zLink1 + t1;
  d->zTop = d->zLink2 + t2;
  const double w1 = std::clamp(0.36 * a1, 30.0, 120.0), w2 = std::clamp(0.34 * a2, 26.0, 100.0);
  const Colour column{0.32, 0.35, 0.42}, link{0.90, 0.91, 0.93}, housing{0.72, 0.74, 0.78}, quill{0.66, 0.68, 0.72},
      cup{0.13, 0.13, 0.14}, fin{0.95, 0.55, 0.10};
  // Column (base frame: it does not turn with q1) and the joint-1 housing.
  d->add(cylinderData(0.0, 0.0, std::max(w1 * 0.65, 45.0), floorZ, d->zLink1, 48), Frame::Base, column);
  d->add(boxData(-110.0, 110.0, -110.0, 110.0, floorZ, floorZ + 25.0), Frame::Base, column);
  d->add(cylinderData(0.0, 0.0, w1 * 0.5, d->zLink1, d->zLink2), Frame::Link1, housing);
  // Link 1 and the elbow housing spanning both links.
  d->add(boxData(0.0, a1, -0.5 * w1, 0.5 * w1, d->zLink1, d->zLink2), Frame::Link1, link);
  d->add(cylinderData(a1, 0.0, w1 * 0.5, d->zLink1, d->zLink2), Frame::Link1, link);
  d->add(cylinderData(0.0, 0.0, w2 * 0.5 + 4.0, d->zLink2, d->zTop + 6.0), Frame::Link2, housing);
  // Link 2 and the wrist housing the quill runs through.
  d->add(boxData(0.0, a2, -0.5 * w2, 0.5 * w2, d->zLink2, d->zTop), Frame::Link2, link);
  d->add(cylinderData(a2, 0.0, w2 * 0.5, d->zLink2, d->zTop), Frame::Link2, link);
  // Quill (ball-screw spline): from the flange up, longer than the stroke.
  d->add(cylinderData(0.0, 0.0, 11.0, kToolLength, kToolLength + stroke + 90.0, 24), Frame::Quill, quill);
  // Tool: suction cup, adapter and a fin that shows the tool rotation (q4).
  d->add(cylinderData(0.0, 0.0, 9.0, 0.0, 14.0, 24), Frame::Tool, cup);
  d->add(cylinderData(0.0, 0.0, 15.0, 14.0, kToolLength, 24), Frame::Tool, housing);
  d->add(boxData(12.0, 42.0, -3.0, 3.0, 18.0, 34.0), Frame::Tool, fin);
  d->pose();
  d->applyStyle();
}

void ArmAssembly::setJoints(const kinematics::JointVector& q) {
  d->q = q;
  d->pose();
}

const kinematics::JointVector& ArmAssembly::joints() const { return d->q; }

void ArmAssembly::setVisible(bool visible) {
  d->visible = visible;
  d->applyStyle();
}

bool ArmAssembly::isVisible() const { return d->visible; }

void ArmAssembly::setDimmed(bool dimmed) {
  if (dimmed == d->dimmed) return;
  d->dimmed = dimmed;
  d->applyStyle();
}

void ArmAssembly::setStale(bool stale) {
  if (stale == d->stale) return;
  d->stale = stale;
  d->applyStyle();
}

bool ArmAssembly::isStale() const { return d->stale; }

path::Point3 ArmAssembly::toolTip() const {
  double p[3] = {0.0, 0.0, 0.0};
  d->tTool->TransformPoint(p, p);
  return {p[0], p[1], p[2]};
}

std::array<path::Point3, 3> ArmAssembly::jointAxes() const {
  std::array<path::Point3, 3> out;
  vtkTransform* ts[3] = {d->t1, d->t2, d->tQuill};
  for (int i = 0; i < 3; ++i) {
    double p[3] = {0.0, 0.0, 0.0};
    if (i < 2) p[2] = d->zLink1;
    ts[i]->TransformPoint(p, p);
    out[static_cast<std::size_t>(i)] = {p[0], p[1], i < 2 ? p[2] : d->zLink2};
  }
  return out;
}

double ArmAssembly::topZ() const { return d->zTop; }

}  // namespace pickline::widgets::view3d
