#pragma once
//! \file What the profile plots draw, built from core results: one S-curve (the level move) or
//! the three S-curves of a door path on one time axis. Plain data and pure functions (no Qt):
//! safe to call from a worker thread.

#include <string>
#include <utility>
#include <vector>

#include "pickline/motion/scurve.hpp"
#include "pickline/path/door_path.hpp"
#include "pickline/pick/tracking_prediction.hpp"

namespace pickline::widgets {

//! One planned move placed on the plots' common time axis.
struct PlotMove {
  std::string label;              //!< "level", "up", "down"
  double timeOffset{0.0};         //!< start of the move on the common axis [s]
  double positionOffset{0.0};     //!< path length already covered at its start [mm]
  motion::ScurveProfile profile;  //!< the move as planned by the core
};

//! One axis of a multi-axis motion (the tracking pick): its samples on the plots' time axis.
struct PlotAxis {
  std::string label;                          //!< "x (belt)", "y", "z"
  std::vector<motion::ProfileState> samples;  //!< t [s], j, a, v of the axis, s = its position [mm]
  motion::MotionLimits limits;                //!< the axis' limits (dashed for the first axis)
};

//! A phase of a multi-axis motion, drawn as a labelled span between dashed boundaries.
struct PlotPhase {
  std::string label;   //!< "rise", "intercept", "descent", "grip", "lift", "leave"
  double start{0.0};   //!< [s] on the plots' time axis
  double end{0.0};     //!< [s]
};

//! What the plots show: one move (S-curve mode), several (door-path mode), or, with `axes`, a
//! multi-axis motion (tracking mode: no moves; `samples` are the first axis' samples, drawn as the
//! main series; the other axes are drawn beside them in their own colours).
struct ProfilePlotData {
  std::vector<PlotMove> moves;                //!< one: S-curve mode; more: door-path mode
  std::vector<motion::ProfileState> samples;  //!< t [s] on the common axis, j, a, v, s (s cumulative)
  std::vector<PlotAxis> axes;                 //!< tracking mode: x (belt), y, z; empty otherwise
  std::vector<PlotPhase> phases;              //!< tracking mode: the pick's phases in order
  std::string title;                          //!< tracking mode: the summary's first words (or, without axes, the whole summary)
  //! tracking mode: key figures for the summary (label, value [s]) in order, e.g. ("T_m", 0.81).
  std::vector<std::pair<std::string, double>> figures;
};

//! One of the seven segments of a plotted move (the segment table).
struct SegmentRow {
  std::string move;               //!< the move's label ("level", "up", "down")
  int segment{0};                 //!< 1..7 (t1..t7)
  double t_start{0.0};            //!< start on the plots' time axis [s]
  double duration{0.0};           //!< length of the segment [s] (0: the segment is absent)
  motion::ProfileState start;     //!< j (the segment's jerk), a, v, s at its start [mm/s^3, mm/s^2, mm/s, mm]
  motion::ProfileState end;       //!< the same at its end (s on the plots' cumulative axis)
};

//! The seven segments of every move, in order: durations and jerks of the profile, a, v, s at
//! its boundaries (ScurveProfile::boundaries), t and s offset by the move's place on the axes.
[[nodiscard]] std::vector<SegmentRow> segmentRows(const ProfilePlotData& data);

//! The moves of a door path on one time axis: "up" at 0, "level" after T_up, "down" after
//! T_up + T_level, each with the path length covered before it [s, mm].
[[nodiscard]] std::vector<PlotMove> doorPathMoves(const path::DoorPath& path);

//! Samples of a door path's three S-curves on one time axis at 0, T_s, 2 T_s, ... and the exact
//! end (t [s] from the start of the up move, s [mm] = arc length from P1). Empty when the period
//! is not valid for the path's duration (motion::validate_sampling).
[[nodiscard]] std::vector<motion::ProfileState> doorPathSamples(const path::DoorPath& path, double period);

//! Plot data of one S-curve with its samples (e.g. profile.sample(T_s)).
[[nodiscard]] ProfilePlotData scurvePlotData(const motion::ScurveProfile& profile,
                                             std::vector<motion::ProfileState> samples);
//! Plot data of a door path with its samples (doorPathSamples()).
[[nodiscard]] ProfilePlotData doorPlotData(const path::DoorPath& path,
                                           std::vector<motion::ProfileState> samples);

//! Plot data of a planned tracking pick (pick::plan_tracking_pick, belt frame: x along the belt's
//! travel): the axes x (belt), y, z sampled at 0, T_s, ... and the exact end from plan.at(t)
//! (j, a, v of each axis, s = its position [mm]); phases rise, intercept, descent, grip, lift, leave;
//! figures T_m (the meet), follow (leave_start - meet_time), T (duration). Empty data for a period
//! outside motion::validate_sampling, and for a plan that is not planned (its title then says why:
//! "No tracking pick: workpiece has left the pick area", shown as the summary).
[[nodiscard]] ProfilePlotData trackingPlotData(const pick::TrackingPickPlan& plan, double period);

}  // namespace pickline::widgets
