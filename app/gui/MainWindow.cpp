// The main window: views, docks, menus and the wiring between them and the model. What is where:
//   WorkbenchModel / WorkbenchPlan  state and planning (inline or on the planning thread)
//   CellFiles                       New / Open / Recent / Save / Save As, unsaved changes
//   ViewExport                      PNG / SVG of a view, CSV of the plotted samples
//   ComparisonRunner                the comparison study on a worker thread
//   widgets::PredictionTable        the pick-prediction dock
//   CameraPanel                     the Camera tab (acquisition, detection, tracking on its worker)
#include "MainWindow.h"

#include <vtkVersion.h>

#include <Eigen/Core>
#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QScreen>
#include <QScrollArea>
#include <QSplitter>
#include <QSettings>
#include <QStatusBar>
#include <QTabWidget>
#include <QToolBar>
#include <QUndoStack>
#include <QUndoView>
#include <QVBoxLayout>
#include <algorithm>
#include <array>
#include <optional>
#include <opencv2/core/version.hpp>

#include "CalibrationCommand.h"
#include "CameraPanel.h"
#include "CellFiles.h"
#include "CellPage.h"
#include "CellMapping.h"
#include "ComparisonRunner.h"
#include "HelpDialogs.h"
#include "HistoryBrowser.h"
#include "LimitFitDialog.h"
#include "LiveDock.h"
#include "ParameterCommand.h"
#include "SimulationPage.h"
#include "ConnectionPanel.h"
#include "DashboardPage.h"
#include "ViewExport.h"
#include "WorkbenchModel.h"
#include "pickline/camera/cell_calibration.hpp"
#include "pickline/widgets/CalibrationDialog.h"
#include "pickline/widgets/CameraView.h"
#include "pickline/widgets/CellView3D.h"
#include "pickline/widgets/ComparisonView.h"
#include "pickline/widgets/PlaybackClock.h"
#include "pickline/widgets/DoorPathView3D.h"
#include "pickline/widgets/JointPlotWidget.h"
#include "pickline/widgets/ParametersPanel.h"
#include "pickline/widgets/PredictionTable.h"
#include "pickline/widgets/ProfilePlotData.h"
#include "pickline/widgets/ProfilePlotWidget.h"
#include "pickline/widgets/SegmentTable.h"
#include "pickline/widgets/WorkspaceView.h"

// pickline_gui_lib is static: reference its resources so that the linker keeps them.
static void initPicklineResources() { Q_INIT_RESOURCE(pickline); }

namespace pickline::gui {

namespace {

QString methodText(pick::Method m) {
  const auto s = pick::to_string(m);
  return QString::fromLatin1(s.data(), static_cast<qsizetype>(s.size()));
}

}  // namespace

struct MainWindow::Private {
  MainWindow* q{nullptr};
  Options options;
  WorkbenchModel* model{nullptr};
  QUndoStack* undo{nullptr};
  CellFiles* files{nullptr};
  ComparisonRunner* study{nullptr};
  widgets::ParametersPanel* panel{nullptr};
  widgets::ProfilePlotWidget* plots{nullptr};
  widgets::WorkspaceView* workspace{nullptr};
  widgets::ComparisonView* comparison{nullptr};
  widgets::DoorPathView3D* view3d{nullptr};  // created when first shown (ensureView3d)
  QWidget* door3dPage{nullptr};               // the tab that holds it
  void ensureView3d();
  CameraPanel* camera{nullptr};
  widgets::PredictionTable* pickTable{nullptr};
  widgets::SegmentTable* segmentTable{nullptr};
  widgets::JointPlotWidget* jointPlot{nullptr};
  QTabWidget* profileDetails{nullptr};
  QTabWidget* tabs{nullptr};
  // gui3d: the line simulation and the 3D cell with the playback (their own files), and the
  // page of each View in the tab widget (nullptr: absent on this platform).
  SimulationPage* simPage{nullptr};
  CellPage* cellPage{nullptr};
  DashboardPage* dashboard{nullptr};  // issue 10: the operator's view (DashboardPage.cpp)
  std::array<QWidget*, kViewCount> pages{};
  void buildSimulationViews();
  QComboBox* plotMode{nullptr};
  QComboBox* methodBox{nullptr};
  QLabel* statusPlan{nullptr};
  QLabel* statusFile{nullptr};
  QLabel* statusPick{nullptr};
  QAction* doorAction{nullptr};
  widgets::WorkspaceScene scene;  // of the shown plan
  bool updatingPanel{false};
  bool shownOnce{false};
  QList<double> presetKey;

