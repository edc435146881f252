// record::feedback_streams: the feedback packets of a recording as limit-fit samples. The packets
// are written here with the core encoder (encode_feedback), the expectations are their fields.
#include <gtest/gtest.h>

#include "pickline/link/dobot_feedback.hpp"
#include "pickline/record/feedback_samples.hpp"

namespace pickline::record {
namespace {

Record packet(std::uint16_t link, std::uint64_t ms, double x, double scaling = 1.0) {
  link::FeedbackPacket p;
  p.time_stamp = ms;
  p.tool_vector_actual = {x, -2.0, 3.0, 0.0, 0.0, 0.0};
  p.speed_scaling = scaling;
  return {RecordType::Received, link, static_cast<std::int64_t>(ms) * 1000000, 0, 0, 0, link::encode_feedback(p)};
}

TEST(FeedbackSamples, StreamsSplitWhereTheClockGoesBackAndDuplicatesAreDropped) {
  Recording rec;
  rec.records.push_back({RecordType::LinkName, 0, 0, 0, 0, 0, "dobot.dashboard"});
  rec.records.push_back({RecordType::LinkName, 1, 0, 0, 0, 0, "dobot.feedback"});
  rec.records.push_back(packet(1, 8, 1.0));
  rec.records.push_back(packet(0, 9, 99.0));  // another link: ignored
  // Two packets in one chunk, the second split over two chunks.
  Record two = packet(1, 16, 2.0);
  const Record third = packet(1, 24, 3.0, 0.5);
  two.data += third.data.substr(0, 100);
  rec.records.push_back(two);
  Record rest = third;
  rest.data = third.data.substr(100);
  rec.records.push_back(rest);
  rec.records.push_back(packet(1, 24, 3.0));  // the same time stamp again
  rec.records.push_back({RecordType::State, 1, 0, 0, 0, 0, {}});  // reconnect
  rec.records.push_back(packet(1, 8, 10.0));  // a restarted controller's clock
  const FeedbackStreams fs = feedback_streams(rec);
  ASSERT_EQ(fs.status, FeedbackStatus::Ok);
  ASSERT_EQ(fs.streams.size(), 2u);
  ASSERT_EQ(fs.streams[0].size(), 3u);
  EXPECT_EQ(fs.streams[0][1].t, 0.016);
  EXPECT_EQ(fs.streams[0][1].x, 2.0);
  EXPECT_EQ(fs.streams[0][2].speed_scaling, 0.5);
  EXPECT_EQ(fs.streams[0][2].y, -2.0);
  EXPECT_EQ(fs.streams[0][2].z, 3.0);
  EXPECT_EQ(fs.streams[1][0].x, 10.0);
  EXPECT_EQ(fs.samples, 4u);
  EXPECT_EQ(fs.duplicates, 1u);
}

TEST(FeedbackSamples, NoFeedbackLink) {
  Recording rec;
  rec.records.push_back({RecordType::LinkName, 0, 0, 0, 0, 0, "encoder"});
  EXPECT_EQ(feedback_streams(rec).status, FeedbackStatus::NoFeedback);
}

}  // namespace
}  // namespace pickline::record
