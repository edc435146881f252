#pragma once
//! \file Planned versus executed (issue 10, section 4) while the closed loop runs: the Dobot
//! 8 ms feedback of the loop's `dobot.feedback` link tapped as it arrives (FeedbackTap, a run
//! hook: live, simulator and replay alike), cut into moves by the limit fit's segmentation
//! (motion::segment_moves, the same as `pickline-cli fit` and Tools > Identify limits) and each
//! move compared with the S-curve the cell's limits plan for its distance (ExecutedMoveTracker).
//! docs/dashboard.md section 2, docs/limit-fit.md.

#include <QObject>
#include <limits>
#include <mutex>
#include <optional>
#include <vector>

#include "pickline/link/dobot_feedback.hpp"
#include "pickline/motion/limit_fit.hpp"
#include "run_hooks.hpp"

namespace pickline::gui {

//! One executed move against its plan.
struct ExecutedMove {
  motion::MoveAxis axis{motion::MoveAxis::Level};  //!< level (x, y) or vertical (z)
  double start{0.0};               //!< fitted start of the motion, controller clock [s]
  double distance{0.0};            //!< L measured between the rests [mm]
  double plannedDuration{0.0};     //!< T of the rest-to-rest S-curve of the cell's limits for L [s]
  double measuredDuration{0.0};    //!< executed duration from the feedback [s]
  double durationDifference{0.0};  //!< measured - planned [s]
  double plannedPeakSpeed{0.0};    //!< v_peak of that plan [mm/s]
  double measuredPeakSpeed{0.0};   //!< largest sample-to-sample speed of the move [mm/s]
  bool slowed{false};              //!< the controller reported SpeedScaling < 1 during it
};

//! The comparison of one measured move with the plan of `planned` limits. The measured duration
//! is that of a reference profile fitted to the samples (free start, exact time scaling:
//! motion::compare_with_plan); the reference is the planned limits with F = the measured peak
//! speed (exact when the move cruises, the profile itself when it does not), so a controller that
//! cruises slower than planned is measured with its own cruise, not with a stretched plan.
[[nodiscard]] std::optional<ExecutedMove> compareExecutedMove(const motion::MeasuredMove& move,
                                                              const motion::MotionLimits& planned);

//! Feedback samples in, completed moves out (plain C++; the GUI thread calls it).
class ExecutedMoveTracker {
 public:
  //! The plan's limits: level (/motion) and vertical (/heights/vertical_limits or the level ones).
  void setLimits(const motion::MotionLimits& level, const motion::MotionLimits& vertical);
  //! Forgets the samples and the moves reported (a new run).
  void reset();
  //! Adds samples (time-ordered; one not after the last starts a new stream) and returns the moves
  //! they completed, in order of start. A move is complete once `pad_samples` samples of rest
  //! follow it; each is reported once.
  [[nodiscard]] std::vector<ExecutedMove> add(const std::vector<motion::FeedbackSample>& samples);
  //! Samples held (the last `kKeepS` seconds of controller time at most).
  [[nodiscard]] std::size_t buffered() const { return m_buffer.size(); }
  //! Moves of the buffer held back: compared with invalid limits, or too few samples.
  [[nodiscard]] std::size_t skipped() const { return m_skipped; }

  //! Controller time kept for the segmentation [s]: longer than any pick-and-place move.
  static constexpr double kKeepS = 20.0;

 private:
  motion::MotionLimits m_level;
  motion::MotionLimits m_vertical;
  motion::SegmentationOptions m_options;
  std::vector<motion::FeedbackSample> m_buffer;
  double m_lastReported[2]{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  std::size_t m_skipped{0};
};

//! A run hook that decodes the `dobot.feedback` link's bytes as they arrive (on whichever thread
//! the link emits them; it reads no clock, so a recorded run stays replayable) and keeps the
//! samples until the GUI thread takes them.
class FeedbackTap : public cellrun::RunHooks {
 public:
  FeedbackTap() = default;
  void attach(comms::LinkManager& manager) override;
  //! The samples decoded since the last call (time stamp [s], TCP x, y, z [mm], SpeedScaling).
  [[nodiscard]] std::vector<motion::FeedbackSample> take();

 private:
  QObject m_ctx;
  std::mutex m_mutex;
  link::FeedbackStreamDecoder m_decoder;
  std::vector<motion::FeedbackSample> m_pending;
};

}  // namespace pickline::gui
