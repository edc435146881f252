// Live feedback -> views, at display rate. The pose is mapped base -> cell frame with the cell's
// base pose (cell/frames.hpp); the elbow is the end of link 1 at q1 (the feedback's QActual).
#include "LiveOverlay.h"

#include <QTimer>
#include <algorithm>
#include <cmath>

#include "LiveConnections.h"
#include "pickline/cell/frames.hpp"
#include "pickline/widgets/ProfilePlotWidget.h"
#include "pickline/widgets/WorkspaceView.h"

namespace pickline::gui {

widgets::LiveRobotPose livePoseInCell(const cell::Cell& cell, const link::RobotState& state) {
  const cell::BaseFrame frame = cell::base_frame(cell.robot);
  widgets::LiveRobotPose p;
  p.valid = true;
  const cell::CellPoint tool = frame.to_cell(cell::BasePoint{state.tool.x, state.tool.y, state.tool.z});
  const double a1 = cell.robot.link_lengths[0];
  const cell::CellPoint elbow = frame.to_cell(
      cell::BasePoint{a1 * std::cos(state.joints.q[0]), a1 * std::sin(state.joints.q[0]), state.tool.z});
  p.tool = {tool.x, tool.y};
  p.elbow = {elbow.x, elbow.y};
  p.z = tool.z;
  p.r = state.tool.r + cell.robot.base.yaw;
  p.joints = state.joints.q;  // QActual: the 3D view's live arm (base-frame joints need no mapping)
  p.tcpSpeed = state.tcp_speed;
  p.condition = link::to_string(state.condition);
  return p;
}

LiveOverlay::LiveOverlay(LiveConnections* live, widgets::WorkspaceView* workspace,
                         widgets::ProfilePlotWidget* plots, QObject* parent)
    : QObject(parent), m_live(live), m_workspace(workspace), m_plots(plots), m_timer(new QTimer(this)) {
  connect(m_live, &LiveConnections::robotFeedback, this, &LiveOverlay::onFeedback);
  connect(m_live, &LiveConnections::stateChanged, this, [this](LiveSource s) {
    if (s != LiveSource::Robot) return;
    // The status is read when this queued signal is handled: on a loaded machine the link may
    // already be connected again (a short backoff). A connect count that moved is a loss too.
    const auto status = m_live->status(LiveSource::Robot);
    const bool up = status.state == comms::LinkState::Connected;
    const bool reconnected = status.connects != m_connectsSeen;
    m_connectsSeen = status.connects;
    if (!m_live->isActive(LiveSource::Robot)) {
      m_pose = {};
      publish();
    } else if ((!up || reconnected) && m_pose.valid) {
      m_pose.stale = true;  // the last pose of a lost link, greyed until the feedback is back
      publish();
    }
  });
  connect(m_timer, &QTimer::timeout, this, &LiveOverlay::flush);
  m_timer->start(33);
}

void LiveOverlay::setCell(const cell::Cell& cell) {
  m_cell = cell;
  m_tracker.setLimits(cell.motion, cell::vertical_limits(cell));
}

void LiveOverlay::setFramePeriodMs(int ms) { m_timer->start(std::max(1, ms)); }

// One place hands the pose to every view: the 2D workspace directly, the 3D cell through
// poseChanged (the 3D cell page forwards it to its view once that exists).
void LiveOverlay::publish() {
  m_workspace->setLivePose(m_pose);
  emit poseChanged(m_pose);
}

void LiveOverlay::onFeedback(const comms::DobotFeedbackSample& sample) {
  ++m_samples;
  m_sinceFeedback.restart();
  const auto& st = sample.state;
  const std::uint64_t stamp = sample.packet.time_stamp;
  const bool moving = st.tcp_speed > m_threshold;
  if (moving && !m_moving) {
    // Rest -> motion: the move began after the last packet at rest.
    m_moveStartMs = m_haveRest ? m_restStampMs : stamp;
    m_speed.clear();
    m_speed.emplace_back(0.0, 0.0);
    m_parts.clear();
    m_livePeak = 0.0;
    m_clearPending = true;
    ++m_moves;
    emit moveStarted();
  }
  if (!moving) {
    m_haveRest = true;
    m_restStampMs = stamp;
  }
  if (moving || m_moving) {
    // The samples of the move, and the first one at rest after it (the end of the move).
    const double t = stamp >= m_moveStartMs ? static_cast<double>(stamp - m_moveStartMs) * 1e-3 : 0.0;
    m_speed.emplace_back(t, st.tcp_speed);
  }
  if (moving) m_livePeak = std::max(m_livePeak, st.tcp_speed);
  m_samplesPending.push_back({static_cast<double>(stamp) * 1e-3, st.tool.x, st.tool.y, st.tool.z, st.speed_scaling});
  m_moving = moving;
  m_latest = sample;
  m_havePending = true;
}

void LiveOverlay::flush() {
  if (!m_havePending) {
    // No packet for longer than the heartbeat: the pose shown is stale, whatever the link states
    // say (their queued signals may arrive after a quick reconnect).
    if (m_pose.valid && !m_pose.stale && m_sinceFeedback.isValid() &&
        m_sinceFeedback.elapsed() > m_live->settings().heartbeatMs) {
      m_pose.stale = true;
      publish();
    }
    return;
  }
  m_havePending = false;
  m_pose = livePoseInCell(m_cell, m_latest.state);
  publish();
  if (m_clearPending) {
    m_plots->clearLiveSeries(widgets::ProfilePlotWidget::Quantity::Velocity);
    m_clearPending = false;
  }
  if (!m_speed.empty()) {
    m_plots->appendLiveSamples(widgets::ProfilePlotWidget::Quantity::Velocity, m_speed);
    m_speed.clear();
  }
  if (!m_samplesPending.empty()) {
    // The parts of the live move (rise, level, descent) complete a few packets after they end.
    // (The fitted start may precede the last packet at rest: v < 0.01 mm/s for 1.15 ms after it.)
    const double liveStart = static_cast<double>(m_moveStartMs) * 1e-3 - 0.01;
    bool added = false;
    for (const ExecutedMove& m : m_tracker.add(m_samplesPending))
      if (m.start >= liveStart) {
        m_parts.push_back(m);
        added = true;
      }
    m_samplesPending.clear();
    if (added) showExecuted();
  }
  ++m_frames;
}

void LiveOverlay::showExecuted() {
  widgets::ProfilePlotWidget::ExecutedMoveReadout r;
  if (m_plots->isDoorPathMode()) {
    // The whole move: from the first part's start to the last part's end (a blended arch's parts
    // overlap), against the sum of the parts' plans (the sequential door path, eq. (1)).
    double begin = m_parts.front().start, end = begin;
    for (const ExecutedMove& m : m_parts) {
      begin = std::min(begin, m.start);
      end = std::max(end, m.start + m.measuredDuration);
      r.plannedDuration += m.plannedDuration;
      r.plannedPeak = std::max(r.plannedPeak, m.plannedPeakSpeed);
    }
    r.measuredDuration = end - begin;
    r.measuredPeak = m_livePeak;
    r.label = tr("move (%n part(s))", nullptr, static_cast<int>(m_parts.size()));
  } else {
    const auto level = std::find_if(m_parts.rbegin(), m_parts.rend(),
                                    [](const ExecutedMove& m) { return m.axis == motion::MoveAxis::Level; });
    if (level == m_parts.rend()) return;
    r.plannedDuration = level->plannedDuration;
    r.measuredDuration = level->measuredDuration;
    r.plannedPeak = level->plannedPeakSpeed;
    r.measuredPeak = level->measuredPeakSpeed;
    r.label = tr("level move, L = %1 mm").arg(level->distance, 0, 'f', 1);
  }
  m_plots->setExecutedMove(r);
}

}  // namespace pickline::gui
