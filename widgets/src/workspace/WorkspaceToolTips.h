#pragma once
// Internal to pickline_widgets: what the workspace view's tooltip says at a pixel.
#include <QPointF>
#include <QString>

#include "pickline/widgets/WorkspaceScene.h"
#include "pickline/widgets/WorkspaceViewport.h"

namespace pickline::widgets::workspace {

//! The tooltip text for the thing under `pixel` (picks first, the selected one before the
//! others; then E, D, critical points, intervals, the base), empty if nothing is there.
[[nodiscard]] QString toolTipText(const WorkspaceScene& scene, const WorkspaceViewport& viewport,
                                  QPointF pixel);

}  // namespace pickline::widgets::workspace
