#pragma once
// An independent rest-to-rest S-curve for tests of the limit fit: durations from the closed form
// solved by bisection on the peak velocity (distance without cruise = v_p (t_j + v_p / a) with
// t_j = a / J above c = a^2 / J, else 2 v_p sqrt(v_p / J)), position by integrating the jerk
// sequence (+J, 0, -J, cruise, -J, 0, +J). Shares nothing with core/motion.
#include <algorithm>
#include <array>
#include <cmath>

namespace pickline::testing {

struct Law {
  double F, a, J;
};

// Segment durations of the rest-to-rest move of length L (independent closed form + bisection).
inline std::array<double, 7> durations(double L, const Law& k) {
  const auto accTime = [&](double v, double& tj, double& ta) {
    const double c = k.a * k.a / k.J;
    if (v <= c) {
      tj = std::sqrt(v / k.J);
      ta = 0.0;
    } else {
      tj = k.a / k.J;
      ta = v / k.a - tj;
    }
    return 2.0 * tj + ta;
  };
  double tj = 0.0, ta = 0.0;
  const double dF = k.F * accTime(k.F, tj, ta);  // distance of accelerating to F and back
  double vp = k.F, cruise = 0.0;
  if (dF <= L) {
    cruise = (L - dF) / k.F;
  } else {
    double lo = 0.0, hi = k.F;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (mid * accTime(mid, tj, ta) < L ? lo : hi) = mid;
    }
    vp = 0.5 * (lo + hi);
  }
  accTime(vp, tj, ta);
  return {tj, ta, tj, cruise, tj, ta, tj};
}

// Position [mm] at time t of the move with those durations (piecewise-constant jerk integrated).
inline double position(const std::array<double, 7>& d, const Law& k, double t) {
  const double jerk[7] = {k.J, 0.0, -k.J, 0.0, -k.J, 0.0, k.J};
  double s = 0.0, v = 0.0, a = 0.0;
  for (int i = 0; i < 7 && t > 0.0; ++i) {
    const double h = std::min(t, d[static_cast<std::size_t>(i)]);
    s += v * h + a * h * h / 2.0 + jerk[i] * h * h * h / 6.0;
    v += a * h + jerk[i] * h * h / 2.0;
    a += jerk[i] * h;
    t -= h;
  }
  return s;
}

inline double total(const std::array<double, 7>& d) {
  double T = 0.0;
  for (double x : d) T += x;
  return T;
}

}  // namespace pickline::testing
