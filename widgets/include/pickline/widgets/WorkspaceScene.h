#pragma once
//! \file What the 2D workspace view (and the 3D view) draw: the cell and one pick problem with its
//! critical points and predictions. Plain data built from core results (no Qt).

#include <string>
#include <vector>

#include "pickline/cell/cell.hpp"
#include "pickline/common/validation.hpp"
#include "pickline/pick/critical_points.hpp"
#include "pickline/pick/prediction.hpp"
#include "pickline/widgets/LiveRobotPose.h"

namespace pickline::widgets {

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