  void buildViews();
  void buildDocks();
  void buildActions();
  void connectModel();
  void updatePlots();
  void updateStale();
  void moveObject(widgets::ParameterField xField, pick::Point2 p, const QString& what);
  void updateScene();
  void update3d();
  void updateTitle();
  void updatePlanStatus();
  void refreshPresets();
  void about();
};

void MainWindow::Private::buildViews() {
  tabs = new QTabWidget(q);
  tabs->setDocumentMode(true);

  // Profiles: the plots with a mode switch.
  auto* profilePage = new QWidget(tabs);
  auto* pl = new QVBoxLayout(profilePage);
  pl->setContentsMargins(0, 0, 0, 0);
  pl->setSpacing(0);
  auto* pbar = new QHBoxLayout;
  pbar->setContentsMargins(8, 4, 8, 0);
  pbar->addWidget(new QLabel(tr("Show:"), profilePage));
  plotMode = new QComboBox(profilePage);
  plotMode->setObjectName(QStringLiteral("plotMode"));
  plotMode->addItem(tr("Level move S-curve (v_s → v_e over L)"));
  plotMode->addItem(tr("Door path of the pick cycle (up, level, down)"));
  pbar->addWidget(plotMode);
  pbar->addStretch(1);
  pl->addLayout(pbar);
  // The plots over the segment table and the joint-space plots (a splitter: drag to resize).
  auto* split = new QSplitter(Qt::Vertical, profilePage);
  split->setObjectName(QStringLiteral("profileSplitter"));
  split->setChildrenCollapsible(true);
  plots = new widgets::ProfilePlotWidget(split);
  plots->setObjectName(QStringLiteral("profilePlots"));
  profileDetails = new QTabWidget(split);
  profileDetails->setObjectName(QStringLiteral("profileDetails"));
  profileDetails->setDocumentMode(true);
  segmentTable = new widgets::SegmentTable(profileDetails);
  segmentTable->setObjectName(QStringLiteral("segmentTable"));
  profileDetails->addTab(segmentTable, tr("Segments t1..t7"));
  jointPlot = new widgets::JointPlotWidget(profileDetails);
  jointPlot->setObjectName(QStringLiteral("jointPlot"));
  profileDetails->addTab(jointPlot, tr("Joints q1..q4 (door path, 1 ms check)"));
  split->addWidget(plots);
  split->addWidget(profileDetails);
  // The tables and joint plots may be squeezed (or collapsed) so that the window fits 1280x720.
  profileDetails->setMinimumHeight(40);
  split->setStretchFactor(0, 3);
  split->setStretchFactor(1, 1);
  split->setSizes({600, 170});
  pl->addWidget(split, 1);
  tabs->addTab(profilePage, tr("Profiles"));
  pages[static_cast<int>(View::Profiles)] = profilePage;

  // Workspace: the 2D view with the method choice.
  auto* wsPage = new QWidget(tabs);
  auto* wl = new QVBoxLayout(wsPage);
  wl->setContentsMargins(0, 0, 0, 0);
  wl->setSpacing(0);
  auto* wbar = new QHBoxLayout;
  wbar->setContentsMargins(8, 4, 8, 4);
  wbar->addWidget(new QLabel(tr("Method:"), wsPage));
  methodBox = new QComboBox(wsPage);
  methodBox->setObjectName(QStringLiteral("methodBox"));
  methodBox->addItem(tr("proposed (interval method)"), static_cast<int>(pick::Method::Proposed));
  methodBox->addItem(tr("ni (Newton-Raphson baseline)"), static_cast<int>(pick::Method::Ni));
  methodBox->addItem(tr("optimum (exhaustive reference)"), static_cast<int>(pick::Method::Exhaustive));
  wbar->addWidget(methodBox);
  auto* fit = new QPushButton(tr("Fit"), wsPage);
  fit->setToolTip(tr("Fit the cell into the view (or double-click the view)"));
  wbar->addWidget(fit);
  auto* hint = new QLabel(tr("Drag E or D; wheel zooms, drag the background to pan."), wsPage);
  hint->setStyleSheet(QStringLiteral("color: #666"));
  wbar->addWidget(hint, 1);
  wl->addLayout(wbar);
  workspace = new widgets::WorkspaceView(wsPage);
  workspace->setObjectName(QStringLiteral("workspaceView"));
  wl->addWidget(workspace, 1);
  tabs->addTab(wsPage, tr("Workspace"));
  pages[static_cast<int>(View::Workspace)] = wsPage;
  QObject::connect(fit, &QPushButton::clicked, workspace, &widgets::WorkspaceView::fitToCell);

  comparison = new widgets::ComparisonView(tabs);
  comparison->setObjectName(QStringLiteral("comparisonView"));
  tabs->addTab(comparison, tr("Comparison"));
  pages[static_cast<int>(View::Comparison)] = comparison;

  camera = new CameraPanel(tabs);
  camera->setObjectName(QStringLiteral("cameraPanel"));
  tabs->addTab(camera, tr("Camera"));
  pages[static_cast<int>(View::Camera)] = camera;

  if (widgets::DoorPathView3D::platformSupported()) {
    // The OpenGL view is created when its tab is first shown (ensureView3d): an OpenGL widget
    // makes Qt compose the whole window through OpenGL from then on (CellPage.cpp has the figures).
    door3dPage = new QWidget(tabs);
    auto* dl = new QVBoxLayout(door3dPage);
    dl->setContentsMargins(0, 0, 0, 0);
    tabs->addTab(door3dPage, tr("3D door path"));
    pages[static_cast<int>(View::Door3D)] = door3dPage;
  }
  buildSimulationViews();
  // issue 10: the Dashboard runs the closed loop with the Connections dock's hosts and ports.
  dashboard = new DashboardPage([this] { return model->plan().cell; },
                                [this] {
                                  auto* live = q->findChild<ConnectionPanel*>();
                                  return live ? live->editedSettings() : LiveSettings{};
                                },
                                tabs);
  dashboard->setObjectName(QStringLiteral("dashboardPage"));
  // Every counter row stays visible (the page's minimum height, about 720 px): on a smaller
  // window (1280x720) the page scrolls instead of forcing the window taller than the screen.
  auto* dashboardScroll = new QScrollArea(tabs);
  dashboardScroll->setObjectName(QStringLiteral("dashboardScroll"));
  dashboardScroll->setWidgetResizable(true);
  dashboardScroll->setFrameShape(QFrame::NoFrame);
  dashboardScroll->setWidget(dashboard);
  tabs->addTab(dashboardScroll, tr("Dashboard"));
  pages[static_cast<int>(View::Dashboard)] = dashboardScroll;

  q->setCentralWidget(tabs);

  QObject::connect(plotMode, qOverload<int>(&QComboBox::currentIndexChanged), q, [this](int i) {
    if (doorAction) doorAction->setChecked(i == 1);
    updatePlots();
  });
  QObject::connect(methodBox, qOverload<int>(&QComboBox::currentIndexChanged), q, [this](int i) {
    model->setMethod(static_cast<pick::Method>(methodBox->itemData(i).toInt()));
  });
  // Dragging E or D edits the document: one undo step per drag (the moves merge).
  QObject::connect(workspace, &widgets::WorkspaceView::effectorMoved, q,
                   [this](pick::Point2 p) { moveObject(widgets::ParameterField::EffectorX, p, tr("Move E")); });
  QObject::connect(workspace, &widgets::WorkspaceView::workpieceMoved, q,
                   [this](pick::Point2 p) { moveObject(widgets::ParameterField::WorkpieceX, p, tr("Move D")); });
  QObject::connect(workspace, &widgets::WorkspaceView::cursorMoved, q, [this](pick::Point2 p) {
    q->statusBar()->showMessage(tr("x = %1 mm, y = %2 mm").arg(p.x, 0, 'f', 1).arg(p.y, 0, 'f', 1), 3000);
  });
  QObject::connect(comparison, &widgets::ComparisonView::runRequested, q, [this] { q->runComparison(); });
  QObject::connect(comparison, &widgets::ComparisonView::cancelRequested, q, [this] { study->cancel(); });
  QObject::connect(tabs, &QTabWidget::currentChanged, q, [this](int i) {
    if (i == static_cast<int>(View::Comparison) && !comparison->hasReport() && !study->isRunning())
      q->runComparison();
    if (door3dPage && tabs->widget(i) == door3dPage) {
      ensureView3d();
      update3d();
    }
  });
}

// gui3d: the line simulation tab and the 3D cell tab. The playback clock of the 3D cell is the
// one time of the views: its frame is drawn over the 2D workspace (while the playback is away
// from its start or playing) and its door-path time is the profile plots' cursor (door-path mode).
void MainWindow::Private::buildSimulationViews() {
  simPage = new SimulationPage([this] { return model->plan().cell; }, tabs);
  simPage->setObjectName(QStringLiteral("simulationPage"));
  tabs->addTab(simPage, tr("Line simulation"));
  pages[static_cast<int>(View::Simulation)] = simPage;
  cellPage = new CellPage(tabs);
  cellPage->setObjectName(QStringLiteral("cellPage"));
  tabs->addTab(cellPage, tr("3D cell"));
  pages[static_cast<int>(View::Cell3D)] = cellPage;
  QObject::connect(simPage, &SimulationPage::playRequested, q, [this](std::shared_ptr<const sim::RunReplay> r) {
    cellPage->setRun(std::move(r));
    q->showView(View::Cell3D);
  });
  QObject::connect(cellPage, &CellPage::frameChanged, q,
                   [this](const widgets::CellFrame& frame, std::optional<double> plotTime) {
                     const auto* clock = cellPage->clock();
                     const bool active = clock->isPlaying() || clock->time() > clock->start();
                     workspace->setPlaybackFrame(active ? std::optional<widgets::CellFrame>(frame) : std::nullopt);
                     if (active && plotTime && plotMode->currentIndex() == 1) plots->setCrosshairTime(*plotTime);
                   });
}

void MainWindow::Private::buildDocks() {
  panel = new widgets::ParametersPanel;
  panel->setObjectName(QStringLiteral("parametersPanel"));
  auto* scroll = new QScrollArea;
  scroll->setWidget(panel);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  scroll->setMinimumWidth(panel->sizeHint().width() + 16);
  auto* pdock = new QDockWidget(tr("Parameters"), q);
  pdock->setObjectName(QStringLiteral("parametersDock"));
  pdock->setWidget(scroll);
  q->addDockWidget(Qt::LeftDockWidgetArea, pdock);

  pickTable = new widgets::PredictionTable;
  pickTable->setObjectName(QStringLiteral("pickTable"));
  auto* rdock = new QDockWidget(tr("Pick prediction"), q);
  rdock->setObjectName(QStringLiteral("pickDock"));
  rdock->setWidget(pickTable);
  q->addDockWidget(Qt::BottomDockWidgetArea, rdock);

  auto* undoView = new QUndoView(undo);
  undoView->setEmptyLabel(tr("<opened cell>"));
  auto* udock = new QDockWidget(tr("Undo history"), q);
  udock->setObjectName(QStringLiteral("undoDock"));
  udock->setWidget(undoView);
  q->addDockWidget(Qt::BottomDockWidgetArea, udock);
  q->tabifyDockWidget(rdock, udock);
  rdock->raise();
  q->resizeDocks({rdock}, {pickTable->minimumHeight() + 30}, Qt::Vertical);
  // Live: the connection panel (robot, encoder, detections) and the live pose / speed overlay.
  installLiveDock(q, model, workspace, plots, cellPage, options.useSettings);

  QObject::connect(panel, &widgets::ParametersPanel::parametersEdited, q,
                   [this](const widgets::ParameterSet& before, const widgets::ParameterSet& after,
                          const QString& text, int mergeKey) {
                     if (updatingPanel) return;
                     // Turning the tracking pick on shows its profiles (the pick-cycle plot mode).
                     if (after.pickMode != before.pickMode && after.pickMode == pick::PickMode::Tracking)
                       plotMode->setCurrentIndex(1);
                     undo->push(new ParameterCommand(model, before, after, text, mergeKey));
                   });
}

void MainWindow::Private::buildActions() {
  auto* fileMenu = q->menuBar()->addMenu(tr("&File"));
  auto* tb = q->addToolBar(tr("Main"));
  tb->setObjectName(QStringLiteral("mainToolBar"));
  tb->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  const auto icon = [](const char* themeName, QStyle::StandardPixmap fallback) {
    return QIcon::fromTheme(QString::fromLatin1(themeName), QApplication::style()->standardIcon(fallback));
  };

  files->addActions(fileMenu);
  fileMenu->addSeparator();
  auto* exportMenu = fileMenu->addMenu(tr("&Export"));
  const auto exportView = [this](const QString& title, const QString& suffix, const QString& filter) {
    const QString f =
        QFileDialog::getSaveFileName(q, title, viewName(q->currentView()).toLower() + suffix, filter);
    if (!f.isEmpty() && !q->exportCurrentView(f))
      QMessageBox::warning(q, tr("Export"), tr("Could not write %1").arg(f));
  };
  auto* exportPng = exportMenu->addAction(
      icon("image-x-generic", QStyle::SP_DesktopIcon), tr("Current view as &PNG…"), q,
      [=] { exportView(tr("Export view as PNG"), QStringLiteral(".png"), tr("PNG image (*.png)")); });
  exportPng->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_E));
  exportMenu->addAction(tr("Current view as &SVG…"), q, [=] {
    exportView(tr("Export view as SVG"), QStringLiteral(".svg"), tr("SVG drawing (*.svg)"));
  });
  exportMenu->addAction(tr("Profile samples as &CSV…"), q, [this] {
    const QString f = QFileDialog::getSaveFileName(q, tr("Export sampled profile"),
                                                   QStringLiteral("profile.csv"), tr("CSV (*.csv)"));
    if (!f.isEmpty() && !q->exportProfileCsv(f))
      QMessageBox::warning(q, tr("Export"), tr("Could not write %1").arg(f));
  });
  // The history browser (issue 10 section 2): the cell's history file, shift report.
  fileMenu->addAction(tr("Shift &history…"), q, [this] { showHistoryBrowser(q, files->currentFile(), options.useSettings); });
  fileMenu->addSeparator();
  auto* quit = fileMenu->addAction(tr("&Quit"), q, &QWidget::close);
  quit->setShortcut(QKeySequence::Quit);

  auto* editMenu = q->menuBar()->addMenu(tr("&Edit"));
  // The menu's actions name the step ("Undo Set F = 600 mm/s"); the toolbar's keep a fixed text
  // (the step in the tooltip), so that the buttons after them do not move.
  auto* undoAct = undo->createUndoAction(q, tr("&Undo"));
  undoAct->setShortcut(QKeySequence::Undo);
  undoAct->setIcon(icon("edit-undo", QStyle::SP_ArrowBack));
  auto* redoAct = undo->createRedoAction(q, tr("&Redo"));
  redoAct->setShortcut(QKeySequence::Redo);
  redoAct->setIcon(icon("edit-redo", QStyle::SP_ArrowForward));
  editMenu->addAction(undoAct);
  editMenu->addAction(redoAct);
  auto* undoTool = new QAction(undoAct->icon(), tr("Undo"), q);
  undoTool->setObjectName(QStringLiteral("toolbarUndo"));
  auto* redoTool = new QAction(redoAct->icon(), tr("Redo"), q);
  redoTool->setObjectName(QStringLiteral("toolbarRedo"));
  QObject::connect(undoTool, &QAction::triggered, undo, &QUndoStack::undo);
  QObject::connect(redoTool, &QAction::triggered, undo, &QUndoStack::redo);
  const auto syncTools = [this, undoTool, redoTool] {
    undoTool->setEnabled(undo->canUndo());
    redoTool->setEnabled(undo->canRedo());
    undoTool->setToolTip(undo->canUndo() ? tr("Undo %1 (Ctrl+Z)").arg(undo->undoText()) : tr("Nothing to undo"));
    redoTool->setToolTip(undo->canRedo() ? tr("Redo %1 (Ctrl+Shift+Z)").arg(undo->redoText()) : tr("Nothing to redo"));
  };
  QObject::connect(undo, &QUndoStack::indexChanged, q, syncTools);
  QObject::connect(undo, &QUndoStack::cleanChanged, q, syncTools);
  syncTools();

  auto* viewMenu = q->menuBar()->addMenu(tr("&View"));
  for (int i = 0, n = 0; i < kViewCount; ++i) {
    if (!pages[static_cast<std::size_t>(i)]) continue;
    auto* a = viewMenu->addAction(viewName(static_cast<View>(i)), q,
                                  [this, i] { q->showView(static_cast<View>(i)); });
    a->setShortcut(QKeySequence(Qt::CTRL | static_cast<Qt::Key>(Qt::Key_1 + n++)));
  }
  viewMenu->addSeparator();
  doorAction = viewMenu->addAction(tr("&Door-path mode"));
  doorAction->setCheckable(true);
  doorAction->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_D));
  doorAction->setToolTip(
      tr("Profile plots: the up, level and down moves of the pick cycle on one time axis"));
  QObject::connect(doorAction, &QAction::toggled, q, [this](bool on) { q->setDoorPathMode(on); });
  viewMenu->addAction(tr("&Reset plot zoom"), q, [this] { plots->resetZoom(); });
  viewMenu->addAction(tr("&Fit workspace"), q, [this] { workspace->fitToCell(); });
  viewMenu->addSeparator();
  for (auto* dock : q->findChildren<QDockWidget*>()) viewMenu->addAction(dock->toggleViewAction());

  auto* toolsMenu = q->menuBar()->addMenu(tr("&Tools"));
  toolsMenu->addAction(tr("Run &comparison study"), q, [this] {
    q->showView(View::Comparison);
    q->runComparison();
  });
  toolsMenu->addAction(tr("Camera &calibration…"), q, [this] {
    q->showView(View::Camera);
    widgets::CalibrationDialog dialog(q);
    QObject::connect(&dialog, &widgets::CalibrationDialog::calibrationAccepted, q,
                     [this](const camera::Calibration& c) { camera->setCalibration(c); });
    dialog.exec();
  });
  toolsMenu->addAction(tr("Identify &limits from recording…"), q, [this] {
    const QString path = QFileDialog::getOpenFileName(q, tr("Recording of a run"), QString(),
                                                      tr("Pickline recordings (*.plrec);;All files (*)"));
    if (path.isEmpty()) return;
    const widgets::ParameterSet before = model->parameters();
    LimitFitDialog dialog(before.level.limits, before.effectiveVerticalLimits(), q);
    dialog.loadRecording(path);
    QObject::connect(&dialog, &LimitFitDialog::applyRequested, q,
                     [this, before](const motion::MotionLimits& level, const std::optional<motion::MotionLimits>& vertical) {
                       widgets::ParameterSet after = before;
                       after.level.limits = level;
                       // Vertical limits only where the cell has its own (else z uses the level ones).
                       if (after.separateVerticalLimits && vertical) after.verticalLimits = *vertical;
                       undo->push(new ParameterCommand(model, before, after, tr("Apply fitted limits"), -1));
                     });
    dialog.exec();
  });

  auto* helpMenu = q->menuBar()->addMenu(tr("&Help"));
  auto* guide = helpMenu->addAction(tr("&User guide"), q, [this] {
    showHelpWindow(q, tr("Pickline user guide"), userGuideHtml(), "userGuide");
  });
  guide->setShortcut(QKeySequence::HelpContents);
  helpMenu->addAction(tr("&Keyboard shortcuts"), q, [this] {
    showHelpWindow(q, tr("Pickline keyboard shortcuts"), shortcutsHtml(), "shortcutsHelp");
  });
  helpMenu->addSeparator();
  helpMenu->addAction(tr("&About Pickline"), q, [this] { about(); });
  helpMenu->addAction(tr("About &Qt"), qApp, &QApplication::aboutQt);

  tb->addAction(files->newAction());
  tb->addAction(files->openAction());
  tb->addAction(files->saveAction());
  tb->addSeparator();
  tb->addAction(undoTool);
  tb->addAction(redoTool);
  tb->addSeparator();
  tb->addAction(exportPng);
  tb->addAction(doorAction);
}

