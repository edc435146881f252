// The 2D workspace view: input (drag E and D, pan, zoom, fit, tooltips) and the layer stack.
// What is where:
//   WorkspaceViewport            world (cell frame, mm, y up) <-> pixels
//   workspace/WorkspaceLayer.h   the layers, bottom to top, one file each (workspace/*Layer.cpp)
//   workspace/WorkspaceToolTips  what the tooltip says at a pixel
#include "pickline/widgets/WorkspaceView.h"

#include "pickline/cell/frames.hpp"

#include <QFontMetricsF>
#include <QHelpEvent>
#include <QImage>
#include <QMouseEvent>
#include <QPainter>
#include <QToolTip>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "workspace/PlaybackOverlay.h"
#include "workspace/WorkspaceLayer.h"
#include "workspace/WorkspaceToolTips.h"

namespace pickline::widgets {

WorkspaceScene makeWorkspaceScene(const cell::Cell& cell, const pick::PredictionInput& input,
                                  const Validation& inputValidation, const pick::CriticalPoints& critical,
                                  std::vector<pick::PredictionResult> predictions, pick::Method selected) {
  WorkspaceScene s;
  s.cell = cell;
  s.input = input;
  s.selected = selected;
  s.predictions = std::move(predictions);
  s.criticalValid = inputValidation.ok();
  if (s.criticalValid)
    s.critical = critical;
  else
    s.message = inputValidation.message;
  return s;
}

TrackingOverlay makeTrackingOverlay(const cell::Cell& cell, const pick::TrackingPickPlan& plan, double period) {
  TrackingOverlay o;
  o.planned = plan.planned();
  if (!o.planned) {
    o.reason = std::string(pick::to_string(plan.status));
    if (plan.status == pick::TrackingPickStatus::InvalidInput && !plan.error.message.empty())
      o.reason += ": " + plan.error.message;
    return o;
  }
  const cell::BeltFrame frame = cell::belt_frame(cell.conveyor);
  const auto toCell = [&](pick::Point2 p) {
    const cell::CellPoint c = frame.to_cell(p, 0.0);
    return pick::Point2{c.x, c.y};
  };
  o.meeting = toCell(plan.meeting);
  o.grip = toCell(plan.grip_point);
  const auto leave = plan.at(plan.leave_start), end = plan.at(plan.duration);
  o.leave = toCell({leave.x, leave.y});
  o.end = toCell({end.x, end.y});
  o.meetTime = plan.meet_time;
  o.gripStart = plan.grip_start;
  o.leaveStart = plan.leave_start;
  o.duration = plan.duration;
  const double step = std::max({period, plan.duration / 2000.0, 1e-5});
  const auto n = static_cast<std::size_t>(std::floor(plan.duration / step));
  o.path.reserve(n + 2);
  for (std::size_t k = 0; k <= n; ++k) {
    const auto s = plan.at(static_cast<double>(k) * step);
    o.path.push_back(toCell({s.x, s.y}));
  }
  o.path.push_back(o.end);
  return o;
}

std::string trajectoryCaseText(pick::TrajectoryCase c) {
  switch (c) {
    case pick::TrajectoryCase::None:
      return "D's path does not meet the pick area";
    case pick::TrajectoryCase::Alpha:
      return "case alpha: D's path in the area meets parts I, II and III";
    case pick::TrajectoryCase::Beta:
      return "case beta: D's path in the area meets parts II and III (not I)";
    case pick::TrajectoryCase::Gamma:
      return "case gamma: D's path in the area meets part III only";
  }
  return {};
}

struct WorkspaceView::Private {
  WorkspaceView* q{nullptr};
  WorkspaceScene scene;
  // The mapping follows the widget's current size (also while hidden, before any resize event).
  mutable WorkspaceViewport viewport;
  // Everything but the live pose is painted into `cache` when the scene, the viewport, the size or
  // the font change; a frame with only a new live pose (8 ms feedback, drawn at 30 frames/s) draws
  // the cache and the live layer (issue 9: the GUI's CPU with a live stream).
  std::vector<std::unique_ptr<workspace::WorkspaceLayer>> layers = workspace::staticWorkspaceLayers();
  std::unique_ptr<workspace::WorkspaceLayer> liveLayer = workspace::makeLivePoseLayer();
  std::vector<workspace::PlacedLabel> placedLabels;  // of the last paint (static, then live)
  std::vector<workspace::PlacedLabel> staticLabels;  // of the cached image
  QImage cache;
  quint64 generation{1};       // bumped by every change of what the static layers show
  quint64 cacheGeneration{0};  // the generation the cache shows
  QString cacheKey;            // viewport, size, pixel ratio and font of the cache
  quint64 staticPaints{0};
  bool fitted{false};
  bool userAdjusted{false};  // zoomed or panned since the last fit: resizing keeps the view
  enum class Drag { None, Effector, Workpiece, Pan } drag{Drag::None};
  QPointF lastPos;
  QPointF grabOffset;  // world offset between the grabbed object and the cursor
  std::optional<CellFrame> playback;  // drawn over the layers (workspace/PlaybackOverlay)

