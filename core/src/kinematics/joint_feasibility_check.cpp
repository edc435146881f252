// Joint-space feasibility of a sampled Cartesian trajectory: IK per sample with a fixed elbow,
// position limits per sample, velocity and acceleration limits from finite differences.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "pickline/kinematics/joint_feasibility.hpp"

namespace pickline::kinematics {

std::string_view to_string(ViolationKind kind) noexcept {
  switch (kind) {
    case ViolationKind::Unreachable:
      return "unreachable";
    case ViolationKind::Position:
      return "position";
    case ViolationKind::Velocity:
      return "velocity";
    case ViolationKind::Acceleration:
      return "acceleration";
  }
  return "position";
}

std::string_view to_string(JointLimitHandling handling) noexcept {
  return handling == JointLimitHandling::Reject ? "reject" : "slow_down";
}

namespace {

bool sample_finite(const TrajectorySample& s) noexcept {
  return std::isfinite(s.t) && std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.z) &&
         std::isfinite(s.rotation);
}

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kInvTwoPi = 1.0 / kTwoPi;

// Nearest integer of a value well inside the range of long long (angles / 2 pi here); inlined
// conversion instead of a libm call in the per-sample loop.
inline double round_small(double x) noexcept {
  return static_cast<double>(static_cast<long long>(x >= 0.0 ? x + 0.5 : x - 0.5));
}

// Inverse kinematics for one fixed elbow along a trajectory, with the base rotation and the
// link constants precomputed: two atan2 per sample (the q1 offset is folded into one atan2 by
// rotating (x_b, y_b) by -atan2(a2 s2, a1 + a2 c2)). Turns of q1, q2 and q4 follow the previous
// sample (continuity: a jump of 2 pi would be a fake velocity); only for the first sample is a
// turn into the limits taken when the one nearest the hint is outside.
// Same geometry as inverse_all(), which the kinematics tests check against forward().
class ElbowSolver {
 public:
  ElbowSolver(const ScaraParameters& r, Elbow elbow, bool joint_rotation)
      : r_(r),
        joint_rotation_(joint_rotation),
        c_(std::cos(r.base.yaw)),
        s_(std::sin(r.base.yaw)),
        a1_(r.link_lengths[0]),
        a2_(r.link_lengths[1]),
        k_(r.link_lengths[0] * r.link_lengths[0] + r.link_lengths[1] * r.link_lengths[1]),
        inv_(1.0 / (2.0 * r.link_lengths[0] * r.link_lengths[1])),
        sign_(elbow == Elbow::Positive ? 1.0 : -1.0) {}

  // False when the sample is out of reach (or only the other elbow's stretched pose exists).
  // `hint` must be the previous sample's joints after the first call (continuity).
  bool solve(const TrajectorySample& p, const JointVector& hint, bool first, JointVector& q) noexcept {
    const double dx = p.x - r_.base.x;
    const double dy = p.y - r_.base.y;
    const double xb = c_ * dx + s_ * dy;
    const double yb = -s_ * dx + c_ * dy;
    double c2 = (xb * xb + yb * yb - k_) * inv_;
    if (!(c2 <= 1.0 + 1e-12 && c2 >= -1.0 - 1e-12)) return false;
    c2 = std::clamp(c2, -1.0, 1.0);
    const double s2 = sign_ * std::sqrt(std::max(0.0, 1.0 - c2 * c2));
    if (sign_ < 0.0 && s2 == 0.0 && c2 > 0.0) return false;
    const double kx = a1_ + a2_ * c2;
    const double ky = a2_ * s2;
    // q1 = arg(z1), z1 = (x_b + i y_b) conj(k); q2 = arg(z2), z2 = c2 + i s2.
    const double z1x = xb * kx + yb * ky;
    const double z1y = yb * kx - xb * ky;
    // Between neighbouring samples the angles change little: the change is the argument of
    // z conj(z_prev), whose atan is a short odd series when |tan| <= 0.01 (the omitted term is
    // below 1e-22 rad). This replaces two atan2 calls per sample; every kReanchor samples, and
    // whenever a step is large, the angles are recomputed directly, so rounding cannot drift.
    bool incremental = have_prev_ && ++since_anchor_ < kReanchor;
    if (incremental) {
      const double d1x = z1x * p1x_ + z1y * p1y_;
      const double d1y = z1y * p1x_ - z1x * p1y_;
      const double d2x = c2 * p2x_ + s2 * p2y_;
      const double d2y = s2 * p2x_ - c2 * p2y_;
      if (d1x > 0.0 && std::abs(d1y) <= 0.01 * d1x && d2x > 0.0 && std::abs(d2y) <= 0.01 * d2x) {
        q[0] = hint[0] + small_atan(d1y / d1x);
        q[1] = hint[1] + small_atan(d2y / d2x);
      } else {
        incremental = false;
      }
    }
    if (!incremental) {
      q[0] = turn(std::atan2(z1y, z1x), r_.joint_limits[0], hint[0], first);
      q[1] = turn(std::atan2(s2, c2), r_.joint_limits[1], hint[1], first);
      since_anchor_ = 0;
    }
    have_prev_ = true;
    p1x_ = z1x;
    p1y_ = z1y;
    p2x_ = c2;
    p2y_ = s2;
    q[2] = p.z - r_.base.z;
    q[3] = joint_rotation_ ? p.rotation
                           : turn(p.rotation - r_.base.yaw - q[0] - q[1], r_.joint_limits[3], hint[3], first);
    return true;
  }

