#include "view3d/CellScenery.h"

#include <vtkActor.h>
#include <vtkAxesActor.h>
#include <vtkCamera.h>
#include <vtkCaptionActor2D.h>
#include <vtkCellArray.h>
#include <vtkCubeAxesActor.h>
#include <vtkCubeSource.h>
#include <vtkCylinderSource.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTextProperty.h>
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "pickline/kinematics/scara.hpp"

namespace pickline::widgets::view3d {

namespace {

vtkSmartPointer<vtkActor> actorOf(vtkPolyData* data, double r, double g, double b, double opacity = 1.0) {
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(data);
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(r, g, b);
  actor->GetProperty()->SetOpacity(opacity);
  return actor;
}

vtkSmartPointer<vtkPolyData> box(double x0, double x1, double y0, double y1, double z0, double z1) {
  vtkNew<vtkCubeSource> cube;
  cube->SetBounds(x0, x1, y0, y1, z0, z1);
  cube->Update();
  return cube->GetOutput();
}

vtkSmartPointer<vtkPolyData> disc(double x, double y, double z0, double z1, double radius) {
  vtkNew<vtkCylinderSource> cyl;
  cyl->SetRadius(radius);
  cyl->SetHeight(z1 - z0);
  cyl->SetResolution(32);
  vtkNew<vtkTransform> t;
  t->Translate(x, y, 0.5 * (z0 + z1));
  t->RotateX(90.0);
  vtkNew<vtkTransformPolyDataFilter> f;
  f->SetTransform(t);
  f->SetInputConnection(cyl->GetOutputPort());
  f->Update();
  return f->GetOutput();
}

// Line segments as one polydata.
struct Lines {
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> cells;
  void add(double x0, double y0, double z0, double x1, double y1, double z1) {
    const vtkIdType a = points->InsertNextPoint(x0, y0, z0);
    const vtkIdType b = points->InsertNextPoint(x1, y1, z1);
    const vtkIdType ids[2] = {a, b};
    cells->InsertNextCell(2, ids);
  }
  vtkSmartPointer<vtkPolyData> data() {
    auto p = vtkSmartPointer<vtkPolyData>::New();
    p->SetPoints(points);
    p->SetLines(cells);
    return p;
  }
};

// The pick area on the belt surface: for columns x in the window, the y intervals of the annulus
// r_min <= |p - base| <= r_max that lie on the belt, joined column to column by quads.
vtkSmartPointer<vtkPolyData> pickAreaMesh(const pick::PickArea& a, double yMin, double yMax, double z) {
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> quads;
  const int columns = 160;
  struct Interval {
    double lo, hi;
  };
  auto intervals = [&](double x) {
    const double dx = x - a.base.x;
    std::array<Interval, 2> out{Interval{1, 0}, Interval{1, 0}};
    if (std::abs(dx) > a.r_max) return out;
    const double outer = std::sqrt(a.r_max * a.r_max - dx * dx);
    const double inner = std::abs(dx) < a.r_min ? std::sqrt(a.r_min * a.r_min - dx * dx) : 0.0;
    out[0] = {std::max(a.base.y + inner, yMin), std::min(a.base.y + outer, yMax)};
    out[1] = {std::max(a.base.y - outer, yMin), std::min(a.base.y - inner, yMax)};
    return out;
  };
  const double x0 = a.x_min, x1 = a.x_max;
  for (int i = 0; i < columns; ++i) {
    const double xa = x0 + (x1 - x0) * i / columns, xb = x0 + (x1 - x0) * (i + 1) / columns;
    const auto ia = intervals(xa), ib = intervals(xb);
    for (int k = 0; k < 2; ++k) {
      if (!(ia[k].hi > ia[k].lo) || !(ib[k].hi > ib[k].lo)) continue;
      const vtkIdType p0 = pts->InsertNextPoint(xa, ia[k].lo, z), p1 = pts->InsertNextPoint(xb, ib[k].lo, z),
                      p2 = pts->InsertNextPoint(xb, ib[k].hi, z), p3 = pts->InsertNextPoint(xa, ia[k].hi, z);
      const vtkIdType q[4] = {p0, p1, p2, p3};
      quads->InsertNextCell(4, q);
    }
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(pts);
  poly->SetPolys(quads);
  return poly;
}

}  // namespace

struct CellScenery::Private {
  vtkRenderer* renderer{nullptr};
  vtkRenderer* overlay{nullptr};
  std::vector<vtkSmartPointer<vtkProp>> props, overlayProps;
  std::vector<vtkSmartPointer<vtkActor>> gridActors;
  vtkNew<vtkCubeAxesActor> axes;
  vtkNew<vtkAxesActor> triad;
  double floor{-260.0};
  std::array<double, 6> bounds{-1000, 1000, -500, 700, -260, 400};
  std::array<double, 2> belt{-1200, 900};
  bool gridVisible{true}, axesVisible{true};