  void fit() {
    viewport.setViewSize(q->size());
    viewport.fit(workspace::sceneBounds(scene), 20.0);
    fitted = true;
    userAdjusted = false;
  }
  WorkspaceViewport& vp() const {
    viewport.setViewSize(q->size());
    return viewport;
  }
  [[nodiscard]] bool hits(pick::Point2 world, QPointF pos) const {
    const QPointF px = vp().toPixel(world);
    return std::hypot(px.x() - pos.x(), px.y() - pos.y()) <= 12;
  }
};

WorkspaceView::WorkspaceView(QWidget* parent) : QWidget(parent), d(std::make_unique<Private>()) {
  d->q = this;
  setMouseTracking(true);
  setAttribute(Qt::WA_OpaquePaintEvent);
  setFocusPolicy(Qt::StrongFocus);
}

WorkspaceView::~WorkspaceView() = default;

void WorkspaceView::setScene(const WorkspaceScene& scene) {
  LiveRobotPose live = std::move(d->scene.live);
  d->scene = scene;
  d->scene.live = std::move(live);
  ++d->generation;
  if (!d->fitted && width() > 50) d->fit();
  update();
}

const WorkspaceScene& WorkspaceView::scene() const { return d->scene; }

void WorkspaceView::setLivePose(const LiveRobotPose& pose) {
  if (pose == d->scene.live) return;
  d->scene.live = pose;
  update();
}

const LiveRobotPose& WorkspaceView::livePose() const { return d->scene.live; }
QPointF WorkspaceView::mapFromWorld(pick::Point2 p) const { return d->vp().toPixel(p); }
pick::Point2 WorkspaceView::mapToWorld(QPointF pixel) const { return d->vp().toWorld(pixel); }
double WorkspaceView::scale() const { return d->vp().scale(); }
const WorkspaceViewport& WorkspaceView::viewport() const { return d->vp(); }

void WorkspaceView::fitToCell() {
  d->fit();
  update();
}

void WorkspaceView::zoomAt(QPointF pixel, double factor) {
  d->vp().zoomAt(pixel, factor);
  d->userAdjusted = true;
  update();
}

const pick::PredictionResult* WorkspaceView::selectedPrediction() const {
  for (const auto& p : d->scene.predictions)
    if (p.method == d->scene.selected) return &p;
  return nullptr;
}

QString WorkspaceView::toolTipAt(QPointF pos) const { return workspace::toolTipText(d->scene, d->vp(), pos); }

void WorkspaceView::paintEvent(QPaintEvent*) {
  QFont small = font();
  small.setPointSizeF(small.pointSizeF() * 0.9);
  QFont bold = font();
  bold.setBold(true);
  const WorkspaceViewport& vp = d->vp();
  const QPointF o = vp.toPixel(0.0, 0.0), u = vp.toPixel(1000.0, 1000.0);
  const qreal dpr = devicePixelRatioF();
  const QString key = QStringLiteral("%1,%2,%3,%4,%5x%6@%7|%8")
                          .arg(o.x(), 0, 'g', 17).arg(o.y(), 0, 'g', 17).arg(u.x(), 0, 'g', 17).arg(u.y(), 0, 'g', 17)
                          .arg(width()).arg(height()).arg(dpr).arg(font().key());
  if (d->cache.isNull() || d->cacheGeneration != d->generation || d->cacheKey != key) {
    d->cache = QImage((QSizeF(size()) * dpr).toSize(), QImage::Format_ARGB32_Premultiplied);
    d->cache.setDevicePixelRatio(dpr);
    QPainter c(&d->cache);
    c.fillRect(rect(), QColor(0xf7, 0xf7, 0xf4));
    c.setRenderHint(QPainter::Antialiasing, true);
    std::vector<workspace::Label> labels;
    std::vector<QRectF> obstacles;
    const workspace::LayerContext ctx{d->scene, vp, QRectF(rect()), font(), small, bold, labels, obstacles};
    for (const auto& layer : d->layers) layer->paint(c, ctx);
    d->staticLabels.clear();
    for (const auto& l : labels) d->staticLabels.push_back({l.text, workspace::labelRect(l)});
    d->cacheGeneration = d->generation;
    d->cacheKey = key;
    ++d->staticPaints;
  }
  QPainter p(this);
  p.drawImage(QPointF(0, 0), d->cache);
  p.setRenderHint(QPainter::Antialiasing, true);
  std::vector<workspace::Label> labels;
  std::vector<QRectF> obstacles;
  const workspace::LayerContext ctx{d->scene, vp, QRectF(rect()), font(), small, bold, labels, obstacles};
  if (d->playback) workspace::paintPlaybackFrame(p, ctx, *d->playback);
  d->liveLayer->paint(p, ctx);
  // The live label keeps clear of the static labels and of the live markers.
  std::vector<QRectF> taken = obstacles;
  for (const auto& l : d->staticLabels) taken.push_back(l.rect);
  workspace::layoutLabels(labels, taken);
  workspace::drawLabels(p, labels);
  d->placedLabels = d->staticLabels;
  for (const auto& l : labels) d->placedLabels.push_back({l.text, workspace::labelRect(l)});
}

quint64 WorkspaceView::staticPaintCount() const { return d->staticPaints; }

QList<QPair<QString, QRectF>> WorkspaceView::labelRects() const {
  QList<QPair<QString, QRectF>> out;
  for (const auto& l : d->placedLabels) out.append({l.text, l.rect});
  return out;
}

void WorkspaceView::setPlaybackFrame(const std::optional<CellFrame>& frame) {
  d->playback = frame;
  update();
}

const std::optional<CellFrame>& WorkspaceView::playbackFrame() const { return d->playback; }

void WorkspaceView::resizeEvent(QResizeEvent* e) {
  QWidget::resizeEvent(e);
  if (!d->fitted || !d->userAdjusted) d->fit();
}

void WorkspaceView::mousePressEvent(QMouseEvent* e) {
  const QPointF pos = e->position();
  d->lastPos = pos;
  const auto grab = [&](Private::Drag what, pick::Point2 object) {
    d->drag = what;
    const auto w = d->vp().toWorld(pos);
    d->grabOffset = QPointF(object.x - w.x, object.y - w.y);
    setCursor(Qt::ClosedHandCursor);
  };
  if (e->button() == Qt::LeftButton && d->hits(d->scene.input.workpiece, pos)) {
    grab(Private::Drag::Workpiece, d->scene.input.workpiece);
  } else if (e->button() == Qt::LeftButton && d->hits(d->scene.input.effector, pos)) {
    grab(Private::Drag::Effector, d->scene.input.effector);
  } else {
    d->drag = Private::Drag::Pan;
    setCursor(Qt::SizeAllCursor);
  }
  e->accept();
}

void WorkspaceView::mouseMoveEvent(QMouseEvent* e) {
  const QPointF pos = e->position();
  switch (d->drag) {
    case Private::Drag::Pan:
      d->vp().panByPixels(pos - d->lastPos);
      d->userAdjusted = true;
      update();
      break;
    case Private::Drag::Effector:
    case Private::Drag::Workpiece: {
      const auto w = d->vp().toWorld(pos);
      const pick::Point2 target{w.x + d->grabOffset.x(), w.y + d->grabOffset.y()};
      if (d->drag == Private::Drag::Effector) {
        d->scene.input.effector = target;  // drawn at once; the app answers with a new scene
        ++d->generation;
        emit effectorMoved(target);
      } else {
        d->scene.input.workpiece = target;
        ++d->generation;
        emit workpieceMoved(target);
      }
      update();
      break;
    }
    case Private::Drag::None:
      setCursor(d->hits(d->scene.input.effector, pos) || d->hits(d->scene.input.workpiece, pos)
                    ? Qt::OpenHandCursor
                    : Qt::ArrowCursor);
      break;
  }
  d->lastPos = pos;
  emit cursorMoved(d->vp().toWorld(pos));
  e->accept();
}

void WorkspaceView::mouseReleaseEvent(QMouseEvent* e) {
  const bool object = d->drag == Private::Drag::Effector || d->drag == Private::Drag::Workpiece;
  d->drag = Private::Drag::None;
  unsetCursor();
  if (object) emit dragFinished();
  e->accept();
}

void WorkspaceView::mouseDoubleClickEvent(QMouseEvent* e) {
  fitToCell();
  e->accept();
}

void WorkspaceView::wheelEvent(QWheelEvent* e) {
  zoomAt(e->position(), std::pow(1.2, e->angleDelta().y() / 120.0));
  e->accept();
}

bool WorkspaceView::event(QEvent* e) {
  if (e->type() == QEvent::ToolTip) {
    auto* he = static_cast<QHelpEvent*>(e);
    const QString text = toolTipAt(he->pos());
    if (text.isEmpty())
      QToolTip::hideText();
    else
      QToolTip::showText(he->globalPos(), text, this);
    return true;
  }
  return QWidget::event(e);
}

}  // namespace pickline::widgets