 private:
  static constexpr int kReanchor = 64;
  // atan(t) for |t| <= 0.01: t - t^3/3 + t^5/5 - t^7/7 + t^9/9 (next term < 1e-22).
  static double small_atan(double t) noexcept {
    const double t2 = t * t;
    return t * (1.0 + t2 * (-1.0 / 3.0 + t2 * (1.0 / 5.0 + t2 * (-1.0 / 7.0 + t2 * (1.0 / 9.0)))));
  }
  static double turn(double angle, const JointRange& range, double hint, bool first) noexcept {
    const double near = angle + kTwoPi * round_small((hint - angle) * kInvTwoPi);
    if (!first || range.contains(near, 1e-9)) return near;
    for (double d : {kTwoPi, -kTwoPi, 2 * kTwoPi, -2 * kTwoPi})
      if (range.contains(near + d, 1e-9)) return near + d;
    return near;
  }
  const ScaraParameters& r_;
  bool joint_rotation_;
  double c_, s_, a1_, a2_, k_, inv_, sign_;
  bool have_prev_{false};
  int since_anchor_{0};
  double p1x_{0.0}, p1y_{0.0}, p2x_{1.0}, p2y_{0.0};  // previous z1 and z2
};

// min(|q2|, pi - |q2|) of q2 wrapped into [-pi, pi].
double elbow_margin(double q2) noexcept {
  const double w = std::abs(q2 - kTwoPi * round_small(q2 * kInvTwoPi));
  return std::min(w, std::numbers::pi - w);
}

// Records v as the first violation if it is earlier than the one already held.
void keep_earliest(std::optional<JointViolation>& first, const JointViolation& v) {
  if (!first || v.sample < first->sample) first = v;
}

}  // namespace

namespace {

// The check; with `record`, the joints of every solved sample are kept too (joint_trajectory()).
FeasibilityReport check(const ScaraParameters& robot, const SampledTrajectory& trajectory,
                        const FeasibilityOptions& options, std::vector<JointSample>* record) {
  FeasibilityReport report;
  report.status = FeasibilityStatus::InvalidInput;
  if (auto v = robot.validate(); !v.ok()) {
    report.error = Validation::invalid("robot." + v.field, v.message);
    return report;
  }
  if (trajectory.empty()) {
    report.error = Validation::invalid("trajectory", "trajectory must contain at least one sample");
    return report;
  }
  if (!(options.position_tolerance >= 0.0) || !(options.rate_tolerance >= 0.0) ||
      !std::isfinite(options.position_tolerance) || !std::isfinite(options.rate_tolerance)) {
    report.error = Validation::invalid("options", "tolerances must be finite and >= 0");
    return report;
  }
  if (options.start_joints && !options.start_joints->allFinite()) {
    report.error = Validation::invalid("options.start_joints", "start_joints must be finite");
    return report;
  }
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    if (!sample_finite(trajectory[i])) {
      report.error = Validation::invalid(fmt::format("trajectory[{}]", i),
                                         fmt::format("trajectory[{}] has a non-finite value", i));
      return report;
    }
    if (i > 0 && !(trajectory[i].t > trajectory[i - 1].t)) {
      report.error = Validation::invalid(
          fmt::format("trajectory[{}].t", i),
          fmt::format("trajectory[{}].t must be greater than the previous time {:g} s, got {:g}", i,
                      trajectory[i - 1].t, trajectory[i].t));
      return report;
    }
  }

