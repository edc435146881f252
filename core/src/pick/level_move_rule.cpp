// The level-move rule (pickline/pick/level_move.hpp): is the straight level move E -> F clear of
// the inner workspace circle and within the joint limits with the elbow held? And where along a
// workpiece path can the verdict change (docs/prediction.md, section 5)?
//
// Geometry. Every rule is a circle:
//   * the inner circle r_min around area.base and the held elbow's inner circle rho_in around the
//     arm's base: the segment E-F enters a disc iff it passes closer than its radius to the centre;
//   * the held elbow's outer circle rho_out: the disc is convex and E inside, so only F matters;
//   * q1: the points where q1 = c (c = q1.min or q1.max) lie on the circle of radius a2 around the
//     elbow joint at q1 = c, J_c = base + a1 (cos(yaw + c), sin(yaw + c)). Along the segment, q1
//     followed continuously from E is q1(s) = q1_E + dphi(s) - sigma (beta(r(s)) - beta(r_E)),
//     dphi the polar angle swept around the base, beta the angle between link 1 and the base ->
//     point line (law of cosines), sigma = +-1 the elbow. q1 - c changes sign only where the
//     segment meets that circle, so q1 leaves [q1.min, q1.max] iff it does so at the midpoint of
//     one of the (at most 5) pieces the circle crossings cut the segment into, or at F.
// Along a workpiece path F(x) = (x, y_d) the verdict of a rule changes only where F crosses the
// rule's circle (the path-circle crossings) or where the moving segment becomes tangent to the
// circle (the path's crossings of the two tangents from E; the tangent at E when E lies on the
// circle). Those are closed forms; between two of them the verdict is constant.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "level_move_model.hpp"
#include "range_checks.hpp"

namespace pickline::pick {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double slack(double r) noexcept { return kLevelMoveRadiusSlack * (1.0 + r); }

// |(x, y)|: coordinates are bounded by validation (<= 1e6 mm), so the overflow guard of
// std::hypot (and its cost) is not needed in these hot paths.
inline double norm(double x, double y) noexcept { return std::sqrt(x * x + y * y); }

// Among angle + 2 pi k the value inside `range` (within the slack) closest to `hint`; if none is
// inside, the one nearest the hint (reported as a limit violation). kinematics::inverse_all's
// choice of a turn.
double choose_turn(double angle, const kinematics::JointRange& range, double hint) noexcept {
  const double near = angle + kTwoPi * std::round((hint - angle) / kTwoPi);
  if (range.contains(near, kLevelMoveAngleSlack)) return near;
  double best = near, best_cost = std::numeric_limits<double>::infinity();
  const double k_lo = std::ceil((range.min - kLevelMoveAngleSlack - near) / kTwoPi);
  const double k_hi = std::floor((range.max + kLevelMoveAngleSlack - near) / kTwoPi);
  for (double k = k_lo; k <= k_hi && k - k_lo < 8.0; k += 1.0) {
    const double c = near + k * kTwoPi;
    if (std::abs(c - hint) < best_cost) {
      best = c;
      best_cost = std::abs(c - hint);
    }
  }
  return best;
}

double dist2_point_segment(double px, double py, double ax, double ay, double bx, double by) noexcept {
  const double vx = bx - ax, vy = by - ay;
  const double wx = px - ax, wy = py - ay;
  const double len2 = vx * vx + vy * vy;
  const double t = len2 > 0.0 ? std::clamp((wx * vx + wy * vy) / len2, 0.0, 1.0) : 0.0;
  const double dx = wx - t * vx, dy = wy - t * vy;
  return dx * dx + dy * dy;
}

// Squared distance from P to the triangle (a, b, c) (0 inside).
double dist2_point_triangle(double px, double py, double ax, double ay, double bx, double by, double cx,
                            double cy) noexcept {
  auto cross = [](double ux, double uy, double vx, double vy) { return ux * vy - uy * vx; };
  const double d1 = cross(bx - ax, by - ay, px - ax, py - ay);
  const double d2 = cross(cx - bx, cy - by, px - bx, py - by);
  const double d3 = cross(ax - cx, ay - cy, px - cx, py - cy);
  const bool has_neg = d1 < 0.0 || d2 < 0.0 || d3 < 0.0;
  const bool has_pos = d1 > 0.0 || d2 > 0.0 || d3 > 0.0;
  if (!(has_neg && has_pos) && (has_neg || has_pos)) return 0.0;  // inside a non-degenerate triangle
  return std::min({dist2_point_segment(px, py, ax, ay, bx, by), dist2_point_segment(px, py, bx, by, cx, cy),
                   dist2_point_segment(px, py, cx, cy, ax, ay)});
}

}  // namespace

