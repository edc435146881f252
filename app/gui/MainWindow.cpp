#include "MainWindow.h"

#include "CellMapping.h"
#include "ParameterCommand.h"
#include "WorkbenchModel.h"
#include "pickline/cell/cell_json.hpp"
#include "pickline/widgets/ComparisonView.h"
#include "pickline/widgets/DoorPathView3D.h"
#include "pickline/widgets/ParametersPanel.h"
#include "pickline/widgets/ProfilePlotWidget.h"
#include "pickline/widgets/WorkspaceView.h"

#include <Eigen/Core>
#include <opencv2/core/version.hpp>
#include <vtkVersion.h>

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QFutureWatcher>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QPainter>
#include <QPushButton>
#include <QSaveFile>
#include <QScrollArea>
#include <QSettings>
#include <QStatusBar>
#include <QSvgGenerator>
#include <QTabWidget>
#include <QTableWidget>
#include <QTextStream>
#include <QToolBar>
#include <QUndoStack>
#include <QUndoView>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>

#include <algorithm>
#include <array>

#ifndef PICKLINE_RESOURCE_DIR
#define PICKLINE_RESOURCE_DIR ""
#endif

// pickline_gui_lib is static: reference its resources so that the linker keeps them.
static void initPicklineResources() { Q_INIT_RESOURCE(pickline); }

namespace pickline::gui {

namespace {

constexpr int kMaxRecentFiles = 8;
const char* const kCellFilter = "Pickline cell (*.json);;All files (*)";

QString methodText(pick::Method m) {
  const auto s = pick::to_string(m);
  return QString::fromLatin1(s.data(), static_cast<qsizetype>(s.size()));
}

bool renderWidgetTo(QWidget* w, const QString& fileName) {
  const bool svg = QFileInfo(fileName).suffix().compare(QStringLiteral("svg"), Qt::CaseInsensitive) == 0;
  if (svg) {
    QSvgGenerator gen;
    gen.setFileName(fileName);
    gen.setSize(w->size());
    gen.setViewBox(QRect(QPoint(0, 0), w->size()));
    gen.setTitle(QStringLiteral("Pickline"));
    QPainter painter;
    if (!painter.begin(&gen)) return false;
    w->render(&painter, QPoint(), QRegion(), QWidget::DrawChildren);
    return painter.end();
  }
  return w->grab().save(fileName);
}

//! The comparison layout: the copy compiled into the resources (resources/comparison_layout.json).
pick::LayoutLoadResult loadLayout() {
  QFile qrc(QStringLiteral(":/pickline/comparison_layout.json"));
  if (qrc.open(QIODevice::ReadOnly)) return pick::parse_comparison_layout(qrc.readAll().toStdString());
  return pick::load_comparison_layout(std::string(PICKLINE_RESOURCE_DIR) + "/comparison_layout.json");
}

}  // namespace

struct MainWindow::Private {
  MainWindow* q{nullptr};
  Options options;
  WorkbenchModel* model{nullptr};
  QUndoStack* undo{nullptr};
  widgets::ParametersPanel* panel{nullptr};
  widgets::ProfilePlotWidget* plots{nullptr};
  widgets::WorkspaceView* workspace{nullptr};
  widgets::ComparisonView* comparison{nullptr};
  widgets::DoorPathView3D* view3d{nullptr};
  QTabWidget* tabs{nullptr};
  QComboBox* plotMode{nullptr};
  QComboBox* methodBox{nullptr};
  QTableWidget* pickTable{nullptr};
  QLabel* statusPlan{nullptr};
  QLabel* statusFile{nullptr};
  QLabel* statusPick{nullptr};
  QMenu* recentMenu{nullptr};
  QAction* doorAction{nullptr};
  QString file;
  QString error;
  QStringList recent;
  pick::ComparisonLayout layout;
  bool hasLayout{false};
  QString layoutError;
  QFutureWatcher<pick::ComparisonReport>* watcher{nullptr};
  bool comparisonRunning{false};
  bool updatingPanel{false};
  QList<double> presetKey;

