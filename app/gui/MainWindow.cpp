// The main window: views, docks, menus and the wiring between them and the model. What is where:
//   WorkbenchModel / WorkbenchPlan  state and planning (inline or on the planning thread)
//   CellFiles                       New / Open / Recent / Save / Save As, unsaved changes
//   ViewExport                      PNG / SVG of a view, CSV of the plotted samples
//   ComparisonRunner                the comparison study on a worker thread
//   widgets::PredictionTable        the pick-prediction dock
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
#include <QScrollArea>
#include <QSettings>
#include <QStatusBar>
#include <QTabWidget>
#include <QToolBar>
#include <QUndoStack>
#include <QUndoView>
#include <QVBoxLayout>
#include <algorithm>
#include <opencv2/core/version.hpp>

#include "CellFiles.h"
#include "CellMapping.h"
#include "ComparisonRunner.h"
#include "LiveDock.h"
#include "ParameterCommand.h"
#include "ViewExport.h"
#include "WorkbenchModel.h"
#include "pickline/widgets/ComparisonView.h"
#include "pickline/widgets/DoorPathView3D.h"
#include "pickline/widgets/ParametersPanel.h"
#include "pickline/widgets/PredictionTable.h"
#include "pickline/widgets/ProfilePlotData.h"
#include "pickline/widgets/ProfilePlotWidget.h"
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
  widgets::DoorPathView3D* view3d{nullptr};
  widgets::PredictionTable* pickTable{nullptr};
  QTabWidget* tabs{nullptr};
  QComboBox* plotMode{nullptr};
  QComboBox* methodBox{nullptr};
  QLabel* statusPlan{nullptr};
  QLabel* statusFile{nullptr};
  QLabel* statusPick{nullptr};
  QAction* doorAction{nullptr};
  widgets::WorkspaceScene scene;  // of the shown plan
  bool updatingPanel{false};
  QList<double> presetKey;

  void buildViews();
  void buildDocks();
  void buildActions();
  void connectModel();
  void updatePlots();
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
  plots = new widgets::ProfilePlotWidget(profilePage);
  plots->setObjectName(QStringLiteral("profilePlots"));
  pl->addWidget(plots, 1);
  tabs->addTab(profilePage, tr("Profiles"));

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
  QObject::connect(fit, &QPushButton::clicked, workspace, &widgets::WorkspaceView::fitToCell);

  comparison = new widgets::ComparisonView(tabs);
  comparison->setObjectName(QStringLiteral("comparisonView"));
  tabs->addTab(comparison, tr("Comparison"));

  if (widgets::DoorPathView3D::platformSupported()) {
    view3d = new widgets::DoorPathView3D(tabs);
    view3d->setObjectName(QStringLiteral("doorPathView3D"));
    view3d->setToolTip(
        tr("The pick cycle's door path in the cell: drag to rotate, wheel to zoom, double-click to reset"));
    tabs->addTab(view3d, tr("3D door path"));
  }

  q->setCentralWidget(tabs);

  QObject::connect(plotMode, qOverload<int>(&QComboBox::currentIndexChanged), q, [this](int i) {
    if (doorAction) doorAction->setChecked(i == 1);
    updatePlots();
  });
  QObject::connect(methodBox, qOverload<int>(&QComboBox::currentIndexChanged), q, [this](int i) {
    model->setMethod(static_cast<pick::Method>(methodBox->itemData(i).toInt()));
  });
  QObject::connect(workspace, &widgets::WorkspaceView::effectorMoved, q,
                   [this](pick::Point2 p) { model->setEffector(p); });
  QObject::connect(workspace, &widgets::WorkspaceView::workpieceMoved, q,
                   [this](pick::Point2 p) { model->setWorkpiece(p); });
  QObject::connect(workspace, &widgets::WorkspaceView::cursorMoved, q, [this](pick::Point2 p) {
    q->statusBar()->showMessage(tr("x = %1 mm, y = %2 mm").arg(p.x, 0, 'f', 1).arg(p.y, 0, 'f', 1), 3000);
  });
  QObject::connect(comparison, &widgets::ComparisonView::runRequested, q, [this] { q->runComparison(); });
  QObject::connect(tabs, &QTabWidget::currentChanged, q, [this](int i) {
    if (i == static_cast<int>(View::Comparison) && !comparison->hasReport() && !study->isRunning())
      q->runComparison();
    if (i == static_cast<int>(View::Door3D)) update3d();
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
  q->resizeDocks({rdock}, {pickTable->maximumHeight() + 30}, Qt::Vertical);
  // Live: the connection panel (robot, encoder, detections) and the live pose / speed overlay.
  installLiveDock(q, model, workspace, plots, options.useSettings);

  QObject::connect(panel, &widgets::ParametersPanel::parametersEdited, q,
                   [this](const widgets::ParameterSet& before, const widgets::ParameterSet& after,
                          const QString& text, int mergeKey) {
                     if (updatingPanel) return;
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
  fileMenu->addSeparator();
  auto* quit = fileMenu->addAction(tr("&Quit"), q, &QWidget::close);
  quit->setShortcut(QKeySequence::Quit);

  auto* editMenu = q->menuBar()->addMenu(tr("&Edit"));
  auto* undoAct = undo->createUndoAction(q, tr("&Undo"));
  undoAct->setShortcut(QKeySequence::Undo);
  undoAct->setIcon(icon("edit-undo", QStyle::SP_ArrowBack));
  auto* redoAct = undo->createRedoAction(q, tr("&Redo"));
  redoAct->setShortcut(QKeySequence::Redo);
  redoAct->setIcon(icon("edit-redo", QStyle::SP_ArrowForward));
  editMenu->addAction(undoAct);
  editMenu->addAction(redoAct);

  auto* viewMenu = q->menuBar()->addMenu(tr("&View"));
  for (int i = 0; i < tabs->count(); ++i) {
    auto* a = viewMenu->addAction(viewName(static_cast<View>(i)), q,
                                  [this, i] { q->showView(static_cast<View>(i)); });
    a->setShortcut(QKeySequence(Qt::CTRL | static_cast<Qt::Key>(Qt::Key_1 + i)));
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

  auto* helpMenu = q->menuBar()->addMenu(tr("&Help"));
  helpMenu->addAction(tr("&About Pickline"), q, [this] { about(); });
  helpMenu->addAction(tr("About &Qt"), qApp, &QApplication::aboutQt);

  tb->addAction(files->newAction());
  tb->addAction(files->openAction());
  tb->addAction(files->saveAction());
  tb->addSeparator();
  tb->addAction(undoAct);
  tb->addAction(redoAct);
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
    updatePlots();
    updateScene();
    updatePlanStatus();
  });
  QObject::connect(model, &WorkbenchModel::planningChanged, q, [this](bool) { updatePlanStatus(); });
  QObject::connect(model, &WorkbenchModel::validationChanged, q, [this](const Validation& v) {
    panel->setValidation(v);
    if (!v.ok())
      q->statusBar()->showMessage(
          tr("Invalid: %1 (the last valid plan stays)").arg(QString::fromStdString(v.message)));
    else
      q->statusBar()->clearMessage();
  });
  QObject::connect(undo, &QUndoStack::cleanChanged, q, [this](bool) { updateTitle(); });
  QObject::connect(files, &CellFiles::fileChanged, q, [this] { updateTitle(); });
  QObject::connect(files, &CellFiles::opened, q, [this] { workspace->fitToCell(); });
  QObject::connect(files, &CellFiles::message, q, [this](const QString& text, int timeoutMs) {
    q->statusBar()->showMessage(text, timeoutMs);
  });
  QObject::connect(study, &ComparisonRunner::finished, q, [this](const pick::ComparisonReport& report) {
    comparison->setReport(study->layout(), report);
    comparison->setBusy(false, tr("%1 case solutions (cases × 3 methods)").arg(report.cases.size()));
    emit q->comparisonFinished();
  });
}

// The plot data is built here, in the GUI thread, from the plan's samples (a copy per update).
void MainWindow::Private::updatePlots() {
  const auto& plan = model->plan();
  if (plotMode->currentIndex() == 1)
    plots->setData(widgets::doorPlotData(plan.doorPath, *plan.doorSamples));
  else
    plots->setData(widgets::scurvePlotData(plan.levelPlan.profile, *plan.levelSamples));
}

void MainWindow::Private::updateScene() {
  const auto& plan = model->plan();
  // Everything the views draw is in the cell frame (the plan maps critical points and picks).
  scene = widgets::makeWorkspaceScene(plan.cell, cell::in_cell_frame(plan.cell, plan.input), plan.inputValidation,
                                      plan.critical, plan.predictions, plan.method);
  workspace->setScene(scene);
  update3d();
  pickTable->setPredictions(plan.predictions, plan.method);
  const auto& sel = plan.selectedPrediction();
  statusPick->setText(
      sel.reachable
          ? tr("%1: T = %2 s").arg(methodText(sel.method)).arg(sel.pick_time, 0, 'f', 3)
          : tr("%1: %2").arg(methodText(plan.method), QString::fromStdString(std::string(sel.reason()))));
  const int idx = methodBox->findData(static_cast<int>(model->method()));
  if (idx >= 0 && idx != methodBox->currentIndex()) {
    QSignalBlocker b(methodBox);
    methodBox->setCurrentIndex(idx);
  }
}

// The 3D scene is rebuilt only while its tab is shown (VTK pipelines are not free).
void MainWindow::Private::update3d() {
  if (!view3d || tabs->currentWidget() != view3d) return;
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
  const QList<double> key{p.level.distance, p.level.start_velocity, p.level.end_velocity, p.samplePeriod};
  if (key == presetKey && !panel->presets().empty()) return;
  presetKey = key;
  panel->setPresets(presetsFromLayout(study->layout(), p));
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
  d->updatePlanStatus();
  d->refreshPresets();
  d->updateTitle();
  resize(1500, 950);

  if (options.useSettings) {
    QSettings s;
    restoreGeometry(s.value(QStringLiteral("window/geometry")).toByteArray());
    restoreState(s.value(QStringLiteral("window/state")).toByteArray());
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

bool MainWindow::openFile(const QString& fileName, bool quiet) { return d->files->open(fileName, quiet); }
bool MainWindow::saveFile(const QString& fileName, bool quiet) { return d->files->save(fileName, quiet); }
QString MainWindow::currentFile() const { return d->files->currentFile(); }
QString MainWindow::lastError() const { return d->files->lastError(); }
QStringList MainWindow::recentFiles() const { return d->files->recentFiles(); }

void MainWindow::showView(View view) { d->tabs->setCurrentIndex(static_cast<int>(view)); }
MainWindow::View MainWindow::currentView() const { return static_cast<View>(d->tabs->currentIndex()); }

QWidget* MainWindow::viewWidget(View view) const {
  switch (view) {
    case View::Profiles:
      return d->plots;
    case View::Workspace:
      return d->workspace;
    case View::Comparison:
      return d->comparison;
    case View::Door3D:
      return d->view3d;
  }
  return nullptr;
}

bool MainWindow::hasView(View view) const { return viewWidget(view) != nullptr; }

QString MainWindow::viewName(View view) {
  switch (view) {
    case View::Profiles:
      return QStringLiteral("Profiles");
    case View::Workspace:
      return QStringLiteral("Workspace");
    case View::Comparison:
      return QStringLiteral("Comparison");
    case View::Door3D:
      return QStringLiteral("3D door path");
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
    case View::Door3D:
      return d->view3d && d->view3d->grabFramebuffer().save(fileName);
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
  d->comparison->setBusy(true,
                         tr("Solving %1 cases × 3 methods in the background…").arg(d->study->caseCount()));
  d->study->start();
}

bool MainWindow::comparisonRunning() const { return d->study->isRunning(); }
const pick::ComparisonLayout& MainWindow::comparisonLayout() const { return d->study->layout(); }
bool MainWindow::hasComparisonLayout() const { return d->study->hasLayout(); }

WorkbenchModel* MainWindow::model() const { return d->model; }
QUndoStack* MainWindow::undoStack() const { return d->undo; }
widgets::ParametersPanel* MainWindow::parametersPanel() const { return d->panel; }
widgets::ProfilePlotWidget* MainWindow::profilePlot() const { return d->plots; }
widgets::WorkspaceView* MainWindow::workspaceView() const { return d->workspace; }
widgets::ComparisonView* MainWindow::comparisonView() const { return d->comparison; }
widgets::DoorPathView3D* MainWindow::doorPathView3D() const { return d->view3d; }

QString MainWindow::libraryVersions() {
  return QStringLiteral("Qt %1 (built with %2), VTK %3, OpenCV %4, Eigen %5.%6.%7")
      .arg(QString::fromLatin1(qVersion()), QStringLiteral(QT_VERSION_STR),
           QString::fromLatin1(vtkVersion::GetVTKVersion()), QStringLiteral(CV_VERSION))
      .arg(EIGEN_WORLD_VERSION)
      .arg(EIGEN_MAJOR_VERSION)
      .arg(EIGEN_MINOR_VERSION);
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
