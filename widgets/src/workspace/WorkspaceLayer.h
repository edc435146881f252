#pragma once
// Internal to pickline_widgets: the 2D workspace view paints a stack of layers, bottom to top
// (defaultWorkspaceLayers()). A layer draws one kind of thing from the scene through the
// viewport; text goes to the label list, which the label layer draws above all shapes, so label
// placement (collisions, priorities) lives in one place. New content (the robot arm, a live pose,
// simulated workpieces, a playback cursor) is a new layer.
#include <QColor>
#include <QFont>
#include <QRectF>
#include <QString>
#include <memory>
#include <optional>
#include <vector>

#include "pickline/widgets/WorkspaceScene.h"
#include "pickline/widgets/WorkspaceViewport.h"

class QPainter;

namespace pickline::widgets::workspace {

//! A text drawn by the label layer: at a baseline point, or inside a rectangle with alignment flags.
struct Label {
  QString text;
  QFont font;
  QColor color;
  QPointF baseline;  //!< left end of the baseline [px] (when not boxed)
  QRectF rect;       //!< box to align the text in [px] (when boxed)
  int flags{0};      //!< Qt::Alignment / Qt::TextFlag for rect
  bool boxed{false};
  QPointF anchor;    //!< the point labelled [px]: a colliding label is moved around it (not boxed)
  int priority{0};   //!< higher is placed first (keeps its preferred place)
};

//! Where the label layer put each label (its text's rectangle [px]); boxed labels keep theirs.
struct PlacedLabel {
  QString text;
  QRectF rect;
};

//! Places labels without overlap: each in priority order at the first of its preferred place and
//! the candidates around its anchor (right, left, above, below, at growing distances) whose
//! rectangle meets no label placed before and no obstacle (markers: E, D, base, points). A
//! label with no free place keeps its preferred one. Returns the placed rectangles, in the
//! order of `labels`; `labels`' baselines are updated.
std::vector<PlacedLabel> layoutLabels(std::vector<Label>& labels, const std::vector<QRectF>& obstacles);

//! What every layer sees while painting one frame.
struct LayerContext {
  const WorkspaceScene& scene;
  const WorkspaceViewport& viewport;
  QRectF bounds;  //!< the widget's rectangle [px]
  QFont font;     //!< the widget's font
  QFont small;    //!< 0.9 x font
  QFont bold;     //!< font, bold
  std::vector<Label>& labels;
  std::vector<QRectF>& obstacles;  //!< markers labels must not cover [px]

  //! A label with its baseline; `anchor` (default: the baseline) is the point it names.
  void label(const QString& text, const QFont& f, const QColor& c, QPointF baseline, int priority = 0,
             std::optional<QPointF> anchor = std::nullopt) const {
    labels.push_back({text, f, c, baseline, {}, 0, false, anchor.value_or(baseline), priority});
  }
  void label(const QString& text, const QFont& f, const QColor& c, const QRectF& rect, int flags) const {
    labels.push_back({text, f, c, {}, rect, flags, true, rect.center(), 100});
  }
  //! A marker [px] that labels keep clear of.
  void obstacle(const QRectF& r) const { obstacles.push_back(r); }
  [[nodiscard]] QPointF px(double x, double y) const { return viewport.toPixel(x, y); }
  [[nodiscard]] QPointF px(pick::Point2 p) const { return viewport.toPixel(p); }
  //! The prediction of method m in the scene, or nullptr.
  [[nodiscard]] const pick::PredictionResult* prediction(pick::Method m) const;
};

class WorkspaceLayer {
 public:
  virtual ~WorkspaceLayer() = default;
  virtual void paint(QPainter& p, const LayerContext& ctx) const = 0;
};

//! The view's layers in paint order: grid, belts, camera, workspace annulus, pick area, robot
//! base, part circles around E, workpiece path and intervals, critical points, picks, E and D,
//! labels, then the legend, scale bar and status overlays.
[[nodiscard]] std::vector<std::unique_ptr<WorkspaceLayer>> defaultWorkspaceLayers();
//! The layers that do not change with the live pose (defaultWorkspaceLayers() without the live
//! pose layer): the view paints them once into a cached image and the live layer over it.
[[nodiscard]] std::vector<std::unique_ptr<WorkspaceLayer>> staticWorkspaceLayers();
//! The live robot pose (tool, both links, its label), drawn every frame over the cache.
[[nodiscard]] std::unique_ptr<WorkspaceLayer> makeLivePoseLayer();
//! The rectangle a label's text covers [px] (boxed: its bounding rectangle in its box).
[[nodiscard]] QRectF labelRect(const Label& label);
//! Draws labels (after layoutLabels) as the label layer does.
void drawLabels(QPainter& p, const std::vector<Label>& labels);

// Extents of the drawn cell [mm, cell frame], shared by the belt layer and the view's fit:
// conveyor I's low-x and high-x ends (for a -x belt the entry is the high-x end) and its
// downstream end.
[[nodiscard]] double inputBeltStartX(const WorkspaceScene& scene);
[[nodiscard]] double inputBeltEndX(const WorkspaceScene& scene);
[[nodiscard]] double inputBeltDownstreamX(const WorkspaceScene& scene);
[[nodiscard]] std::pair<double, double> outputBeltX(const WorkspaceScene& scene);
//! Everything worth seeing: the workspace disc, the belt, E and D.
[[nodiscard]] WorkspaceViewport::WorldRect sceneBounds(const WorkspaceScene& scene);

//! Colour and name of an S-curve part (the intervals, R2 / R3 discs and the legend).
[[nodiscard]] QColor partColor(motion::Part part);
[[nodiscard]] QString partName(motion::Part part);

//! The name drawn for a critical point: "c1", "c2", ... in path order (the paper's letters A..G
//! would read as the effector E and the workpiece D next to them); the paper's letter is in the
//! tooltip. `label` is CriticalPoint::label.
[[nodiscard]] QString criticalName(const pick::CriticalPoints& points, char label);

}  // namespace pickline::widgets::workspace
