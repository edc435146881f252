// The whole pipeline against the simulation's truth on a short stream per kind (the long run is
// `pickline-cli detect-bench`, README figures): every piece found, classified and reported once.
#include <gtest/gtest.h>

#include "pickline/vision/stream_evaluation.hpp"

namespace pv = pickline::vision;

TEST(StreamEvaluation, ShortStreamsOfEveryKind) {
  for (const auto& s : pickline::sim::workpiece_shapes())
    for (auto format : {pickline::camera::PixelFormat::Mono8, pickline::camera::PixelFormat::Rgb8}) {
      pv::StreamEvaluationConfig c;
      c.kind = s.kind;
      c.frames = 90;
      c.seed = 3;
      c.render.format = format;
      const auto e = pv::evaluate_stream(c);
      ASSERT_TRUE(e.error.ok()) << e.error.message;
      ASSERT_GT(e.instances, 20u) << s.name;
      EXPECT_EQ(e.detected, e.instances) << s.name;
      EXPECT_EQ(e.classified, e.detected) << s.name;
      EXPECT_EQ(e.false_positives, 0u) << s.name;
      EXPECT_EQ(e.duplicates, 0u) << s.name;
      EXPECT_EQ(e.missed_pieces, 0u) << s.name;
      EXPECT_EQ(e.unmatched_reports, 0u) << s.name;
      for (double err : e.position_errors) ASSERT_LT(err, 0.5) << s.name;
      EXPECT_LT(e.calibration.rms_px, 0.1);
    }
  pv::StreamEvaluationConfig bad;
  bad.frames = 0;
  EXPECT_EQ(pv::evaluate_stream(bad).error.field, "frames");
}
