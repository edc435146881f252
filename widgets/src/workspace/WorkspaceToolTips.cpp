#include "workspace/WorkspaceToolTips.h"

#include <QObject>
#include <algorithm>
#include <cmath>
#include <vector>

#include "MethodStyle.h"
#include "workspace/WorkspaceLayer.h"

namespace pickline::widgets::workspace {

namespace {

QString kindName(pick::CriticalKind k) {
  switch (k) {
    case pick::CriticalKind::AreaEntry:
      return QObject::tr("enters the pick area");
    case pick::CriticalKind::AreaExit:
      return QObject::tr("leaves the pick area");
    case pick::CriticalKind::CircleR2:
      return QObject::tr("crosses the R2 circle (part I | II)");
    case pick::CriticalKind::CircleR3:
      return QObject::tr("crosses the R3 circle (part II | III)");
    case pick::CriticalKind::Closest:
      return QObject::tr("closest approach to E (G)");
    case pick::CriticalKind::LevelMoveClear:
      return QObject::tr("level move from E becomes feasible");
    case pick::CriticalKind::LevelMoveBlocked:
      return QObject::tr("level move from E becomes blocked");
  }
  return {};
}

double distancePointSegment(QPointF p, QPointF a, QPointF b) {
  const QPointF ab = b - a;
  const double len2 = QPointF::dotProduct(ab, ab);
  double u = len2 > 0 ? QPointF::dotProduct(p - a, ab) / len2 : 0.0;
  u = std::clamp(u, 0.0, 1.0);
  const QPointF c = a + u * ab;
  return std::hypot(p.x() - c.x(), p.y() - c.y());
}

QString pickText(const WorkspaceScene& sc, const pick::PredictionResult& r) {
  QString iv;
  if (sc.criticalValid && r.interval >= 0 &&
      static_cast<std::size_t>(r.interval) < sc.critical.interval_count) {
    const auto& it = sc.critical.intervals[static_cast<std::size_t>(r.interval)];
    iv = QObject::tr("interval %1 (%2→%3)")
             .arg(r.interval)
             .arg(criticalName(sc.critical, it.from), criticalName(sc.critical, it.to));
  } else {
    iv = QObject::tr("interval %1").arg(r.interval);
  }
  return QObject::tr(
             "<b>%1</b>: pick at (%2, %3) mm<br>T = %4 s = T_total %5 s + wait %6 s<br>"
             "T_up %7 s, T_level %8 s, T_down %9 s<br>level distance %10 mm, part %11, %12<br>%13 iterations")
      .arg(style::methodLabel(r.method))
      .arg(r.pick_point.x, 0, 'f', 1)
      .arg(r.pick_point.y, 0, 'f', 1)
      .arg(r.pick_time, 0, 'f', 4)
      .arg(r.t_total, 0, 'f', 4)
      .arg(r.wait_time, 0, 'f', 4)
      .arg(r.t_up, 0, 'f', 4)
      .arg(r.t_level, 0, 'f', 4)
      .arg(r.t_down, 0, 'f', 4)
      .arg(r.level_distance, 0, 'f', 1)
      .arg(partName(r.part), iv)
      .arg(r.iterations);
}

}  // namespace

QString toolTipText(const WorkspaceScene& sc, const WorkspaceViewport& vp, QPointF pos) {
  const auto near = [&](QPointF a, double r) { return std::hypot(a.x() - pos.x(), a.y() - pos.y()) <= r; };
  // Pick points, selected first.
  std::vector<const pick::PredictionResult*> order;
  for (const auto& r : sc.predictions)
    if (r.method == sc.selected) order.push_back(&r);
  for (const auto& r : sc.predictions)
    if (r.method != sc.selected) order.push_back(&r);
  for (const auto* r : order)
    if (r->reachable && near(vp.toPixel(r->pick_point), 10)) return pickText(sc, *r);
  if (near(vp.toPixel(sc.input.effector), 12))
    return QObject::tr("Effector E at (%1, %2) mm. Drag to move.")
        .arg(sc.input.effector.x, 0, 'f', 1)
        .arg(sc.input.effector.y, 0, 'f', 1);
  if (near(vp.toPixel(sc.input.workpiece), 12))
    return QObject::tr("Workpiece D at (%1, %2) mm, moving at %3 mm/s. Drag to move.")
        .arg(sc.input.workpiece.x, 0, 'f', 1)
        .arg(sc.input.workpiece.y, 0, 'f', 1)
        .arg(sc.input.conveyor_velocity, 0, 'f', 0);
  if (sc.criticalValid) {
    for (std::size_t i = 0; i < sc.critical.point_count; ++i) {
      const auto& pt = sc.critical.points[i];
      if (near(vp.toPixel(pt.x, pt.y), 7))
        return QObject::tr("<b>%1</b> (critical point, the paper's %6): the workpiece %2<br>x = %3 mm, reached in "
                           "%4 s, %5 mm from E")
            .arg(criticalName(sc.critical, pt.label))
            .arg(kindName(pt.kind))
            .arg(pt.x, 0, 'f', 1)
            .arg(pt.time, 0, 'f', 3)
            .arg(pt.distance, 0, 'f', 1)
            .arg(QChar::fromLatin1(pt.label));
    }
    for (std::size_t i = 0; i < sc.critical.interval_count; ++i) {
      const auto& it = sc.critical.intervals[i];
      if (distancePointSegment(pos, vp.toPixel(it.x_begin, sc.input.workpiece.y),
                               vp.toPixel(it.x_end, sc.input.workpiece.y)) <= 5)
        return QObject::tr("Interval %1 (%2→%3): part %4, %5<br>x in [%6, %7] mm, t in [%8, %9] s")
            .arg(i)
            .arg(criticalName(sc.critical, it.from), criticalName(sc.critical, it.to))
            .arg(partName(it.part))
            .arg(it.approaching ? QObject::tr("approaching E") : QObject::tr("moving away from E"))
            .arg(it.x_begin, 0, 'f', 1)
            .arg(it.x_end, 0, 'f', 1)
            .arg(it.t_begin, 0, 'f', 3)
            .arg(it.t_end, 0, 'f', 3);
    }
  }
  if (near(vp.toPixel(sc.input.area.base), 10))
    return QObject::tr("Robot base at (%1, %2) mm; workspace r in [%3, %4] mm")
        .arg(sc.input.area.base.x, 0, 'f', 1)
        .arg(sc.input.area.base.y, 0, 'f', 1)
        .arg(sc.input.area.r_min, 0, 'f', 1)
        .arg(sc.input.area.r_max, 0, 'f', 1);
  return {};
}

}  // namespace pickline::widgets::workspace
