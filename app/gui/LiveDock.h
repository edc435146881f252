#pragma once
//! \file Installs the live parts in the main window: LiveConnections (the links), the
//! "Connections" dock (ConnectionPanel) on the right, and the LiveOverlay on the workspace view,
//! the 3D cell and the profile plots, fed with the model's cell. Everything is a child of the
//! window (find it with findChild<ConnectionPanel*>() / findChild<LiveOverlay*>()).

class QMainWindow;

namespace pickline::widgets {
class WorkspaceView;
class ProfilePlotWidget;
}  // namespace pickline::widgets

namespace pickline::gui {

class CellPage;
class WorkbenchModel;

//! `cellPage` (may be null) gets the live pose for its 3D view.
void installLiveDock(QMainWindow* window, WorkbenchModel* model, widgets::WorkspaceView* workspace,
                     widgets::ProfilePlotWidget* plots, CellPage* cellPage, bool useSettings);

}  // namespace pickline::gui
