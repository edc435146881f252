#pragma once
//! \file The "3D cell" tab: widgets::CellView3D with camera presets, grid and axes switches, and
//! the playback of one pick cycle of the workbench plan or of the last line-simulation run
//! (CellPlayback.h builds the frames; one widgets::PlaybackClock is the time of every view: the
//! main window routes frameChanged() to the 2D workspace and the profile plots' cursor).
//! On a platform without OpenGL widgets (offscreen) the page shows a note instead of the view;
//! the playback still runs (the 2D workspace shows it).

#include <QWidget>
#include <memory>
#include <optional>

#include "CellPlayback.h"
#include "pickline/widgets/LiveRobotPose.h"

class QCheckBox;
class QComboBox;

namespace pickline::widgets {
class CellView3D;
class PlaybackBar;
class PlaybackClock;
}  // namespace pickline::widgets

namespace pickline::gui {

class CellPage : public QWidget {
  Q_OBJECT
 public:
  enum class Source { PickCycle = 0, Run = 1 };

  explicit CellPage(QWidget* parent = nullptr);
  ~CellPage() override;

  //! The workbench plan whose pick cycle is played (the cell of the view is the plan's cell
  //! while the pick cycle is the source).
  void setPlan(std::shared_ptr<const WorkbenchPlan> plan);
  //! A finished run (selects it as the source).
  void setRun(std::shared_ptr<const sim::RunReplay> replay);
  void setSource(Source source);
  [[nodiscard]] Source source() const;
  [[nodiscard]] bool hasRun() const { return m_run != nullptr; }

  [[nodiscard]] widgets::PlaybackClock* clock() const { return m_clock; }
  [[nodiscard]] widgets::PlaybackBar* bar() const { return m_bar; }
  //! The 3D view, or nullptr without OpenGL widgets or before the page was first shown.
  [[nodiscard]] widgets::CellView3D* view() const { return m_view; }
  //! Creates the 3D view now (it is created when the page is first shown).
  void ensureView();
  //! True where the page can have a 3D view (an OpenGL platform).
  [[nodiscard]] bool supports3d() const { return m_viewHost != nullptr; }
  //! The frame shown (of the clock's time).
  [[nodiscard]] const widgets::CellFrame& frame() const { return m_frame; }
  [[nodiscard]] const PlaybackSource* playbackSource() const { return m_active.get(); }
  //! The live robot from the controller's feedback (LiveOverlay::poseChanged): drawn by the 3D
  //! view as a second arm over the playback (kept for a view created later).
  void setLivePose(const widgets::LiveRobotPose& pose);
  [[nodiscard]] const widgets::LiveRobotPose& livePose() const { return m_livePose; }

 signals:
  //! A new frame at the clock's time; plotTime: the time on the profile plots' door-path axis.
  void frameChanged(const pickline::widgets::CellFrame& frame, std::optional<double> plotTime);

 protected:
  void showEvent(QShowEvent* e) override;

 private:
  void activate();
  void showTime(double t);

  widgets::PlaybackClock* m_clock{nullptr};
  widgets::PlaybackBar* m_bar{nullptr};
  widgets::CellView3D* m_view{nullptr};
  QWidget* m_viewHost{nullptr};  // holds m_view once created
  QCheckBox* m_grid{nullptr};
  QCheckBox* m_axes{nullptr};
  bool m_haveCell{false};
  QComboBox* m_sourceBox{nullptr};
  std::shared_ptr<const WorkbenchPlan> m_plan;
  std::shared_ptr<const sim::RunReplay> m_run;
  std::unique_ptr<PlaybackSource> m_active;
  widgets::CellFrame m_frame;
  widgets::LiveRobotPose m_livePose;
  cell::Cell m_cell;
};

}  // namespace pickline::gui
