// The limit fit (pickline/motion/limit_fit.hpp) on synthetic feedback generated independently of
// the planner: each move is integrated here from its jerk sequence (+J, 0, -J, cruise, -J, 0, +J)
// with durations from the rest-to-rest closed form solved by bisection on the peak velocity
// (distance without cruise = v_p (t_j + v_p / a) with t_j = a / J above c = a^2 / J, else
// 2 v_p sqrt(v_p / J)), sampled every 8 ms at a random phase, quantized and with noise.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pickline/motion/limit_fit.hpp"
#include "property_env.hpp"
#include "reference_scurve.hpp"

namespace pickline::motion {
namespace {

using pickline::testing::property_cases;
using pickline::testing::property_seed;

using pickline::testing::Law;
using pickline::testing::durations;
using pickline::testing::position;
using pickline::testing::total;

struct Stream {
  std::vector<FeedbackSample> samples;
  std::vector<double> level_distances, level_durations, vertical_distances;
};

// Moves one after the other: level (x, y along a random direction) and vertical (z), each
// followed by a rest; with `jumps` the rise, level and descent follow each other without rest.
Stream generate(std::mt19937_64& rng, const Law& level, const Law& vertical, int count, double lmin, double lmax,
                double noise, double quantum, bool jumps) {
  struct Seg {
    int axis;  // 0 level, 1 vertical
    double L, dirx, diry, sign, rest_after;
  };
  std::uniform_real_distribution<double> len(lmin, lmax), ang(-M_PI, M_PI), rest(0.06, 0.4);
  std::vector<Seg> segs;
  for (int i = 0; i < count; ++i) {
    const double th = ang(rng);
    if (jumps) {
      const double h = std::uniform_real_distribution<double>(20.0, 80.0)(rng);
      segs.push_back({1, h, 0, 0, 1.0, 0.0});
      segs.push_back({0, len(rng), std::cos(th), std::sin(th), 0, 0.0});
      segs.push_back({1, h, 0, 0, -1.0, rest(rng)});
    } else {
      segs.push_back({i % 3 == 2 ? 1 : 0, len(rng), std::cos(th), std::sin(th), i % 2 ? 1.0 : -1.0, rest(rng)});
    }
  }
  Stream out;
  // Build the piecewise timeline, then sample it.
  struct Piece {
    double t0, T;
    Seg seg;
    std::array<double, 7> d;
    Law law;
    double x0, y0, z0;
  };
  std::vector<Piece> pieces;
  double t = 0.3, x = 10.0, y = -250.0, z = 0.0;
  for (const Seg& s : segs) {
    const Law& law = s.axis == 0 ? level : vertical;
    const auto d = durations(s.L, law);
    pieces.push_back({t, total(d), s, d, law, x, y, z});
    if (s.axis == 0) {
      x += s.dirx * s.L;
      y += s.diry * s.L;
      out.level_distances.push_back(s.L);
      out.level_durations.push_back(total(d));
    } else {
      z += s.sign * s.L;
      out.vertical_distances.push_back(s.L);
    }
    t += total(d) + s.rest_after;
  }
  const double end = t + 0.3;
  std::normal_distribution<double> gauss(0.0, noise);
  const double phase = std::uniform_real_distribution<double>(0.0, 0.008)(rng);
  std::size_t k = 0;
  for (double ts = phase; ts < end; ts += 0.008) {
    while (k + 1 < pieces.size() && ts >= pieces[k + 1].t0) ++k;
    const Piece& p = pieces[k];
    double px = p.x0, py = p.y0, pz = p.z0;
    if (ts >= p.t0) {
      const double s = ts - p.t0 >= p.T ? p.seg.L : position(p.d, p.law, ts - p.t0);
      if (p.seg.axis == 0) {
        px += p.seg.dirx * s;
        py += p.seg.diry * s;
      } else {
        pz += p.seg.sign * s;
      }
    }
    const auto q = [&](double v) {
      v += noise > 0.0 ? gauss(rng) : 0.0;
      return quantum > 0.0 ? std::round(v / quantum) * quantum : v;
    };
    out.samples.push_back({ts, q(px), q(py), q(pz), 1.0});
  }
  return out;
}

const Law kLevel{405.0, 1000.0, 12000.0};    // Table 1 (a) x (0.9, 1, 0.8): the simulator test's limits
const Law kVertical{300.0, 1500.0, 20000.0};

std::vector<MeasuredMove> ofAxis(const std::vector<MeasuredMove>& all, MoveAxis axis) {
  std::vector<MeasuredMove> out;
  for (const auto& m : all)
    if (m.axis == axis) out.push_back(m);
  return out;
}

TEST(LimitFit, SegmentsEveryMoveWithItsDistance) {
  std::mt19937_64 rng(property_seed());
  const Stream s = generate(rng, kLevel, kVertical, 30, 20.0, 400.0, 0.0, 0.0, true);
  // Exact samples and a rest tolerance of 1e-9 mm: every moving interval counts as motion.
  const MoveSegmentation seg = segment_moves(s.samples, {1e-9, 1.0, 8, 1.5});
  ASSERT_TRUE(seg.ok()) << seg.error.message;
  const auto level = ofAxis(seg.moves, MoveAxis::Level);
  const auto vertical = ofAxis(seg.moves, MoveAxis::Vertical);
  ASSERT_EQ(level.size(), s.level_distances.size());
  ASSERT_EQ(vertical.size(), s.vertical_distances.size());
  for (std::size_t i = 0; i < level.size(); ++i) {
    EXPECT_NEAR(level[i].distance, s.level_distances[i], 1e-9);
    // The sampled bracket holds the true duration: (t_first_rest - t_last_rest - 2 T_s, t_first_rest - t_last_rest].
    const double span = level[i].t_first_rest - level[i].t_last_rest;
    EXPECT_LE(s.level_durations[i], span + 1e-9);
    EXPECT_GE(s.level_durations[i], span - 0.016 - 1e-9);
  }
  for (std::size_t i = 0; i < vertical.size(); ++i) EXPECT_NEAR(vertical[i].distance, s.vertical_distances[i], 1e-9);
}

TEST(LimitFit, RecoversLimitsWithinHalfAPercentFromNoisyQuantizedFeedback) {
  const std::size_t cases = property_cases(3);
  std::mt19937_64 rng(property_seed() + 1);
  for (std::size_t c = 0; c < cases; ++c) {
    // 10 um quantization plus 5 um noise: above a real controller's position resolution.
    const Stream s = generate(rng, kLevel, kVertical, 40, 10.0, 450.0, 0.005, 0.01, c % 2 == 0);
    SegmentationOptions so;
    so.rest_tolerance = 0.05;
    const MoveSegmentation seg = segment_moves(s.samples, so);
    ASSERT_TRUE(seg.ok());
    const LimitFitResult fit = fit_limits(ofAxis(seg.moves, MoveAxis::Level));
    ASSERT_TRUE(fit.ok()) << to_string(fit.status) << " " << fit.error.message;
    EXPECT_EQ(fit.velocity.identifiability, Identifiability::Identified);
    EXPECT_EQ(fit.acceleration.identifiability, Identifiability::Identified);
    EXPECT_EQ(fit.jerk.identifiability, Identifiability::Identified);
    EXPECT_NEAR(fit.velocity.value / kLevel.F, 1.0, 0.005) << "case " << c;
    EXPECT_NEAR(fit.acceleration.value / kLevel.a, 1.0, 0.005) << "case " << c;
    EXPECT_NEAR(fit.jerk.value / kLevel.J, 1.0, 0.005) << "case " << c;
    EXPECT_LT(fit.rms_residual, 0.02);
    EXPECT_GT(fit.velocity.standard_error, 0.0);
    std::printf("case %zu: F %+.4f %% (se %.4f %%), a_max %+.4f %% (se %.4f %%), J_max %+.4f %% (se %.4f %%), rms %.4f mm\n", c,
                100.0 * (fit.velocity.value / kLevel.F - 1.0), 100.0 * fit.velocity.standard_error / fit.velocity.value,
                100.0 * (fit.acceleration.value / kLevel.a - 1.0),
                100.0 * fit.acceleration.standard_error / fit.acceleration.value, 100.0 * (fit.jerk.value / kLevel.J - 1.0),
                100.0 * fit.jerk.standard_error / fit.jerk.value, fit.rms_residual);
    if (c % 2 == 0) {  // the jumps also have vertical moves (20..80 mm: F_v = 300 not reached)
      const LimitFitResult v = fit_limits(ofAxis(seg.moves, MoveAxis::Vertical));
      ASSERT_TRUE(v.ok()) << v.error.message;
      EXPECT_EQ(v.velocity.identifiability, Identifiability::NotReached);
      EXPECT_LT(v.velocity.value, kVertical.F);  // a lower bound, not a value
      EXPECT_NEAR(v.acceleration.value / kVertical.a, 1.0, 0.005);
      EXPECT_NEAR(v.jerk.value / kVertical.J, 1.0, 0.005);
    }
  }
}

TEST(LimitFit, ExactSamplesGiveTheLimitsToRounding) {
  std::mt19937_64 rng(property_seed() + 2);
  const Stream s = generate(rng, kLevel, kVertical, 25, 10.0, 450.0, 0.0, 0.0, false);
  const MoveSegmentation seg = segment_moves(s.samples, {1e-9, 1.0, 8, 1.5});
  const LimitFitResult fit = fit_limits(ofAxis(seg.moves, MoveAxis::Level));
  ASSERT_TRUE(fit.ok()) << fit.error.message;
  EXPECT_NEAR(fit.limits.max_velocity / kLevel.F, 1.0, 1e-6);
  EXPECT_NEAR(fit.limits.max_acceleration / kLevel.a, 1.0, 1e-6);
  EXPECT_NEAR(fit.limits.max_jerk / kLevel.J, 1.0, 1e-6);
  EXPECT_LT(fit.rms_residual, 1e-6);
}

TEST(LimitFit, ShortMovesLeaveFUnidentified) {
  // R3 = F (a/J + F/a) = 197.8 mm: moves of 20..150 mm never cruise.
  std::mt19937_64 rng(property_seed() + 3);
  const Stream s = generate(rng, kLevel, kVertical, 30, 20.0, 150.0, 0.0, 0.001, false);
  const LimitFitResult fit = fit_limits(ofAxis(segment_moves(s.samples).moves, MoveAxis::Level));
  ASSERT_TRUE(fit.ok()) << fit.error.message;
  EXPECT_EQ(fit.velocity.identifiability, Identifiability::NotReached);
  EXPECT_EQ(fit.velocity.moves_at_limit, 0u);
  EXPECT_EQ(fit.velocity.standard_error, 0.0);
  // The bound is the fastest move's peak: below F, above what a 150 mm move at these limits reaches - 5 %.
  EXPECT_LT(fit.velocity.value, kLevel.F);
  EXPECT_GT(fit.velocity.value, 0.8 * kLevel.F);
  EXPECT_NEAR(fit.acceleration.value / kLevel.a, 1.0, 0.005);
  EXPECT_NEAR(fit.jerk.value / kLevel.J, 1.0, 0.005);
}

TEST(LimitFit, TinyMovesLeaveFAndAccelerationUnidentified) {
  // R2 = 2 c sqrt(c / J) = 13.9 mm (c = a^2/J = 83.3 mm/s): moves of 2..10 mm are jerk only.
  std::mt19937_64 rng(property_seed() + 4);
  const Stream s = generate(rng, kLevel, kVertical, 30, 2.0, 10.0, 0.0, 0.0, false);
  const LimitFitResult fit = fit_limits(ofAxis(segment_moves(s.samples, {1e-9, 1.0, 8, 1.5}).moves, MoveAxis::Level));
  ASSERT_TRUE(fit.ok()) << fit.error.message;
  EXPECT_EQ(fit.velocity.identifiability, Identifiability::NotReached);
  EXPECT_EQ(fit.acceleration.identifiability, Identifiability::NotReached);
  EXPECT_LT(fit.acceleration.value, kLevel.a);
  EXPECT_EQ(fit.jerk.identifiability, Identifiability::Identified);
  EXPECT_NEAR(fit.jerk.value / kLevel.J, 1.0, 0.005);
}

TEST(LimitFit, ComparisonMeasuresTheExecutedDuration) {
  std::mt19937_64 rng(property_seed() + 5);
  const Stream s = generate(rng, kLevel, kVertical, 12, 30.0, 400.0, 0.0, 0.001, false);
  const auto level = ofAxis(segment_moves(s.samples).moves, MoveAxis::Level);
  ASSERT_EQ(level.size(), s.level_distances.size());
  const MotionLimits planned{450.0, 1000.0, 15000.0};
  for (std::size_t i = 0; i < level.size(); ++i) {
    // Reference = the true limits: the measured duration is the true one to well under a sample.
    const CompareResult c = compare_with_plan(level[i], planned, {kLevel.F, kLevel.a, kLevel.J});
    ASSERT_TRUE(c.ok()) << c.error.message;
    const Law plannedLaw{450.0, 1000.0, 15000.0};
    EXPECT_NEAR(c.comparison.measured_duration, s.level_durations[i], 2e-4);
    EXPECT_NEAR(c.comparison.planned_duration, total(durations(level[i].distance, plannedLaw)), 1e-9);
    EXPECT_GT(c.comparison.duration_difference, 0.0);  // the controller is slower than the plan
    EXPECT_GT(c.comparison.max_velocity_difference, 1.0);
    // Reference = the plan (J 25 % and F 11 % off the executed shape): a rough figure only, the
    // stretched wrong shape is up to 3.6 % off over seeds (docs/limit-fit.md); the CLI uses the fit.
    const CompareResult p = compare_with_plan(level[i], planned, planned);
    ASSERT_TRUE(p.ok());
    EXPECT_NEAR(p.comparison.measured_duration / s.level_durations[i], 1.0, 0.05);
  }
}

TEST(LimitFit, SlowedMovesAreLeftOut) {
  std::mt19937_64 rng(property_seed() + 6);
  Stream s = generate(rng, kLevel, kVertical, 6, 30.0, 400.0, 0.0, 0.0, false);
  for (auto& p : s.samples) p.speed_scaling = 0.7;
  const auto moves = ofAxis(segment_moves(s.samples).moves, MoveAxis::Level);
  ASSERT_EQ(moves.size(), 4u);
  for (const auto& m : moves) EXPECT_TRUE(m.slowed);
  const LimitFitResult fit = fit_limits(moves);
  EXPECT_EQ(fit.status, FitStatus::TooFewMoves);
  EXPECT_EQ(fit.error.field, "moves");
  EXPECT_EQ(fit.error.message,
            "moves: at least 3 moves the controller did not slow down are needed to fit limits, got 0 (4 slowed ones "
            "left out)");
}

TEST(LimitFit, BadInputGetsExactMessages) {
  std::vector<FeedbackSample> s{{0.0, 0, 0, 0, 1}, {0.008, 0, 0, 0, 1}, {0.016, 0, 0, 0, 1}, {0.016, 1, 0, 0, 1}};
  MoveSegmentation seg = segment_moves(s);
  EXPECT_EQ(seg.status, SegmentStatus::InvalidInput);
  EXPECT_EQ(seg.error.field, "samples[3].t");
  EXPECT_EQ(seg.error.message, "samples[3].t: time stamps must increase strictly, got 0.016 s after 0.016 s");
  s[3] = {0.024, std::nan(""), 0, 0, 1};
  seg = segment_moves(s);
  EXPECT_EQ(seg.error.message, "samples[3]: time and position must be finite, got t = 0.024, (x, y, z) = (NaN, 0, 0)");
  SegmentationOptions o;
  o.rest_tolerance = -1.0;
  EXPECT_EQ(segment_moves(s, o).error.message,
            "options.rest_tolerance: rest tolerance must be a finite number in [0, 100] mm, got -1");
  LimitFitOptions fo;
  fo.min_phase_time = 0.0;
  EXPECT_EQ(fit_limits({}, fo).error.message,
            "options.min_phase_time: time a limit is held must be a finite number in (0, 10] s, got 0");
  const LimitFitResult none = fit_limits({});
  EXPECT_EQ(none.status, FitStatus::TooFewMoves);
  EXPECT_EQ(none.error.message,
            "moves: at least 3 moves the controller did not slow down are needed to fit limits, got 0 (0 slowed ones "
            "left out)");
  MeasuredMove bad;
  bad.distance = -2.0;
  EXPECT_EQ(fit_limits({bad}).error.message, "moves[0].distance: L must be a finite number in (0, 1e+09] mm, got -2");
  bad.distance = 5.0;
  EXPECT_EQ(fit_limits({bad}).error.message, "moves[0].samples: a move needs at least 3 samples, got 0");
  const CompareResult c = compare_with_plan(bad, {0.0, 1.0, 1.0}, {});
  EXPECT_EQ(c.status, CompareStatus::InvalidInput);
  EXPECT_EQ(c.error.field.rfind("planned.", 0), 0u) << c.error.field;
}

TEST(LimitFit, ThreeDimensionalMovesAreNoLevelOrVerticalMove) {
  // A straight 3D move (x and z together) is neither a level nor a vertical move.
  std::vector<FeedbackSample> s;
  const Law k{400.0, 1000.0, 12000.0};
  const auto d = durations(100.0, k);
  for (int i = 0; i < 200; ++i) {
    const double t = 0.008 * i;
    const double u = t < 0.2 ? 0.0 : (t - 0.2 >= total(d) ? 100.0 : position(d, k, t - 0.2));
    s.push_back({t, 0.6 * u, 0.0, 0.8 * u, 1.0});
  }
  const MoveSegmentation seg = segment_moves(s);
  ASSERT_TRUE(seg.ok());
  EXPECT_TRUE(seg.moves.empty());
}

}  // namespace
}  // namespace pickline::motion

namespace pickline::motion {
namespace {

TEST(LimitFit, MergeKeepsWhatWasNotReached) {
  LimitFitResult fit;
  fit.velocity = {Identifiability::NotReached, 300.0, 0.0, 300.0, 0};
  fit.acceleration = {Identifiability::Identified, 800.0, 1.0, 790.0, 4};
  fit.jerk = {Identifiability::Identified, 9000.0, 5.0, 9000.0, 4};
  const MergedLimits m = merge_fitted_limits({450.0, 1000.0, 15000.0}, fit);
  EXPECT_EQ(m.limits, (MotionLimits{450.0, 800.0, 9000.0}));
  EXPECT_EQ(m.kept, (std::array<bool, 3>{true, false, false}));
}

}  // namespace
}  // namespace pickline::motion
