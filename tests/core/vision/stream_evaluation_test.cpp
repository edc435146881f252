// The whole pipeline against the simulation's truth on a short stream per kind (the long run is
// `pickline-cli detect-bench`, README figures): every piece found, classified and reported once.
#include <gtest/gtest.h>

#include "pickline/vision/stream_evaluation.hpp"

#include <cmath>

#include "pickline/camera/camera_model.hpp"
#include "pickline/camera/scene.hpp"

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

TEST(ObserveStream, TheLineSimulationsStreamAsVisionReportsIt) {
  // The default cell's stream (mixed kinds, regular, seed 7) through the camera: every piece that
  // crosses the view whole is reported once, with its kind, where it was at the reporting exposure.
  pickline::cell::Cell cell;
  pickline::sim::SimulationConfig sc;
  sc.count = 8;
  sc.seed = 7;
  sc.stream.rate = 30;
  const pickline::camera::StreamScene scene(pickline::camera::line_stream(cell, sc), cell.conveyor.speed);
  pv::StreamObservationConfig c;
  c.render.camera = pickline::camera::camera_model_for(cell);
  c.render.format = pickline::camera::PixelFormat::Rgb8;
  c.t_begin = 0.0;
  c.t_end = scene.pieces().back().entry_time + 6.0;  // the last piece has crossed the view
  pickline::Validation error;
  const auto obs = pv::observe_stream(scene, c, &error);
  ASSERT_TRUE(error.ok()) << error.message;
  ASSERT_EQ(obs.size(), 8u);
  for (const auto& o : obs) {
    const auto& piece = scene.pieces()[o.id];
    EXPECT_TRUE(o.reported) << o.id;
    EXPECT_EQ(o.kind, piece.kind) << o.id;
    // Truth at the reporting exposure: x = speed (t - entry), y as generated.
    EXPECT_NEAR(o.position.x, cell.conveyor.speed * (o.exposure_time - piece.entry_time), 0.3) << o.id;
    EXPECT_NEAR(o.position.y, piece.y, 0.3) << o.id;
    EXPECT_EQ(o.encoder_count, std::llround(10.0 * cell.conveyor.speed * o.exposure_time));
  }
  c.t_end = c.t_begin;
  (void)pv::observe_stream(scene, c, &error);
  EXPECT_EQ(error.field, "t_end");
}