namespace detail {

LevelMoveModel::LevelMoveModel(const PickArea& area, const std::optional<LevelMoveArm>& arm,
                               Point2 from) noexcept
    : ex_(from.x), ey_(from.y), acx_(area.base.x), acy_(area.base.y), ar_(0.0) {
  if (area.r_min > 0.0) {
    ar_ = std::max(area.r_min - slack(area.r_min), 0.0);
    if (norm(ex_ - acx_, ey_ - acy_) < area.r_min - 0.5 * slack(area.r_min))
      start_problem_ = StartProblem::InsideInnerCircle;
  }
  if (!arm) return;
  has_arm_ = true;
  const LevelMoveArm& a = *arm;
  bx_ = a.base.x;
  by_ = a.base.y;
  cos_ = std::cos(a.yaw);
  sin_ = std::sin(a.yaw);
  a1_ = a.link_lengths[0];
  a2_ = a.link_lengths[1];
  sigma_ = a.elbow == kinematics::Elbow::Positive ? 1.0 : -1.0;
  q1_lo_ = a.q1.min;
  q1_hi_ = a.q1.max;

  // E's joints with the held elbow (kinematics::inverse_with_elbow's geometry and turn choice:
  // q2 = sigma acos(c2), q1 = atan2(y_b, x_b) - sigma beta, beta the angle between link 1 and the
  // base -> E line; the turn of q1 within its limits nearest the hint, of q2 nearest its
  // principal value).
  const double dx = ex_ - bx_, dy = ey_ - by_;
  ebx_ = cos_ * dx + sin_ * dy;
  eby_ = -sin_ * dx + cos_ * dy;
  const double r_e = norm(ebx_, eby_);
  const double c2_raw = (r_e * r_e - a1_ * a1_ - a2_ * a2_) / (2.0 * a1_ * a2_);
  const double c2 = std::clamp(c2_raw, -1.0, 1.0);
  const double v_e = std::acos(c2);
  beta_e_ = std::atan2(a2_ * std::sqrt(std::max(0.0, 1.0 - c2 * c2)), a1_ + a2_ * c2);
  q1_e_ = choose_turn(std::atan2(eby_, ebx_) - sigma_ * beta_e_, a.q1, a.q1_hint);
  q2_e_ = choose_turn(sigma_ * v_e, a.q2, sigma_ * v_e);
  if (start_problem_ == StartProblem::None) {
    // Out of reach beyond the inverse kinematics' slack, or the stretched pose with the negative
    // elbow (q2 = 0 belongs to the positive one).
    if (!(c2_raw <= 1.0 + 1e-12 && c2_raw >= -1.0 - 1e-12) || (sigma_ < 0.0 && c2 >= 1.0))
      start_problem_ = StartProblem::OutOfReach;
    else if (!a.q1.contains(q1_e_, kLevelMoveAngleSlack))
      start_problem_ = StartProblem::Q1Limit;
    else if (!a.q2.contains(q2_e_, kLevelMoveAngleSlack))
      start_problem_ = StartProblem::Q2Limit;
  }

  // The band of |q2| the held elbow can use without changing q2's turn: sigma |q2| + 2 pi k in
  // [q2.min, q2.max] for the k of E's q2. |q2| decreases with the distance from the base, so
  // the band is an annulus [r(v_hi), r(v_lo)].
  const double k = std::round((q2_e_ - sigma_ * v_e) / kTwoPi);
  double lo = sigma_ > 0.0 ? a.q2.min - kTwoPi * k : kTwoPi * k - a.q2.max;
  double hi = sigma_ > 0.0 ? a.q2.max - kTwoPi * k : kTwoPi * k - a.q2.min;
  lo = std::max(lo, 0.0);
  hi = std::min(hi, std::numbers::pi);
  if (!(lo <= hi)) lo = hi = v_e;  // E itself outside (start_problem_ says so)
  auto radius = [&](double v) {
    return std::sqrt(std::max(0.0, a1_ * a1_ + a2_ * a2_ + 2.0 * a1_ * a2_ * std::cos(v)));
  };
  const double rho_in = radius(hi);
  // The stretched pose (q2 = 0) belongs to the positive elbow only (kinematics::inverse_all's
  // convention, which the simulation's joint check follows): the negative elbow's outer circle
  // lies just inside a1 + a2.
  const double rho_out = sigma_ < 0.0 && lo <= 0.0 ? (a1_ + a2_) - 1e-6 * (1.0 + a1_ + a2_) : radius(lo);
  // E itself is never blocked: the inverse kinematics admits it with a 1e-9 rad slack on q2,
  // which can put it a few 1e-7 mm inside the band.
  rho_in_ = std::max(std::min(rho_in - slack(rho_in), r_e - slack(r_e)), 1e-6);
  rho_out_ = std::max(sigma_ < 0.0 && lo <= 0.0 ? rho_out : rho_out + slack(rho_out), r_e + slack(r_e));

  for (int i = 0; i < 2; ++i) {
    const double c = i == 0 ? q1_lo_ : q1_hi_;
    jbx_[i] = a1_ * std::cos(c);
    jby_[i] = a1_ * std::sin(c);
    jx_[i] = bx_ + cos_ * jbx_[i] - sin_ * jby_[i];
    jy_[i] = by_ + sin_ * jbx_[i] + cos_ * jby_[i];
  }
}

LevelMoveBlock LevelMoveModel::block(Point2 to, unsigned rules) const noexcept {
  const double fx = to.x - ex_, fy = to.y - ey_;
  const double len2 = fx * fx + fy * fy;
  // Does the segment E -> to pass closer than `radius` to (cx, cy)?
  auto closer = [&](double cx, double cy, double radius) {
    const double wx = cx - ex_, wy = cy - ey_;
    const double t = len2 > 0.0 ? std::clamp((wx * fx + wy * fy) / len2, 0.0, 1.0) : 0.0;
    const double px = wx - t * fx, py = wy - t * fy;
    return px * px + py * py < radius * radius;
  };
  if ((rules & kRuleAreaInner) && ar_ > 0.0 && closer(acx_, acy_, ar_)) return LevelMoveBlock::InnerCircle;
  if (!has_arm_) return LevelMoveBlock::None;
  if ((rules & kRuleArmInner) && closer(bx_, by_, rho_in_)) return LevelMoveBlock::JointQ2;
  if (rules & kRuleArmOuter) {
    const double dx = to.x - bx_, dy = to.y - by_;
    if (dx * dx + dy * dy > rho_out_ * rho_out_) return LevelMoveBlock::JointQ2;
  }
  if ((rules & (kRuleQ1Low | kRuleQ1High)) && q1_breaks(to, rules)) return LevelMoveBlock::JointQ1;
  return LevelMoveBlock::None;
}

bool LevelMoveModel::q1_breaks(Point2 to, unsigned rules) const noexcept {
  const double dx = to.x - bx_, dy = to.y - by_;
  const double ddx = cos_ * dx + sin_ * dy - ebx_;
  const double ddy = -sin_ * dx + cos_ * dy - eby_;
  const double A = ddx * ddx + ddy * ddy;
  if (!(A > 0.0)) return false;
  // Where the segment p(s) = e + s d meets the limit circles |p - J| = a2, 0 < s <= 1.
  std::array<double, 6> s{};
  std::size_t n = 0;
  s[n++] = 0.0;
  for (int i = 0; i < 2; ++i) {
    if (!(rules & (i == 0 ? kRuleQ1Low : kRuleQ1High))) continue;
    const double wx = ebx_ - jbx_[i], wy = eby_ - jby_[i];
    const double B = wx * ddx + wy * ddy;
    const double C = wx * wx + wy * wy - a2_ * a2_;
    const double disc = B * B - A * C;
    if (!(disc > 0.0)) continue;
    const double q = -(B + std::copysign(std::sqrt(disc), B));
    for (const double root : {q / A, q != 0.0 ? C / q : -B / A})
      if (root > 0.0 && root <= 1.0) s[n++] = root;
  }
  for (std::size_t i = 2; i < n; ++i)  // insertion sort of at most 4 roots
    for (std::size_t k = i; k > 1 && s[k - 1] > s[k]; --k) std::swap(s[k - 1], s[k]);
  s[n++] = 1.0;
  auto q1_at = [&](double t) {
    const double px = ebx_ + t * ddx, py = eby_ + t * ddy;
    const double r2 = px * px + py * py;
    const double dphi = std::atan2(ebx_ * py - eby_ * px, ebx_ * px + eby_ * py);
    const double c = std::clamp((r2 - a1_ * a1_ - a2_ * a2_) / (2.0 * a1_ * a2_), -1.0, 1.0);
    const double beta = std::atan2(a2_ * std::sqrt(std::max(0.0, 1.0 - c * c)), a1_ + a2_ * c);
    return q1_e_ + dphi - sigma_ * (beta - beta_e_);
  };
  auto beyond = [&](double q) {
    return ((rules & kRuleQ1High) && q - q1_hi_ > kLevelMoveAngleSlack) ||
           ((rules & kRuleQ1Low) && q1_lo_ - q > kLevelMoveAngleSlack);
  };
  if (beyond(q1_at(1.0))) return true;
  if (n == 2) return false;  // no crossing in (0, 1]: q1 - c keeps the sign it has at F
  for (std::size_t k = 0; k + 1 < n; ++k)
    if (beyond(q1_at(0.5 * (s[k] + s[k + 1])))) return true;
  return false;
}

unsigned LevelMoveModel::active_rules(double y, double xa, double xb) const noexcept {
  unsigned rules = 0;
  auto tri2 = [&](double px, double py) { return dist2_point_triangle(px, py, ex_, ey_, xa, y, xb, y); };
  auto d2 = [](double x, double yy) { return x * x + yy * yy; };
  if (ar_ > 0.0 && tri2(acx_, acy_) < ar_ * ar_) rules |= kRuleAreaInner;
  if (!has_arm_) return rules;
  if (tri2(bx_, by_) < rho_in_ * rho_in_) rules |= kRuleArmInner;
  if (std::max(d2(xa - bx_, y - by_), d2(xb - bx_, y - by_)) > rho_out_ * rho_out_) rules |= kRuleArmOuter;
  // The limit circle can only be crossed if it meets the triangle: min distance <= a2 <= max.
  const double lo2 = std::pow(a2_ - 1e-9 * (1.0 + a2_), 2), hi2 = std::pow(a2_ + 1e-9 * (1.0 + a2_), 2);
  for (int i = 0; i < 2; ++i) {
    const double dmax2 =
        std::max({d2(ex_ - jx_[i], ey_ - jy_[i]), d2(xa - jx_[i], y - jy_[i]), d2(xb - jx_[i], y - jy_[i])});
    if (dmax2 >= lo2 && tri2(jx_[i], jy_[i]) <= hi2) rules |= i == 0 ? kRuleQ1Low : kRuleQ1High;
  }
  return rules;
}

void LevelMoveModel::circle_events(double cx, double cy, double radius, bool tangents, double y, double xa,
                                   double xb, LevelEvents& out) const noexcept {
  auto keep = [&](double x) {
    if (x > xa && x < xb) out.add(x);
  };
  // F on the circle.
  const double dyc = y - cy;
  if (std::abs(dyc) < radius) {
    const double w = std::sqrt((radius - dyc) * (radius + dyc));
    keep(cx - w);
    keep(cx + w);
  }
  if (!tangents) return;
  // The segment tangent to the circle: the path's crossings of the tangents from E.
  auto line = [&](double dx, double dy, bool ray) {
    if (dy == 0.0) return;
    const double t = (y - ey_) / dy;
    if (ray && !(t > 0.0)) return;
    keep(ex_ + t * dx);
  };
  const double wx = ex_ - cx, wy = ey_ - cy;
  const double d = norm(wx, wy);
  if (d > radius && d > 0.0) {
    const double ux = wx / d, uy = wy / d;
    const double ca = radius / d;
    const double sa = std::sqrt((d - radius) * (d + radius)) / d;
    for (const double sg : {1.0, -1.0}) {
      const double tx = cx + radius * (ca * ux - sg * sa * uy);
      const double ty = cy + radius * (ca * uy + sg * sa * ux);
      line(tx - ex_, ty - ey_, true);
    }
  }
  // E (nearly) on the circle: the tangent at E as well (extra candidates are harmless).
  if (std::abs(d - radius) <= 1e-6 * (1.0 + radius)) line(-wy, wx, false);
}

void LevelMoveModel::events(unsigned rules, double y, double xa, double xb, LevelEvents& out) const noexcept {
  if (rules & kRuleAreaInner) circle_events(acx_, acy_, ar_, true, y, xa, xb, out);
  if (!has_arm_) return;
  if (rules & kRuleArmInner) circle_events(bx_, by_, rho_in_, true, y, xa, xb, out);
  if (rules & kRuleArmOuter) circle_events(bx_, by_, rho_out_, false, y, xa, xb, out);
  if (rules & kRuleQ1Low) circle_events(jx_[0], jy_[0], a2_, true, y, xa, xb, out);
  if (rules & kRuleQ1High) circle_events(jx_[1], jy_[1], a2_, true, y, xa, xb, out);
}

}  // namespace detail

