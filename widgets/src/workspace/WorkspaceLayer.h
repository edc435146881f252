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
};

//! What every layer sees while painting one frame.
struct LayerContext {
  const WorkspaceScene& scene;
  const WorkspaceViewport& viewport;
  QRectF bounds;  //!< the widget's rectangle [px]
  QFont font;     //!< the widget's font
  QFont small;    //!< 0.9 x font
  QFont bold;     //!< font, bold
  std::vector<Label>& labels;

  void label(const QString& text, const QFont& f, const QColor& c, QPointF baseline) const {
    labels.push_back({text, f, c, baseline, {}, 0, false});
  }
  void label(const QString& text, const QFont& f, const QColor& c, const QRectF& rect, int flags) const {
    labels.push_back({text, f, c, {}, rect, flags, true});
  }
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

}  // namespace pickline::widgets::workspace