  // Elbow: the one the arm has, or the rule's choice for the first sample.
  JointVector hint = JointVector::Zero();
  for (int j = 0; j < kJointCount; ++j)
    hint[j] = 0.5 * (robot.joint_limits[j].min + robot.joint_limits[j].max);
  Elbow elbow = Elbow::Positive;
  const auto& s0 = trajectory.front();
  const Pose p0{s0.x, s0.y, s0.z, s0.rotation};
  if (options.start_joints) {
    hint = *options.start_joints;
    elbow = hint[1] >= 0.0 ? Elbow::Positive : Elbow::Negative;
  } else {
    const IkResult first = inverse(robot, p0, options.elbow_rule, hint);
    if (first.status == IkStatus::Ok) elbow = first.elbow;
  }
  report.elbow = elbow;

  // Samples closer than a quarter of the nominal spacing (typically the exact end point appended
  // after the last full period) are checked for position but skipped by the finite differences:
  // dividing by a tiny dt would amplify rounding into fake velocity/acceleration peaks.
  const double span = trajectory.back().t - trajectory.front().t;
  const double nominal = trajectory.size() > 1 ? span / static_cast<double>(trajectory.size() - 1) : 0.0;
  const double min_dt = 0.25 * nominal;

  std::optional<JointViolation> first;
  double min_sing = std::numbers::pi;
  // Rate history: up to three kept samples (time, joints, index).
  double t_prev2 = 0.0, t_prev1 = 0.0;
  JointVector q_prev2 = JointVector::Zero(), q_prev1 = JointVector::Zero();
  std::size_t i_prev1 = 0;
  int kept = 0;
  double inv_h_prev = 0.0;  // 1 / (t_prev1 - t_prev2)
  const double ptol = options.position_tolerance;
  const double rtol = 1.0 + options.rate_tolerance;
  std::array<double, kJointCount> v_lim{}, a_lim{};
  for (int j = 0; j < kJointCount; ++j) {
    v_lim[j] = robot.joint_max_velocity[j] * rtol;
    a_lim[j] = robot.joint_max_acceleration[j] * rtol;
  }