void MainWindow::Private::connectModel() {
  QObject::connect(model, &WorkbenchModel::parametersChanged, q, [this] {
    updatingPanel = true;
    panel->setParameters(model->requestedParameters());
    updatingPanel = false;
    refreshPresets();
  });
  QObject::connect(model, &WorkbenchModel::planChanged, q, [this] {
    camera->setBeltSpeed(model->cell().conveyor.speed);
    cellPage->setPlan(model->sharedPlan());  // gui3d: the pick cycle played in the 3D cell
    updatePlots();
    updateScene();
    updatePlanStatus();
  });
  QObject::connect(model, &WorkbenchModel::planningChanged, q, [this](bool) { updatePlanStatus(); });
  // The cell's calibration (/camera/calibration: from the file, `pickline-cli calibrate --cell`,
  // or "Apply to cell") goes to the Camera tab, which shows it as the cell's.
  QObject::connect(model, &WorkbenchModel::cameraCalibrationChanged, q, [this](bool edited) {
    camera->setCellCalibration(model->cell().camera.calibration, edited);
  });
  QObject::connect(camera, &CameraPanel::applyToCellRequested, q,
                   [this](const camera::Calibration& c) { q->applyCalibrationToCell(c); });
  QObject::connect(model, &WorkbenchModel::validationChanged, q, [this](const Validation& v) {
    panel->setValidation(v);
    if (!v.ok())
      q->statusBar()->showMessage(tr("Invalid: %1 (the last valid plan stays)").arg(panel->validationMessage()));
    else
      q->statusBar()->clearMessage();
    updateStale();
  });
  QObject::connect(undo, &QUndoStack::cleanChanged, q, [this](bool) { updateTitle(); });
  QObject::connect(files, &CellFiles::fileChanged, q, [this] { updateTitle(); });
  QObject::connect(files, &CellFiles::opened, q, [this] { workspace->fitToCell(); });
  QObject::connect(files, &CellFiles::message, q, [this](const QString& text, int timeoutMs) {
    q->statusBar()->showMessage(text, timeoutMs);
  });
  QObject::connect(study, &ComparisonRunner::progress, q,
                   [this](int done, int total) { comparison->setProgress(done, total); });
  QObject::connect(study, &ComparisonRunner::finished, q, [this](const pick::ComparisonReport& report) {
    comparison->setBusy(false);
    comparison->setReport(study->layout(), report);
    comparison->setBusy(false, study->wasCancelled()
                                   ? tr("Cancelled: %1 case solutions of the sets solved so far").arg(report.cases.size())
                                   : tr("%1 case solutions (cases × 3 methods; the last set is the panel's values)")
                                         .arg(report.cases.size()));
    emit q->comparisonFinished();
  });
}

