#pragma once
// Private: the level-move rule (pickline/pick/level_move.hpp) precomputed for one start point E,
// with the closed-form critical points it adds on a workpiece path (docs/prediction.md, section 5).
#include <array>
#include <cstddef>
#include <optional>

#include "pickline/pick/level_move.hpp"

namespace pickline::pick::detail {

// Sub-rules, as bits, so that a stretch only pays for the rules that can bite there.
enum LevelRule : unsigned {
  kRuleAreaInner = 1u,  // area.r_min around area.base
  kRuleArmInner = 2u,   // the held elbow's inner circle (q2 limit)
  kRuleArmOuter = 4u,   // the held elbow's outer circle (q2 limit, target only: the disc is convex)
  kRuleQ1Low = 8u,      // q1 >= q1.min along the line
  kRuleQ1High = 16u,    // q1 <= q1.max along the line
  kAllRules = 31u,
};

// Candidate x positions on a workpiece path where the verdict of the rule may change.
struct LevelEvents {
  std::array<double, 32> x{};
  std::size_t count{0};
  void add(double v) noexcept {
    if (count < x.size()) x[count++] = v;
  }
};

// Why the start E is not admissible (validate_level_move_start's message).
enum class StartProblem { None, InsideInnerCircle, OutOfReach, Q1Limit, Q2Limit };

class LevelMoveModel {
 public:
  LevelMoveModel(const PickArea& area, const std::optional<LevelMoveArm>& arm, Point2 from) noexcept;

  [[nodiscard]] StartProblem start_problem() const noexcept { return start_problem_; }
  [[nodiscard]] double start_q1() const noexcept { return q1_e_; }
  [[nodiscard]] double start_q2() const noexcept { return q2_e_; }
  [[nodiscard]] bool has_arm() const noexcept { return has_arm_; }

  // The verdict for the level move E -> to, checking only the sub-rules in `rules`.
  [[nodiscard]] LevelMoveBlock block(Point2 to, unsigned rules = kAllRules) const noexcept;

  // The sub-rules that can block a move from E to some point of the path piece y = `y`,
  // x in [xa, xb] (the moves sweep the triangle E, (xa, y), (xb, y)).
  [[nodiscard]] unsigned active_rules(double y, double xa, double xb) const noexcept;

  // Appends the x in (xa, xb) on y = `y` where the verdict of `rules` can change: the path's
  // crossings of the rule's circles and of the tangents from E to them (closed form).
  void events(unsigned rules, double y, double xa, double xb, LevelEvents& out) const noexcept;

 private:
  [[nodiscard]] bool q1_breaks(Point2 to, unsigned rules) const noexcept;
  void circle_events(double cx, double cy, double radius, bool tangents, double y, double xa, double xb,
                     LevelEvents& out) const noexcept;

  double ex_, ey_;
  // area inner circle (radius with the slack taken off; 0 = none)
  double acx_, acy_, ar_;
  // arm
  bool has_arm_{false};
  double bx_{0.0}, by_{0.0}, cos_{1.0}, sin_{0.0};
  double a1_{1.0}, a2_{1.0}, sigma_{1.0};
  double q1_lo_{0.0}, q1_hi_{0.0};
  double q1_e_{0.0}, q2_e_{0.0}, beta_e_{0.0};
  double ebx_{0.0}, eby_{0.0};  // E in the base frame
  double rho_in_{0.0};          // held elbow's inner radius, slack taken off (>= 1e-6)
  double rho_out_{0.0};         // held elbow's outer radius, slack added
  // q1 limit circles: centre = elbow joint at q1 = limit, radius a2; cell frame and base frame
  std::array<double, 2> jx_{}, jy_{}, jbx_{}, jby_{};
  StartProblem start_problem_{StartProblem::None};
};

// validate_level_move_start for an already built model.
[[nodiscard]] Validation start_validation(const LevelMoveModel& m, const PickArea& area,
                                          const std::optional<LevelMoveArm>& arm, Point2 from,
                                          const char* field);

}  // namespace pickline::pick::detail
