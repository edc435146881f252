// Tracking across frames: one report per workpiece with the mean of its sightings carried to the
// reporting frame, the encoder count of that frame, no second report after a gap or a re-detection,
// partial and uncalibrated detections ignored; a seeded property test over random streams.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <random>

#include "pickline/camera/tracker.hpp"
#include "property_env.hpp"

namespace pc = pickline::camera;
using K = pickline::sim::WorkpieceKind;

namespace {

constexpr double kCpm = 10.0;  // counts per mm

pc::Detection det(K kind, double x, double y, double angle = 0.0, bool partial = false) {
  pc::Detection d;
  d.kind = kind;
  d.shape = kind == K::RedSquare ? pc::Shape::Square : pc::Shape::Round;
  d.calibrated = true;
  d.partial = partial;
  d.position = {x, y};
  d.angle = angle;
  d.confidence = 0.9;
  return d;
}

pc::TrackerFrame frame(std::uint64_t id, std::int64_t count, std::vector<pc::Detection> ds) {
  pc::TrackerFrame f;
  f.frame_id = id;
  f.exposure_time = static_cast<double>(id) / 30.0;
  f.encoder_count = count;
  f.detections = std::move(ds);
  return f;
}

}  // namespace

TEST(Tracker, ReportsOnceAtTheThirdSightingWithTheMeanPosition) {
  pc::Tracker t;  // min_observations 3
  // A piece riding on the belt: material position m = x - count / cpm = 100, sightings 100 +- 0.1.
  const std::vector<double> noise{0.1, -0.1, 0.06};
  std::vector<pc::TrackReport> reports;
  for (int k = 0; k < 3; ++k) {
    const std::int64_t count = 1000 + 33 * k;
    auto u = t.update(frame(k + 1, count, {det(K::RedSquare, 100.0 + static_cast<double>(count) / kCpm + noise[k], 5.0, 0.1)}));
    ASSERT_EQ(u.track_ids.size(), 1u);
    EXPECT_EQ(u.track_ids[0], std::optional<std::uint64_t>(1));
    for (auto& r : u.reports) reports.push_back(r);
    if (k < 2) {
      EXPECT_TRUE(u.reports.empty());
    }
  }
  ASSERT_EQ(reports.size(), 1u);
  const auto& r = reports[0];
  EXPECT_EQ(r.id, 1u);
  EXPECT_EQ(r.kind, K::RedSquare);
  EXPECT_EQ(r.frame_id, 3u);
  EXPECT_EQ(r.encoder_count, 1066);
  EXPECT_NEAR(r.position.x, 100.0 + (0.1 - 0.1 + 0.06) / 3 + 106.6, 1e-9);  // mean m + travel of frame 3
  EXPECT_NEAR(r.position.y, 5.0, 1e-12);
  EXPECT_NEAR(r.angle, 0.1, 1e-12);
  EXPECT_EQ(r.observations, 3);
  // Later sightings of the same piece: no new report.
  for (int k = 3; k < 30; ++k) {
    const std::int64_t count = 1000 + 33 * k;
    EXPECT_TRUE(t.update(frame(k + 1, count, {det(K::RedSquare, 100.0 + static_cast<double>(count) / kCpm, 5.0)})).reports.empty());
  }
  EXPECT_TRUE(t.finish().empty());
  // Where it is at a later count: carried by the belt.
  const auto p = pc::position_at(r, 1066 + 250, kCpm);
  EXPECT_NEAR(p.x, r.position.x + 25.0, 1e-12);
  EXPECT_NEAR(p.y, 5.0, 1e-12);
}

TEST(Tracker, AngleMeanRespectsTheSymmetry) {
  pc::Tracker t;
  const double q = std::numbers::pi / 2;  // square: -44 deg and +44 deg are 2 deg apart (mod 90)
  const double a1 = -44.0 * std::numbers::pi / 180, a2 = 44.0 * std::numbers::pi / 180;
  std::vector<pc::TrackReport> rs;
  for (int k = 0; k < 4; ++k) {
    auto u = t.update(frame(k, 0, {det(K::RedSquare, 50, 0, k % 2 ? a1 : a2)}));
    rs.insert(rs.end(), u.reports.begin(), u.reports.end());
  }
  ASSERT_EQ(rs.size(), 1u);
  EXPECT_NEAR(std::abs(rs[0].angle), q / 2, 1.5 * std::numbers::pi / 180) << rs[0].angle;
}

TEST(Tracker, GapsAndReappearanceNeverGiveASecondReport) {
  pc::TrackerConfig c;
  c.max_missed = 3;
  pc::Tracker t(c);
  int reports = 0;
  std::int64_t count = 0;
  auto step = [&](bool seen, double extra = 0.0) {
    count += 33;
    std::vector<pc::Detection> ds;
    if (seen) ds.push_back(det(K::GreenRound, 40.0 + static_cast<double>(count) / kCpm + extra, -10.0));
    reports += static_cast<int>(t.update(frame(static_cast<std::uint64_t>(count), count, ds)).reports.size());
  };
  for (int i = 0; i < 5; ++i) step(true);
  for (int i = 0; i < 10; ++i) step(false);  // closed after 3 misses
  EXPECT_EQ(t.open_tracks(), 0u);
  for (int i = 0; i < 5; ++i) step(true, 0.3);  // seen again: the same workpiece (material position)
  for (int i = 0; i < 10; ++i) step(false);
  EXPECT_EQ(reports, 1);
  EXPECT_EQ(t.reported(), 1u);
}

