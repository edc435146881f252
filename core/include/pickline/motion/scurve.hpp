#pragma once
//! \file Jerk-limited 7-segment S-curve (ACC/DEC) planning along one axis or path parameter.
//!
//! The profile follows the paper's Figure 2: t1 jerk up (+J), t2 constant acceleration, t3 jerk
//! down (-J), t4 cruise, t5 jerk (-J), t6 constant deceleration, t7 jerk (+J). Zero acceleration
//! at both ends; 0 <= v_s, v_e <= F. The planner returns the time-optimal profile of the
//! acceleration-then-deceleration (7-segment) family: the velocity rises from v_s to one peak
//! v_p >= max(v_s, v_e) and falls to v_e. It uses the paper's displacement segmentation
//! (docs/scurve.md derives every closed form and lists the paper's typos). A distance shorter
//! than the direct change v_s -> v_e has no profile in this family (ShorterThanDirectChange).
//!
//! Units everywhere: mm, s, mm/s, mm/s^2, mm/s^3.

#include "pickline/common/validation.hpp"

#include <array>
#include <string_view>
#include <vector>

namespace pickline::motion {

//! Upper bounds accepted by validate(): they keep every intermediate far from overflow.
inline constexpr double kMaxDistance = 1.0e9;       //!< largest distance L [mm]
inline constexpr double kMaxVelocityLimit = 1.0e7;  //!< largest F [mm/s]
inline constexpr double kMaxAccelerationLimit = 1.0e10;  //!< largest a_max [mm/s^2]
inline constexpr double kMaxJerkLimit = 1.0e13;     //!< largest J_max [mm/s^3]
inline constexpr double kMinLimit = 1.0e-6;         //!< smallest F, a_max, J_max [unit of each]
inline constexpr std::size_t kMaxSamples = 50'000'000;  //!< most samples sample() will produce
inline constexpr double kMaxSamplePeriod = 1.0e3;       //!< largest sampling period T_s [s]

//! Kinematic limits of one motion (the paper's F, a_max, J_max).
struct MotionLimits {
  double max_velocity{450.0};       //!< F, command (cruise) velocity [mm/s], > 0
  double max_acceleration{1000.0};  //!< a_max [mm/s^2], > 0
  double max_jerk{15000.0};         //!< J_max [mm/s^3], > 0

  //! Checks every field; the message names the field and its allowed range.
  [[nodiscard]] Validation validate() const;
  bool operator==(const MotionLimits&) const = default;
};

//! One S-curve planning problem.
struct ScurveInput {
  double distance{0.0};        //!< L, distance to travel [mm], in [0, 1e9]
  double start_velocity{0.0};  //!< v_s [mm/s], in [0, F]
  double end_velocity{0.0};    //!< v_e [mm/s], in [0, F]
  MotionLimits limits;         //!< F, a_max, J_max

  //! Checks every field (limits first); the message names the field and its allowed range.
  [[nodiscard]] Validation validate() const;
  bool operator==(const ScurveInput&) const = default;
};

//! Part of the displacement segmentation a distance falls into (paper Figures 4 and 5).
//! The paper's "four parts by no more than three steps": with v_s != v_e there is a transition
//! part between R1 and R2; for rest-to-rest (door path) R1 == R2 and it vanishes, leaving the
//! paper's parts I, II, III.
enum class Part {
  I,    //!< L <= R1: no constant-acceleration segment (t2 = t6 = 0), no cruise
  I_II, //!< R1 < L <= R2: constant acceleration only on the side with the larger velocity change
  II,   //!< R2 < L <= R3: constant acceleration on both sides, no cruise
  III,  //!< L > R3: cruise at F (t4 > 0)
};

//! "I", "I-II", "II" or "III".
[[nodiscard]] std::string_view to_string(Part part) noexcept;

//! The paper's displacement segmentation by assumed maximum velocity (eqs. (2)-(4), corrected).
struct Segmentation {
  double v_max1{0.0};  //!< min(v_s, v_e) + a_max^2/J_max, clipped to [max(v_s,v_e), F] [mm/s]
  double v_max2{0.0};  //!< max(v_s, v_e) + a_max^2/J_max, clipped to [max(v_s,v_e), F] [mm/s]
  double v_max3{0.0};  //!< F [mm/s]
  double R1{0.0};      //!< displacement with peak v_max1 [mm]
  double R2{0.0};      //!< displacement with peak v_max2 [mm]
  double R3{0.0};      //!< displacement with peak v_max3 = F, i.e. start of cruise [mm]
  double shortest_distance{0.0};  //!< L_min: fastest direct change v_s -> v_e [mm]
  double shortest_time{0.0};      //!< duration of that fastest change [s]
  double velocity_low{0.0};       //!< min(v_s, v_e) [mm/s]
  double velocity_high{0.0};      //!< max(v_s, v_e) [mm/s]
  double velocity_threshold{0.0}; //!< a_max^2/J_max: largest change without constant acceleration [mm/s]