// The plot data is built here, in the GUI thread, from the plan's samples (a copy per update).
void MainWindow::Private::updatePlots() {
  const auto& plan = model->plan();
  const QString cycleText = plan.isTracking() ? tr("Tracking pick of the pick cycle (x, y, z per axis)")
                                              : tr("Door path of the pick cycle (up, level, down)");
  if (plotMode->itemText(1) != cycleText) plotMode->setItemText(1, cycleText);
  if (plotMode->currentIndex() == 1 && plan.isTracking())
    plots->setData(widgets::trackingPlotData(plan.tracking, plan.parameters.samplePeriod));
  else if (plotMode->currentIndex() == 1)
    plots->setData(widgets::doorPlotData(plan.doorPath, *plan.doorSamples));
  else
    plots->setData(widgets::scurvePlotData(plan.levelPlan.profile, *plan.levelSamples));
  segmentTable->setData(plots->data());
  plots->setExportCaption(tr("Pickline %1 — %2; v_c = %3 mm/s, T_s = %4 s")
                              .arg(QStringLiteral(PICKLINE_VERSION), files->displayName())
                              .arg(plan.parameters.conveyorSpeed, 0, 'g', 6)
                              .arg(plan.parameters.samplePeriod, 0, 'g', 6));
  // The segment table lists S-curve segments: the tracking pick's per-axis profiles have none.
  const bool trackingPlotted = plan.isTracking() && plotMode->currentIndex() == 1;
  if (profileDetails->isTabEnabled(0) == trackingPlotted) {
    profileDetails->setTabEnabled(0, !trackingPlotted);
    profileDetails->setTabToolTip(0, trackingPlotted ? tr("The tracking pick has no S-curve segments: see its phases "
                                                          "on the plots and its CSV export")
                                                     : QString());
    if (trackingPlotted && profileDetails->currentIndex() == 0) profileDetails->setCurrentIndex(1);
  }
  const QString jointsTab = plan.isTracking() ? tr("Joints q1..q4 (tracking pick, 1 ms check)")
                                              : tr("Joints q1..q4 (door path, 1 ms check)");
  if (profileDetails->tabText(1) != jointsTab) profileDetails->setTabText(1, jointsTab);
  if (plan.isTracking()) {
    if (plan.trackingJoints)
      jointPlot->setTrajectory(*plan.trackingJoints, plan.cell.robot, tr("Tracking pick (q4 held)"));
    else
      jointPlot->clear(tr("No tracking pick: %1").arg(QString::fromStdString(plan.trackingFigures.reason)));
  } else if (plan.joints) {
    jointPlot->setTrajectory(*plan.joints, plan.cell.robot,
                             plan.doorIsPickCycle ? tr("Door path of the pick cycle") : tr("Door path E → E + L"));
  } else {
    jointPlot->clear(tr("No door path: nothing to check."));
  }
}