std::string_view to_string(LevelMoveBlock block) noexcept {
  switch (block) {
    case LevelMoveBlock::None:
      return "none";
    case LevelMoveBlock::InnerCircle:
      return "inner circle";
    case LevelMoveBlock::JointQ2:
      return "joint q2 limit";
    case LevelMoveBlock::JointQ1:
      return "joint q1 limit";
  }
  return "?";
}

Validation LevelMoveArm::validate() const {
  if (!detail::in_closed(base.x, -kMaxCoordinate, kMaxCoordinate))
    return check_range("base.x", base.x, -kMaxCoordinate, kMaxCoordinate, "mm");
  if (!detail::in_closed(base.y, -kMaxCoordinate, kMaxCoordinate))
    return check_range("base.y", base.y, -kMaxCoordinate, kMaxCoordinate, "mm");
  if (!detail::in_closed(yaw, -kTwoPi, kTwoPi)) return check_range("yaw", yaw, -kTwoPi, kTwoPi, "rad");
  constexpr const char* kLinks[2] = {"link_lengths[0]", "link_lengths[1]"};
  for (std::size_t i = 0; i < 2; ++i)
    if (!detail::in_open_low(link_lengths[i], 0.0, kinematics::kMaxLinkLength))
      return check_range_open_low(kLinks[i], link_lengths[i], 0.0, kinematics::kMaxLinkLength, "mm");
  struct Range {
    const char *lo, *hi;
    const kinematics::JointRange& range;
  };
  for (const Range& r : {Range{"q1.min", "q1.max", q1}, Range{"q2.min", "q2.max", q2}}) {
    const double bound = kinematics::kMaxRevoluteRange;
    if (!detail::in_closed(r.range.min, -bound, bound))
      return check_range(r.lo, r.range.min, -bound, bound, "rad");
    if (!detail::in_closed(r.range.max, -bound, bound))
      return check_range(r.hi, r.range.max, -bound, bound, "rad");
    if (!(r.range.max > r.range.min))
      return Validation::invalid(r.hi, fmt::format("{} must be greater than {} ({:g} rad), got {:g}", r.hi,
                                                   r.lo, r.range.min, r.range.max));
  }
  if (!detail::in_closed(q1_hint, -kinematics::kMaxRevoluteRange, kinematics::kMaxRevoluteRange))
    return check_range("q1_hint", q1_hint, -kinematics::kMaxRevoluteRange, kinematics::kMaxRevoluteRange,
                       "rad");
  return Validation::valid();
}

