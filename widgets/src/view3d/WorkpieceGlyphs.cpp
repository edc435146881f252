#include "view3d/WorkpieceGlyphs.h"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkGlyph3DMapper.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>

#include <numbers>

#include "WorkpieceOutline.h"

namespace pickline::widgets::view3d {

namespace {

// A prism: the outline extruded from z = 0 to z = h (caps and sides), with normals.
vtkSmartPointer<vtkPolyData> prism(const std::vector<pick::Point2>& outline, double h) {
  vtkNew<vtkPoints> pts;
  const auto n = static_cast<vtkIdType>(outline.size());
  for (const auto& p : outline) pts->InsertNextPoint(p.x, p.y, 0.0);
  for (const auto& p : outline) pts->InsertNextPoint(p.x, p.y, h);
  vtkNew<vtkCellArray> polys;
  std::vector<vtkIdType> cap(static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i) cap[static_cast<std::size_t>(i)] = n - 1 - i;  // bottom faces down
  polys->InsertNextCell(n, cap.data());
  for (vtkIdType i = 0; i < n; ++i) cap[static_cast<std::size_t>(i)] = n + i;
  polys->InsertNextCell(n, cap.data());
  for (vtkIdType i = 0; i < n; ++i) {
    const vtkIdType j = (i + 1) % n;
    const vtkIdType quad[4] = {i, j, n + j, n + i};
    polys->InsertNextCell(4, quad);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(pts);
  poly->SetPolys(polys);
  vtkNew<vtkPolyDataNormals> normals;
  normals->SetInputData(poly);
  normals->SetFeatureAngle(50.0);
  normals->SplittingOn();
  normals->ConsistencyOn();
  normals->Update();
  return normals->GetOutput();
}

}  // namespace

struct WorkpieceGlyphs::Private {
  struct Kind {
    vtkNew<vtkPoints> points;
    vtkNew<vtkDoubleArray> rotation;
    vtkNew<vtkUnsignedCharArray> colours;
    vtkNew<vtkPolyData> data;
    vtkNew<vtkGlyph3DMapper> mapper;
    vtkNew<vtkActor> actor;
    int count{0};
  };
  std::array<Kind, sim::kWorkpieceKindCount> kinds;
};

WorkpieceGlyphs::WorkpieceGlyphs(vtkRenderer* renderer) : d(std::make_unique<Private>()) {
  for (std::size_t k = 0; k < sim::kWorkpieceKindCount; ++k) {
    auto& kind = d->kinds[k];
    const auto wk = static_cast<sim::WorkpieceKind>(k);
    kind.rotation->SetName("rotation");
    kind.rotation->SetNumberOfComponents(3);
    kind.colours->SetName("colour");
    kind.colours->SetNumberOfComponents(3);
    kind.data->SetPoints(kind.points);
    kind.data->GetPointData()->AddArray(kind.rotation);
    kind.data->GetPointData()->AddArray(kind.colours);
    kind.mapper->SetInputData(kind.data);
    kind.mapper->SetSourceData(prism(workpieceOutline(wk, 24), workpieceThickness(wk)));
    kind.mapper->ScalingOff();
    kind.mapper->OrientOn();
    kind.mapper->SetOrientationModeToRotation();  // (x, y, z) rotation angles in degrees
    kind.mapper->SetOrientationArray("rotation");
    kind.mapper->SetScalarModeToUsePointFieldData();
    kind.mapper->SelectColorArray("colour");
    kind.mapper->SetColorModeToDirectScalars();
    kind.mapper->ScalarVisibilityOn();
    kind.actor->SetMapper(kind.mapper);
    kind.actor->GetProperty()->SetSpecular(0.2);
    // Closed, opaque prisms with outward faces: the faces turned away are hidden anyway, and culling
    // them before rasterization saves Mesa's software rasterizer about half of the pieces' triangles.
    kind.actor->GetProperty()->BackfaceCullingOn();
    renderer->AddActor(kind.actor);
  }
}

WorkpieceGlyphs::~WorkpieceGlyphs() = default;

void WorkpieceGlyphs::setWorkpieces(const std::vector<FrameWorkpiece>& pieces) {
  for (auto& kind : d->kinds) {
    kind.count = 0;
    kind.points->Reset();
    kind.rotation->Reset();
    kind.colours->Reset();
  }
  for (const auto& p : pieces) {
    auto& kind = d->kinds[static_cast<std::size_t>(p.kind)];
    kind.points->InsertNextPoint(p.position.x, p.position.y, p.position.z);
    const double rot[3] = {0.0, 0.0, p.orientation * 180.0 / std::numbers::pi};
    kind.rotation->InsertNextTuple(rot);
    Rgb c = workpieceColor(p.kind);
    if (p.status == sim::WorkpieceStatus::Missed) c = {(c.r + 2 * 110) / 3, (c.g + 2 * 110) / 3, (c.b + 2 * 110) / 3};
    const unsigned char rgb[3] = {static_cast<unsigned char>(c.r), static_cast<unsigned char>(c.g),
                                  static_cast<unsigned char>(c.b)};
    kind.colours->InsertNextTypedTuple(rgb);
    ++kind.count;
  }
  for (auto& kind : d->kinds) {
    kind.points->Modified();
    kind.rotation->Modified();
    kind.colours->Modified();
    kind.data->Modified();
    kind.actor->SetVisibility(kind.count > 0 ? 1 : 0);
  }
}

std::array<int, sim::kWorkpieceKindCount> WorkpieceGlyphs::counts() const {
  std::array<int, sim::kWorkpieceKindCount> out{};
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = d->kinds[k].count;
  return out;
}

path::Point3 WorkpieceGlyphs::drawnPosition(sim::WorkpieceKind kind, int i) const {
  const auto& k = d->kinds[static_cast<std::size_t>(kind)];
  if (i < 0 || i >= k.count) return {};
  double p[3];
  k.points->GetPoint(i, p);
  return {p[0], p[1], p[2]};
}

}  // namespace pickline::widgets::view3d