// While an input is invalid every view shows the last valid plan: say so on each.
void MainWindow::Private::updateStale() {
  const QString reason = model->validation().ok() ? QString() : panel->validationMessage();
  plots->setStale(reason);
  pickTable->setStale(reason);
  if (scene.stale != reason.toStdString()) {
    scene.stale = reason.toStdString();
    workspace->setScene(scene);
  }
}

void MainWindow::Private::moveObject(widgets::ParameterField xField, pick::Point2 p, const QString& what) {
  const widgets::ParameterSet before = model->requestedParameters();
  widgets::ParameterSet after = before;
  (xField == widgets::ParameterField::EffectorX ? after.effector : after.workpiece) = p;
  if (after == before) return;
  undo->push(new ParameterCommand(model, before, after,
                                  tr("%1 to (%2, %3) mm").arg(what).arg(p.x, 0, 'f', 1).arg(p.y, 0, 'f', 1),
                                  static_cast<int>(xField)));
}

void MainWindow::Private::updateScene() {
  const auto& plan = model->plan();
  // Everything the views draw is in the cell frame (the plan maps critical points and picks).
  scene = widgets::makeWorkspaceScene(plan.cell, cell::in_cell_frame(plan.cell, plan.input), plan.inputValidation,
                                      plan.critical, plan.predictions, plan.method);
  scene.problems = plan.problems;
  if (plan.isTracking() && plan.inputValidation.ok())
    scene.tracking = widgets::makeTrackingOverlay(plan.cell, plan.tracking, plan.trackingInput.sample_period);
  scene.stale = model->validation().ok() ? std::string() : panel->validationMessage().toStdString();
  workspace->setScene(scene);
  update3d();
  if (plan.isTracking())
    pickTable->setTracking(plan.trackingFigures, plan.problems);
  else
    pickTable->setPredictions(plan.predictions, plan.method, plan.problems);
  const auto& sel = plan.selectedPrediction();
  const auto& tf = plan.trackingFigures;
  statusPick->setText(
      plan.isTracking()
          ? (tf.planned ? tr("tracking: meet %1 s, grip %2 s, cycle %3 s%4")
                              .arg(tf.meetTime, 0, 'f', 3)
                              .arg(tf.gripStart, 0, 'f', 3)
                              .arg(tf.cycleTime, 0, 'f', 3)
                              .arg(plan.problems.empty() ? QString() : tr(" — not executable"))
                        : tr("tracking: %1").arg(QString::fromStdString(tf.reason)))
      : sel.reachable
          ? tr("%1: T = %2 s%3%4")
                .arg(methodText(sel.method))
                .arg(sel.pick_time, 0, 'f', 3)
                .arg(sel.wait_time > 5e-4 ? tr(" (waits %1 s)").arg(sel.wait_time, 0, 'f', 3) : QString())
                .arg(plan.problems.empty() ? QString() : tr(" — not executable"))
          : tr("%1: %2").arg(methodText(plan.method), QString::fromStdString(std::string(sel.reason()))));
  const int idx = methodBox->findData(static_cast<int>(model->method()));
  if (idx >= 0 && idx != methodBox->currentIndex()) {
    QSignalBlocker b(methodBox);
    methodBox->setCurrentIndex(idx);
  }
}