  void add(vtkSmartPointer<vtkProp> p) {
    renderer->AddViewProp(p);
    props.push_back(std::move(p));
  }
  void addOverlay(vtkSmartPointer<vtkProp> p) {
    overlay->AddViewProp(p);
    overlayProps.push_back(std::move(p));
  }
  void clear() {
    for (auto& p : props) renderer->RemoveViewProp(p);
    for (auto& p : overlayProps) overlay->RemoveViewProp(p);
    props.clear();
    overlayProps.clear();
    gridActors.clear();
  }
};

CellScenery::CellScenery(vtkRenderer* renderer, vtkRenderer* overlay) : d(std::make_unique<Private>()) {
  d->renderer = renderer;
  d->overlay = overlay;
}

CellScenery::~CellScenery() { d->clear(); }

void CellScenery::setCell(const cell::Cell& c, double armTopZ) {
  d->clear();
  const auto& conv = c.conveyor;
  const auto span = cell::belt_span(conv);
  const auto ws = kinematics::workspace(c.robot);
  const pick::PickArea area{{c.robot.base.x, c.robot.base.y}, ws.r_min, ws.r_max, c.pick_window.x_min,
                            c.pick_window.x_max};
  double lowest = conv.surface_z;
  for (const auto& p : c.output.place_points) lowest = std::min(lowest, p.z);
  d->floor = lowest - kFloorDepth;
  const double zBelt = conv.surface_z;

  // Conveyor I: from upstream of the entry and the camera to past the workspace.
  const double bx0 = std::min({conv.entry_x, c.camera.fov_x_min - 150.0, area.x_min - 250.0,
                               area.base.x - area.r_max - 150.0});
  const double bx1 = std::max({conv.entry_x, c.camera.fov_x_max + 150.0, area.x_max + 250.0,
                               area.base.x + area.r_max + 150.0});
  d->belt = {bx0, bx1};
  d->add(actorOf(box(bx0, bx1, span.y_min, span.y_max, zBelt - 6.0, zBelt), 0.23, 0.24, 0.26));  // belt
  d->add(actorOf(box(bx0 - 20, bx1 + 20, span.y_min - 25, span.y_min, zBelt - 60, zBelt + 12), 0.62, 0.64,
                 0.67));  // side rails
  d->add(actorOf(box(bx0 - 20, bx1 + 20, span.y_max, span.y_max + 25, zBelt - 60, zBelt + 12), 0.62, 0.64, 0.67));
  for (double x : {bx0 + 40.0, 0.5 * (bx0 + bx1), bx1 - 40.0})
    for (double y : {span.y_min - 20.0, span.y_max + 5.0})
      d->add(actorOf(box(x - 8, x + 8, y, y + 15, d->floor, zBelt - 60), 0.5, 0.52, 0.55));
  // Camera field of view: a translucent box above the belt.
  d->addOverlay(actorOf(box(c.camera.fov_x_min, c.camera.fov_x_max, span.y_min, span.y_max, zBelt, zBelt + 150.0),
                        0.12, 0.47, 0.71, 0.13));
  d->add(actorOf(box(0.5 * (c.camera.fov_x_min + c.camera.fov_x_max) - 30, 0.5 * (c.camera.fov_x_min + c.camera.fov_x_max) + 30,
                     conv.center_y - 30, conv.center_y + 30, zBelt + 150.0, zBelt + 190.0),
                 0.15, 0.18, 0.22));  // the camera body
  // Pick area on the belt and the pick window's limits.
  d->addOverlay(actorOf(pickAreaMesh(area, span.y_min, span.y_max, zBelt + 0.6), 0.45, 0.75, 0.35, 0.55));
  {
    Lines l;
    for (double x : {area.x_min, area.x_max}) l.add(x, span.y_min - 30, zBelt + 1.0, x, span.y_max + 30, zBelt + 1.0);
    auto a = actorOf(l.data(), 0.85, 0.5, 0.12);
    a->GetProperty()->SetLineWidth(2.5);
    d->add(a);
  }
  // Conveyor II and the place points.
  if (!c.output.place_points.empty()) {
    double px0 = 1e300, px1 = -1e300, zOut = c.output.place_points.front().z;
    for (const auto& p : c.output.place_points) {
      px0 = std::min(px0, p.x);
      px1 = std::max(px1, p.x);
      d->add(actorOf(disc(p.x, p.y, p.z - 0.5, p.z + 1.5, 16.0), 0.25, 0.25, 0.28));
      d->add(actorOf(disc(p.x, p.y, p.z + 1.5, p.z + 2.5, 6.0), 0.95, 0.85, 0.2));
    }
    const double y0 = c.output.center_y - 0.5 * c.output.belt_width, y1 = c.output.center_y + 0.5 * c.output.belt_width;
    d->add(actorOf(box(px0 - 300, px1 + 300, y0, y1, zOut - 8.0, zOut - 0.5), 0.55, 0.57, 0.6));
    d->add(actorOf(box(px0 - 320, px1 + 320, y0 - 20, y0, zOut - 50, zOut + 10), 0.7, 0.72, 0.75));
    d->add(actorOf(box(px0 - 320, px1 + 320, y1, y1 + 20, zOut - 50, zOut + 10), 0.7, 0.72, 0.75));
    for (double x : {px0 - 280, px1 + 280})
      d->add(actorOf(box(x - 8, x + 8, y0 - 18, y0 - 3, d->floor, zOut - 50), 0.5, 0.52, 0.55));
  }

  // Extent: belts, workspace disc, arm top.
  std::array<double, 6> b{bx0, bx1, std::min(span.y_min - 30, area.base.y - area.r_max), std::max(span.y_max + 30, area.base.y + area.r_max),
                          d->floor, std::max(armTopZ, zBelt + 190.0)};
  for (const auto& p : c.output.place_points) {
    b[2] = std::min(b[2], p.y - 0.5 * c.output.belt_width);
    b[3] = std::max(b[3], p.y + 0.5 * c.output.belt_width);
  }
  d->bounds = b;

  // Floor grid at 100 mm (every 500 mm darker), covering the extent.
  {
    Lines minor, major;
    const double gx0 = std::floor(b[0] / 500.0) * 500.0, gx1 = std::ceil(b[1] / 500.0) * 500.0;
    const double gy0 = std::floor(b[2] / 500.0) * 500.0, gy1 = std::ceil(b[3] / 500.0) * 500.0;
    const double z = d->floor;
    for (double x = gx0; x <= gx1 + 1e-6; x += 100.0)
      (std::fmod(std::abs(x), 500.0) < 1e-6 ? major : minor).add(x, gy0, z, x, gy1, z);
    for (double y = gy0; y <= gy1 + 1e-6; y += 100.0)
      (std::fmod(std::abs(y), 500.0) < 1e-6 ? major : minor).add(gx0, y, z, gx1, y, z);
    auto a = actorOf(minor.data(), 0.78, 0.80, 0.83);
    auto m = actorOf(major.data(), 0.58, 0.61, 0.66);
    m->GetProperty()->SetLineWidth(1.5);
    d->gridActors = {a, m};
    d->add(a);
    d->add(m);
  }
  // Axes with ticks in mm around the cell, and a triad at the origin of the cell frame.
  d->axes->SetBounds(b[0], b[1], b[2], b[3], b[4], b[5]);
  d->axes->SetCamera(d->renderer->GetActiveCamera());
  d->axes->SetXTitle("x [mm]");
  d->axes->SetYTitle("y [mm]");
  d->axes->SetZTitle("z [mm]");
  d->axes->SetXLabelFormat("%.0f");
  d->axes->SetYLabelFormat("%.0f");
  d->axes->SetZLabelFormat("%.0f");
  d->axes->SetFlyModeToOuterEdges();
  d->axes->SetLabelScaling(false, 0, 0, 0);  // labels in mm, not "x10^3"
  d->axes->SetScreenSize(9.0);
  d->axes->SetLabelOffset(12.0);
  d->axes->SetTitleOffset(18.0);
  for (int i = 0; i < 3; ++i) {
    d->axes->GetTitleTextProperty(i)->SetColor(0.2, 0.2, 0.25);
    d->axes->GetLabelTextProperty(i)->SetColor(0.25, 0.25, 0.3);
  }
  d->axes->GetXAxesLinesProperty()->SetColor(0.35, 0.35, 0.4);
  d->axes->GetYAxesLinesProperty()->SetColor(0.35, 0.35, 0.4);
  d->axes->GetZAxesLinesProperty()->SetColor(0.35, 0.35, 0.4);
  d->axes->SetVisibility(d->axesVisible ? 1 : 0);
  d->add(vtkSmartPointer<vtkProp>(d->axes.GetPointer()));
  d->triad->SetTotalLength(150.0, 150.0, 150.0);
  d->triad->SetShaftTypeToCylinder();
  d->triad->SetCylinderRadius(0.02);
  d->triad->SetConeRadius(0.25);
  // At the grid's front-left corner (x min, y min), without labels (red x, green y,
  // blue z; the cube axes carry the titles): at the cell origin it would stand in the column.
  d->triad->SetAxisLabels(0);
  vtkNew<vtkTransform> tt;
  tt->Translate(std::floor(b[0] / 100.0) * 100.0, std::floor(b[2] / 100.0) * 100.0, d->floor + 1.0);
  d->triad->SetUserTransform(tt);
  for (auto* cap : {d->triad->GetXAxisCaptionActor2D(), d->triad->GetYAxisCaptionActor2D(),
                    d->triad->GetZAxisCaptionActor2D()}) {
    cap->GetCaptionTextProperty()->SetColor(0.15, 0.15, 0.2);
    cap->GetCaptionTextProperty()->ShadowOff();
    cap->GetCaptionTextProperty()->SetFontSize(14);
  }
  d->triad->SetVisibility(d->axesVisible ? 1 : 0);
  d->add(vtkSmartPointer<vtkProp>(d->triad.GetPointer()));
  for (auto& a : d->gridActors) a->SetVisibility(d->gridVisible ? 1 : 0);
}

double CellScenery::floorZ() const { return d->floor; }
std::array<double, 6> CellScenery::bounds() const { return d->bounds; }
std::array<double, 2> CellScenery::beltX() const { return d->belt; }

void CellScenery::setGridVisible(bool visible) {
  d->gridVisible = visible;
  for (auto& a : d->gridActors) a->SetVisibility(visible ? 1 : 0);
}

void CellScenery::setAxesVisible(bool visible) {
  d->axesVisible = visible;
  d->axes->SetVisibility(visible ? 1 : 0);
  d->triad->SetVisibility(visible ? 1 : 0);
}

}  // namespace pickline::widgets::view3d
