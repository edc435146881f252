// Planned versus executed while the loop runs (docs/dashboard.md, section 2).
//
// Why the reference of the comparison is the plan with F = the measured peak speed: the measured
// duration comes from a profile fitted to the samples with a free start and an exact time scaling
// (compare_with_plan). With the plan itself as reference, a controller whose F is lower than the
// cell's (the simulator's --speed-scale 0.9) would be fitted by the whole plan stretched by
// F / F_controller, jerk and acceleration phases included, and measured about 10 % too long.
// The peak sample-to-sample speed is the cruise speed exactly when the move cruises, and at most a
// hundredth of a mm/s below the true peak when it does not (then F does not shape the profile), so
// that reference has the executed shape whenever the controller differs from the plan in F only;
// a different a_max or J_max is still absorbed by the time scaling (docs/limit-fit.md, section 3).
#include "ExecutedMoves.h"

#include <algorithm>
#include <cmath>

#include "LinkInterface.h"
#include "LinkManager.h"

namespace pickline::gui {

namespace {
constexpr std::size_t kMaxPending = 75'000;
}  // namespace

std::optional<ExecutedMove> compareExecutedMove(const motion::MeasuredMove& move, const motion::MotionLimits& planned) {
  if (!(move.peak_speed > 0.0) || !std::isfinite(move.peak_speed)) return std::nullopt;
  motion::MotionLimits reference = planned;
  reference.max_velocity = move.peak_speed;
  const motion::CompareResult c = motion::compare_with_plan(move, planned, reference);
  if (!c.ok()) return std::nullopt;
  const motion::PlanResult plan = motion::plan_scurve({move.distance, 0.0, 0.0, planned});
  if (!plan.ok()) return std::nullopt;
  ExecutedMove e;
  e.axis = move.axis;
  e.start = c.comparison.measured_start;
  e.distance = move.distance;
  e.plannedDuration = c.comparison.planned_duration;
  e.measuredDuration = c.comparison.measured_duration;
  e.durationDifference = c.comparison.duration_difference;
  e.plannedPeakSpeed = plan.profile.v_peak;
  e.measuredPeakSpeed = move.peak_speed;
  e.slowed = move.slowed;
  return e;
}

void ExecutedMoveTracker::setLimits(const motion::MotionLimits& level, const motion::MotionLimits& vertical) {
  m_level = level;
  m_vertical = vertical;
}

void ExecutedMoveTracker::reset() {
  m_buffer.clear();
  m_lastReported[0] = m_lastReported[1] = -std::numeric_limits<double>::infinity();
  m_skipped = 0;
}

std::vector<ExecutedMove> ExecutedMoveTracker::add(const std::vector<motion::FeedbackSample>& samples) {
  std::vector<ExecutedMove> out;
  if (samples.empty()) return out;
  for (const auto& s : samples) {
    if (!m_buffer.empty() && !(s.t > m_buffer.back().t)) {
      if (s.t == m_buffer.back().t) continue;  // a repeated packet
      // The controller's clock went back (a restarted controller): a new stream.
      m_buffer.clear();
      m_lastReported[0] = m_lastReported[1] = -std::numeric_limits<double>::infinity();
    }
    m_buffer.push_back(s);
  }
  // Only the last kKeepS of controller time: a move cut at the front has no rest before it and is
  // not a move of the segmentation; one that was complete has been reported already.
  const double keepFrom = m_buffer.back().t - kKeepS;
  const auto first = std::find_if(m_buffer.begin(), m_buffer.end(), [&](const auto& s) { return s.t >= keepFrom; });
  m_buffer.erase(m_buffer.begin(), first);
  if (m_buffer.size() < 2 * m_options.pad_samples + 2) return out;

  const motion::MoveSegmentation seg = motion::segment_moves(m_buffer, m_options);
  if (!seg.ok()) return out;
  const double last = m_buffer.back().t;
  for (const motion::MeasuredMove& m : seg.moves) {
    const int axis = m.axis == motion::MoveAxis::Level ? 0 : 1;
    if (!(m.t_last_rest > m_lastReported[axis])) continue;  // reported already
    // Complete: the rest after it holds the samples the comparison pads the move with.
    if (last < m.t_first_rest + static_cast<double>(m_options.pad_samples) * m.sample_period) continue;
    m_lastReported[axis] = m.t_last_rest;
    if (auto e = compareExecutedMove(m, axis == 0 ? m_level : m_vertical))
      out.push_back(*e);
    else
      ++m_skipped;
  }
  std::sort(out.begin(), out.end(), [](const ExecutedMove& a, const ExecutedMove& b) { return a.start < b.start; });
  return out;
}

void FeedbackTap::attach(comms::LinkManager& manager) {
  {
    std::lock_guard lock(m_mutex);
    m_decoder.reset();
    m_pending.clear();
  }
  // Direct connections: the slots run on the thread that emits (the loop's or the link's), under
  // the mutex; m_ctx only bounds their lifetime.
  QObject::connect(
      &manager, &comms::LinkManager::linkAdded, &m_ctx,
      [this](comms::LinkInterface* l) {
        if (l->name() != QLatin1String("dobot.feedback")) return;
        QObject::connect(
            l, &comms::LinkInterface::bytesReceived, &m_ctx,
            [this](const comms::LinkChunk& chunk) {
              std::lock_guard lock(m_mutex);
              std::vector<link::StreamFault> faults;
              m_decoder.feed_each(
                  std::string_view(chunk.data.constData(), static_cast<std::size_t>(chunk.data.size())),
                  [this](const link::FeedbackPacket& p) {
                    const link::RobotState s = link::to_robot_state(p);
                    m_pending.push_back({static_cast<double>(p.time_stamp) / 1000.0, s.tool.x, s.tool.y, s.tool.z,
                                         s.speed_scaling});
                  },
                  faults);
              // Bounded when nobody takes them (about 10 min of an 8 ms feedback).
              if (m_pending.size() > kMaxPending)
                m_pending.erase(m_pending.begin(), m_pending.begin() + static_cast<std::ptrdiff_t>(m_pending.size() - kMaxPending));
            },
            Qt::DirectConnection);
        // A new connection is a new byte stream (as record::feedback_streams restarts its decoder).
        QObject::connect(
            l, &comms::LinkInterface::stateChanged, &m_ctx,
            [this](comms::LinkState) {
              std::lock_guard lock(m_mutex);
              m_decoder.reset();
            },
            Qt::DirectConnection);
      },
      Qt::DirectConnection);
}

std::vector<motion::FeedbackSample> FeedbackTap::take() {
  std::lock_guard lock(m_mutex);
  std::vector<motion::FeedbackSample> out;
  out.swap(m_pending);
  return out;
}

}  // namespace pickline::gui
