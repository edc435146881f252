#pragma once
//! \file Joint-space feasibility of a sampled Cartesian trajectory, and the slow-down rule.
//!
//! A trajectory is a list of timed tool poses (typically the door path sampled at T_s = 1 ms).
//! Every sample is mapped through inverse kinematics keeping the elbow chosen at the first sample
//! (the arm never flips along a move); joint velocities and accelerations are finite differences
//! of the joint samples. The first violation of a position, velocity or acceleration limit is
//! reported with its time, joint, value and limit.
//!
//! Slow-down: scaling (F, a_max, J_max) by (s, s^2, s^3) scales time by 1/s for every rest-to-rest
//! S-curve, so the geometric path is unchanged, joint velocities scale by s and joint
//! accelerations by s^2 (q' = J p', q'' = J p'' + J' p'). The required s follows in closed form
//! from the observed peaks; a resampled check confirms it (see slow_down_until_feasible()).

#include <functional>
#include <optional>
#include <string_view>
#include <vector>

#include "pickline/kinematics/scara.hpp"
#include "pickline/motion/scurve.hpp"

namespace pickline::kinematics {

//! One sample of a Cartesian trajectory in the cell frame.
struct TrajectorySample {
  double t{0.0};         //!< time since the start of the move [s]
  double x{0.0};         //!< tool x [mm]
  double y{0.0};         //!< tool y [mm]
  double z{0.0};         //!< tool z [mm]
  double rotation{0.0};  //!< tool rotation about the vertical [rad]
  bool operator==(const TrajectorySample&) const = default;
};

//! A sampled trajectory: strictly increasing times.
using SampledTrajectory = std::vector<TrajectorySample>;

//! What a violation exceeded.
enum class ViolationKind {
  Unreachable,   //!< no inverse kinematics for the sample (out of reach or the elbow's limits)
  Position,      //!< a joint position limit
  Velocity,      //!< a joint velocity limit
  Acceleration,  //!< a joint acceleration limit
};

//! "unreachable", "position", "velocity", "acceleration".
[[nodiscard]] std::string_view to_string(ViolationKind kind) noexcept;

//! The first violation along a trajectory.
struct JointViolation {
  ViolationKind kind{ViolationKind::Position};  //!< which limit
  double time{0.0};                             //!< time of the sample [s]
  int joint{0};                                 //!< joint index 0..3 (q1, q2, q3, q4); -1 for Unreachable
  double value{0.0};                            //!< offending value [rad, rad/s, rad/s^2; mm.. for q3]
  double limit{0.0};      //!< the limit it exceeded (the nearer bound for positions) [same unit]
  std::size_t sample{0};  //!< index of the sample
};

//! How TrajectorySample::rotation is read.
enum class RotationMode {
  Tool,   //!< the tool's rotation about the vertical in the cell frame [rad] (q4 follows by IK)
  Joint,  //!< q4 itself [rad]: the tool axis interpolated in joint space (SCARA controllers often
          //!< do this; q4 then never leaves the range of its end values)
};

//! Options of the feasibility check.
struct FeasibilityOptions {
  RotationMode rotation_mode{RotationMode::Tool};  //!< meaning of TrajectorySample::rotation
  //! How the elbow is chosen when start_joints is empty (Nearest: nearest to the middle of the
  //! joint ranges). With start_joints the arm keeps the elbow it has (the sign of q2).
  ElbowRule elbow_rule{ElbowRule::Nearest};
  std::optional<JointVector> start_joints;  //!< present joints [rad, mm]; also the hint for turns of q1, q4
  double position_tolerance{1e-9};          //!< slack on position limits [rad or mm], >= 0
  double rate_tolerance{1e-6};              //!< relative slack on velocity/acceleration limits, >= 0
};

//! Outcome of check_joint_feasibility().
enum class FeasibilityStatus {
  Feasible,      //!< every sample within every limit
  Violation,     //!< see violation
  InvalidInput,  //!< empty trajectory, non-finite values, times not increasing, bad robot (see error)
};

//! Result of the check, with the peak of every joint for diagnostics and for slow-down.
struct FeasibilityReport {
  FeasibilityStatus status{FeasibilityStatus::InvalidInput};  //!< overall result
  std::optional<JointViolation> violation;             //!< the first violation when status == Violation
  Validation error;                                    //!< the reason when status == InvalidInput
  Elbow elbow{Elbow::Positive};                        //!< elbow used along the trajectory
  JointVector peak_velocity{JointVector::Zero()};      //!< max |q'| per joint [rad/s, mm/s]
  JointVector peak_acceleration{JointVector::Zero()};  //!< max |q''| per joint [rad/s^2, mm/s^2]
  double min_singularity_distance{0.0};  //!< min SingularityDistance::joint over the samples [rad]
  std::size_t samples{0};                //!< number of samples checked

