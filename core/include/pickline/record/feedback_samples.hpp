#pragma once
//! \file The Dobot real-time feedback of a recording as samples for the limit fit
//! (docs/limit-fit.md, section 1): the packets of the `dobot.feedback` link's Received records,
//! decoded by the core codec (link/dobot_feedback.hpp), as (TimeStamp [s], ToolVectorActual x, y,
//! z [mm], SpeedScaling). Plain C++ (no Qt): used by `pickline-cli fit` and the GUI.
#include <cstddef>
#include <vector>

#include "pickline/motion/limit_fit.hpp"
#include "pickline/record/recording.hpp"

namespace pickline::record {

//! Result of feedback_streams().
enum class FeedbackStatus {
  Ok,          //!< the link exists (it may hold no packets)
  NoFeedback,  //!< the recording has no link named `dobot.feedback`
};

//! The feedback samples of a recording, split into streams.
struct FeedbackStreams {
  FeedbackStatus status{FeedbackStatus::NoFeedback};        //!< Ok or why not
  std::vector<std::vector<motion::FeedbackSample>> streams;  //!< each with strictly increasing time stamps
  std::size_t samples{0};                                   //!< packets taken, over all streams [-]
  std::size_t duplicates{0};                                //!< packets dropped for repeating the previous time stamp [-]
};

//! The packets of the `dobot.feedback` link in file order. The decoder restarts at each State
//! record of the link (a new connection is a new byte stream); a new stream starts wherever the
//! controller clock does not increase (a restarted controller); a repeated time stamp is dropped.
[[nodiscard]] FeedbackStreams feedback_streams(const Recording& recording);

}  // namespace pickline::record
