#pragma once
//! \file What the 2D workspace view (and the 3D view) draw: the cell and one pick problem with its
//! critical points and predictions. Plain data built from core results (no Qt).

#include <optional>
#include <string>
#include <vector>

#include "pickline/cell/cell.hpp"
#include "pickline/common/validation.hpp"
#include "pickline/pick/critical_points.hpp"
#include "pickline/pick/prediction.hpp"
#include "pickline/pick/tracking_prediction.hpp"
#include "pickline/widgets/LiveRobotPose.h"

namespace pickline::widgets {

//! The tracking pick drawn over the scene (cell frame): the tool's path from E to the meeting
//! point M, the follow segment on the belt (M to the leave point, the grip in between) and the
//! leave to its end. Built by makeTrackingOverlay() from the core's plan.
struct TrackingOverlay {
  bool planned{false};            //!< false: `reason` says why there is no tracking pick
  std::string reason;             //!< the core's status in words when not planned
  std::vector<pick::Point2> path;  //!< the tool's x, y at T_s samples from now to the end [mm]
  pick::Point2 meeting;           //!< M: where the tool meets the workpiece (moving with it) [mm]
  pick::Point2 grip;              //!< the workpiece at the grip's start [mm]
  pick::Point2 leave;             //!< where the follow ends and the leave starts [mm]
  pick::Point2 end;               //!< where the leave ends, at rest [mm]
  double meetTime{0.0};           //!< T_m since now [s]
  double gripStart{0.0};          //!< [s]
  double leaveStart{0.0};         //!< [s]
  double duration{0.0};           //!< [s]
};

//! The overlay of a tracking pick plan (belt frame, as pick::plan_tracking_pick gives it) mapped
//! to the cell frame of `cell` (cell::belt_frame); the path sampled at `period` [s] (at most 2,000
//! points: a coarser step for a long plan).
[[nodiscard]] TrackingOverlay makeTrackingOverlay(const cell::Cell& cell, const pick::TrackingPickPlan& plan,
                                                  double period);

//! Everything the workspace view draws (computed by the app layer). Every position is in the
//! cell frame: the app maps the belt-frame problem and its answers with cell::in_cell_frame
//! (cell/pick_problem.hpp); for a -x belt the workpiece moves towards -x.
struct WorkspaceScene {
  cell::Cell cell;                                  //!< conveyors, camera, window, place points, robot base
  pick::PredictionInput input;                      //!< E, D, v_c and the pick area (annulus + window), cell frame
  bool criticalValid{false};                        //!< false when the input is invalid
  pick::CriticalPoints critical;                    //!< critical points and intervals, cell frame
  std::vector<pick::PredictionResult> predictions;  //!< one per method (any order), pick points in the cell frame
  pick::Method selected{pick::Method::Proposed};    //!< drawn solid; the others ghosted
  std::string message;                              //!< shown when not empty (e.g. an invalid input)
  std::vector<std::string> problems;                //!< why the shown pick cannot be executed (red list)
  std::string stale;  //!< not empty: an input is invalid and this is the last valid scene (the reason)
  //! Tracking mode: the tracking pick (drawn solid; the static picks of `predictions` are then
  //! drawn ghosted for comparison). Empty: static mode.
  std::optional<TrackingOverlay> tracking;
  LiveRobotPose live;                               //!< the live arm (WorkspaceView::setLivePose; setScene keeps it)
};

//! "the path of D meets parts II and III (not I)" for the trajectory case (what alpha, beta and
//! gamma mean in the paper).
[[nodiscard]] std::string trajectoryCaseText(pick::TrajectoryCase c);

//! The scene of one pick problem: `critical` is used when `inputValidation` is ok, otherwise the
//! validation message is shown instead of the critical points.
[[nodiscard]] WorkspaceScene makeWorkspaceScene(const cell::Cell& cell, const pick::PredictionInput& input,
                                                const Validation& inputValidation,
                                                const pick::CriticalPoints& critical,
                                                std::vector<pick::PredictionResult> predictions,
                                                pick::Method selected);

}  // namespace pickline::widgets