// The 3D scene is rebuilt only while its tab is shown (VTK pipelines are not free).
void MainWindow::Private::update3d() {
  if (!view3d || tabs->currentWidget() != door3dPage) return;
  view3d->setScene(scene, model->doorPath(), model->doorPathIsPickCycle());
}

void MainWindow::Private::updatePlanStatus() {
  statusPlan->setText(model->isPlanning() ? tr("planning…")
                                          : tr("plan %1 µs").arg(model->lastPlanMicroseconds(), 0, 'f', 0));
}

void MainWindow::Private::updateTitle() {
  q->setWindowTitle(tr("%1[*] — Pickline").arg(files->displayName()));
  q->setWindowModified(!undo->isClean());
  statusFile->setText(files->currentFile().isEmpty() ? files->displayName() : files->currentFile());
}

void MainWindow::Private::refreshPresets() {
  // A preset keeps the fields it does not set (the level move and T_s): rebuild the list only
  // when those change, not on every slider step.
  if (!study->hasLayout()) return;
  const auto& p = model->requestedParameters();
  const QList<double> key{p.level.distance, p.level.start_velocity, p.level.end_velocity, p.samplePeriod,
                          p.effector.x,       p.effector.y,             p.workpiece.x,          p.workpiece.y,
                          static_cast<double>(p.pickMode)};
  if (key == presetKey && !panel->presets().empty()) return;
  presetKey = key;
  panel->setPresets(presetsFromLayout(study->baseLayout(), p));
}

void MainWindow::Private::about() {
  QMessageBox::about(
      q, tr("About Pickline"),
      tr("<h3>Pickline %1</h3><p>Conveyor pick-and-place workbench for SCARA robots: jerk-limited "
         "S-curve planning, door paths and dynamic prediction of the picking position.</p>"
         "<p>Built with %2.</p>")
          .arg(QStringLiteral(PICKLINE_VERSION), libraryVersions().toHtmlEscaped()));
}

