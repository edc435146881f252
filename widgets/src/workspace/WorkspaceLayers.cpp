// The layer stack of the 2D workspace view and the extents the layers and the view share.
#include <algorithm>

#include "workspace/WorkspaceLayer.h"

namespace pickline::widgets::workspace {

std::unique_ptr<WorkspaceLayer> makeGridLayer();
std::unique_ptr<WorkspaceLayer> makeBeltLayer();
std::unique_ptr<WorkspaceLayer> makeCameraLayer();
std::unique_ptr<WorkspaceLayer> makeWorkspaceAnnulusLayer();
std::unique_ptr<WorkspaceLayer> makePickAreaLayer();
std::unique_ptr<WorkspaceLayer> makeRobotBaseLayer();
std::unique_ptr<WorkspaceLayer> makePartCirclesLayer();
std::unique_ptr<WorkspaceLayer> makeIntervalLayer();
std::unique_ptr<WorkspaceLayer> makeCriticalPointLayer();
std::unique_ptr<WorkspaceLayer> makePickLayer();
std::unique_ptr<WorkspaceLayer> makeTrackingLayer();
std::unique_ptr<WorkspaceLayer> makeEffectorWorkpieceLayer();
std::unique_ptr<WorkspaceLayer> makeLabelLayer();
std::unique_ptr<WorkspaceLayer> makeLegendLayer();
std::unique_ptr<WorkspaceLayer> makeScaleBarLayer();
std::unique_ptr<WorkspaceLayer> makeStatusLayer();

namespace {
constexpr std::size_t kLivePoseLayerIndex = 12;  // in defaultWorkspaceLayers()
}  // namespace

std::vector<std::unique_ptr<WorkspaceLayer>> staticWorkspaceLayers() {
  auto layers = defaultWorkspaceLayers();
  layers.erase(layers.begin() + kLivePoseLayerIndex);
  return layers;
}

std::vector<std::unique_ptr<WorkspaceLayer>> defaultWorkspaceLayers() {
  std::vector<std::unique_ptr<WorkspaceLayer>> layers;
  layers.push_back(makeGridLayer());
  layers.push_back(makeBeltLayer());
  layers.push_back(makeCameraLayer());
  layers.push_back(makeWorkspaceAnnulusLayer());
  layers.push_back(makePickAreaLayer());
  layers.push_back(makeRobotBaseLayer());
  layers.push_back(makePartCirclesLayer());
  layers.push_back(makeIntervalLayer());
  layers.push_back(makeCriticalPointLayer());
  layers.push_back(makePickLayer());
  layers.push_back(makeTrackingLayer());
  layers.push_back(makeEffectorWorkpieceLayer());
  layers.push_back(makeLivePoseLayer());  // kLivePoseLayerIndex
  layers.push_back(makeLabelLayer());
  layers.push_back(makeLegendLayer());
  layers.push_back(makeScaleBarLayer());
  layers.push_back(makeStatusLayer());
  return layers;
}

const pick::PredictionResult* LayerContext::prediction(pick::Method m) const {
  for (const auto& p : scene.predictions)
    if (p.method == m) return &p;
  return nullptr;
}

// Conveyor I from its entry past the camera and the pick area, for either direction of travel
// (cell frame: a -x belt enters at its high-x end).
namespace {
bool beltForward(const WorkspaceScene& scene) {
  return scene.cell.conveyor.direction == cell::BeltDirection::PositiveX;
}
}  // namespace

double inputBeltStartX(const WorkspaceScene& scene) {
  const auto& a = scene.input.area;
  return beltForward(scene) ? std::min(scene.cell.conveyor.entry_x, scene.cell.camera.fov_x_min - 100.0)
                            : std::min(a.x_min, a.base.x - a.r_max) - 200.0;
}

double inputBeltEndX(const WorkspaceScene& scene) {
  const auto& a = scene.input.area;
  return beltForward(scene) ? std::max(a.x_max, a.base.x + a.r_max) + 200.0
                            : std::max(scene.cell.conveyor.entry_x, scene.cell.camera.fov_x_max + 100.0);
}

double inputBeltDownstreamX(const WorkspaceScene& scene) {
  return beltForward(scene) ? inputBeltEndX(scene) : inputBeltStartX(scene);
}

std::pair<double, double> outputBeltX(const WorkspaceScene& scene) {
  double lo = 1e300, hi = -1e300;
  for (const auto& p : scene.cell.output.place_points) {
    lo = std::min(lo, p.x);
    hi = std::max(hi, p.x);
  }
  if (lo > hi) lo = hi = scene.input.area.base.x;
  return {lo - 300.0, hi + 300.0};
}

WorkspaceViewport::WorldRect sceneBounds(const WorkspaceScene& scene) {
  const auto& a = scene.input.area;
  WorkspaceViewport::WorldRect b{a.base.x - a.r_max, a.base.x + a.r_max, a.base.y - a.r_max,
                                 a.base.y + a.r_max};
  const auto span = cell::belt_span(scene.cell.conveyor);
  b.x0 = std::min(b.x0, inputBeltStartX(scene));
  b.x1 = std::max(b.x1, inputBeltEndX(scene));
  b.y0 = std::min(b.y0, span.y_min);
  b.y1 = std::max(b.y1, span.y_max);
  for (const auto& p : {scene.input.effector, scene.input.workpiece}) {
    b.x0 = std::min(b.x0, p.x);
    b.x1 = std::max(b.x1, p.x);
    b.y0 = std::min(b.y0, p.y);
    b.y1 = std::max(b.y1, p.y);
  }
  return b;
}

QColor partColor(motion::Part part) {
  switch (part) {
    case motion::Part::I:
      return {0xe7, 0x6f, 0x51};
    case motion::Part::I_II:
      return {0xe9, 0xc4, 0x6a};
    case motion::Part::II:
      return {0x2a, 0x9d, 0x8f};
    case motion::Part::III:
      return {0x3a, 0x6e, 0xa5};
  }
  return Qt::gray;
}

QString partName(motion::Part p) {
  const auto s = motion::to_string(p);
  return QString::fromLatin1(s.data(), static_cast<qsizetype>(s.size()));
}

QString criticalName(const pick::CriticalPoints& points, char label) {
  for (std::size_t i = 0; i < points.point_count; ++i)
    if (points.points[i].label == label) return QStringLiteral("c%1").arg(i + 1);
  return QStringLiteral("c?");
}

}  // namespace pickline::widgets::workspace
