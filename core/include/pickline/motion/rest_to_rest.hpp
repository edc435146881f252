#pragma once
//! \file The rest-to-rest S-curve time law (v_s = v_e = 0) in closed form, with its constants
//! computed once per set of limits. This is the one implementation of the law: the door path's
//! time model (path::door_times), motion::rest_to_rest_duration / rest_to_rest_distance and the
//! pick prediction all call it.
//!
//! With a = a_max, J = J_max, F and c = a^2 / J (paper eqs. (2)-(9), (14), corrected as in
//! docs/scurve.md: v_max1 = v_s + a^2/J, not a/J):
//!   v1 = min(c, F),  R2 = 2 v1 sqrt(v1 / J),  R3 = F (a/J + F/a) if F > c, else R2
//!   part I   (L <= R2):      t_acc = t_dec = 2 sqrt(v_max / J)       eq. (5),  L = v_max t_acc
//!   part II  (R2 < L <= R3): t_acc = t_dec = a/J + v_max / a         eq. (7),  L = v_max t_acc
//!   part III (L > R3):       t_acc = a/J + F/a (2 sqrt(F/J) if F <= c), L = F t_acc + F t_con
//!                                                                    eqs. (8), (9)
//!   T = t_acc + t_dec + t_con                                        eq. (14)
//! The paper's single unknown u of a part is v_max (parts I, II) or t_con (part III).
//!
//! Units: mm, s, mm/s, mm/s^2, mm/s^3.

#include "pickline/motion/scurve.hpp"

namespace pickline::motion {

//! The rest-to-rest law for one set of limits (limits must be valid: each > 0, finite).
struct RestToRestLaw {
  double a{0.0};   //!< a_max [mm/s^2]
  double j{0.0};   //!< J_max [mm/s^3]
  double f{0.0};   //!< F [mm/s]
  double c{0.0};   //!< a_max^2 / J_max: peak velocity at which a constant-acceleration phase starts [mm/s]
  double v1{0.0};  //!< min(c, F): peak velocity at the end of part I [mm/s]
  bool has_part2{false};  //!< F > c: part II exists
  double r2{0.0};         //!< R2: longest distance of part I [mm]
  double r3{0.0};         //!< R3: longest distance without cruise (= R2 without part II) [mm]
  double t_r2{0.0};       //!< duration at L = R2 [s]
  double t_r3{0.0};       //!< duration at L = R3 [s]
  double t_acc3{0.0};     //!< t_acc = t_dec of part III [s]

  RestToRestLaw() = default;
  //! Precomputes the constants for `limits` (valid limits).
  explicit RestToRestLaw(const MotionLimits& limits) noexcept;

  //! Part of a distance [mm]: I (L <= R2), II (R2 < L <= R3), III (L > R3).
  [[nodiscard]] Part part(double distance) const noexcept;
  //! Duration [s] of a rest-to-rest move over `distance` [mm] (0 for distance <= 0).
  [[nodiscard]] double duration(double distance) const noexcept;
  //! Inverse of duration(): the distance [mm] covered in `duration` [s] (0 for duration <= 0).
  [[nodiscard]] double distance(double duration) const noexcept;

  //! The distance covered in a given time and its rate d distance / d duration [mm/s].
  struct Reach {
    double distance{0.0};  //!< [mm]
    double rate{0.0};      //!< d distance / d duration [mm/s]
  };
  //! distance(duration) with its derivative.
  [[nodiscard]] Reach reach(double duration) const noexcept;

  //! The paper's unknown of part p for a distance [mm]: v_max [mm/s] (parts I, II) or t_con [s]
  //! (part III); the distance is clamped to >= 0.
  [[nodiscard]] double unknown(Part p, double distance) const noexcept;

  //! A point of the law in the paper's unknown, with derivatives.
  struct Point {
    double distance{0.0};    //!< L(u) [mm]
    double duration{0.0};    //!< T(u) [s]
    double d_distance{0.0};  //!< dL/du [mm per unit of u]
    double d_duration{0.0};  //!< dT/du [s per unit of u] (+inf at u = 0 in part I)
  };
  //! L, T and their derivatives at the unknown u of part p (eqs. (5)-(9), (14)).
  [[nodiscard]] Point at(Part p, double u) const noexcept;
};

}  // namespace pickline::motion