MainWindow::MainWindow(const Options& options, QWidget* parent)
    : QMainWindow(parent), d(std::make_unique<Private>()) {
  d->q = this;
  d->options = options;
  initPicklineResources();
  setObjectName(QStringLiteral("picklineMainWindow"));
  setWindowIcon(QIcon(QStringLiteral(":/pickline/icons/pickline.svg")));
  d->undo = new QUndoStack(this);
  d->model = new WorkbenchModel(this);
  d->files = new CellFiles(d->model, d->undo, this, options.useSettings);
  d->study = new ComparisonRunner(this);
  d->statusPlan = new QLabel(this);
  d->statusPick = new QLabel(this);
  d->statusFile = new QLabel(this);
  statusBar()->addPermanentWidget(d->statusPick);
  statusBar()->addPermanentWidget(d->statusPlan);
  statusBar()->addPermanentWidget(d->statusFile);

  d->buildViews();
  d->buildDocks();
  d->buildActions();
  d->connectModel();
  if (!d->study->hasLayout())
    d->comparison->setMessage(tr("Comparison layout not available: %1").arg(d->study->layoutError()));

  // Show the model's current state.
  d->panel->setParameters(d->model->requestedParameters());
  d->updatePlots();
  d->updateScene();
  d->cellPage->setPlan(d->model->sharedPlan());
  d->updatePlanStatus();
  d->refreshPresets();
  d->updateTitle();
  resize(kPreferredSize);
  fitToScreen();

  if (options.useSettings) {
    QSettings s;
    restoreGeometry(s.value(QStringLiteral("window/geometry")).toByteArray());
    restoreState(s.value(QStringLiteral("window/state")).toByteArray());
    fitToScreen();  // the layout may come from a larger screen
    d->tabs->setCurrentIndex(
        std::clamp(s.value(QStringLiteral("view/tab"), 0).toInt(), 0, d->tabs->count() - 1));
    d->plotMode->setCurrentIndex(s.value(QStringLiteral("view/doorMode"), false).toBool() ? 1 : 0);
    const QString last = s.value(QStringLiteral("files/last")).toString();
    if (!last.isEmpty() && QFileInfo::exists(last)) openFile(last, true);
  }
}

MainWindow::~MainWindow() {
  // QUndoStack's destructor emits cleanChanged; the window is half gone by then.
  QObject::disconnect(d->undo, nullptr, this, nullptr);
  QObject::disconnect(d->model, nullptr, this, nullptr);
  QObject::disconnect(d->study, nullptr, this, nullptr);
}

bool MainWindow::applyCalibrationToCell(const camera::Calibration& calibration, QString* error) {
  const auto& current = d->model->cell().camera.calibration;
  if (current == calibration) return true;
  if (const Validation v = camera::check_cell_calibration(d->model->cell(), calibration); !v.ok()) {
    const QString why = tr("Not applied to the cell: %1").arg(QString::fromStdString(v.message));
    d->camera->showApplyError(why);
    statusBar()->showMessage(why, 0);
    if (error) *error = why;
    return false;
  }
  d->undo->push(new CalibrationCommand(d->model, current, calibration,
                                       tr("Apply camera calibration (%1 x %2 px, RMS %3 px)")
                                           .arg(calibration.image_width)
                                           .arg(calibration.image_height)
                                           .arg(calibration.rms_px, 0, 'f', 3)));
  statusBar()->showMessage(tr("Camera calibration applied to the cell: File > Save writes it (/camera/calibration)"), 6000);
  return true;
}

bool MainWindow::openFile(const QString& fileName, bool quiet) { return d->files->open(fileName, quiet); }
bool MainWindow::saveFile(const QString& fileName, bool quiet) { return d->files->save(fileName, quiet); }
QString MainWindow::currentFile() const { return d->files->currentFile(); }
QString MainWindow::lastError() const { return d->files->lastError(); }
QStringList MainWindow::recentFiles() const { return d->files->recentFiles(); }

void MainWindow::showView(View view) {
  if (auto* page = d->pages[static_cast<std::size_t>(view)]) d->tabs->setCurrentWidget(page);
}

MainWindow::View MainWindow::currentView() const {
  for (int i = 0; i < kViewCount; ++i)
    if (d->pages[static_cast<std::size_t>(i)] && d->pages[static_cast<std::size_t>(i)] == d->tabs->currentWidget())
      return static_cast<View>(i);
  return View::Profiles;
}

QWidget* MainWindow::viewWidget(View view) const {
  switch (view) {
    case View::Profiles:
      return d->plots;
    case View::Workspace:
      return d->workspace;
    case View::Comparison:
      return d->comparison;
    case View::Camera:
      return d->camera;
    case View::Door3D:
      d->ensureView3d();
      return d->view3d;
    case View::Simulation:
      return d->simPage;
    case View::Cell3D:
      d->cellPage->ensureView();
      return d->cellPage->view();
    case View::Dashboard:
      return d->dashboard;
  }
  return nullptr;
}

bool MainWindow::hasView(View view) const {
  // Without creating the OpenGL views (they are made when first shown).
  if (view == View::Door3D) return d->door3dPage != nullptr;
  if (view == View::Cell3D) return d->cellPage->supports3d();
  return viewWidget(view) != nullptr;
}

QString MainWindow::viewName(View view) {
  switch (view) {
    case View::Profiles:
      return QStringLiteral("Profiles");
    case View::Workspace:
      return QStringLiteral("Workspace");
    case View::Comparison:
      return QStringLiteral("Comparison");
    case View::Camera:
      return QStringLiteral("Camera");
    case View::Door3D:
      return QStringLiteral("3D door path");
    case View::Simulation:
      return QStringLiteral("Line simulation");
    case View::Cell3D:
      return QStringLiteral("3D cell");
    case View::Dashboard:
      return QStringLiteral("Dashboard");
  }
  return {};
}

void MainWindow::setDoorPathMode(bool on) { d->plotMode->setCurrentIndex(on ? 1 : 0); }
bool MainWindow::doorPathMode() const { return d->plotMode->currentIndex() == 1; }

bool MainWindow::exportCurrentView(const QString& fileName) {
  switch (currentView()) {
    case View::Profiles:
      return d->plots->exportImage(fileName);
    case View::Workspace:
      return renderWidgetToFile(d->workspace, fileName);
    case View::Comparison:
      return renderWidgetToFile(d->comparison, fileName);
    case View::Camera:
      return renderWidgetToFile(d->camera->view(), fileName);
    case View::Door3D:
      d->ensureView3d();
      return d->view3d && d->view3d->grabFramebuffer().save(fileName);
    case View::Simulation:
      return renderWidgetToFile(d->simPage, fileName);
    case View::Cell3D:
      d->cellPage->ensureView();
      return d->cellPage->view() && d->cellPage->view()->grabFramebuffer().save(fileName);
    case View::Dashboard:
      return renderWidgetToFile(d->dashboard, fileName);
  }
  return false;
}