  void buildViews();
  void buildDocks();
  void buildActions();
  void connectModel();
  void updatePlots();
  void updateScene();
  void updatePickTable();
  void update3d();
  void updateTitle();
  void refreshPresets();
  void addRecent(const QString& f);
  void rebuildRecentMenu();
  bool maybeSave();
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
    view3d->setToolTip(tr("The pick cycle's door path in the cell: drag to rotate, wheel to zoom, double-click to reset"));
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
  QObject::connect(workspace, &widgets::WorkspaceView::effectorMoved, q, [this](pick::Point2 p) { model->setEffector(p); });
  QObject::connect(workspace, &widgets::WorkspaceView::workpieceMoved, q, [this](pick::Point2 p) { model->setWorkpiece(p); });
  QObject::connect(workspace, &widgets::WorkspaceView::cursorMoved, q, [this](pick::Point2 p) {
    q->statusBar()->showMessage(tr("x = %1 mm, y = %2 mm").arg(p.x, 0, 'f', 1).arg(p.y, 0, 'f', 1), 3000);
  });
  QObject::connect(comparison, &widgets::ComparisonView::runRequested, q, [this] { q->runComparison(); });
  QObject::connect(tabs, &QTabWidget::currentChanged, q, [this](int i) {
    if (i == static_cast<int>(View::Comparison) && !comparison->hasReport() && !comparisonRunning) q->runComparison();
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

  pickTable = new QTableWidget(3, 8);
  pickTable->setObjectName(QStringLiteral("pickTable"));
  pickTable->setHorizontalHeaderLabels({tr("Method"), tr("T [s]"), tr("T_total [s]"), tr("wait [s]"), tr("pick x, y [mm]"),
                                        tr("part"), tr("interval"), tr("iter.")});
  pickTable->verticalHeader()->hide();
  pickTable->setEditTriggers(QAbstractItemView::NoEditTriggers);
  pickTable->setSelectionMode(QAbstractItemView::NoSelection);
  pickTable->horizontalHeader()->setStretchLastSection(false);
  pickTable->verticalHeader()->setDefaultSectionSize(pickTable->fontMetrics().height() + 6);
  pickTable->setMinimumHeight(4 * (pickTable->fontMetrics().height() + 6) + 8);
  pickTable->setMaximumHeight(5 * (pickTable->fontMetrics().height() + 6) + 12);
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

  QObject::connect(panel, &widgets::ParametersPanel::parametersEdited, q,
                   [this](const widgets::ParameterSet& before, const widgets::ParameterSet& after, const QString& text,
                          int mergeKey) {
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

  auto* newAct = fileMenu->addAction(icon("document-new", QStyle::SP_FileIcon), tr("&New"), q, [this] {
    if (!maybeSave()) return;
    model->setCell(cell::default_cell());
    file.clear();
    undo->clear();
    updateTitle();
  });
  newAct->setShortcut(QKeySequence::New);
  auto* openAct = fileMenu->addAction(icon("document-open", QStyle::SP_DialogOpenButton), tr("&Open…"), q, [this] {
    if (!maybeSave()) return;
    const QString f = QFileDialog::getOpenFileName(q, tr("Open cell"), QFileInfo(file).path(), tr(kCellFilter));
    if (!f.isEmpty()) q->openFile(f);
  });
  openAct->setShortcut(QKeySequence::Open);
  recentMenu = fileMenu->addMenu(tr("Open &Recent"));
  auto* saveAct = fileMenu->addAction(icon("document-save", QStyle::SP_DialogSaveButton), tr("&Save"), q, [this] {
    if (file.isEmpty()) {
      const QString f = QFileDialog::getSaveFileName(q, tr("Save cell"), QStringLiteral("cell.json"), tr(kCellFilter));
      if (!f.isEmpty()) q->saveFile(f);
    } else {
      q->saveFile(file);
    }
  });
  saveAct->setShortcut(QKeySequence::Save);
  auto* saveAsAct = fileMenu->addAction(tr("Save &As…"), q, [this] {
    const QString f = QFileDialog::getSaveFileName(q, tr("Save cell as"), file.isEmpty() ? QStringLiteral("cell.json") : file,
                                                   tr(kCellFilter));
    if (!f.isEmpty()) q->saveFile(f);
  });
  saveAsAct->setShortcut(QKeySequence::SaveAs);
  fileMenu->addSeparator();
  auto* exportMenu = fileMenu->addMenu(tr("&Export"));
  auto* exportPng = exportMenu->addAction(icon("image-x-generic", QStyle::SP_DesktopIcon), tr("Current view as &PNG…"), q, [this] {
    const QString f = QFileDialog::getSaveFileName(q, tr("Export view as PNG"),
                                                   viewName(q->currentView()).toLower() + QStringLiteral(".png"),
                                                   tr("PNG image (*.png)"));
    if (!f.isEmpty() && !q->exportCurrentView(f)) QMessageBox::warning(q, tr("Export"), tr("Could not write %1").arg(f));
  });
  exportPng->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_E));
  exportMenu->addAction(tr("Current view as &SVG…"), q, [this] {
    const QString f = QFileDialog::getSaveFileName(q, tr("Export view as SVG"),
                                                   viewName(q->currentView()).toLower() + QStringLiteral(".svg"),
                                                   tr("SVG drawing (*.svg)"));
    if (!f.isEmpty() && !q->exportCurrentView(f)) QMessageBox::warning(q, tr("Export"), tr("Could not write %1").arg(f));
  });
  exportMenu->addAction(tr("Profile samples as &CSV…"), q, [this] {
    const QString f = QFileDialog::getSaveFileName(q, tr("Export sampled profile"), QStringLiteral("profile.csv"),
                                                   tr("CSV (*.csv)"));
    if (!f.isEmpty() && !q->exportProfileCsv(f)) QMessageBox::warning(q, tr("Export"), tr("Could not write %1").arg(f));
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
    auto* a = viewMenu->addAction(viewName(static_cast<View>(i)), q, [this, i] { q->showView(static_cast<View>(i)); });
    a->setShortcut(QKeySequence(Qt::CTRL | static_cast<Qt::Key>(Qt::Key_1 + i)));
  }
  viewMenu->addSeparator();
  doorAction = viewMenu->addAction(tr("&Door-path mode"));
  doorAction->setCheckable(true);
  doorAction->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_D));
  doorAction->setToolTip(tr("Profile plots: the up, level and down moves of the pick cycle on one time axis"));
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

  tb->addAction(newAct);
  tb->addAction(openAct);
  tb->addAction(saveAct);
  tb->addSeparator();
  tb->addAction(undoAct);
  tb->addAction(redoAct);
  tb->addSeparator();
  tb->addAction(exportPng);
  tb->addAction(doorAction);

  rebuildRecentMenu();
}

void MainWindow::Private::connectModel() {
  QObject::connect(model, &WorkbenchModel::parametersChanged, q, [this] {
    updatingPanel = true;
    panel->setParameters(model->requestedParameters());
    updatingPanel = false;
  });
  QObject::connect(model, &WorkbenchModel::planChanged, q, [this] {
    updatePlots();
    statusPlan->setText(tr("plan %1 µs").arg(model->lastPlanMicroseconds(), 0, 'f', 0));
    refreshPresets();
  });
  QObject::connect(model, &WorkbenchModel::sceneChanged, q, [this] { updateScene(); });
  QObject::connect(model, &WorkbenchModel::validationChanged, q, [this](const Validation& v) {
    panel->setValidation(v);
    if (!v.ok())
      q->statusBar()->showMessage(tr("Invalid: %1 (the last valid plan stays)").arg(QString::fromStdString(v.message)));
    else
      q->statusBar()->clearMessage();
  });
  QObject::connect(undo, &QUndoStack::cleanChanged, q, [this](bool) { updateTitle(); });
}

void MainWindow::Private::updatePlots() {
  plots->setData(plotMode->currentIndex() == 1 ? model->doorPlot() : model->scurvePlot());
}

void MainWindow::Private::updateScene() {
  workspace->setScene(model->scene());
  update3d();
  updatePickTable();
  const auto& sel = model->selectedPrediction();
  statusPick->setText(sel.reachable ? tr("%1: T = %2 s").arg(methodText(sel.method)).arg(sel.pick_time, 0, 'f', 3)
                                    : tr("%1: %2").arg(methodText(model->method()),
                                                       QString::fromStdString(std::string(sel.reason()))));
  const int idx = methodBox->findData(static_cast<int>(model->method()));
  if (idx >= 0 && idx != methodBox->currentIndex()) {
    QSignalBlocker b(methodBox);
    methodBox->setCurrentIndex(idx);
  }
}

// The 3D scene is rebuilt only while its tab is shown (VTK pipelines are not free).
void MainWindow::Private::update3d() {
  if (!view3d || tabs->currentWidget() != view3d) return;
  view3d->setScene(model->scene(), model->doorPath(), model->doorPathIsPickCycle());
}

void MainWindow::Private::updatePickTable() {
  const auto& preds = model->scene().predictions;
  pickTable->setRowCount(static_cast<int>(preds.size()));
  for (int r = 0; r < static_cast<int>(preds.size()); ++r) {
    const auto& p = preds[static_cast<std::size_t>(r)];
    QStringList cells;
    cells << methodText(p.method);
    if (p.reachable) {
      const auto part = motion::to_string(p.part);
      cells << QString::number(p.pick_time, 'f', 4) << QString::number(p.t_total, 'f', 4)
            << QString::number(p.wait_time, 'f', 4)
            << QStringLiteral("%1, %2").arg(p.pick_point.x, 0, 'f', 1).arg(p.pick_point.y, 0, 'f', 1)
            << QString::fromLatin1(part.data(), static_cast<qsizetype>(part.size())) << QString::number(p.interval)
            << QString::number(p.iterations);
    } else {
      cells << QString::fromStdString(std::string(p.reason())) << QString() << QString() << QString() << QString()
            << QString() << QString::number(p.iterations);
    }
    for (int c = 0; c < cells.size(); ++c) {
      auto* it = pickTable->item(r, c);
      if (!it) {
        it = new QTableWidgetItem;
        pickTable->setItem(r, c, it);
      }
      if (it->text() != cells[c]) it->setText(cells[c]);
      QFont f = it->font();
      if (f.bold() != (p.method == model->method())) {
        f.setBold(p.method == model->method());
        it->setFont(f);
      }
    }
    if (!p.reachable) pickTable->setSpan(r, 1, 1, 6);
    else if (pickTable->columnSpan(r, 1) > 1) pickTable->setSpan(r, 1, 1, 1);
  }
  pickTable->resizeColumnsToContents();
}

void MainWindow::Private::updateTitle() {
  const QString name = file.isEmpty() ? tr("built-in default cell") : QFileInfo(file).fileName();
  q->setWindowTitle(tr("%1[*] — Pickline").arg(name));
  q->setWindowModified(!undo->isClean());
  statusFile->setText(file.isEmpty() ? name : file);
}

void MainWindow::Private::refreshPresets() {
  // A preset keeps the fields it does not set (the level move and T_s): rebuild the list only
  // when those change, not on every slider step.
  if (!hasLayout) return;
  const auto& p = model->requestedParameters();
  const QList<double> key{p.level.distance, p.level.start_velocity, p.level.end_velocity, p.samplePeriod};
  if (key == presetKey && !panel->presets().empty()) return;
  presetKey = key;
  panel->setPresets(presetsFromLayout(layout, p));
}

void MainWindow::Private::addRecent(const QString& f) {
  const QString abs = QFileInfo(f).absoluteFilePath();
  recent.removeAll(abs);
  recent.prepend(abs);
  while (recent.size() > kMaxRecentFiles) recent.removeLast();
  if (options.useSettings) {
    QSettings s;
    s.setValue(QStringLiteral("files/recent"), recent);
    s.setValue(QStringLiteral("files/last"), abs);
  }
  rebuildRecentMenu();
}

void MainWindow::Private::rebuildRecentMenu() {
  recentMenu->clear();
  for (const auto& f : recent) {
    recentMenu->addAction(QFileInfo(f).fileName() + QStringLiteral("  —  ") + QFileInfo(f).path(), q, [this, f] {
      if (maybeSave()) q->openFile(f);
    });
  }
  if (!recent.isEmpty()) {
    recentMenu->addSeparator();
    recentMenu->addAction(tr("Clear list"), q, [this] {
      recent.clear();
      if (options.useSettings) QSettings().setValue(QStringLiteral("files/recent"), recent);
      rebuildRecentMenu();
    });
  }
  recentMenu->setEnabled(!recent.isEmpty());
}

bool MainWindow::Private::maybeSave() {
  if (undo->isClean() || !q->isVisible()) return true;
  const auto answer = QMessageBox::question(q, tr("Unsaved changes"), tr("Save the changes to the cell first?"),
                                            QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
  if (answer == QMessageBox::Cancel) return false;
  if (answer == QMessageBox::Save) {
    QString f = file;
    if (f.isEmpty()) f = QFileDialog::getSaveFileName(q, tr("Save cell"), QStringLiteral("cell.json"), tr(kCellFilter));
    return !f.isEmpty() && q->saveFile(f);
  }
  return true;
}

void MainWindow::Private::about() {
  QMessageBox::about(q, tr("About Pickline"),
                     tr("<h3>Pickline %1</h3><p>Conveyor pick-and-place workbench for SCARA robots: jerk-limited "
                        "S-curve planning, door paths and dynamic prediction of the picking position.</p>"
                        "<p>Built with %2.</p>")
                         .arg(QStringLiteral(PICKLINE_VERSION), libraryVersions().toHtmlEscaped()));
}

MainWindow::MainWindow(const Options& options, QWidget* parent) : QMainWindow(parent), d(std::make_unique<Private>()) {
  d->q = this;
  d->options = options;
  initPicklineResources();
  setObjectName(QStringLiteral("picklineMainWindow"));
  setWindowIcon(QIcon(QStringLiteral(":/pickline/icons/pickline.svg")));
  d->undo = new QUndoStack(this);
  d->model = new WorkbenchModel(this);
  d->statusPlan = new QLabel(this);
  d->statusPick = new QLabel(this);
  d->statusFile = new QLabel(this);
  statusBar()->addPermanentWidget(d->statusPick);
  statusBar()->addPermanentWidget(d->statusPlan);
  statusBar()->addPermanentWidget(d->statusFile);

  d->buildViews();
  d->buildDocks();
  if (options.useSettings) d->recent = QSettings().value(QStringLiteral("files/recent")).toStringList();
  d->buildActions();
  d->connectModel();

  const auto layout = loadLayout();
  if (layout.ok()) {
    d->layout = layout.layout;
    d->hasLayout = true;
  } else {
    d->layoutError = QString::fromStdString(layout.error.message);
    d->comparison->setMessage(tr("Comparison layout not available: %1").arg(d->layoutError));
  }

  d->watcher = new QFutureWatcher<pick::ComparisonReport>(this);
  connect(d->watcher, &QFutureWatcher<pick::ComparisonReport>::finished, this, [this] {
    d->comparisonRunning = false;
    d->comparison->setReport(d->layout, d->watcher->result());
    d->comparison->setBusy(false, tr("%1 case solutions (cases × 3 methods)").arg(d->watcher->result().cases.size()));
    emit comparisonFinished();
  });

  // Show the model's current state.
  d->panel->setParameters(d->model->requestedParameters());
  d->updatePlots();
  d->updateScene();
  d->refreshPresets();
  d->updateTitle();
  resize(1500, 950);

  if (options.useSettings) {
    QSettings s;
    restoreGeometry(s.value(QStringLiteral("window/geometry")).toByteArray());
    restoreState(s.value(QStringLiteral("window/state")).toByteArray());
    d->tabs->setCurrentIndex(std::clamp(s.value(QStringLiteral("view/tab"), 0).toInt(), 0, d->tabs->count() - 1));
    d->plotMode->setCurrentIndex(s.value(QStringLiteral("view/doorMode"), false).toBool() ? 1 : 0);
    const QString last = s.value(QStringLiteral("files/last")).toString();
    if (!last.isEmpty() && QFileInfo::exists(last)) openFile(last, true);
  }
}

MainWindow::~MainWindow() {
  if (d->watcher->isRunning()) d->watcher->waitForFinished();
  // QUndoStack's destructor emits cleanChanged; the window is half gone by then.
  QObject::disconnect(d->undo, nullptr, this, nullptr);
  QObject::disconnect(d->model, nullptr, this, nullptr);
}

bool MainWindow::openFile(const QString& fileName, bool quiet) {
  const auto result = cell::load_cell_file(fileName.toStdString());
  if (!result.ok()) {
    d->error = result.error.field.empty()
                   ? QString::fromStdString(result.error.message)
                   : tr("%1: %2").arg(QString::fromStdString(result.error.field), QString::fromStdString(result.error.message));
    if (!quiet) QMessageBox::warning(this, tr("Open cell"), tr("Cannot open %1:\n%2").arg(fileName, d->error));
    statusBar()->showMessage(tr("Cannot open %1: %2").arg(fileName, d->error));
    return false;
  }
  d->model->setCell(result.cell);
  d->file = QFileInfo(fileName).absoluteFilePath();
  d->undo->clear();
  d->addRecent(fileName);
  d->updateTitle();
  d->workspace->fitToCell();
  statusBar()->showMessage(tr("Opened %1").arg(fileName), 4000);
  return true;
}

bool MainWindow::saveFile(const QString& fileName, bool quiet) {
  const Validation v = cell::save_cell_file(d->model->cell(), fileName.toStdString());
  if (!v.ok()) {
    d->error = QString::fromStdString(v.message);
    if (!quiet) QMessageBox::warning(this, tr("Save cell"), tr("Cannot save %1:\n%2").arg(fileName, d->error));
    return false;
  }
  d->file = QFileInfo(fileName).absoluteFilePath();
  d->undo->setClean();
  d->addRecent(fileName);
  d->updateTitle();
  statusBar()->showMessage(tr("Saved %1").arg(fileName), 4000);
  return true;
}

QString MainWindow::currentFile() const { return d->file; }
QString MainWindow::lastError() const { return d->error; }

void MainWindow::showView(View view) { d->tabs->setCurrentIndex(static_cast<int>(view)); }
MainWindow::View MainWindow::currentView() const { return static_cast<View>(d->tabs->currentIndex()); }

QWidget* MainWindow::viewWidget(View view) const {
  switch (view) {
    case View::Profiles: return d->plots;
    case View::Workspace: return d->workspace;
    case View::Comparison: return d->comparison;
    case View::Door3D: return d->view3d;
  }
  return nullptr;
}

bool MainWindow::hasView(View view) const { return viewWidget(view) != nullptr; }

QString MainWindow::viewName(View view) {
  switch (view) {
    case View::Profiles: return QStringLiteral("Profiles");
    case View::Workspace: return QStringLiteral("Workspace");
    case View::Comparison: return QStringLiteral("Comparison");
    case View::Door3D: return QStringLiteral("3D door path");
  }
  return {};
}

void MainWindow::setDoorPathMode(bool on) { d->plotMode->setCurrentIndex(on ? 1 : 0); }
bool MainWindow::doorPathMode() const { return d->plotMode->currentIndex() == 1; }

bool MainWindow::exportCurrentView(const QString& fileName) {
  switch (currentView()) {
    case View::Profiles: return d->plots->exportImage(fileName);
    case View::Workspace: return renderWidgetTo(d->workspace, fileName);
    case View::Comparison: return renderWidgetTo(d->comparison, fileName);
    case View::Door3D: return d->view3d && d->view3d->grabFramebuffer().save(fileName);
  }
  return false;
}

bool MainWindow::exportProfileCsv(const QString& fileName) {
  QSaveFile f(fileName);
  if (!f.open(QIODevice::WriteOnly | QIODevice::Text)) return false;
  QTextStream out(&f);
  const bool door = doorPathMode();
  const auto& plotData = door ? d->model->doorPlot() : d->model->scurvePlot();
  out << "t_s,j_mm_s3,a_mm_s2,v_mm_s,s_mm" << (door ? ",x_mm,y_mm,z_mm,move" : "") << "\n";
  out.setRealNumberPrecision(10);
  for (const auto& s : plotData.samples) {
    out << s.t << ',' << s.j << ',' << s.a << ',' << s.v << ',' << s.s;
    if (door) {
      const auto p = d->model->doorPath().at(s.t);
      const char* move = "up";
      for (const auto& m : plotData.moves)
        if (s.t >= m.timeOffset) move = m.label.c_str();
      out << ',' << p.x << ',' << p.y << ',' << p.z << ',' << move;
    }
    out << '\n';
  }
  out.flush();
  return f.commit();
}

void MainWindow::runComparison() {
  if (d->comparisonRunning) return;
  if (!d->hasLayout) {
    d->comparison->setMessage(tr("Comparison layout not available: %1").arg(d->layoutError));
    emit comparisonFinished();
    return;
  }
  d->comparisonRunning = true;
  std::size_t cases = d->layout.sets.size() * d->layout.place_points.size() * d->layout.workpieces.size();
  d->comparison->setBusy(true, tr("Solving %1 cases × 3 methods in the background…").arg(cases));
  const pick::ComparisonLayout layout = d->layout;
  d->watcher->setFuture(QtConcurrent::run([layout] {
    pick::ComparisonOptions opts;
    opts.timing_repeats = 5;
    return pick::run_comparison(layout, opts);
  }));
}

bool MainWindow::comparisonRunning() const { return d->comparisonRunning; }
const pick::ComparisonLayout& MainWindow::comparisonLayout() const { return d->layout; }
bool MainWindow::hasComparisonLayout() const { return d->hasLayout; }

WorkbenchModel* MainWindow::model() const { return d->model; }
QUndoStack* MainWindow::undoStack() const { return d->undo; }
widgets::ParametersPanel* MainWindow::parametersPanel() const { return d->panel; }
widgets::ProfilePlotWidget* MainWindow::profilePlot() const { return d->plots; }
widgets::WorkspaceView* MainWindow::workspaceView() const { return d->workspace; }
widgets::ComparisonView* MainWindow::comparisonView() const { return d->comparison; }
widgets::DoorPathView3D* MainWindow::doorPathView3D() const { return d->view3d; }
QStringList MainWindow::recentFiles() const { return d->recent; }

QString MainWindow::libraryVersions() {
  return QStringLiteral("Qt %1 (built with %2), VTK %3, OpenCV %4, Eigen %5.%6.%7")
      .arg(QString::fromLatin1(qVersion()), QStringLiteral(QT_VERSION_STR), QString::fromLatin1(vtkVersion::GetVTKVersion()),
           QStringLiteral(CV_VERSION))
      .arg(EIGEN_WORLD_VERSION)
      .arg(EIGEN_MAJOR_VERSION)
      .arg(EIGEN_MINOR_VERSION);
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!d->maybeSave()) {
    event->ignore();
    return;
  }
  if (d->options.useSettings) {
    QSettings s;
    s.setValue(QStringLiteral("window/geometry"), saveGeometry());
    s.setValue(QStringLiteral("window/state"), saveState());
    s.setValue(QStringLiteral("view/tab"), d->tabs->currentIndex());
    s.setValue(QStringLiteral("view/doorMode"), doorPathMode());
    if (!d->file.isEmpty()) s.setValue(QStringLiteral("files/last"), d->file);
  }
  event->accept();
}

}  // namespace pickline::gui
