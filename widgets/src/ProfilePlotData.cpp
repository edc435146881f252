#include "pickline/widgets/ProfilePlotData.h"

#include <array>
#include <cmath>

namespace pickline::widgets {

std::vector<PlotMove> doorPathMoves(const path::DoorPath& path) {
  const double tUp = path.up_profile.duration, tLevel = path.level_profile.duration;
  const double sUp = path.up_profile.input.distance, sLevel = path.level_profile.input.distance;
  return {{"up", 0.0, 0.0, path.up_profile},
          {"level", tUp, sUp, path.level_profile},
          {"down", tUp + tLevel, sUp + sLevel, path.down_profile}};
}

std::vector<motion::ProfileState> doorPathSamples(const path::DoorPath& path, double period) {
  std::vector<motion::ProfileState> out;
  const auto moves = doorPathMoves(path);
  const double total = moves.back().timeOffset + moves.back().profile.duration;
  if (!motion::validate_sampling(total, period).ok()) return out;
  const auto n = static_cast<std::size_t>(std::floor(total / period));
  out.reserve(n + 2);
  // Samples walk forward in time: the move index only ever advances.
  std::size_t move = 0;
  const auto stateAt = [&](double t) {
    while (move + 1 < moves.size() && t >= moves[move + 1].timeOffset) ++move;
    const PlotMove& m = moves[move];
    motion::ProfileState s = m.profile.at(t - m.timeOffset);
    s.t = t;
    s.s += m.positionOffset;
    return s;
  };
  for (std::size_t k = 0; k <= n; ++k) out.push_back(stateAt(static_cast<double>(k) * period));
  if (out.back().t < total) out.push_back(stateAt(total));
  return out;
}

std::vector<SegmentRow> segmentRows(const ProfilePlotData& data) {
  std::vector<SegmentRow> rows;
  rows.reserve(7 * data.moves.size());
  for (const auto& m : data.moves) {
    const auto& p = m.profile;
    for (int k = 0; k < 7; ++k) {
      SegmentRow r;
      r.move = m.label;
      r.segment = k + 1;
      r.duration = p.durations[static_cast<std::size_t>(k)];
      r.start = p.boundaries[static_cast<std::size_t>(k)];
      r.end = p.boundaries[static_cast<std::size_t>(k) + 1];
      // Within a segment the jerk is constant: the boundary states carry the next segment's.
      r.start.j = r.end.j = p.jerks[static_cast<std::size_t>(k)];
      r.t_start = m.timeOffset + r.start.t;
      r.start.t += m.timeOffset;
      r.end.t += m.timeOffset;
      r.start.s += m.positionOffset;
      r.end.s += m.positionOffset;
      rows.push_back(r);
    }
  }
  return rows;
}

ProfilePlotData scurvePlotData(const motion::ScurveProfile& profile,
                               std::vector<motion::ProfileState> samples) {
  ProfilePlotData d;
  d.moves.push_back({"level", 0.0, 0.0, profile});
  d.samples = std::move(samples);
  return d;
}

ProfilePlotData doorPlotData(const path::DoorPath& path, std::vector<motion::ProfileState> samples) {
  ProfilePlotData d;
  d.moves = doorPathMoves(path);
  d.samples = std::move(samples);
  return d;
}

ProfilePlotData trackingPlotData(const pick::TrackingPickPlan& plan, double period) {
  ProfilePlotData d;
  if (!plan.planned()) {
    d.title = "No tracking pick: " + std::string(pick::to_string(plan.status));
    return d;
  }
  if (!motion::validate_sampling(plan.duration, period).ok()) return d;
  // The axes' limits as planned: x, y of the intercept, z of the follow's descent.
  std::array<motion::MotionLimits, 3> limits{};
  if (plan.intercept.profile.axes.size() >= 2) {
    limits[0] = plan.intercept.profile.axes[0].input.limits;
    limits[1] = plan.intercept.profile.axes[1].input.limits;
  }
  limits[2] = plan.follow.descent_profile.input.limits;
  d.axes = {{"x (belt)", {}, limits[0]}, {"y", {}, limits[1]}, {"z", {}, limits[2]}};
  const auto n = static_cast<std::size_t>(std::floor(plan.duration / period));
  for (auto& a : d.axes) a.samples.reserve(n + 2);
  const auto push = [&](double t) {
    const path::TrackingSample s = plan.at(t);
    d.axes[0].samples.push_back({t, s.jx, s.ax, s.vx, s.x});
    d.axes[1].samples.push_back({t, s.jy, s.ay, s.vy, s.y});
    d.axes[2].samples.push_back({t, s.jz, s.az, s.vz, s.z});
  };
  for (std::size_t k = 0; k <= n; ++k) push(static_cast<double>(k) * period);
  if (d.axes[0].samples.back().t < plan.duration) push(plan.duration);
  d.samples = d.axes[0].samples;
  const double tRise = plan.rise.duration;
  d.phases = {{"rise", 0.0, tRise},
              {"intercept", tRise, plan.meet_time},
              {"descent", plan.meet_time, plan.grip_start},
              {"grip", plan.grip_start, plan.grip_end},
              {"lift", plan.grip_end, plan.leave_start},
              {"leave", plan.leave_start, plan.duration}};
  d.title = "Tracking pick";
  d.figures = {{"T_m", plan.meet_time},
               {"follow", plan.leave_start - plan.meet_time},
               {"T", plan.duration}};
  return d;
}

}  // namespace pickline::widgets
