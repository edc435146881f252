#pragma once
// Internal to pickline_widgets: a playback instant (CellFrame) over the 2D workspace: the SCARA
// seen from above (link 1 base -> elbow, link 2 elbow -> tool point, from the joints and the
// scene's robot), the workpieces as their outlines (the 3D view extrudes the same outlines), the
// door move's ground track and the frame's caption. Drawn above every layer.
#include <QPointF>
#include <array>

#include "pickline/widgets/CellFrame.h"
#include "workspace/WorkspaceLayer.h"

namespace pickline::widgets::workspace {

void paintPlaybackFrame(QPainter& p, const LayerContext& ctx, const CellFrame& frame);

//! Base axis, elbow and tool point of the arm seen from above [mm] (the planar forward
//! kinematics: base + R(yaw) (a1 cos q1, a1 sin q1), + R(yaw) a2 (cos(q1 + q2), sin(q1 + q2))).
[[nodiscard]] std::array<pick::Point2, 3> armPlan(const kinematics::ScaraParameters& robot, const kinematics::JointVector& q);

}  // namespace pickline::widgets::workspace
