// Step 5 of the synchronized axis planner: one duration for several axes. Without a requested
// duration: start at the largest minimum and move up past any axis' blocked interval
// (earliest_from) until every axis can take it; this ends because every axis' last interval is
// unbounded and each pass either stops or raises T to the start of a later interval.
#include <fmt/format.h>

#include <cmath>
#include <string>

#include "sync_family.hpp"

namespace pickline::motion {

SyncPlanResult plan_synchronized(std::span<const AxisMoveInput> axes, std::optional<double> duration) {
  SyncPlanResult result;
  if (axes.empty() || axes.size() > 16) {
    result.status = SyncStatus::InvalidInput;
    result.error = Validation::invalid("axes", fmt::format("axes must hold 1 to 16 axis moves, got {}", axes.size()));
    return result;
  }
  for (std::size_t k = 0; k < axes.size(); ++k) {
    if (auto v = axes[k].validate(); !v.ok()) {
      result.status = SyncStatus::InvalidInput;
      result.error = with_prefix(fmt::format("axes[{}].", k).c_str(), v);
      return result;
    }
  }
  result.durations.reserve(axes.size());
  for (const AxisMoveInput& a : axes) result.durations.push_back(axis_durations(a));

  double T = 0.0;
  if (duration) {
    T = *duration;
    if (!(std::isfinite(T) && T >= 0.0)) {
      result.status = SyncStatus::InvalidInput;
      result.error = Validation::invalid("duration", fmt::format("duration must be a finite number >= 0 s, got {}", T));
      return result;
    }
    for (std::size_t k = 0; k < axes.size(); ++k) {
      const AxisDurations& ds = result.durations[k];
      if (T < ds.minimum() * (1.0 - 1e-12) - 1e-12) {
        result.status = SyncStatus::BelowMinimumDuration;
        result.error = Validation::invalid(fmt::format("axes[{}].duration", k),
                                           fmt::format("duration must be at least axis {}'s minimum {:.9g} s, got {:.9g} s",
                                                       k, ds.minimum(), T));
        return result;
      }
      if (!ds.contains(T)) {
        result.status = SyncStatus::DurationBlocked;
        result.error = Validation::invalid(
            fmt::format("axes[{}].duration", k),
            fmt::format("duration {:.9g} s lies in a blocked interval of axis {}; its next reachable duration is {:.9g} s",
                        T, k, ds.earliest_from(T)));
        return result;
      }
    }
  } else {
    for (const AxisDurations& ds : result.durations) T = std::max(T, ds.minimum());
    for (int pass = 0; pass < 64; ++pass) {
      double next = T;
      for (const AxisDurations& ds : result.durations) next = std::max(next, ds.earliest_from(next));
      if (next == T) break;
      T = next;
    }
  }
  result.profile.duration = T;
  result.profile.axes.reserve(axes.size());
  for (const AxisMoveInput& a : axes)
    result.profile.axes.push_back(detail::plan_axis_for(a, detail::admissible_pieces(detail::Family(a)), T));
  result.status = SyncStatus::Ok;
  return result;
}

}  // namespace pickline::motion