bool MainWindow::exportProfileCsv(const QString& fileName) {
  return writeProfileCsv(fileName, d->model->plan(), doorPathMode());
}

void MainWindow::runComparison() {
  if (d->study->isRunning()) return;
  if (!d->study->hasLayout()) {
    d->comparison->setMessage(tr("Comparison layout not available: %1").arg(d->study->layoutError()));
    emit comparisonFinished();
    return;
  }
  // The study includes the panel's values as one more set, so that it answers for what is tuned.
  const auto& p = d->model->parameters();
  pick::ComparisonSet panelSet;
  panelSet.name = "panel";
  panelSet.group = "current values";
  panelSet.limits.level = p.level.limits;
  if (p.separateVerticalLimits) panelSet.limits.vertical = p.verticalLimits;
  panelSet.conveyor_velocity = p.conveyorSpeed;
  panelSet.up_height = p.upHeight;
  panelSet.down_height = p.downHeight;
  const int sets = static_cast<int>(d->study->baseLayout().sets.size()) + 1;
  d->comparison->setBusy(true, tr("Solving %1 parameter sets × %2 cases × 3 methods in the background…")
                                   .arg(sets)
                                   .arg(d->study->caseCount() / std::max<std::size_t>(d->study->baseLayout().sets.size(), 1)));
  d->comparison->setProgress(0, sets);
  d->study->start(panelSet);
}

bool MainWindow::comparisonRunning() const { return d->study->isRunning(); }
const pick::ComparisonLayout& MainWindow::comparisonLayout() const { return d->study->layout(); }
bool MainWindow::hasComparisonLayout() const { return d->study->hasLayout(); }

WorkbenchModel* MainWindow::model() const { return d->model; }
QUndoStack* MainWindow::undoStack() const { return d->undo; }
widgets::ParametersPanel* MainWindow::parametersPanel() const { return d->panel; }
widgets::ProfilePlotWidget* MainWindow::profilePlot() const { return d->plots; }
widgets::SegmentTable* MainWindow::segmentTable() const { return d->segmentTable; }
widgets::JointPlotWidget* MainWindow::jointPlot() const { return d->jointPlot; }
widgets::PredictionTable* MainWindow::predictionTable() const { return d->pickTable; }
widgets::WorkspaceView* MainWindow::workspaceView() const { return d->workspace; }
widgets::ComparisonView* MainWindow::comparisonView() const { return d->comparison; }
widgets::DoorPathView3D* MainWindow::doorPathView3D() const {
  d->ensureView3d();
  return d->view3d;
}

void MainWindow::Private::ensureView3d() {
  if (view3d || !door3dPage) return;
  view3d = new widgets::DoorPathView3D(door3dPage);
  view3d->setObjectName(QStringLiteral("doorPathView3D"));
  view3d->setToolTip(
      tr("The pick cycle's door path in the cell: drag to rotate, wheel to zoom, double-click to reset"));
  door3dPage->layout()->addWidget(view3d);
}
CameraPanel* MainWindow::cameraPanel() const { return d->camera; }
CellPage* MainWindow::cellPage() const { return d->cellPage; }
SimulationPage* MainWindow::simulationPage() const { return d->simPage; }
DashboardPage* MainWindow::dashboardPage() const { return d->dashboard; }

QString MainWindow::libraryVersions() {
  return QStringLiteral("Qt %1 (built with %2), VTK %3, OpenCV %4, Eigen %5.%6.%7")
      .arg(QString::fromLatin1(qVersion()), QStringLiteral(QT_VERSION_STR),
           QString::fromLatin1(vtkVersion::GetVTKVersion()), QStringLiteral(CV_VERSION))
      .arg(EIGEN_WORLD_VERSION)
      .arg(EIGEN_MAJOR_VERSION)
      .arg(EIGEN_MINOR_VERSION);
}

QSize MainWindow::fittedSize(QSize wanted, const QRect& available, QSize frame) {
  const QSize room(std::max(available.width() - frame.width(), 1), std::max(available.height() - frame.height(), 1));
  return wanted.boundedTo(room);
}

void MainWindow::fitToScreen() {
  const QScreen* s = screen();
  if (!s || isMaximized() || isFullScreen()) return;
  const QRect available = s->availableGeometry();
  // Before the first show the frame is not known: assume a title bar of 32 px and 2 px borders.
  const QRect frame = frameGeometry(), inner = geometry();
  const QSize frameExtra = testAttribute(Qt::WA_WState_Created)
                               ? QSize(frame.width() - inner.width(), frame.height() - inner.height())
                               : QSize(4, 34);
  const QSize fitted = fittedSize(size(), available, frameExtra);
  if (fitted != size()) resize(fitted);
  // Keep the whole frame on the screen (title buttons included).
  QRect f = frameGeometry();
  if (f.width() <= available.width() && f.height() <= available.height() && !available.contains(f)) {
    f.moveLeft(std::clamp(f.left(), available.left(), available.right() - f.width() + 1));
    f.moveTop(std::clamp(f.top(), available.top(), available.bottom() - f.height() + 1));
    move(f.topLeft());
  }
}

void MainWindow::showEvent(QShowEvent* event) {
  QMainWindow::showEvent(event);
  if (!d->shownOnce) {
    d->shownOnce = true;
    // The real frame is known now; a window manager may also have placed it partly off-screen.
    QMetaObject::invokeMethod(this, [this] { fitToScreen(); }, Qt::QueuedConnection);
  }
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!d->files->maybeSave()) {
    event->ignore();
    return;
  }
  if (d->options.useSettings) {
    QSettings s;
    s.setValue(QStringLiteral("window/geometry"), saveGeometry());
    s.setValue(QStringLiteral("window/state"), saveState());
    s.setValue(QStringLiteral("view/tab"), d->tabs->currentIndex());
    s.setValue(QStringLiteral("view/doorMode"), doorPathMode());
    if (!d->files->currentFile().isEmpty()) s.setValue(QStringLiteral("files/last"), d->files->currentFile());
  }
  event->accept();
}

}  // namespace pickline::gui