LevelMoveArm arm_from_robot(const kinematics::ScaraParameters& robot, const kinematics::JointVector& present,
                            bool mirror_x) noexcept {
  LevelMoveArm a;
  a.base = {robot.base.x, robot.base.y};
  a.yaw = robot.base.yaw;
  a.link_lengths = robot.link_lengths;
  a.q1 = robot.joint_limits[0];
  a.q2 = robot.joint_limits[1];
  a.q1_hint = present[0];
  double q2 = present[1];
  if (mirror_x) {
    // x' = -x: a direction at angle theta becomes pi - theta, so yaw' + q1' = pi - (yaw + q1) and
    // q2' = -q2 (the mirror reverses the sense of rotation).
    a.base.x = -a.base.x;
    a.yaw = std::numbers::pi - robot.base.yaw;
    a.q1 = {-robot.joint_limits[0].max, -robot.joint_limits[0].min};
    a.q2 = {-robot.joint_limits[1].max, -robot.joint_limits[1].min};
    a.q1_hint = -present[0];
    q2 = -q2;
  }
  a.elbow = q2 >= 0.0 ? kinematics::Elbow::Positive : kinematics::Elbow::Negative;
  return a;
}

Validation validate_level_move_start(const PickArea& area, const std::optional<LevelMoveArm>& arm,
                                     Point2 from, const char* field) {
  return detail::start_validation(detail::LevelMoveModel(area, arm, from), area, arm, from, field);
}