TEST(Tracker, ShortTracksPartialAndUncalibratedDetections) {
  pc::Tracker t;
  // Partial and uncalibrated detections never make tracks.
  auto p = det(K::RedSquare, 10, 10, 0, true);
  auto u = det(K::RedSquare, 60, 10);
  u.calibrated = false;
  auto r = t.update(frame(1, 0, {p, u}));
  EXPECT_FALSE(r.track_ids[0].has_value());
  EXPECT_FALSE(r.track_ids[1].has_value());
  EXPECT_EQ(t.open_tracks(), 0u);
  // Two sightings only (min 3): reported when the track closes, with the last sighting's count.
  (void)t.update(frame(2, 100, {det(K::WhiteRound, 200 + 10, 0)}));
  (void)t.update(frame(3, 133, {det(K::WhiteRound, 200 + 13.3, 0)}));
  const auto rest = t.finish();
  ASSERT_EQ(rest.size(), 1u);
  EXPECT_EQ(rest[0].encoder_count, 133);
  EXPECT_EQ(rest[0].observations, 2);
  EXPECT_NEAR(rest[0].position.x, 213.3, 1e-9);
  // With report_short_tracks off: nothing.
  pc::TrackerConfig c;
  c.report_short_tracks = false;
  pc::Tracker t2(c);
  (void)t2.update(frame(2, 100, {det(K::WhiteRound, 210, 0)}));
  EXPECT_TRUE(t2.finish().empty());
}

TEST(Tracker, InvalidConfigReportsNothing) {
  pc::TrackerConfig c;
  c.counts_per_mm = 0;
  pc::Tracker t(c);
  EXPECT_EQ(t.config_error().field, "counts_per_mm");
  for (int k = 0; k < 5; ++k) EXPECT_TRUE(t.update(frame(k, 0, {det(K::RedSquare, 0, 0)})).reports.empty());
}

TEST(TrackerProperty, RandomStreamsAreReportedOnceEach) {
  std::mt19937_64 rng(pickline::testing::property_seed(17));
  std::uniform_real_distribution<double> uy(-90, 90), unit(0, 1);
  std::normal_distribution<double> noise(0.0, 0.05);
  const std::size_t cases = pickline::testing::property_cases(60);
  for (std::size_t c = 0; c < cases; ++c) {
    // Pieces on a belt at 100 mm/s, seen by a 30 fps camera over belt x in [300, 500], spaced >= 30 mm.
    std::vector<std::pair<double, double>> pieces;  // material x (at count 0), y
    double m = 0;
    for (int i = 0; i < 12; ++i) {
      m -= 30 + 60 * unit(rng);
      pieces.emplace_back(m, uy(rng));
    }
    const double miss = 0.2 * unit(rng);  // chance a sighting is missed
    pc::Tracker t;
    std::map<std::uint64_t, int> by_id;
    std::vector<pc::TrackReport> reports;
    for (int k = 0; k < 400; ++k) {
      const std::int64_t count = static_cast<std::int64_t>(std::llround(k * 100.0 / 30.0 * kCpm));
      const double travel = static_cast<double>(count) / kCpm;
      std::vector<pc::Detection> ds;
      for (const auto& [mx, y] : pieces) {
        const double x = mx + travel + 300;
        if (x < 300 || x > 500 || unit(rng) < miss) continue;
        ds.push_back(det(K::GreenRound, x + noise(rng), y + noise(rng)));
      }
      std::shuffle(ds.begin(), ds.end(), rng);
      auto u = t.update(frame(k, count, ds));
      reports.insert(reports.end(), u.reports.begin(), u.reports.end());
    }
    auto rest = t.finish();
    reports.insert(reports.end(), rest.begin(), rest.end());
    // Every piece that crossed the view once, and only once, within 0.2 mm.
    std::vector<int> hits(pieces.size(), 0);
    const double end_travel = 399 * 100.0 / 30.0;
    for (const auto& r : reports) {
      const double mr = r.position.x - static_cast<double>(r.encoder_count) / kCpm - 300;
      std::size_t best = 0;
      double bd = 1e9;
      for (std::size_t i = 0; i < pieces.size(); ++i) {
        const double d = std::hypot(pieces[i].first - mr, pieces[i].second - r.position.y);
        if (d < bd) bd = d, best = i;
      }
      ASSERT_LT(bd, 0.2) << "case " << c;
      ++hits[best];
    }
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      const bool crossed = pieces[i].first + end_travel > 10;  // seen for a few frames at least
      if (crossed) EXPECT_EQ(hits[i], 1) << "case " << c << " piece " << i;
      else EXPECT_LE(hits[i], 1);
    }
  }
}