  [[nodiscard]] bool feasible() const noexcept { return status == FeasibilityStatus::Feasible; }
};

//! Checks a sampled trajectory against the robot's joint limits. Scans every sample (peaks are
//! over the whole trajectory) and reports the earliest violation. Never throws.
[[nodiscard]] FeasibilityReport check_joint_feasibility(const ScaraParameters& robot,
                                                        const SampledTrajectory& trajectory,
                                                        const FeasibilityOptions& options = {});

//! The joints at one sample of a checked trajectory.
struct JointSample {
  double t{0.0};                                  //!< time of the sample [s]
  JointVector position{JointVector::Zero()};      //!< q1, q2 [rad], q3 [mm], q4 [rad]
  JointVector velocity{JointVector::Zero()};      //!< q' [rad/s, mm/s]: the check's central difference
                                                  //!< (the first interval's at the first sample, the
                                                  //!< neighbour's at the last)
  JointVector acceleration{JointVector::Zero()};  //!< q'' [rad/s^2, mm/s^2]: the check's second divided
                                                  //!< difference (the neighbour's at both ends)
};

//! A checked trajectory with its joints: what a joint-space plot draws.
struct JointTrajectory {
  FeasibilityReport report;          //!< exactly check_joint_feasibility()'s result
  std::vector<JointSample> samples;  //!< one per sample up to the first unreachable one; a sample
                                     //!< the finite differences skip (closer than a quarter of the
                                     //!< spacing, e.g. the exact end point) repeats its predecessor's rates
};

//! check_joint_feasibility() that also keeps the joints of every sample: the same inverse
//! kinematics, elbow, turns and finite differences, so the peaks over `samples` are the report's
//! peak_velocity / peak_acceleration and the violation is at one of the samples.
[[nodiscard]] JointTrajectory joint_trajectory(const ScaraParameters& robot, const SampledTrajectory& trajectory,
                                               const FeasibilityOptions& options = {});

//! What to do when a planned move violates a joint limit (a cell setting).
enum class JointLimitHandling {
  Reject,    //!< give up the pick
  SlowDown,  //!< scale F, a_max, J_max by (s, s^2, s^3) until the joint limits hold
};

//! "reject" or "slow_down".
[[nodiscard]] std::string_view to_string(JointLimitHandling handling) noexcept;

//! Limits scaled for a time scaling by s in (0, 1]: (s F, s^2 a_max, s^3 J_max).
[[nodiscard]] motion::MotionLimits scale_limits(const motion::MotionLimits& limits, double s) noexcept;

//! The largest s in (0, 1] that, by exact time scaling, brings the report's peaks within the robot's
//! velocity and acceleration limits; 1 if they already hold. Position violations cannot be
//! fixed by slowing down: returns 0 for them (and for unreachable samples).
[[nodiscard]] double required_time_scale(const ScaraParameters& robot, const FeasibilityReport& report,
                                         const FeasibilityOptions& options = {}) noexcept;

//! Builds the sampled trajectory of one move for the given limits (e.g. the door path at 1 ms).
using TrajectoryBuilder = std::function<SampledTrajectory(const motion::MotionLimits& limits)>;

//! Result of slow_down_until_feasible().
struct SlowDownResult {
  bool feasible{false};         //!< a scale was found at which every limit holds
  double scale{1.0};            //!< s applied to the limits (1 = unchanged)
  motion::MotionLimits limits;  //!< the scaled limits
  FeasibilityReport report;     //!< the check at the final scale (or the first failing one)
  int iterations{0};            //!< trajectories built and checked
};

//! Slow-down option: builds the trajectory with `limits`, checks it, and when only velocity or
//! acceleration limits are exceeded scales the limits by the closed-form s (times a 0.99 margin,
//! repeated while finite differences still report a violation) down to `min_scale`. With
//! JointLimitHandling::Reject use check_joint_feasibility() directly.
[[nodiscard]] SlowDownResult slow_down_until_feasible(const ScaraParameters& robot,
                                                      const TrajectoryBuilder& build,
                                                      const motion::MotionLimits& limits,
                                                      const FeasibilityOptions& options = {},
                                                      double min_scale = 0.05, int max_iterations = 8);

}  // namespace pickline::kinematics
