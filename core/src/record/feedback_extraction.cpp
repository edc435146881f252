// The feedback samples of a recording (docs/limit-fit.md, section 1).
#include <optional>

#include "pickline/link/dobot_feedback.hpp"
#include "pickline/record/feedback_samples.hpp"

namespace pickline::record {

FeedbackStreams feedback_streams(const Recording& recording) {
  FeedbackStreams out;
  const std::vector<std::string> names = recording.link_names();
  std::optional<std::uint16_t> link;
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == "dobot.feedback") link = static_cast<std::uint16_t>(i);
  if (!link) return out;
  out.status = FeedbackStatus::Ok;
  out.streams.emplace_back();
  link::FeedbackStreamDecoder decoder;
  std::vector<link::StreamFault> faults;
  for (const Record& r : recording.records) {
    if (r.link != *link) continue;
    if (r.type == RecordType::State) {
      decoder.reset();
      continue;
    }
    if (r.type != RecordType::Received) continue;
    decoder.feed_each(
        r.data,
        [&](const link::FeedbackPacket& p) {
          const link::RobotState s = link::to_robot_state(p);
          const motion::FeedbackSample x{static_cast<double>(p.time_stamp) / 1000.0, s.tool.x, s.tool.y, s.tool.z,
                                         s.speed_scaling};
          auto& cur = out.streams.back();
          if (!cur.empty() && !(x.t > cur.back().t)) {
            if (x.t == cur.back().t) {
              ++out.duplicates;
              return;
            }
            out.streams.emplace_back();
          }
          out.streams.back().push_back(x);
          ++out.samples;
        },
        faults);
    faults.clear();
  }
  return out;
}

}  // namespace pickline::record