  //! Part of a distance L >= shortest_distance [mm].
  [[nodiscard]] Part classify(double distance) const noexcept;
};

//! Step 1: thresholds for given end velocities [mm/s] and limits. Inputs must be valid.
[[nodiscard]] Segmentation segment_displacement(double start_velocity, double end_velocity,
                                                const MotionLimits& limits) noexcept;

//! Distance [mm] covered by the 7-segment profile whose peak is v_peak (no cruise), i.e. the
//! paper's corrected eq. (6); v_peak in [max(v_s, v_e), F].
[[nodiscard]] double distance_for_peak(double v_peak, double start_velocity, double end_velocity,
                                       const MotionLimits& limits) noexcept;

//! Kinematic state at one instant.
struct ProfileState {
  double t{0.0};  //!< time since the start of the profile [s]
  double j{0.0};  //!< jerk [mm/s^3]
  double a{0.0};  //!< acceleration [mm/s^2]
  double v{0.0};  //!< velocity [mm/s]
  double s{0.0};  //!< position (distance travelled) [mm]
};

//! A planned S-curve: segment durations, the state at every boundary, evaluation and sampling.
struct ScurveProfile {
  ScurveInput input;                     //!< the problem this profile solves
  std::array<double, 7> durations{};     //!< t1..t7 [s]
  std::array<double, 7> jerks{};         //!< jerk applied in each segment [mm/s^3]
  std::array<ProfileState, 8> boundaries{};  //!< state at the start of each segment, then the end
  double v_peak{0.0};                    //!< highest velocity reached [mm/s]
  double duration{0.0};                  //!< total time t1 + ... + t7 [s]
  Part part{Part::I};                    //!< displacement-segmentation part of input.distance
  Segmentation segmentation;             //!< R1, R2, R3 and the assumed maximum velocities

  //! State at time t [s]; t is clamped to [0, duration].
  [[nodiscard]] ProfileState at(double t) const noexcept;
  //! Index 0..6 of the segment that contains t [s] (clamped).
  [[nodiscard]] int segment_at(double t) const noexcept;
  //! Time [s] at which the position first reaches s [mm] (clamped to [0, L]).
  [[nodiscard]] double time_at_position(double s) const noexcept;
  //! States at 0, T_s, 2 T_s, ... and at the exact end point. period [s] must be finite and > 0
  //! and duration/period + 2 <= kMaxSamples (see validate_sampling); otherwise returns empty.
  [[nodiscard]] std::vector<ProfileState> sample(double period) const;
};

//! Checks a sampling period [s] in (0, kMaxSamplePeriod] for a profile of the given duration [s]
//! (at most kMaxSamples samples).
[[nodiscard]] Validation validate_sampling(double duration, double period);

//! Outcome of plan_scurve().
enum class PlanStatus {
  Ok,                  //!< profile is valid
  InvalidInput,        //!< a field is out of range (see error)
  //! L < L_min, the distance of the fastest direct change from v_s to v_e (see
  //! shortest_distance): no acceleration-then-deceleration (7-segment) profile covers L. This
  //! does not mean that no motion exists: one that first slows below min(v_s, v_e) and then
  //! speeds up is shorter (docs/scurve.md, "Feasibility"), but it is outside the 7-segment family.
  ShorterThanDirectChange,
  //! Former name of ShorterThanDirectChange (the move can be monotone in position: v >= 0).
  InfeasibleMonotone [[deprecated("use PlanStatus::ShorterThanDirectChange")]] = ShorterThanDirectChange,
};

//! Result of planning: status, the error (field + message) and the profile when Ok.
struct PlanResult {
  PlanStatus status{PlanStatus::InvalidInput};
  Validation error;                //!< field and message when status != Ok
  double shortest_distance{0.0};   //!< L_min [mm] (set when the input was valid)
  ScurveProfile profile;           //!< valid only when status == Ok

  [[nodiscard]] bool ok() const noexcept { return status == PlanStatus::Ok; }
};

//! Plans the time-optimal S-curve for `input`. Never throws for bad input: returns the reason.
[[nodiscard]] PlanResult plan_scurve(const ScurveInput& input);

//! Fast path for rest-to-rest moves (v_s = v_e = 0): total time [s] for distance L [mm].
//! Inputs must be valid (L >= 0, limits > 0). Closed form, no allocation.
[[nodiscard]] double rest_to_rest_duration(double distance, const MotionLimits& limits) noexcept;

//! Inverse of rest_to_rest_duration: the longest distance [mm] a rest-to-rest move covers in
//! time T [s] (T >= 0). Closed form.
[[nodiscard]] double rest_to_rest_distance(double duration, const MotionLimits& limits) noexcept;

}  // namespace pickline::motion
