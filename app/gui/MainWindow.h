#pragma once
//! \file The workbench main window: views in tabs (profiles, workspace, comparison, camera), the
//! parameters and pick-result docks, menus, toolbar, status bar, files, export, undo/redo,
//! settings. Planning is the WorkbenchModel's; the comparison study runs off the GUI thread.

#include "pickline/camera/calibration.hpp"
#include "pickline/pick/comparison_study.hpp"

#include <QMainWindow>
#include <QRect>
#include <QSize>
#include <QString>

#include <memory>
#include <vector>

class QUndoStack;
class QTabWidget;

namespace pickline::widgets {
class ParametersPanel;
class ProfilePlotWidget;
class WorkspaceView;
class ComparisonView;
class DoorPathView3D;
class SegmentTable;
class JointPlotWidget;
class PredictionTable;
}  // namespace pickline::widgets

namespace pickline::gui {

class WorkbenchModel;
class CameraPanel;
class CellPage;
class SimulationPage;
class DashboardPage;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  struct Options {
    bool useSettings{true};  //!< restore/save window layout, recent files and the last file
  };
  //! The views of the central tab widget, in order. Door3D and the 3D view of Cell3D exist only on
  //! an OpenGL platform (not with QT_QPA_PLATFORM=offscreen): see hasView(). Simulation is the
  //! line simulation tab, Cell3D the 3D cell with the playback (CellPage), Camera the camera tab.
  //! Dashboard is the operator's view of the live cell (DashboardPage, docs/dashboard.md).
  enum class View { Profiles = 0, Workspace = 1, Comparison = 2, Camera = 3, Door3D = 4, Simulation = 5, Cell3D = 6, Dashboard = 7 };
  static constexpr int kViewCount = 8;

  explicit MainWindow(const Options& options, QWidget* parent = nullptr);
  MainWindow() : MainWindow(Options{}) {}
  ~MainWindow() override;

  //! Opens a cell file; false (with a message box unless quiet) if it cannot be read.
  bool openFile(const QString& fileName, bool quiet = false);
  //! Saves the current cell; false if writing failed.
  bool saveFile(const QString& fileName, bool quiet = false);
  [[nodiscard]] QString currentFile() const;

  //! Puts `calibration` into the document's cell (/camera/calibration) as one undo step (the
  //! Camera tab's "Apply to cell"). Refused, with `error` and the reason shown in the Camera tab
  //! and the status bar, when camera::check_cell_calibration() refuses it (its image size against
  //! the cell's camera, its fields). True without a step when the cell holds it already.
  bool applyCalibrationToCell(const camera::Calibration& calibration, QString* error = nullptr);
  [[nodiscard]] QString lastError() const;

  void showView(View view);
  [[nodiscard]] View currentView() const;
  [[nodiscard]] QWidget* viewWidget(View view) const;
  [[nodiscard]] bool hasView(View view) const;
  [[nodiscard]] static QString viewName(View view);
  //! Door-path mode of the profile plots (up, level, down of the pick cycle).
  void setDoorPathMode(bool on);
  [[nodiscard]] bool doorPathMode() const;

  //! Saves the current view as PNG or SVG (by suffix).
  bool exportCurrentView(const QString& fileName);
  //! Writes the samples shown in the profile plots as CSV.
  bool exportProfileCsv(const QString& fileName);

  //! Starts the comparison study in the background (no-op if it runs already).
  void runComparison();
  [[nodiscard]] bool comparisonRunning() const;
  [[nodiscard]] const pick::ComparisonLayout& comparisonLayout() const;
  [[nodiscard]] bool hasComparisonLayout() const;

  [[nodiscard]] WorkbenchModel* model() const;
  [[nodiscard]] QUndoStack* undoStack() const;
  [[nodiscard]] widgets::ParametersPanel* parametersPanel() const;
  [[nodiscard]] widgets::ProfilePlotWidget* profilePlot() const;
  [[nodiscard]] widgets::SegmentTable* segmentTable() const;
  [[nodiscard]] widgets::JointPlotWidget* jointPlot() const;
  [[nodiscard]] widgets::PredictionTable* predictionTable() const;
  [[nodiscard]] widgets::WorkspaceView* workspaceView() const;
  [[nodiscard]] widgets::ComparisonView* comparisonView() const;
  //! The Camera tab (live frames or an image with the vision overlays, calibration).
  [[nodiscard]] CameraPanel* cameraPanel() const;
  //! The 3D view, or nullptr on a platform without OpenGL widgets.
  [[nodiscard]] widgets::DoorPathView3D* doorPathView3D() const;
  [[nodiscard]] QStringList recentFiles() const;
  //! The 3D cell tab with the playback, and the line simulation tab.
  [[nodiscard]] CellPage* cellPage() const;
  [[nodiscard]] SimulationPage* simulationPage() const;
  //! The operator's Dashboard (the closed loop on a worker thread, counters, alarms, line control).
  [[nodiscard]] DashboardPage* dashboardPage() const;

  //! The size the window asks for on a large screen; on a smaller one it fits the screen.
  static constexpr QSize kPreferredSize{1500, 950};
  //! `wanted` bounded so that it plus the window frame fits `available` (a screen's available
  //! geometry, without task bars) [px].
  [[nodiscard]] static QSize fittedSize(QSize wanted, const QRect& available, QSize frame);
  //! Shrinks and moves the window so that it, frame included, lies on its screen's available
  //! geometry (done at start, after restoring a layout and when first shown).
  void fitToScreen();

  //! "Qt 6.4.2, VTK 9.1.0, OpenCV 4.6.0, Eigen 3.4.0" (the versions in the About box).
  [[nodiscard]] static QString libraryVersions();

 signals:
  void comparisonFinished();

 protected:
  void closeEvent(QCloseEvent* event) override;
  void showEvent(QShowEvent* event) override;

 private:
  struct Private;
  std::unique_ptr<Private> d;
};

}  // namespace pickline::gui
