#include "LiveDock.h"

#include <QDockWidget>
#include <QMainWindow>
#include <QScrollArea>

#include "ConnectionPanel.h"
#include "LiveConnections.h"
#include "LiveOverlay.h"
#include "WorkbenchModel.h"

namespace pickline::gui {

void installLiveDock(QMainWindow* window, WorkbenchModel* model, widgets::WorkspaceView* workspace,
                     widgets::ProfilePlotWidget* plots, bool useSettings) {
  auto* live = new LiveConnections(window);
  live->setObjectName(QStringLiteral("liveConnections"));
  auto* panel = new ConnectionPanel(live, useSettings);
  auto* scroll = new QScrollArea;
  scroll->setWidget(panel);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  scroll->setMinimumWidth(panel->sizeHint().width() + 16);
  auto* dock = new QDockWidget(QObject::tr("Connections"), window);
  dock->setObjectName(QStringLiteral("connectionsDock"));
  dock->setWidget(scroll);
  window->addDockWidget(Qt::RightDockWidgetArea, dock);

  auto* overlay = new LiveOverlay(live, workspace, plots, window);
  overlay->setObjectName(QStringLiteral("liveOverlay"));
  overlay->setCell(model->plan().cell);
  QObject::connect(model, &WorkbenchModel::planChanged, overlay,
                   [overlay, model] { overlay->setCell(model->plan().cell); });
}

}  // namespace pickline::gui
