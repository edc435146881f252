#pragma once
//! \file The robot's live pose as the views draw it (from a controller's feedback, mapped to the
//! cell frame by the app layer). Plain data, no Qt.

#include <array>
#include <string>

#include "pickline/pick/prediction.hpp"

namespace pickline::widgets {

//! One live pose of the SCARA arm, cell frame.
struct LiveRobotPose {
  bool valid{false};          //!< false: nothing is drawn (no feedback, or the link is down)
  bool stale{false};          //!< true: the last pose of a lost link (drawn greyed)
  pick::Point2 tool;          //!< tool centre point (x, y) [mm], cell frame
  pick::Point2 elbow;         //!< the elbow joint (end of link 1) [mm], cell frame
  double z{0.0};              //!< tool height [mm], cell frame
  double r{0.0};              //!< tool rotation about z [rad], cell frame
  //! The controller's joints (QActual): q1, q2 [rad], q3 [mm], q4 [rad]; the 3D view poses its
  //! live arm with them.
  std::array<double, 4> joints{0.0, 0.0, 0.0, 0.0};
  double tcpSpeed{0.0};       //!< |v| of the tool [mm/s]
  std::string condition;      //!< "idle", "running", "alarm", ... (the controller's mode)
  bool operator==(const LiveRobotPose&) const = default;
};

}  // namespace pickline::widgets