  ElbowSolver solver(robot, elbow, options.rotation_mode == RotationMode::Joint);
  if (!options.start_joints) {
    // Start from the turns inverse_all() picks for the first sample.
    const IkResult ik0 = inverse_with_elbow(robot, p0, elbow, hint);
    if (ik0.status == IkStatus::Ok || ik0.status == IkStatus::JointLimit) hint = ik0.q;
  }
  JointVector q = JointVector::Zero();
  std::vector<std::size_t> kept_index;  // with `record`: the samples the finite differences use
  if (record) {
    record->clear();
    record->reserve(trajectory.size());
    kept_index.reserve(trajectory.size());
  }
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const auto& s = trajectory[i];
    report.samples = i + 1;
    if (!solver.solve(s, hint, i == 0 && !options.start_joints, q)) {
      keep_earliest(first, JointViolation{ViolationKind::Unreachable, s.t, -1, 0.0, 0.0, i});
      break;  // no joints to difference past this point
    }
    hint = q;  // continuity of the turns of q1, q2 and q4
    if (record) record->push_back(JointSample{s.t, q, JointVector::Zero(), JointVector::Zero()});
    min_sing = std::min(min_sing, elbow_margin(q[1]));
    if (!first) {
      for (int j = 0; j < kJointCount; ++j) {
        const JointRange& r = robot.joint_limits[j];
        if (q[j] < r.min - ptol) {
          keep_earliest(first, JointViolation{ViolationKind::Position, s.t, j, q[j], r.min, i});
          break;
        }
        if (q[j] > r.max + ptol) {
          keep_earliest(first, JointViolation{ViolationKind::Position, s.t, j, q[j], r.max, i});
          break;
        }
      }
    }
    if (kept > 0 && s.t - t_prev1 < min_dt) continue;  // e.g. the exact end point: position only
    // Velocity at the previous kept sample (central difference over its neighbours), and
    // acceleration there (second divided difference, exact for quadratics on uneven grids).
    if (kept >= 2) {
      const double h1 = t_prev1 - t_prev2;
      const double h2 = s.t - t_prev1;
      // Reciprocals: the previous interval's is reused, and on the (usual) uniform grid the
      // span's is half of it, so most samples need one division.
      const double inv_h1 = inv_h_prev;
      const double inv_h2 = 1.0 / h2;
      const double inv_span = h1 == h2 ? 0.5 * inv_h2 : 1.0 / (h1 + h2);
      inv_h_prev = inv_h2;
      for (int j = 0; j < kJointCount; ++j) {
        const double d1 = q_prev1[j] - q_prev2[j];
        const double d2 = q[j] - q_prev1[j];
        const double vel = (d1 + d2) * inv_span;                          // central difference
        const double acc = 2.0 * (d2 * inv_h2 - d1 * inv_h1) * inv_span;  // second divided difference
        if (record) {
          (*record)[i_prev1].velocity[j] = vel;
          (*record)[i_prev1].acceleration[j] = acc;
        }
        const double av = std::abs(vel);
        const double aa = std::abs(acc);
        if (av > report.peak_velocity[j]) report.peak_velocity[j] = av;
        if (aa > report.peak_acceleration[j]) report.peak_acceleration[j] = aa;
        if (av > v_lim[j] && !first)
          first =
              JointViolation{ViolationKind::Velocity, t_prev1, j, vel, robot.joint_max_velocity[j], i_prev1};
        if (aa > a_lim[j] && !first)
          first = JointViolation{ViolationKind::Acceleration,     t_prev1, j, acc,
                                 robot.joint_max_acceleration[j], i_prev1};
      }
    } else if (kept == 1) {
      // First interval: its velocity is a lower bound for the velocity near the start.
      const double inv_h = 1.0 / (s.t - t_prev1);
      inv_h_prev = inv_h;
      for (int j = 0; j < kJointCount; ++j) {
        const double v = (q[j] - q_prev1[j]) * inv_h;
        if (record) (*record)[i_prev1].velocity[j] = v;
        report.peak_velocity[j] = std::max(report.peak_velocity[j], std::abs(v));
        if (!first && std::abs(v) > v_lim[j])
          first =
              JointViolation{ViolationKind::Velocity, t_prev1, j, v, robot.joint_max_velocity[j], i_prev1};
      }
    }
    t_prev2 = t_prev1;
    q_prev2 = q_prev1;
    t_prev1 = s.t;
    q_prev1 = q;
    i_prev1 = i;
    ++kept;
    if (record) kept_index.push_back(i);
  }
  report.min_singularity_distance = min_sing;
  report.violation = first;
  report.status = first ? FeasibilityStatus::Violation : FeasibilityStatus::Feasible;
  if (record && !kept_index.empty()) {
    auto& r = *record;
    const std::size_t n = kept_index.size();
    // The ends have no central difference: the first sample keeps the first interval's velocity
    // (what the check bounds there) and its neighbour's acceleration, the last repeats its
    // neighbour's rates. So every value is one the check compared with the limits.
    if (n >= 2) {
      const JointSample a = r[kept_index[n - 2]];
      JointSample& b = r[kept_index[n - 1]];
      b.velocity = a.velocity;
      b.acceleration = a.acceleration;
      if (n >= 3) r[kept_index[0]].acceleration = r[kept_index[1]].acceleration;
    }
    // Samples the differences skipped repeat their predecessor's rates.
    std::size_t k = 0;
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (k < n && kept_index[k] == i) {
        ++k;
        continue;
      }
      if (i > 0) {
        r[i].velocity = r[i - 1].velocity;
        r[i].acceleration = r[i - 1].acceleration;
      }
    }
  }
  return report;
}

}  // namespace

FeasibilityReport check_joint_feasibility(const ScaraParameters& robot, const SampledTrajectory& trajectory,
                                          const FeasibilityOptions& options) {
  return check(robot, trajectory, options, nullptr);
}

JointTrajectory joint_trajectory(const ScaraParameters& robot, const SampledTrajectory& trajectory,
                                 const FeasibilityOptions& options) {
  JointTrajectory out;
  out.report = check(robot, trajectory, options, &out.samples);
  return out;
}

}  // namespace pickline::kinematics
