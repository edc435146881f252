#pragma once
//! \file The robot's live feedback drawn over the workbench's views: the arm's pose in the 2D
//! workspace view (cell frame) and in the 3D cell (poseChanged), and the executed TCP speed over
//! the planned profile in the velocity plot. The 8 ms feedback is collected as it arrives and handed to the views at most
//! every `framePeriodMs` (default 33 ms: 30 frames/s), so the GUI paints at a display rate, not
//! at the packet rate.
//!
//! A move is "being executed" from the first packet with a TCP speed above `moveThreshold` after
//! a packet at rest; its live speed series starts at t = 0 (the time of the last packet at rest,
//! from the feedback's TimeStamp: the controller's clock) and is drawn over the plotted plan,
//! whose time axis also starts at the move's start. A new move clears the series.
//!
//! Planned versus executed (issue 10, section 4): the same packets feed an ExecutedMoveTracker
//! (the limit fit's segmentation per axis); each completed part of the live move is compared with
//! the S-curve the cell's limits plan for its measured distance, and the plots' readout shows
//! executed - planned duration and peak speed: the level move in S-curve mode, the whole move
//! (rise, level, descent) in door-path mode.

#include <QElapsedTimer>
#include <QObject>
#include <QPointF>
#include <vector>

#include "DobotSession.h"
#include "ExecutedMoves.h"
#include "pickline/cell/cell.hpp"
#include "pickline/widgets/LiveRobotPose.h"

class QTimer;

namespace pickline::widgets {
class WorkspaceView;
class ProfilePlotWidget;
}  // namespace pickline::widgets

namespace pickline::gui {

class LiveConnections;

//! The arm's pose in the cell frame from one feedback state (base frame on the wire): the tool
//! from ToolVectorActual, the elbow from q1 and link 1 (pure; also used by the tests' checks).
[[nodiscard]] widgets::LiveRobotPose livePoseInCell(const cell::Cell& cell, const link::RobotState& state);

class LiveOverlay : public QObject {
  Q_OBJECT
 public:
  LiveOverlay(LiveConnections* live, widgets::WorkspaceView* workspace, widgets::ProfilePlotWidget* plots,
              QObject* parent = nullptr);

  //! The cell the pose is mapped with (its robot base and links) and the moves are planned with.
  void setCell(const cell::Cell& cell);
  void setFramePeriodMs(int ms);
  //! TCP speed above which the robot counts as moving [mm/s] (default 0.01: a jerk-limited start
  //! passes it about 1 ms after it began at 15000 mm/s^3; raise it for a noisy controller).
  void setMoveThreshold(double mmPerS) { m_threshold = mmPerS; }

  //! The last pose handed to the workspace view.
  [[nodiscard]] const widgets::LiveRobotPose& pose() const { return m_pose; }
  //! Moves seen (rest -> motion transitions) and frames handed to the views.
  [[nodiscard]] quint64 movesSeen() const { return m_moves; }
  [[nodiscard]] quint64 framesDrawn() const { return m_frames; }
  [[nodiscard]] quint64 samplesSeen() const { return m_samples; }
  //! The parts of the current (or last) live move compared with their plan so far.
  [[nodiscard]] const std::vector<ExecutedMove>& liveMoveParts() const { return m_parts; }

 signals:
  //! A move started (the live speed series was cleared).
  void moveStarted();
  //! The pose handed to the workspace view, at the same moments (display rate; stale and cleared
  //! poses too): the 3D cell connects here.
  void poseChanged(const pickline::widgets::LiveRobotPose& pose);

 private:
  void onFeedback(const comms::DobotFeedbackSample& sample);
  void flush();
  void showExecuted();
  void publish();

  LiveConnections* m_live;
  widgets::WorkspaceView* m_workspace;
  widgets::ProfilePlotWidget* m_plots;
  cell::Cell m_cell;
  QTimer* m_timer;
  double m_threshold{0.01};
  bool m_moving{false};
  bool m_haveRest{false};
  std::uint64_t m_restStampMs{0};
  std::uint64_t m_moveStartMs{0};
  bool m_clearPending{false};
  bool m_havePending{false};
  QElapsedTimer m_sinceFeedback;  // wall time since the last feedback packet
  comms::DobotFeedbackSample m_latest;
  std::vector<QPointF> m_speed;  // (t [s] since the move started, |v| [mm/s]) not drawn yet
  std::vector<motion::FeedbackSample> m_samplesPending;  // for the tracker, at frame rate
  ExecutedMoveTracker m_tracker;
  std::vector<ExecutedMove> m_parts;  // the parts of the live move measured so far
  double m_livePeak{0.0};             // largest TCP speed of the live move [mm/s]
  widgets::LiveRobotPose m_pose;
  quint64 m_moves{0};
  quint64 m_frames{0};
  quint64 m_samples{0};
  quint64 m_connectsSeen{0};  // the robot's connect count at the last state change
};

}  // namespace pickline::gui