Validation detail::start_validation(const LevelMoveModel& m, const PickArea& area,
                                    const std::optional<LevelMoveArm>& arm, Point2 from, const char* field) {
  // One error vocabulary (docs/errors.md): "<field>: E (start of the level move) must be <rule>,
  // got (x, y)", values by format_value.
  if (m.start_problem() == detail::StartProblem::None) return Validation::valid();
  const FieldName name{field, "E (start of the level move)", "mm"};
  const std::string value = fmt::format("({}, {})", format_value(from.x), format_value(from.y));
  const char* elbow = arm && arm->elbow == kinematics::Elbow::Negative ? "negative" : "positive";
  auto f = [](double v) { return format_value(v); };
  switch (m.start_problem()) {
    case detail::StartProblem::None:
      return Validation::valid();
    case detail::StartProblem::InsideInnerCircle:
      return Validation::invalid(
          name, value,
          fmt::format("at or outside the inner workspace circle (distance to area.base >= area.r_min = {} mm; "
                      "it is {} mm)",
                      f(area.r_min), f(std::hypot(from.x - area.base.x, from.y - area.base.y))));
    case detail::StartProblem::OutOfReach:
      return Validation::invalid(
          name, value,
          fmt::format("within the arm's reach with its {} elbow (distance to arm.base in [{}, {}] mm; it is {} mm)",
                      elbow, f(std::abs(arm->link_lengths[0] - arm->link_lengths[1])),
                      f(arm->link_lengths[0] + arm->link_lengths[1]),
                      f(std::hypot(from.x - arm->base.x, from.y - arm->base.y))));
    case detail::StartProblem::Q1Limit:
      return Validation::invalid(name, value,
                                 fmt::format("reachable with q1 in arm.q1 = [{}, {}] rad with the {} elbow (it "
                                             "needs q1 = {} rad)",
                                             f(arm->q1.min), f(arm->q1.max), elbow, f(m.start_q1())));
    case detail::StartProblem::Q2Limit:
      return Validation::invalid(name, value,
                                 fmt::format("reachable with q2 in arm.q2 = [{}, {}] rad with the {} elbow (it "
                                             "needs q2 = {} rad)",
                                             f(arm->q2.min), f(arm->q2.max), elbow, f(m.start_q2())));
  }
  return Validation::valid();
}

LevelMoveBlock check_level_move(const PickArea& area, const std::optional<LevelMoveArm>& arm, Point2 from,
                                Point2 to) noexcept {
  return detail::LevelMoveModel(area, arm, from).block(to);
}

}  // namespace pickline::pick
