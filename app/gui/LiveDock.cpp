#include "LiveDock.h"

#include <QDockWidget>
#include <QMainWindow>
#include <QScrollArea>
#include <algorithm>

#include "CellPage.h"
#include "ConnectionPanel.h"
#include "LiveConnections.h"
#include "LiveOverlay.h"
#include "WorkbenchModel.h"

namespace pickline::gui {

void installLiveDock(QMainWindow* window, WorkbenchModel* model, widgets::WorkspaceView* workspace,
                     widgets::ProfilePlotWidget* plots, CellPage* cellPage, bool useSettings) {
  auto* live = new LiveConnections(window);
  live->setObjectName(QStringLiteral("liveConnections"));
  auto* panel = new ConnectionPanel(live, useSettings);
  auto* scroll = new QScrollArea;
  scroll->setWidget(panel);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  // Narrow screens (1280 x 720) keep the whole window on screen: the panel scrolls sideways below
  // 360 px instead of widening the window.
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAsNeeded);
  scroll->setMinimumWidth(std::min(panel->sizeHint().width() + 16, 360));
  auto* dock = new QDockWidget(QObject::tr("Connections"), window);
  dock->setObjectName(QStringLiteral("connectionsDock"));
  dock->setWidget(scroll);
  // A tab beside the parameters (the engineer's panel stays in front; the operator clicks
  // "Connections"): one side column, so the views keep the width.
  if (auto* parameters = window->findChild<QDockWidget*>(QStringLiteral("parametersDock"))) {
    window->tabifyDockWidget(parameters, dock);
    parameters->raise();
  } else {
    window->addDockWidget(Qt::LeftDockWidgetArea, dock);
  }

  auto* overlay = new LiveOverlay(live, workspace, plots, window);
  overlay->setObjectName(QStringLiteral("liveOverlay"));
  overlay->setCell(model->plan().cell);
  QObject::connect(model, &WorkbenchModel::planChanged, overlay,
                   [overlay, model] { overlay->setCell(model->plan().cell); });
  // The same pose, at the same moments, in the 3D cell (issue 9 section 5).
  if (cellPage) QObject::connect(overlay, &LiveOverlay::poseChanged, cellPage, &CellPage::setLivePose);
}

}  // namespace pickline::gui
